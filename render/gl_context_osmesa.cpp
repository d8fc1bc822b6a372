// The OSMesa backend: the only file that calls OSMesa. Links libOSMesa alone (no libGL, no X),
// so it runs on headless machines; llvmpipe does the rasterisation.
#include "render/gl_context.h"

#include <GL/osmesa.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace perigran::render {

namespace {

class OsmesaContext final : public GlContext {
public:
  OsmesaContext() {
    const int attributes[] = {OSMESA_FORMAT,      OSMESA_RGBA, OSMESA_DEPTH_BITS, 0,
                              OSMESA_STENCIL_BITS, 0,           OSMESA_PROFILE,    OSMESA_CORE_PROFILE,
                              OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3,
                              0};
    context_ = OSMesaCreateContextAttribs(attributes, nullptr);
    if (!context_) throw std::runtime_error("OSMesa could not create an OpenGL 3.3 core context");
    // OSMesa needs a colour buffer to make the context current. All drawing goes to the
    // renderer's framebuffer object, so a 1×1 buffer suffices.
    if (!OSMesaMakeCurrent(context_, dummy_buffer_, GL_UNSIGNED_BYTE, 1, 1)) {
      OSMesaDestroyContext(context_);
      throw std::runtime_error("OSMesaMakeCurrent failed");
    }
    GLint max_width = 0, max_height = 0;
    OSMesaGetIntegerv(OSMESA_MAX_WIDTH, &max_width);
    OSMesaGetIntegerv(OSMESA_MAX_HEIGHT, &max_height);
    max_size_ = std::min(max_width, max_height);
  }
  ~OsmesaContext() override { OSMesaDestroyContext(context_); }

  void* proc_address(const char* name) const override {
    return reinterpret_cast<void*>(OSMesaGetProcAddress(name));
  }
  int max_framebuffer_size() const override { return max_size_; }
  std::string backend_name() const override { return "OSMesa"; }

private:
  OSMesaContext context_ = nullptr;
  unsigned char dummy_buffer_[4] = {};
  int max_size_ = 0;
};

} // namespace

std::unique_ptr<GlContext> create_offscreen_context() { return std::make_unique<OsmesaContext>(); }

} // namespace perigran::render
