// The OpenGL renderer: static geometry uploaded once into vertex buffers, bodies drawn from
// two unit shapes with per-body transforms, a multisampled framebuffer resolved and read back.

#include "groundstar/render/renderer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "gl.hpp"
#include "groundstar/common/error.hpp"
#include "ticks.hpp"

namespace groundstar::render {
namespace {

struct Vertex {
  float p[3];
  float n[3];
  std::uint8_t c[4];
};

struct Color {
  float r, g, b, a = 1.0f;
};

Color to_color(Rgb c, float a = 1.0f) { return {c.r / 255.0f, c.g / 255.0f, c.b / 255.0f, a}; }

std::uint8_t to_byte(float v) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
}

void push(std::vector<Vertex>& out, const Vec3& p, const Vec3& n, const Color& c) {
  out.push_back({{float(p.x()), float(p.y()), float(p.z())},
                 {float(n.x()), float(n.y()), float(n.z())},
                 {to_byte(c.r), to_byte(c.g), to_byte(c.b), to_byte(c.a)}});
}

void push_triangle(std::vector<Vertex>& out, const Vec3& a, const Vec3& b, const Vec3& c,
                   const Color& col) {
  Vec3 n = (b - a).cross(c - a);
  const double len = n.norm();
  if (len <= 0) return;
  n /= len;
  push(out, a, n, col);
  push(out, b, n, col);
  push(out, c, n, col);
}

void push_quad(std::vector<Vertex>& out, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d,
               const Color& col) {
  push_triangle(out, a, b, c, col);
  push_triangle(out, a, c, d, col);
}

// An axis-aligned box as 12 triangles.
void push_box(std::vector<Vertex>& out, const Vec3& lo, const Vec3& hi, const Color& col) {
  const auto P = [&](int i) {
    return Vec3(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  };
  push_quad(out, P(0), P(2), P(3), P(1), col);  // -z
  push_quad(out, P(4), P(5), P(7), P(6), col);  // +z
  push_quad(out, P(0), P(1), P(5), P(4), col);  // -y
  push_quad(out, P(2), P(6), P(7), P(3), col);  // +y
  push_quad(out, P(0), P(4), P(6), P(2), col);  // -x
  push_quad(out, P(1), P(3), P(7), P(5), col);  // +x
}

// A square tube of half width w from a to b, lifted by w so it lies on the surface.
void push_tube(std::vector<Vertex>& out, Vec3 a, Vec3 b, double w, const Color& col) {
  const Vec3 lift(0, 0, w);
  a += lift;
  b += lift;
  const Vec3 d = b - a;
  if (d.norm() < 1e-9) return;
  const Vec3 dir = d.normalized();
  Vec3 side = dir.cross(Vec3::UnitZ());
  if (side.norm() < 1e-6) side = Vec3::UnitX();
  side = side.normalized() * w;
  const Vec3 up = side.cross(dir).normalized() * w;
  const Vec3 c[4] = {side + up, -side + up, -side - up, side - up};
  for (int i = 0; i < 4; ++i) {
    const Vec3& p = c[i];
    const Vec3& q = c[(i + 1) % 4];
    push_quad(out, a + p, b + p, b + q, a + q, col);
  }
}

void push_sphere(std::vector<Vertex>& out, const Vec3& center, double r, const Color& col) {
  constexpr int kLat = 12, kLon = 20;
  const auto P = [&](int i, int j) {
    const double th = std::numbers::pi * i / kLat, ph = 2 * std::numbers::pi * j / kLon;
    return Vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
  };
  for (int i = 0; i < kLat; ++i) {
    for (int j = 0; j < kLon; ++j) {
      const Vec3 a = P(i, j), b = P(i + 1, j), c = P(i + 1, j + 1), d = P(i, j + 1);
      // Smooth normals: the unit vectors themselves.
      for (const Vec3* v : {&a, &b, &c, &a, &c, &d}) push(out, center + r * *v, *v, col);
    }
  }
}

// Unit cylinder along y (radius 1, y in [-1, 1]) with smooth sides and flat caps.
void push_unit_cylinder(std::vector<Vertex>& out, const Color& col) {
  constexpr int kSeg = 24;
  for (int j = 0; j < kSeg; ++j) {
    const double a0 = 2 * std::numbers::pi * j / kSeg, a1 = 2 * std::numbers::pi * (j + 1) / kSeg;
    const Vec3 n0(std::cos(a0), 0, std::sin(a0)), n1(std::cos(a1), 0, std::sin(a1));
    const Vec3 y(0, 1, 0);
    for (const auto& [p, n] : std::array<std::pair<Vec3, Vec3>, 6>{{{n0 - y, n0},
                                                                    {n1 - y, n1},
                                                                    {n1 + y, n1},
                                                                    {n0 - y, n0},
                                                                    {n1 + y, n1},
                                                                    {n0 + y, n0}}}) {
      push(out, p, n, col);
    }
    push_triangle(out, y, n1 + y, n0 + y, col);
    push_triangle(out, -y, n0 - y, n1 - y, col);
  }
}

void push_line(std::vector<Vertex>& out, const Vec3& a, const Vec3& b, const Color& col) {
  push(out, a, Vec3::Zero(), col);
  push(out, b, Vec3::Zero(), col);
}

// Small leaves blue, large red, through cyan and yellow.
Color leaf_color(int level, int max_level) {
  const float t = max_level > 0 ? float(level) / float(max_level) : 0.0f;
  static constexpr Color kStops[] = {
      {0.15f, 0.3f, 0.9f}, {0.0f, 0.7f, 0.8f}, {0.95f, 0.8f, 0.1f}, {0.85f, 0.15f, 0.1f}};
  const float x = t * 3.0f;
  const int i = std::min(int(x), 2);
  const float f = x - float(i);
  const Color &a = kStops[i], &b = kStops[i + 1];
  return {a.r + (b.r - a.r) * f, a.g + (b.g - a.g) * f, a.b + (b.b - a.b) * f, 0.55f};
}

constexpr const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 a_color;
uniform mat4 u_mvp;
uniform mat3 u_normal;
uniform vec4 u_tint;
out vec3 v_normal;
out vec4 v_color;
void main() {
  gl_Position = u_mvp * vec4(a_pos, 1.0);
  v_normal = u_normal * a_normal;
  v_color = a_color * u_tint;
}
)";

constexpr const char* kFragmentShader = R"(#version 330 core
in vec3 v_normal;
in vec4 v_color;
uniform vec3 u_light;
uniform float u_ambient;
uniform float u_lit;
out vec4 frag;
void main() {
  float shade = 1.0;
  if (u_lit > 0.5) {
    // Two-sided: meshes from files do not all wind their triangles the same way.
    float d = abs(dot(normalize(v_normal), u_light));
    shade = u_ambient + (1.0 - u_ambient) * d;
  }
  frag = vec4(v_color.rgb * shade, v_color.a);
}
)";

