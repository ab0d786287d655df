#pragma once
// The seam between the renderer and whatever gives it an OpenGL context without a display.
// Today that is OSMesa (software, llvmpipe); an EGL-surfaceless context can replace it by
// implementing this interface. No GL types appear here.

#include <memory>
#include <string>

namespace groundstar::render {

class OffscreenContext {
 public:
  virtual ~OffscreenContext() = default;
  /// Makes the context current on this thread. Throws std::runtime_error on failure.
  virtual void make_current() = 0;
  /// The address of a GL entry point (core or extension), or null.
  virtual void* proc_address(const char* name) const = 0;
  /// What it is, for logs: "OSMesa".
  virtual std::string name() const = 0;
};

/// An OSMesa context with OpenGL 4.5 core (3.3 core at least). The renderer draws into its
/// own framebuffer objects, so the context's default framebuffer is tiny. Throws
/// std::runtime_error when OSMesa cannot create one.
[[nodiscard]] std::unique_ptr<OffscreenContext> make_osmesa_context();

/// The default off-screen context for this build (OSMesa).
[[nodiscard]] std::unique_ptr<OffscreenContext> make_default_context();

}  // namespace groundstar::render
