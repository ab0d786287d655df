#include <stdexcept>
#include <string>

#include "gl.hpp"

namespace groundstar::render::gl {

Api load(const OffscreenContext& context) {
  Api api;
#define GS_GL_LOAD(type, fn)                                                          \
  api.fn = reinterpret_cast<type>(context.proc_address("gl" #fn));                    \
  if (!api.fn) {                                                                      \
    throw std::runtime_error(context.name() + ": OpenGL function gl" #fn " missing"); \
  }
  GS_GL_FUNCTIONS(GS_GL_LOAD)
#undef GS_GL_LOAD
  return api;
}

}  // namespace groundstar::render::gl