// The multisample resolve: the mean of every sample of the pixel. (glBlitFramebuffer does
// the same, but on llvmpipe it costs 12 ms a 1280x720 frame; this pass about 2 ms.)
constexpr const char* kResolveVertexShader = R"(#version 330 core
void main() {
  vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);
  gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
)";

constexpr const char* kResolveFragmentShader = R"(#version 330 core
uniform sampler2DMS u_color;
out vec4 frag;
void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  vec4 sum = vec4(0.0);
  for (int i = 0; i < SAMPLES; ++i) sum += texelFetch(u_color, p, i);
  frag = sum / float(SAMPLES);
}
)";

}  // namespace

void check_image_size(int width, int height, const std::string& what) {
  const auto bad = [&](const std::string& why) {
    throw InputError(what + ": " + why + " (e.g. 1280x720)");
  };
  if (width <= 0 || height <= 0) bad("width and height must be > 0");
  if (width % 2 || height % 2) bad("width and height must be even (video encoders need it)");
  if (width > kMaxImageSide || height > kMaxImageSide) {
    bad("width and height must be at most " + std::to_string(kMaxImageSide));
  }
}

struct Renderer::Impl {
  std::unique_ptr<OffscreenContext> context;
  gl::Api gl;
  RenderOptions options;
  double half_width_m = 0.0;
  std::string info;

