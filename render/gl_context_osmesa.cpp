// The OSMesa backend: the only file that calls OSMesa. libOSMesa (no libGL, no X) is loaded with
// dlopen when the first context is made, so commands that never render (run, info, bench, …) do
// not map Mesa and LLVM: that keeps a simulation's resident memory ~40 MB smaller. llvmpipe does
// the rasterisation.
#include "render/gl_context.h"

#include <GL/osmesa.h>
#include <dlfcn.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

namespace perigran::render {

namespace {

// The handful of OSMesa entry points the backend uses, resolved once.
struct OsmesaApi {
  decltype(&OSMesaCreateContextAttribs) create_context_attribs = nullptr;
  decltype(&OSMesaMakeCurrent) make_current = nullptr;
  decltype(&OSMesaDestroyContext) destroy_context = nullptr;
  decltype(&OSMesaGetIntegerv) get_integerv = nullptr;
  decltype(&OSMesaGetProcAddress) get_proc_address = nullptr;
};

const OsmesaApi& osmesa() {
  static const OsmesaApi api = [] {
    void* library = nullptr;
    for (const char* name : {"libOSMesa.so.8", "libOSMesa.so"})
      if ((library = dlopen(name, RTLD_NOW | RTLD_LOCAL))) break;
    if (!library)
      throw std::runtime_error(
          std::string("cannot load libOSMesa.so.8 (Debian package libosmesa6): ") + dlerror());
    auto symbol = [library](const char* name) {
      void* address = dlsym(library, name);
      if (!address) throw std::runtime_error(std::string("libOSMesa lacks ") + name);
      return address;
    };
    OsmesaApi a;
    a.create_context_attribs =
        reinterpret_cast<decltype(a.create_context_attribs)>(symbol("OSMesaCreateContextAttribs"));
    a.make_current = reinterpret_cast<decltype(a.make_current)>(symbol("OSMesaMakeCurrent"));
    a.destroy_context =
        reinterpret_cast<decltype(a.destroy_context)>(symbol("OSMesaDestroyContext"));
    a.get_integerv = reinterpret_cast<decltype(a.get_integerv)>(symbol("OSMesaGetIntegerv"));
    a.get_proc_address =
        reinterpret_cast<decltype(a.get_proc_address)>(symbol("OSMesaGetProcAddress"));
    return a;
  }();
  return api;
}

class OsmesaContext final : public GlContext {
public:
  OsmesaContext() {
    const int attributes[] = {OSMESA_FORMAT,
                              OSMESA_RGBA,
                              OSMESA_DEPTH_BITS,
                              0,
                              OSMESA_STENCIL_BITS,
                              0,
                              OSMESA_PROFILE,
                              OSMESA_CORE_PROFILE,
                              OSMESA_CONTEXT_MAJOR_VERSION,
                              3,
                              OSMESA_CONTEXT_MINOR_VERSION,
                              3,
                              0};
    context_ = osmesa().create_context_attribs(attributes, nullptr);
    if (!context_) throw std::runtime_error("OSMesa could not create an OpenGL 3.3 core context");
    // OSMesa needs a colour buffer to make the context current. All drawing goes to the
    // renderer's framebuffer object, so a 1×1 buffer suffices.
    if (!osmesa().make_current(context_, dummy_buffer_, GL_UNSIGNED_BYTE, 1, 1)) {
      osmesa().destroy_context(context_);
      throw std::runtime_error("OSMesaMakeCurrent failed");
    }
    GLint max_width = 0, max_height = 0;
    osmesa().get_integerv(OSMESA_MAX_WIDTH, &max_width);
    osmesa().get_integerv(OSMESA_MAX_HEIGHT, &max_height);
    max_size_ = std::min(max_width, max_height);
  }
  ~OsmesaContext() override { osmesa().destroy_context(context_); }

  void* proc_address(const char* name) const override {
    return reinterpret_cast<void*>(osmesa().get_proc_address(name));
  }
  int max_framebuffer_size() const override { return max_size_; }

private:
  OSMesaContext context_ = nullptr;
  unsigned char dummy_buffer_[4] = {};
  int max_size_ = 0;
};

} // namespace

std::unique_ptr<GlContext> create_offscreen_context() {
  return std::make_unique<OsmesaContext>();
}

} // namespace perigran::render
