// The OSMesa implementation of OffscreenContext: software OpenGL (llvmpipe), no display.

#include <GL/osmesa.h>

#include <stdexcept>
#include <vector>

#include "groundstar/render/context.hpp"

namespace groundstar::render {
namespace {

class OsMesaContext final : public OffscreenContext {
 public:
  OsMesaContext() {
    // Core profile, newest first; the renderer needs 3.3.
    for (const auto& [major, minor] : {std::pair{4, 5}, std::pair{3, 3}}) {
      const int attribs[] = {OSMESA_FORMAT,
                             OSMESA_RGBA,
                             OSMESA_DEPTH_BITS,
                             0,
                             OSMESA_STENCIL_BITS,
                             0,
                             OSMESA_PROFILE,
                             OSMESA_CORE_PROFILE,
                             OSMESA_CONTEXT_MAJOR_VERSION,
                             major,
                             OSMESA_CONTEXT_MINOR_VERSION,
                             minor,
                             0};
      context_ = OSMesaCreateContextAttribs(attribs, nullptr);
      if (context_) break;
    }
    if (!context_) {
      throw std::runtime_error(
          "OSMesa: cannot create an OpenGL 3.3 core context (is libosmesa6 installed?)");
    }
    make_current();
  }
  ~OsMesaContext() override {
    if (OSMesaGetCurrentContext() == context_) OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
    OSMesaDestroyContext(context_);
  }
  OsMesaContext(const OsMesaContext&) = delete;
  OsMesaContext& operator=(const OsMesaContext&) = delete;

  void make_current() override {
    // The default framebuffer is never drawn to (the renderer has its own FBOs).
    if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, kSide, kSide)) {
      throw std::runtime_error("OSMesa: cannot make the context current");
    }
  }
  void* proc_address(const char* name) const override {
    return reinterpret_cast<void*>(OSMesaGetProcAddress(name));
  }
  std::string name() const override { return "OSMesa"; }

 private:
  static constexpr int kSide = 16;
  OSMesaContext context_ = nullptr;
  std::vector<unsigned char> buffer_ = std::vector<unsigned char>(4 * kSide * kSide);
};

}  // namespace

#if defined(__SANITIZE_ADDRESS__)
// Mesa 22's OSMesa allocates a framebuffer record in every first OSMesaMakeCurrent with a
// buffer and never frees it (OSMesaDestroyContext does not; there is no buffer list any
// more): 480 bytes per context, reproduced by a program that only creates, binds and
// destroys one context. Not ours to fix, so LeakSanitizer is told to ignore allocations
// made inside libOSMesa; everything else is still checked.
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }
// Keeps a CLI error a single line under the sanitizers (no "Suppressions used" table).
extern "C" const char* __lsan_default_options() { return "print_suppressions=0"; }
#endif

std::unique_ptr<OffscreenContext> make_osmesa_context() {
  return std::make_unique<OsMesaContext>();
}

std::unique_ptr<OffscreenContext> make_default_context() { return make_osmesa_context(); }

}  // namespace groundstar::render
