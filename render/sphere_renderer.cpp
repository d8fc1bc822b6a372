#include "render/sphere_renderer.h"

#include "render/gl_context.h"
#include "render/gl_functions.h"
#include "render/input_error.h"
#include "render/occlusion_cull.h"
#include "render/sphere_instances.h"
#include "render/sphere_shaders.h"

#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <string>

namespace perigran::render {

VisibleSpheres visible_spheres(const IdImage& ids) {
  VisibleSpheres visible;
  for (std::uint32_t code : ids.codes) {
    if (code == 0) continue;
    (SphereCode::is_wall(code) ? visible.wall : visible.transported)
        .insert(SphereCode::index(code));
  }
  return visible;
}

struct SphereRenderer::Impl {
  std::unique_ptr<GlContext> context;
  GlFunctions gl;
  GLuint programs[2][2] = {{0, 0}, {0, 0}}; // [perspective][id pass]
  GLuint vertex_array = 0, instance_buffer = 0;
  GLuint colour_framebuffer = 0, id_framebuffer = 0;
  GLuint colour_buffer = 0, id_buffer = 0, depth_buffer = 0;
  int fb_width = 0, fb_height = 0;
  std::vector<std::uint8_t> readback;
  bool occlusion_culling = true;

  GLuint compile(GLenum kind, const std::string& source) {
    const GLuint shader = gl.CreateShader(kind);
    const char* text = source.c_str();
    gl.ShaderSource(shader, 1, &text, nullptr);
    gl.CompileShader(shader);
    GLint ok = 0;
    gl.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      char log[4096] = {};
      gl.GetShaderInfoLog(shader, sizeof log, nullptr, log);
      throw std::runtime_error(std::string("sphere shader does not compile: ") + log);
    }
    return shader;
  }

  GLuint program(bool perspective, bool id_pass) {
    GLuint& p = programs[perspective][id_pass];
    if (p) return p;
    std::string header = "#version 330 core\n";
    if (perspective) header += "#define PERSPECTIVE\n";
    if (id_pass) header += "#define ID_PASS\n";
    if (!perspective) header += "#define CONSERVATIVE_DEPTH\n";
    const GLuint vs = compile(GL_VERTEX_SHADER, header + shaders::kSphereVertex);
    const GLuint fs = compile(GL_FRAGMENT_SHADER, header + shaders::kSphereFragment);
    p = gl.CreateProgram();
    gl.AttachShader(p, vs);
    gl.AttachShader(p, fs);
    gl.LinkProgram(p);
    gl.DeleteShader(vs);
    gl.DeleteShader(fs);
    GLint ok = 0;
    gl.GetProgramiv(p, GL_LINK_STATUS, &ok);
    if (!ok) {
      char log[4096] = {};
      gl.GetProgramInfoLog(p, sizeof log, nullptr, log);
      throw std::runtime_error(std::string("sphere program does not link: ") + log);
    }
    return p;
  }

  // One record per piece (occlusion_cull.h): the sphere, and the rectangle drawn for it, in
  // normalised device coordinates (x0 > x1: the sphere's whole quad).
  struct PieceInstance {
    SphereInstance sphere;
    float rect[4];
  };

