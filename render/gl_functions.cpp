#include "render/gl_functions.h"

#include <stdexcept>
#include <string>

namespace perigran::render {

void GlFunctions::load(const GlContext& context) {
#define PERIGRAN_LOAD_GL(type, name)                                                               \
  name = reinterpret_cast<type>(context.proc_address("gl" #name));                                 \
  if (!name) throw std::runtime_error("the GL implementation lacks gl" #name);
  PERIGRAN_GL_FUNCTIONS(PERIGRAN_LOAD_GL)
#undef PERIGRAN_LOAD_GL
}

} // namespace perigran::render