  GLuint program = 0, resolve_program = 0, empty_vao = 0;
  GLint u_resolve_color = -1;
  GLuint tex_color_ms = 0;
  GLint u_mvp = -1, u_normal = -1, u_tint = -1, u_light = -1, u_ambient = -1, u_lit = -1;
  GLuint fbo_ms = 0, rb_color_ms = 0, rb_depth_ms = 0;
  GLuint fbo_resolve = 0, rb_color = 0;

  struct Batch {
    GLuint vao = 0, vbo = 0;
    GLsizei count = 0;
  };
  Batch floor, floor_lines, solids, leaf_lines, cube, cylinder;
  std::vector<sim::ReplayBody> bodies;
  std::vector<std::uint8_t> rgba;

  Batch upload(const std::vector<Vertex>& v) {
    Batch b;
    b.count = GLsizei(v.size());
    if (v.empty()) return b;
    gl.GenVertexArrays(1, &b.vao);
    gl.BindVertexArray(b.vao);
    gl.GenBuffers(1, &b.vbo);
    gl.BindBuffer(GL_ARRAY_BUFFER, b.vbo);
    gl.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(v.size() * sizeof(Vertex)), v.data(), GL_STATIC_DRAW);
    gl.EnableVertexAttribArray(0);
    gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                           reinterpret_cast<void*>(offsetof(Vertex, p)));
    gl.EnableVertexAttribArray(1);
    gl.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                           reinterpret_cast<void*>(offsetof(Vertex, n)));
    gl.EnableVertexAttribArray(2);
    gl.VertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(Vertex),
                           reinterpret_cast<void*>(offsetof(Vertex, c)));
    gl.BindVertexArray(0);
    return b;
  }

  void release(Batch& b) {
    if (b.vbo) gl.DeleteBuffers(1, &b.vbo);
    if (b.vao) gl.DeleteVertexArrays(1, &b.vao);
    b = {};
  }

  GLuint compile(GLenum type, const char* src) {
    const GLuint s = gl.CreateShader(type);
    gl.ShaderSource(s, 1, &src, nullptr);
    gl.CompileShader(s);
    GLint ok = 0;
    gl.GetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      char log[2048] = {};
      gl.GetShaderInfoLog(s, sizeof log, nullptr, log);
      gl.DeleteShader(s);
      throw std::runtime_error(std::string("renderer: shader does not compile: ") + log);
    }
    return s;
  }

  GLuint link(const char* vs_src, const char* fs_src) {
    const GLuint vs = compile(GL_VERTEX_SHADER, vs_src);
    const GLuint fs = compile(GL_FRAGMENT_SHADER, fs_src);
    const GLuint p = gl.CreateProgram();
    gl.AttachShader(p, vs);
    gl.AttachShader(p, fs);
    gl.LinkProgram(p);
    gl.DeleteShader(vs);
    gl.DeleteShader(fs);
    GLint ok = 0;
    gl.GetProgramiv(p, GL_LINK_STATUS, &ok);
    if (!ok) {
      char log[2048] = {};
      gl.GetProgramInfoLog(p, sizeof log, nullptr, log);
      gl.DeleteProgram(p);
      throw std::runtime_error(std::string("renderer: shaders do not link: ") + log);
    }
    return p;
  }

  void build_program() {
    program = link(kVertexShader, kFragmentShader);
    u_mvp = gl.GetUniformLocation(program, "u_mvp");
    u_normal = gl.GetUniformLocation(program, "u_normal");
    u_tint = gl.GetUniformLocation(program, "u_tint");
    u_light = gl.GetUniformLocation(program, "u_light");
    u_ambient = gl.GetUniformLocation(program, "u_ambient");
    u_lit = gl.GetUniformLocation(program, "u_lit");
    // The sample count as a constant, so the loop unrolls.
    std::string resolve = kResolveFragmentShader;
    resolve.replace(resolve.find("SAMPLES"), 7, std::to_string(options.samples));
    resolve.replace(resolve.find("SAMPLES"), 7, std::to_string(options.samples));
    resolve_program = link(kResolveVertexShader, resolve.c_str());
    u_resolve_color = gl.GetUniformLocation(resolve_program, "u_color");
    gl.GenVertexArrays(1, &empty_vao);
  }

  void build_framebuffers() {
    const int w = options.width, h = options.height;
    GLint max_rb = 0, max_samples = 0;
    gl.GetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_rb);
    gl.GetIntegerv(GL_MAX_SAMPLES, &max_samples);
    if (w > max_rb || h > max_rb) {
      throw InputError("image " + std::to_string(w) + "x" + std::to_string(h) +
                       ": larger than this OpenGL supports (" + std::to_string(max_rb) + ")");
    }
    const int samples = std::clamp(options.samples, 1, std::max(int(max_samples), 1));
    options.samples = samples;
    gl.GenFramebuffers(1, &fbo_resolve);
    gl.GenRenderbuffers(1, &rb_color);
    gl.BindRenderbuffer(GL_RENDERBUFFER, rb_color);
    gl.RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    gl.BindFramebuffer(GL_FRAMEBUFFER, fbo_resolve);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb_color);

    gl.GenFramebuffers(1, &fbo_ms);
    gl.BindFramebuffer(GL_FRAMEBUFFER, fbo_ms);
    gl.GenRenderbuffers(1, &rb_depth_ms);
    gl.BindRenderbuffer(GL_RENDERBUFFER, rb_depth_ms);
    if (samples > 1) {
      // Colour in a multisample texture, so the resolve pass can read its samples.
      gl.GenTextures(1, &tex_color_ms);
      gl.BindTexture(GL_TEXTURE_2D_MULTISAMPLE, tex_color_ms);
      gl.TexImage2DMultisample(GL_TEXTURE_2D_MULTISAMPLE, samples, GL_RGBA8, w, h, GL_TRUE);
      gl.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D_MULTISAMPLE,
                              tex_color_ms, 0);
      gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, w, h);
    } else {
      gl.GenRenderbuffers(1, &rb_color_ms);
      gl.BindRenderbuffer(GL_RENDERBUFFER, rb_color_ms);
      gl.RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
      gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                 rb_color_ms);
      gl.BindRenderbuffer(GL_RENDERBUFFER, rb_depth_ms);
      gl.RenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
    }
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, rb_depth_ms);
    if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      throw std::runtime_error("renderer: the multisampled framebuffer is incomplete");
    }
  }

  void build_geometry(const SceneDesc& scene) {
    const Aabb bounds = scene.bounds();
    const double diag = std::max(bounds.size().norm(), 1e-3);
    half_width_m = options.path_half_width_m > 0
                       ? options.path_half_width_m
                       : diag * std::max(0.0025, 1.6 / std::min(options.width, options.height));
    const Layers& layers = options.layers;

    std::vector<Vertex> v;
    if (scene.floor_z && layers.floor && !scene.floor_area.empty()) {
      const double z = *scene.floor_z;
      const Aabb& a = scene.floor_area;
      push_quad(v, {a.min.x(), a.min.y(), z}, {a.max.x(), a.min.y(), z}, {a.max.x(), a.max.y(), z},
                {a.min.x(), a.max.y(), z}, to_color({226, 222, 210}));
    }
    floor = upload(v);

    v.clear();
    if (scene.floor_z && layers.grid && !scene.floor_area.empty()) {
      const double z = *scene.floor_z;
      const Aabb& a = scene.floor_area;
      const double step =
          scene.grid_step_m > 0
              ? scene.grid_step_m
              : detail::nice_step(std::max(a.max.x() - a.min.x(), a.max.y() - a.min.y()), 20);
      const Color c = to_color({178, 174, 162});
      for (double x = std::ceil(a.min.x() / step) * step; x <= a.max.x() + 1e-9; x += step) {
        push_line(v, {x, a.min.y(), z}, {x, a.max.y(), z}, c);
      }
      for (double y = std::ceil(a.min.y() / step) * step; y <= a.max.y() + 1e-9; y += step) {
        push_line(v, {a.min.x(), y, z}, {a.max.x(), y, z}, c);
      }
    }
    floor_lines = upload(v);

    v.clear();
    if (layers.mesh) {
      const Color grey = to_color(kObstacleGrey);
      for (const auto& t : scene.mesh.triangles) {
        push_triangle(v, scene.mesh.vertices[t[0]], scene.mesh.vertices[t[1]],
                      scene.mesh.vertices[t[2]], grey);
      }
    }
    if (layers.path) {
      const double w = half_width_m;
      const auto vertical = [](const planner::PathSegment& s) {
        return s.kind == planner::SegmentKind::kClimb || s.kind == planner::SegmentKind::kDescent ||
               s.kind == planner::SegmentKind::kDrop;
      };
      const auto colour = [](const planner::PathSegment& s) {
        switch (s.kind) {
          case planner::SegmentKind::kClimb:
          case planner::SegmentKind::kDescent:
            return kPathClimb;
          case planner::SegmentKind::kDrop:
            return kPathDrop;
          case planner::SegmentKind::kObstacle:
            return kPathObstacle;
          case planner::SegmentKind::kGround:
            break;
        }
        return kPathGround;
      };
      for (const planner::PathSegment& s : scene.path) {
        push_tube(v, s.from, s.to, vertical(s) ? 1.4 * w : w, to_color(colour(s)));
      }
      // Joints: a small box at every vertex fills the gaps between tubes.
      for (std::size_t i = 0; i < scene.path.size(); ++i) {
        const planner::PathSegment& s = scene.path[i];
        const Rgb c = colour(s);
        const double jw = vertical(s) ? 1.4 * w : w;
        for (const Vec3& p : {s.from, s.to}) {
          push_box(v, p + Vec3(-jw, -jw, w - jw), p + Vec3(jw, jw, w + jw), to_color(c));
        }
      }
      const double r = 3.0 * w;
      if (scene.start) push_sphere(v, *scene.start + Vec3(0, 0, r), r, to_color(kStartYellow));
      if (scene.goal) push_sphere(v, *scene.goal + Vec3(0, 0, r), r, to_color(kGoalGreen));
    }
    solids = upload(v);

    v.clear();
    if (layers.octree) {
      for (const LeafBox& l : scene.leaves) {
        const Color c = leaf_color(l.level, scene.max_leaf_level);
        const Vec3 &lo = l.box.min, &hi = l.box.max;
        const auto P = [&](int i) {
          return Vec3(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
        };
        static constexpr int kEdges[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3},
                                              {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
        for (const auto& e : kEdges) push_line(v, P(e[0]), P(e[1]), c);
      }
    }
    leaf_lines = upload(v);

    bodies = scene.bodies;
    v.clear();
    push_box(v, Vec3::Constant(-1), Vec3::Constant(1), {1, 1, 1});
    cube = upload(v);
    v.clear();
    push_unit_cylinder(v, {1, 1, 1});
    cylinder = upload(v);
  }

  void set_matrices(const Eigen::Matrix4d& view_proj, const Eigen::Matrix4d& model) {
    const Eigen::Matrix4f mvp = (view_proj * model).cast<float>();
    const Eigen::Matrix3f nm = model.block<3, 3>(0, 0).inverse().transpose().cast<float>();
    gl.UniformMatrix4fv(u_mvp, 1, GL_FALSE, mvp.data());  // Eigen is column-major, as GL
    gl.UniformMatrix3fv(u_normal, 1, GL_FALSE, nm.data());
  }

  void draw(const Batch& b, GLenum mode) {
    if (!b.count) return;
    gl.BindVertexArray(b.vao);
    gl.DrawArrays(mode, 0, b.count);
  }

  void render(const Camera& camera, std::span<const sim::Pose> poses, Image& out) {
    context->make_current();
    const int w = options.width, h = options.height;
    gl.BindFramebuffer(GL_FRAMEBUFFER, fbo_ms);
    gl.Viewport(0, 0, w, h);
    gl.ClearColor(kBackground.r / 255.0f, kBackground.g / 255.0f, kBackground.b / 255.0f, 1.0f);
    gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    gl.Enable(GL_DEPTH_TEST);
    gl.DepthFunc(GL_LEQUAL);
    gl.DepthMask(GL_TRUE);
    gl.Disable(GL_BLEND);
    gl.Disable(GL_CULL_FACE);
    gl.UseProgram(program);
    const Eigen::Vector3f light = Eigen::Vector3f(0.35f, -0.45f, 0.85f).normalized();
    gl.Uniform3fv(u_light, 1, light.data());
    gl.Uniform1f(u_ambient, 0.45f);
    const float white[4] = {1, 1, 1, 1};
    gl.Uniform4fv(u_tint, 1, white);

    const Eigen::Matrix4d view_proj = camera.projection(double(w) / double(h)) * camera.view();
    const Eigen::Matrix4d identity = Eigen::Matrix4d::Identity();
    set_matrices(view_proj, identity);
    gl.Uniform1f(u_lit, 1.0f);
    // The floor a little behind, so grid lines and anything lying on it win the depth test.
    // Solids first, so the depth test skips the floor under them.
    draw(solids, GL_TRIANGLES);
    gl.Enable(GL_POLYGON_OFFSET_FILL);
    gl.PolygonOffset(1.0f, 2.0f);
    draw(floor, GL_TRIANGLES);
    gl.Disable(GL_POLYGON_OFFSET_FILL);
    gl.Uniform1f(u_lit, 0.0f);
    draw(floor_lines, GL_LINES);

    // Bodies.
    gl.Uniform1f(u_lit, 1.0f);
    const std::size_t n = std::min(poses.size(), bodies.size());
    for (std::size_t i = 0; i < n; ++i) {
      const sim::ReplayBody& b = bodies[i];
      Eigen::Matrix4d model = Eigen::Matrix4d::Identity();
      model.block<3, 3>(0, 0) = poses[i].orientation.normalized().toRotationMatrix();
      model.block<3, 1>(0, 3) = poses[i].position_m;
      Eigen::Matrix4d scale = Eigen::Matrix4d::Identity();
      const bool box = b.shape == sim::ReplayBody::Shape::kBox;
      if (box) {
        scale.diagonal().head<3>() = b.half_extents_m.cwiseMax(1e-6);
      } else {
        scale.diagonal().head<3>() = Vec3(b.radius_m, 0.5 * b.width_m, b.radius_m).cwiseMax(1e-6);
      }
      set_matrices(view_proj, model * scale);
      const float tint[4] = {box ? 0.16f : 0.17f, box ? 0.38f : 0.17f, box ? 0.78f : 0.19f, 1.0f};
      gl.Uniform4fv(u_tint, 1, tint);
      draw(box ? cube : cylinder, GL_TRIANGLES);
    }
    gl.Uniform4fv(u_tint, 1, white);

    // Octree outlines last, translucent, without writing depth.
    if (leaf_lines.count) {
      set_matrices(view_proj, identity);
      gl.Uniform1f(u_lit, 0.0f);
      gl.Enable(GL_BLEND);
      gl.BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
      gl.DepthMask(GL_FALSE);
      draw(leaf_lines, GL_LINES);
      gl.DepthMask(GL_TRUE);
      gl.Disable(GL_BLEND);
    }
    gl.BindVertexArray(0);

    // Resolve the samples, read back, flip rows (GL's row 0 is the bottom).
    GLuint read_fbo = fbo_ms;
    if (tex_color_ms) {
      gl.BindFramebuffer(GL_FRAMEBUFFER, fbo_resolve);
      gl.Disable(GL_DEPTH_TEST);
      gl.UseProgram(resolve_program);
      gl.ActiveTexture(GL_TEXTURE0);
      gl.BindTexture(GL_TEXTURE_2D_MULTISAMPLE, tex_color_ms);
      gl.Uniform1i(u_resolve_color, 0);
      gl.BindVertexArray(empty_vao);
      gl.DrawArrays(GL_TRIANGLES, 0, 3);
      gl.BindVertexArray(0);
      read_fbo = fbo_resolve;
    }
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, read_fbo);
    gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
    gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
    rgba.resize(std::size_t(w) * std::size_t(h) * 4);
    gl.ReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    if (const GLenum err = gl.GetError(); err != GL_NO_ERROR) {
      std::ostringstream os;
      os << "renderer: OpenGL error 0x" << std::hex << err;
      throw std::runtime_error(os.str());
    }
    out.resize(w, h);
    std::uint8_t* dst = out.bytes().data();
    for (int y = 0; y < h; ++y) {
      const std::uint8_t* src = rgba.data() + std::size_t(h - 1 - y) * std::size_t(w) * 4;
      for (int x = 0; x < w; ++x, src += 4, dst += 3) {
        dst[0] = src[0];
        dst[1] = src[1];
        dst[2] = src[2];
      }
    }
  }

  ~Impl() {
    if (!context) return;
    try {
      context->make_current();
    } catch (...) {
      return;
    }
    for (Batch* b : {&floor, &floor_lines, &solids, &leaf_lines, &cube, &cylinder}) release(*b);
    if (program) gl.DeleteProgram(program);
    if (resolve_program) gl.DeleteProgram(resolve_program);
    if (empty_vao) gl.DeleteVertexArrays(1, &empty_vao);
    if (tex_color_ms) gl.DeleteTextures(1, &tex_color_ms);
    if (fbo_ms) gl.DeleteFramebuffers(1, &fbo_ms);
    if (fbo_resolve) gl.DeleteFramebuffers(1, &fbo_resolve);
    for (GLuint* rb : {&rb_color_ms, &rb_depth_ms, &rb_color}) {
      if (*rb) gl.DeleteRenderbuffers(1, rb);
    }
  }
};

