// An off-screen OpenGL 3.3 core context. The renderer draws into its own framebuffer object,
// so a backend only has to make a context current and resolve GL entry points. OSMesa is the
// one backend today (Mesa dropped OSMesa in 25.1; an EGL-surfaceless backend would implement
// this same interface). All context-creation calls live in the backend's one .cpp file.
#pragma once
#include <memory>
#include <string>

namespace perigran::render {

class GlContext {
public:
  virtual ~GlContext() = default;
  // Address of a GL entry point, or nullptr if the implementation lacks it.
  virtual void* proc_address(const char* name) const = 0;
  // Largest framebuffer side the backend can render (the smaller of its own and GL's limits).
  virtual int max_framebuffer_size() const = 0;
};

// Creates a current GL 3.3 core context. Throws std::runtime_error with the reason if none can
// be made (e.g. Mesa built without OSMesa).
std::unique_ptr<GlContext> create_offscreen_context();

} // namespace perigran::render