  void set_up_instance_layout() {
    gl.GenVertexArrays(1, &vertex_array);
    gl.BindVertexArray(vertex_array);
    gl.GenBuffers(1, &instance_buffer);
    gl.BindBuffer(GL_ARRAY_BUFFER, instance_buffer);
    const GLsizei stride = sizeof(PieceInstance);
    auto at = [](std::size_t offset) { return reinterpret_cast<void*>(offset); };
    const std::size_t s = offsetof(PieceInstance, sphere);
    gl.VertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, stride,
                           at(s + offsetof(SphereInstance, centre)));
    gl.VertexAttribPointer(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, stride,
                           at(s + offsetof(SphereInstance, colour)));
    gl.VertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, stride,
                           at(s + offsetof(SphereInstance, occlusion)));
    gl.VertexAttribIPointer(3, 1, GL_UNSIGNED_INT, stride, at(s + offsetof(SphereInstance, code)));
    gl.VertexAttribPointer(4, 4, GL_FLOAT, GL_FALSE, stride, at(offsetof(PieceInstance, rect)));
    for (GLuint a = 0; a < 5; ++a) {
      gl.EnableVertexAttribArray(a);
      gl.VertexAttribDivisor(a, 1);
    }
  }

  // What is drawn: every piece that may show, or every sphere whole when culling is off.
  std::vector<PieceInstance> pieces_to_draw(const std::vector<SphereInstance>& instances,
                                            const Camera& camera, int width, int height) const {
    std::vector<PieceInstance> out;
    if (!occlusion_culling) {
      out.reserve(instances.size());
      for (const SphereInstance& s : instances)
        out.push_back({s, {1.0f, 1.0f, -1.0f, -1.0f}});
      return out;
    }
    const std::vector<SpherePiece> pieces = visible_pieces(instances, camera, width, height);
    out.reserve(pieces.size());
    for (const SpherePiece& piece : pieces) {
      PieceInstance& d = out.emplace_back(PieceInstance{instances[piece.instance], {1, 1, -1, -1}});
      if (!piece.rectangle) continue;
      d.rect[0] = float(2.0 * piece.x0 / width - 1.0),
      d.rect[1] = float(2.0 * piece.y0 / height - 1.0);
      d.rect[2] = float(2.0 * piece.x1 / width - 1.0),
      d.rect[3] = float(2.0 * piece.y1 / height - 1.0);
    }
    return out;
  }

  void release_framebuffers() {
    if (colour_framebuffer) gl.DeleteFramebuffers(1, &colour_framebuffer);
    if (id_framebuffer) gl.DeleteFramebuffers(1, &id_framebuffer);
    const GLuint buffers[3] = {colour_buffer, id_buffer, depth_buffer};
    if (colour_buffer) gl.DeleteRenderbuffers(3, buffers);
    colour_framebuffer = id_framebuffer = colour_buffer = id_buffer = depth_buffer = 0;
    fb_width = fb_height = 0;
  }

  GLuint make_renderbuffer(GLenum format, int width, int height) {
    GLuint rb = 0;
    gl.GenRenderbuffers(1, &rb);
    gl.BindRenderbuffer(GL_RENDERBUFFER, rb);
    gl.RenderbufferStorage(GL_RENDERBUFFER, format, width, height);
    return rb;
  }

  GLuint make_framebuffer(GLuint colour, GLuint depth) {
    GLuint fb = 0;
    gl.GenFramebuffers(1, &fb);
    gl.BindFramebuffer(GL_FRAMEBUFFER, fb);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
    if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("the off-screen framebuffer is incomplete");
    return fb;
  }

  // Colour and id targets share one depth buffer; they are reallocated only on a size change.
  void ensure_framebuffers(int width, int height) {
    if (width == fb_width && height == fb_height) return;
    release_framebuffers();
    colour_buffer = make_renderbuffer(GL_RGBA8, width, height);
    id_buffer = make_renderbuffer(GL_R32UI, width, height);
    depth_buffer = make_renderbuffer(GL_DEPTH_COMPONENT24, width, height);
    colour_framebuffer = make_framebuffer(colour_buffer, depth_buffer);
    id_framebuffer = make_framebuffer(id_buffer, depth_buffer);
    fb_width = width;
    fb_height = height;
  }

  void check_size(int width, int height) const {
    const int limit = max_size();
    if (width < 1 || height < 1 || width > limit || height > limit)
      throw InputError("image size " + std::to_string(width) + "x" + std::to_string(height) +
                       " is outside what the renderer can draw (1 to " + std::to_string(limit) +
                       " per side)");
  }

  int max_size() const {
    GLint renderbuffer_limit = 0, viewport_limits[2] = {0, 0};
    gl.GetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &renderbuffer_limit);
    gl.GetIntegerv(GL_MAX_VIEWPORT_DIMS, viewport_limits);
    int limit = std::min({renderbuffer_limit, viewport_limits[0], viewport_limits[1]});
    if (context->max_framebuffer_size() > 0)
      limit = std::min(limit, context->max_framebuffer_size());
    return limit;
  }

  void draw(const ParticleFrame& frame, const Camera& camera, int width, int height,
            const SceneStyle& style, bool id_pass) {
    check_size(width, height);
    ensure_framebuffers(width, height);
    // Kept in file order (rings along the axis): sorting by depth is slower on llvmpipe, which
    // tests depth after shading anyway and prefers screen-coherent order. Each
    // sphere is drawn only over the tiles where it may show (occlusion_cull.h: the end view's
    // hidden rings), as one rectangle per piece.
    const std::vector<PieceInstance> instances =
        pieces_to_draw(build_instances(frame, camera, style), camera, width, height);
    gl.BindFramebuffer(GL_FRAMEBUFFER, id_pass ? id_framebuffer : colour_framebuffer);
    gl.Viewport(0, 0, width, height);
    gl.Enable(GL_DEPTH_TEST);
    gl.DepthFunc(GL_LESS);
    const GLfloat depth_one = 1.0f;
    gl.ClearBufferfv(GL_DEPTH, 0, &depth_one);
    if (id_pass) {
      const GLuint zero[4] = {0, 0, 0, 0};
      gl.ClearBufferuiv(GL_COLOR, 0, zero);
    } else {
      const GLfloat bg[4] = {style.background.r, style.background.g, style.background.b, 1.0f};
      gl.ClearBufferfv(GL_COLOR, 0, bg);
    }
    if (!instances.empty()) {
      const bool perspective = camera.projection == Projection::perspective;
      const GLuint p = program(perspective, id_pass);
      gl.UseProgram(p);
      const auto view = view_matrix(camera).as_floats();
      const auto projection = projection_matrix(camera, double(width) / double(height)).as_floats();
      gl.UniformMatrix4fv(gl.GetUniformLocation(p, "u_view"), 1, GL_FALSE, view.data());
      gl.UniformMatrix4fv(gl.GetUniformLocation(p, "u_projection"), 1, GL_FALSE, projection.data());
      if (!id_pass) gl.Uniform1f(gl.GetUniformLocation(p, "u_occlusion_strength"), 1.5f);
      gl.Uniform2f(gl.GetUniformLocation(p, "u_viewport"), float(width), float(height));
      gl.Uniform2f(gl.GetUniformLocation(p, "u_inverse_scale"), 1.0f / projection[0],
                   1.0f / projection[5]);
      gl.BindVertexArray(vertex_array);
      gl.BindBuffer(GL_ARRAY_BUFFER, instance_buffer);
      gl.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(instances.size() * sizeof(PieceInstance)),
                    instances.data(), GL_STREAM_DRAW);
      gl.DrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, GLsizei(instances.size()));
    }
    const GLenum error = gl.GetError();
    if (error != GL_NO_ERROR)
      throw std::runtime_error("GL error " + std::to_string(error) + " while drawing spheres");
  }
};