Renderer::Renderer(const SceneDesc& scene, const RenderOptions& options,
                   std::unique_ptr<OffscreenContext> context)
    : impl_(std::make_unique<Impl>()) {
  check_image_size(
      options.width, options.height,
      "image size " + std::to_string(options.width) + "x" + std::to_string(options.height));
  impl_->options = options;
  impl_->context = context ? std::move(context) : make_default_context();
  impl_->context->make_current();
  impl_->gl = gl::load(*impl_->context);
  Impl& m = *impl_;
  m.info = std::string("OpenGL ") + reinterpret_cast<const char*>(m.gl.GetString(GL_VERSION)) +
           " on " + reinterpret_cast<const char*>(m.gl.GetString(GL_RENDERER)) + " via " +
           m.context->name();
  m.build_framebuffers();  // settles the sample count the resolve shader is built for
  m.build_program();
  m.build_geometry(scene);
}

Renderer::~Renderer() = default;
int Renderer::width() const { return impl_->options.width; }
int Renderer::height() const { return impl_->options.height; }
std::string Renderer::info() const { return impl_->info; }
double Renderer::path_half_width_m() const { return impl_->half_width_m; }

void Renderer::render(const Camera& camera, std::span<const sim::Pose> poses, Image& out) {
  impl_->render(camera, poses, out);
}

}  // namespace groundstar::render