SphereRenderer::SphereRenderer() : impl_(std::make_unique<Impl>()) {
  impl_->context = create_offscreen_context();
  impl_->gl.load(*impl_->context);
  impl_->gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  impl_->set_up_instance_layout();
}

SphereRenderer::~SphereRenderer() {
  Impl& d = *impl_;
  d.release_framebuffers();
  for (auto& row : d.programs)
    for (GLuint p : row)
      if (p) d.gl.DeleteProgram(p);
  d.gl.DeleteBuffers(1, &d.instance_buffer);
  d.gl.DeleteVertexArrays(1, &d.vertex_array);
}

void SphereRenderer::set_occlusion_culling(bool on) {
  impl_->occlusion_culling = on;
}

int SphereRenderer::max_image_size() const {
  return impl_->max_size();
}

std::string SphereRenderer::gl_renderer() const {
  return reinterpret_cast<const char*>(impl_->gl.GetString(GL_RENDERER));
}
std::string SphereRenderer::gl_version() const {
  return reinterpret_cast<const char*>(impl_->gl.GetString(GL_VERSION));
}

Image SphereRenderer::render(const ParticleFrame& frame, const Camera& camera, int width,
                             int height, const SceneStyle& style) {
  Impl& d = *impl_;
  d.draw(frame, camera, width, height, style, false);
  d.readback.resize(std::size_t(width) * height * 4);
  d.gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
  d.gl.ReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, d.readback.data());
  Image image(width, height);
  // GL rows run bottom-up; PNG rows top-down.
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* src = d.readback.data() + std::size_t(height - 1 - y) * width * 4;
    std::uint8_t* dst = image.pixels.data() + std::size_t(y) * width * 3;
    for (int x = 0; x < width; ++x) {
      dst[3 * x] = src[4 * x];
      dst[3 * x + 1] = src[4 * x + 1];
      dst[3 * x + 2] = src[4 * x + 2];
    }
  }
  return image;
}

IdImage SphereRenderer::render_ids(const ParticleFrame& frame, const Camera& camera, int width,
                                   int height, const SceneStyle& style) {
  Impl& d = *impl_;
  d.draw(frame, camera, width, height, style, true);
  std::vector<std::uint32_t> bottom_up(std::size_t(width) * height);
  d.gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
  d.gl.ReadPixels(0, 0, width, height, GL_RED_INTEGER, GL_UNSIGNED_INT, bottom_up.data());
  IdImage ids{width, height, std::vector<std::uint32_t>(bottom_up.size())};
  for (int y = 0; y < height; ++y)
    std::copy_n(bottom_up.data() + std::size_t(height - 1 - y) * width, width,
                ids.codes.data() + std::size_t(y) * width);
  return ids;
}

} // namespace perigran::render
