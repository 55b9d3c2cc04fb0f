#include "radcam/render/renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <optional>
#include <string_view>
#include <unordered_map>

#include <opencv2/imgproc.hpp>

#include "distortion_map.h"
#include "effects.h"
#include "gl_context.h"
#include "ground_composite.h"
#include "meshes.h"
#include "radcam/core/error.h"
#include "radcam/core/random.h"
#include "shaders.h"

namespace radcam::render {
namespace {

constexpr double kDegToRad = M_PI / 180.0;
constexpr double kNearM = 0.1;  // near clipping plane, metres (no far plane: reversed-z, infinite)
constexpr double kCoarsePx = 8.0;         // vehicles smaller than this (pixels) get the coarse mesh
constexpr double kDetailPx = 0.25;        // posts and rails thinner than this (pixels) are skipped
constexpr float kMinShadowSunZ = 0.035f;  // no planar shadows below ~2 degrees of sun

using Clock = std::chrono::steady_clock;

double MillisecondsSince(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

double SmoothStep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

struct Lighting {
  Eigen::Vector3f sun_dir, sun_radiance, zenith, horizon, ambient;
  float sun_disc = 0, lamps = 0, shadow_alpha = 0;
  float headlights = 0;  // the ego's low beams, 1 = a car's
  double sun_elevation_deg = 0;
};

// Sun position (solar time, declination from the day of the year) and a simple sky model.
Lighting ComputeLighting(const RenderOptions& o) {
  Lighting l;
  const double decl = -23.44 * kDegToRad * std::cos(2 * M_PI * (o.day_of_year + 10) / 365.0);
  const double hour = 15.0 * (o.time_of_day_h - 12.0) * kDegToRad;
  const double lat = o.latitude_deg * kDegToRad;
  const double sin_el =
      std::sin(lat) * std::sin(decl) + std::cos(lat) * std::cos(decl) * std::cos(hour);
  const double el = std::asin(std::clamp(sin_el, -1.0, 1.0));
  // Azimuth from north, clockwise (towards east).
  const double az =
      std::atan2(-std::sin(hour), std::tan(decl) * std::cos(lat) - std::sin(lat) * std::cos(hour));
  l.sun_dir =
      Eigen::Vector3d(std::cos(el) * std::sin(az), std::cos(el) * std::cos(az), std::sin(el))
          .cast<float>();
  const double e = el / kDegToRad;
  l.sun_elevation_deg = e;
  const double oc = o.overcast;
  // Direct sun: Kasten-Young air mass, stronger extinction for blue.
  const double ep = std::max(e, 0.0);
  const double air_mass =
      1.0 / (std::sin(ep * kDegToRad) + 0.50572 * std::pow(ep + 6.07995, -1.6364));
  const Eigen::Vector3d k(0.05, 0.10, 0.21);
  const Eigen::Vector3d T = (-(air_mass - 1.0) * k).array().exp();
  const double visible = SmoothStep(-0.8, 2.0, e);
  const Eigen::Vector3d sun =
      2.4 * Eigen::Vector3d(1.0, 0.97, 0.92).cwiseProduct(T) * visible * (1.0 - 0.92 * oc);
  l.sun_radiance = sun.cast<float>();
  l.sun_disc = static_cast<float>((1.0 - oc) * visible);
  // Sky.
  Eigen::Vector3d zenith =
      (1.0 - oc) * Eigen::Vector3d(0.10, 0.24, 0.62) + oc * Eigen::Vector3d(0.55, 0.57, 0.6);
  Eigen::Vector3d horizon =
      (1.0 - oc) * Eigen::Vector3d(0.62, 0.78, 1.05) + oc * Eigen::Vector3d(0.72, 0.73, 0.75);
  const double warm = (1.0 - SmoothStep(2.0, 12.0, e)) * SmoothStep(-6.0, -1.0, e) * (1 - 0.7 * oc);
  horizon = horizon + 0.45 * warm * (Eigen::Vector3d(1.3, 0.7, 0.4) - horizon);
  zenith = zenith + 0.5 * warm * (Eigen::Vector3d(0.18, 0.2, 0.38) - zenith);
  const double day = SmoothStep(-7.0, 12.0, e);
  const double level = std::pow(day, 1.5) * (1.0 - 0.35 * oc);
  const Eigen::Vector3d night_zenith(0.004, 0.006, 0.014), night_horizon(0.008, 0.01, 0.016);
  zenith = level * zenith + (1.0 - day) * night_zenith;
  horizon = level * horizon + (1.0 - day) * night_horizon;
  l.zenith = zenith.cast<float>();
  l.horizon = horizon.cast<float>();
  // Sky light: the mean sky colour, half desaturated (the ground and haze reflect it too).
  const Eigen::Vector3d sky_mean = 0.5 * (zenith + horizon);
  l.ambient =
      (0.8 * (0.5 * sky_mean + 0.5 * Eigen::Vector3d::Constant(sky_mean.mean()))).cast<float>();
  const double sun_lum = sun.mean() * std::max(sin_el, 0.0),
               amb_lum = l.ambient.cast<double>().mean();
  l.shadow_alpha = 0.0f;
  if (o.shadows && e > 2.0 && sun_lum > 0) {
    const double r = amb_lum / (sun_lum + amb_lum);
    l.shadow_alpha = static_cast<float>(1.0 - std::pow(r, 1.0 / 2.2));
  }
  if (o.vehicle_lights >= 0) {
    l.lamps = static_cast<float>(o.vehicle_lights);
  } else {
    l.lamps = e < 6.0 ? static_cast<float>(3.0 + 22.0 * (1.0 - SmoothStep(-6.0, 6.0, e))) : 0.0f;
  }
  l.headlights =
      static_cast<float>(o.ego_headlights >= 0 ? o.ego_headlights : 1.0 - SmoothStep(-6.0, 6.0, e));
  return l;
}

// Reversed-z projection with an infinite far plane, from K in the pixel convention of core/
// (pixel centres at integers; GL's at +0.5), image row v on framebuffer row v.
Eigen::Matrix4d Projection(const CameraModel& c) {
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P(0, 0) = 2.0 * c.fx / c.width;
  P(0, 2) = 2.0 * (c.cx + 0.5) / c.width - 1.0;
  P(1, 1) = 2.0 * c.fy / c.height;
  P(1, 2) = 2.0 * (c.cy + 0.5) / c.height - 1.0;
  P(2, 3) = kNearM;
  P(3, 2) = 1.0;
  return P;
}

bool SameCamera(const CameraModel& a, const CameraModel& b) {
  return a.width == b.width && a.height == b.height && a.fx == b.fx && a.fy == b.fy &&
         a.cx == b.cx && a.cy == b.cy && a.distortion.k1 == b.distortion.k1 &&
         a.distortion.k2 == b.distortion.k2 && a.distortion.p1 == b.distortion.p1 &&
         a.distortion.p2 == b.distortion.p2 && a.distortion.k3 == b.distortion.k3;
}

void SetupAttributes() {
  const GLsizei stride = sizeof(Vertex);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(offsetof(Vertex, position)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(offsetof(Vertex, normal)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(offsetof(Vertex, colour)));
  glEnableVertexAttribArray(3);
  glVertexAttribPointer(3, 2, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(offsetof(Vertex, uv)));
  glEnableVertexAttribArray(4);
  glVertexAttribPointer(4, 1, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(offsetof(Vertex, material)));
  glEnableVertexAttribArray(5);
  glVertexAttribIPointer(5, 1, GL_UNSIGNED_INT, stride,
                         reinterpret_cast<void*>(offsetof(Vertex, id)));
}

// False when all eight corners of the box lie outside one clipping plane (reversed-z, infinite:
// -w <= x, y <= w and z_c >= near, i.e. clip z <= w).
bool BoxInFrustum(const Eigen::Matrix4d& view_proj, const Eigen::Vector3d& lo,
                  const Eigen::Vector3d& hi) {
  int outside[5] = {0, 0, 0, 0, 0};
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector4d p((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(),
                            (k & 4) ? hi.z() : lo.z(), 1.0);
    const Eigen::Vector4d c = view_proj * p;
    outside[0] += c.x() < -c.w();
    outside[1] += c.x() > c.w();
    outside[2] += c.y() < -c.w();
    outside[3] += c.y() > c.w();
    outside[4] += c.z() > c.w();
  }
  for (int n : outside) {
    if (n == 8) return false;
  }
  return true;
}

double DistanceToBox(const Eigen::Vector3d& p, const Eigen::Vector3d& lo,
                     const Eigen::Vector3d& hi) {
  return (p - p.cwiseMax(lo).cwiseMin(hi)).norm();
}

// A list of vertex ranges for glMultiDrawArrays, adjacent ranges merged.
struct DrawList {
  std::vector<GLint> first;
  std::vector<GLsizei> count;
  void Add(std::size_t f, std::size_t c) {
    if (c == 0) return;
    if (!first.empty() && static_cast<std::size_t>(first.back() + count.back()) == f) {
      count.back() += static_cast<GLsizei>(c);
      return;
    }
    first.push_back(static_cast<GLint>(f));
    count.push_back(static_cast<GLsizei>(c));
  }
  void Draw() const {
    if (!first.empty()) {
      glMultiDrawArrays(GL_TRIANGLES, first.data(), count.data(),
                        static_cast<GLsizei>(first.size()));
    }
  }
};

// llvmpipe's output does not depend on its thread count (checked with 0, 1, 2 and 4), but pin
// it so that the work, and the timing, is the same from run to run (unless the user chose).
void PinLlvmpipeThreads() {
  if (!std::getenv("LP_NUM_THREADS")) setenv("LP_NUM_THREADS", "2", 0);
}

}  // namespace

struct Renderer::Impl {
  RenderOptions options;
  RoadGeometry road;
  CrossSection cross_section;
  std::optional<GlContext> context;
  // The scene's programs per kind of surface (0 objects, 1 road, 2 terrain, 3 the road shaded
  // once per output pixel: its markings mixed after the tone mapping) and with or without
  // the ego's headlights, built when first drawn: llvmpipe pays for every branch of a shader,
  // so what is off (headlights, a wet road) is compiled out.
  GLuint scene_programs[5][2] = {{0, 0}, {0, 0}, {0, 0}, {0, 0}, {0, 0}};
  GLuint shadow_program = 0;
  // Ground per pixel (RenderOptions::ground_per_pixel, supersampled without multisampling): the
  // road, the terrain and the sky are shaded once per output pixel in a ground pass of the output's
  // size; the supersampled colour pass shades the vehicles and objects and marks each ground
  // sample with its surface's code (GroundCode); Output() composites them.
  bool ground_per_pixel = false;
  GLuint ground_marker_program = 0;
  GLuint ground_fbo = 0, ground_colour = 0, ground_depth = 0;
  // The alpha of a ground sample: road (kind 1) 0, terrain (2) 1, sky (3) 2 grey levels; an
  // object's is 255.
  static float GroundCode(int kind) { return static_cast<float>(kind - 1) / 255.0f; }
  GLuint sky_program = 0, id_program = 0;
  GLuint static_vao = 0, static_vbo = 0, dynamic_vao = 0, dynamic_vbo = 0, empty_vao = 0;
  GLsizei static_count = 0;
  std::vector<StaticBatch> batches;
  std::size_t dynamic_capacity = 0;
  int fb_width = 0, fb_height = 0, fb_samples = 0, id_width = 0, id_height = 0;
  // Without anti-aliasing the colour pass also writes the instance ids (a second attachment),
  // sparing the separate instance pass. With an odd supersampling factor too: the middle sample
  // of each ss x ss block lies on its output pixel's centre, where the instance pass samples, so
  // the colour pass writes ids at its own size (ss_id_colour) and they are picked from there.
  bool single_pass = false;
  int ss_ids = 0;  // the supersampling factor the ids are picked at; 0: not supersampled
  bool IdsInColourPass() const { return single_pass || ss_ids > 0; }
  GLuint msaa_fbo = 0, msaa_colour = 0, msaa_depth = 0, resolve_fbo = 0, resolve_colour = 0;
  GLuint id_fbo = 0, id_colour = 0, id_depth = 0, ss_id_colour = 0;
  cv::Mat ss_ids_read;  // the colour pass's ids at its size, kept from frame to frame
  // A fixed camera's static scene (a station: no ego) drawn once: the colour pass's colour,
  // depth and stencil after the objects, the ground, the sky and the static shadows, and the
  // ground pass's pixels, for the view they were drawn through. Each frame through the same view
  // starts from a copy and draws only the vehicles and their shadows on it.
  GLuint static_colour = 0, static_depth = 0;  // renderbuffers
  bool static_valid = false;
  bool copy_image = false;  // glCopyImageSubData is there (GL 4.3 or ARB_copy_image)
  bool CopyImageAvailable() const {
    GLint major = 0, minor = 0, n = 0;
    glGetIntegerv(GL_MAJOR_VERSION, &major);
    glGetIntegerv(GL_MINOR_VERSION, &minor);
    if (major > 4 || (major == 4 && minor >= 3)) return true;
    glGetIntegerv(GL_NUM_EXTENSIONS, &n);
    for (GLint k = 0; k < n; ++k) {
      const auto* name = reinterpret_cast<const char*>(glGetStringi(GL_EXTENSIONS, k));
      if (name && std::string_view(name) == "GL_ARB_copy_image") return true;
    }
    return false;
  }
  Eigen::Matrix4d static_view_proj, static_colour_view_proj;
  double static_vignette_k = 0;
  cv::Mat static_ground;
  std::vector<GLuint> queries;
  std::vector<std::optional<VehicleTemplate>> templates =
      std::vector<std::optional<VehicleTemplate>>(kNumVehicleClasses);
  FrameTimings timings;
  int last_triangles = 0;
  std::optional<CameraModel> map_camera;
  DistortionMap distortion_map;

  Impl(const RoadGeometry& r, const RenderOptions& o) : options(o), road(r) {}

  ~Impl() {
    if (!context) return;
    context->MakeCurrent();
    DeleteFramebuffers();
    if (!queries.empty()) glDeleteQueries(static_cast<GLsizei>(queries.size()), queries.data());
    const GLuint buffers[] = {static_vbo, dynamic_vbo};
    glDeleteBuffers(2, buffers);
    const GLuint arrays[] = {static_vao, dynamic_vao, empty_vao};
    glDeleteVertexArrays(3, arrays);
    for (const auto& kind : scene_programs) {
      for (GLuint p : kind) {
        if (p) glDeleteProgram(p);
      }
    }
    glDeleteProgram(shadow_program);
    glDeleteProgram(ground_marker_program);
    glDeleteProgram(sky_program);
    glDeleteProgram(id_program);
  }

  void DeleteStaticScene() {
    static_valid = false;
    static_ground.release();
    const GLuint rbs[] = {static_colour, static_depth};
    glDeleteRenderbuffers(2, rbs);  // names of 0 are ignored
    static_colour = static_depth = 0;
  }

  void DeleteFramebuffers() {
    DeleteStaticScene();
    if (fb_width == 0) return;
    const GLuint fbos[] = {msaa_fbo, resolve_fbo, id_fbo};
    glDeleteFramebuffers(3, fbos);
    const GLuint rbs[] = {msaa_colour, msaa_depth, resolve_colour, id_colour, id_depth};
    glDeleteRenderbuffers(5, rbs);
    if (ss_id_colour) glDeleteRenderbuffers(1, &ss_id_colour);
    ss_id_colour = 0;
    if (ground_fbo) {
      glDeleteFramebuffers(1, &ground_fbo);
      const GLuint ground[] = {ground_colour, ground_depth};
      glDeleteRenderbuffers(2, ground);
    }
    ground_fbo = ground_colour = ground_depth = 0;
    fb_width = fb_height = id_width = id_height = 0;
  }

  static GLuint Renderbuffer(int samples, GLenum format, int w, int h) {
    GLuint rb = 0;
    glGenRenderbuffers(1, &rb);
    glBindRenderbuffer(GL_RENDERBUFFER, rb);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, format, w, h);
    return rb;
  }

  static GLuint Framebuffer(GLuint colour, GLuint depth) {
    GLuint fbo = 0;
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour);
    if (depth) {
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                                depth);
    }
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      throw Error("render: the off-screen framebuffer is incomplete");
    }
    return fbo;
  }

  // Colour framebuffers of w x h, the instance framebuffer of iw x ih pixels.
  void EnsureFramebuffers(int w, int h, int iw, int ih) {
    const int samples = options.samples > 1 ? options.samples : 0;
    if (w == fb_width && h == fb_height && samples == fb_samples && iw == id_width &&
        ih == id_height) {
      return;
    }
    DeleteFramebuffers();
    msaa_colour = Renderbuffer(samples, GL_RGBA8, w, h);
    msaa_depth = Renderbuffer(samples, GL_DEPTH32F_STENCIL8, w, h);
    msaa_fbo = Framebuffer(msaa_colour, msaa_depth);
    resolve_colour = Renderbuffer(0, GL_RGBA8, w, h);
    resolve_fbo = Framebuffer(resolve_colour, 0);
    id_colour = Renderbuffer(0, GL_R32UI, iw, ih);
    id_depth = Renderbuffer(0, GL_DEPTH32F_STENCIL8, iw, ih);
    id_fbo = Framebuffer(id_colour, id_depth);
    single_pass = samples == 0 && w == iw && h == ih;
    const int ss = w / iw;
    ss_ids = samples == 0 && ss > 1 && ss % 2 == 1 && w == ss * iw && h == ss * ih ? ss : 0;
    if (ss_ids) ss_id_colour = Renderbuffer(0, GL_R32UI, w, h);
    ground_per_pixel =
        options.ground_per_pixel && samples == 0 && ss > 1 && w == ss * iw && h == ss * ih;
    if (ground_per_pixel) {
      ground_colour = Renderbuffer(0, GL_RGBA8, iw, ih);
      ground_depth = Renderbuffer(0, GL_DEPTH32F_STENCIL8, iw, ih);
      ground_fbo = Framebuffer(ground_colour, ground_depth);
    }
    if (IdsInColourPass()) {
      glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_RENDERBUFFER,
                                single_pass ? id_colour : ss_id_colour);
      if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
        throw Error("render: the off-screen framebuffer (colour and ids) is incomplete");
      }
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    CheckGl("creating the framebuffers");
    fb_width = w;
    fb_height = h;
    id_width = iw;
    id_height = ih;
    fb_samples = samples;
  }

  void Init(const std::vector<RoadsideObject>& roadside) {
    options.Validate();
    PinLlvmpipeThreads();
    context.emplace(options.gl_major_version, options.gl_minor_version);
    copy_image = CopyImageAvailable();
    if (options.samples > context->max_samples()) {
      throw Error("render.samples = " + std::to_string(options.samples) +
                  " exceeds what this OpenGL offers (GL_MAX_SAMPLES = " +
                  std::to_string(context->max_samples()) + ")");
    }
    for (const VehicleMeshFile& f : options.vehicle_meshes) {
      templates[static_cast<int>(f.vehicle_class)] = LoadVehicleObj(f);
    }
    cross_section = CrossSectionOf(road);
    const std::string header = "#version 330 core\n";
    shadow_program =
        BuildProgram(shaders::kSceneVertex, header + "#define SHADOW_PASS\n" + shaders::kCommon +
                                                shaders::kSceneFragmentMain);
    sky_program =
        BuildProgram(shaders::kSkyVertex, header + shaders::kCommon + shaders::kSkyFragmentMain);
    id_program = BuildProgram(shaders::kSceneVertex, shaders::kIdFragment);
    ground_marker_program = BuildProgram(shaders::kSceneVertex, shaders::kGroundMarkerFragment);
    const StaticScene static_scene = BuildStaticScene(road, options, roadside);
    const Mesh& scene = static_scene.mesh;
    batches = static_scene.batches;
    static_count = static_cast<GLsizei>(scene.size());
    glGenVertexArrays(1, &static_vao);
    glBindVertexArray(static_vao);
    glGenBuffers(1, &static_vbo);
    glBindBuffer(GL_ARRAY_BUFFER, static_vbo);
    glBufferData(GL_ARRAY_BUFFER, scene.size() * sizeof(Vertex), scene.data(), GL_STATIC_DRAW);
    SetupAttributes();
    glGenVertexArrays(1, &dynamic_vao);
    glBindVertexArray(dynamic_vao);
    glGenBuffers(1, &dynamic_vbo);
    glBindBuffer(GL_ARRAY_BUFFER, dynamic_vbo);
    SetupAttributes();
    glGenVertexArrays(1, &empty_vao);
    glBindVertexArray(0);
    context->ClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    CheckGl("setting up the renderer");
  }

  // kind: 0 objects, 1 road, 2 terrain, 3 road per pixel, 4 matte objects (IsMatte).
  GLuint SceneProgram(int kind, bool headlights) {
    GLuint& p = scene_programs[kind][headlights ? 1 : 0];
    if (p == 0) {
      std::string defines = "#version 330 core\n";
      if (kind == 1 || kind == 3) defines += "#define ROAD_PROGRAM\n";
      if (kind == 3) {
        defines += "#define GROUND_PER_PIXEL\n#define SUBSAMPLES " +
                   std::to_string(options.supersampling) + "\n";
      }
      if (kind == 2) defines += "#define TERRAIN_PROGRAM\n";
      if (kind == 4) defines += "#define MATTE_OBJECTS\n";
      if (headlights) defines += "#define EGO_HEADLIGHTS\n";
      if ((kind == 1 || kind == 3) && options.road_wetness > 0) defines += "#define WET_ROAD\n";
      p = BuildProgram(shaders::kSceneVertex,
                       defines + shaders::kCommon + shaders::kSceneFragmentMain);
    }
    return p;
  }

  // The ego's low beams: two lamps at its front, 0.7 m up, as one source between them.
  template <class Loc>
  void SetHeadlightUniforms(const Loc& loc, const WorldState& world, const Lighting& light) {
    float power = 0;
    Eigen::Vector3f pos = Eigen::Vector3f::Zero(), dir = Eigen::Vector3f::UnitX();
    if (world.ego && light.headlights > 0) {
      const Vehicle& e = *world.ego;
      const Eigen::Vector2d fwd = e.Forward();
      const Eigen::Vector2d front = e.centre_m.head<2>() + fwd * (0.5 * e.length_m);
      pos = Eigen::Vector3f(static_cast<float>(front.x()), static_cast<float>(front.y()),
                            static_cast<float>(e.centre_m.z() + 0.7));
      dir = Eigen::Vector3f(static_cast<float>(fwd.x()), static_cast<float>(fwd.y()), 0.0f);
      power = light.headlights;
    }
    glUniform3fv(loc("u_head_pos"), 1, pos.data());
    glUniform3fv(loc("u_head_dir"), 1, dir.data());
    glUniform1f(loc("u_head_power"), power);
  }

  void SetCommonUniforms(GLuint program, const Lighting& l, const Eigen::Matrix4f& view_proj,
                         const Eigen::Vector3f& camera_pos, const CameraModel& rc,
                         double vignette_k) {
    glUseProgram(program);
    auto loc = [&](const char* name) { return glGetUniformLocation(program, name); };
    glUniformMatrix4fv(loc("u_view_proj"), 1, GL_FALSE, view_proj.data());
    glUniform3fv(loc("u_camera_pos"), 1, camera_pos.data());
    glUniform3fv(loc("u_sun_dir"), 1, l.sun_dir.data());
    glUniform3fv(loc("u_sun_radiance"), 1, l.sun_radiance.data());
    glUniform3fv(loc("u_sky_zenith"), 1, l.zenith.data());
    glUniform3fv(loc("u_sky_horizon"), 1, l.horizon.data());
    glUniform3fv(loc("u_ambient"), 1, l.ambient.data());
    glUniform1f(loc("u_sun_disc"), l.sun_disc);
    glUniform1f(loc("u_fog_extinction"), static_cast<float>(3.912 / options.fog_visibility_m));
    glUniform1f(loc("u_exposure"), static_cast<float>(std::exp2(options.effects.exposure_ev)));
    glUniform1f(loc("u_vignette_k"), static_cast<float>(vignette_k));
    glUniform4f(loc("u_render_camera"), static_cast<float>(rc.fx), static_cast<float>(rc.fy),
                static_cast<float>(rc.cx + 0.5), static_cast<float>(rc.cy + 0.5));
    glUniform1i(loc("u_shadow"), 0);
    glUniform1f(loc("u_alpha"), 1.0f);
  }

  RenderResult Render(const WorldState& world, const CameraModel& camera,
                      const Eigen::Isometry3d& T_camera_world, std::uint64_t seed);

  // What one frame's phases share.
  struct Frame {
    const WorldState* world = nullptr;
    CameraModel camera;                   // the output camera
    const DistortionMap* dmap = nullptr;  // set when the camera has distortion
    CameraModel rc, cc;  // the framebuffer's camera (undistorted); the colour pass's (supersampled)
    int W = 0, H = 0, CW = 0, CH = 0;  // their sizes, pixels
    double vignette_k = 0;
    Lighting light;
    bool shadows = false;
    Eigen::Matrix4d view_proj_d, colour_view_proj_d;
    Eigen::Vector3d eye;
    std::vector<std::pair<GLint, GLsizei>> ranges;  // per vehicle, its vertices
    GLsizei vehicle_count = 0;
    DrawList scene_list, caster_list, object_list, matte_list, road_list, terrain_list;
    cv::Mat rgba, ids_render;          // the colour pass's pixels; the ids at the render size
    cv::Mat ground;                    // ground per pixel: the ground pass's pixels, codes in alpha
    std::vector<GLuint> unoccluded;    // per vehicle, pixels when drawn alone
    Clock::time_point readback_start;  // the colour pass's drawing done
    bool fixed_view = false;           // no ego: the static scene is kept from frame to frame
    bool static_hit = false;           // ... and was kept for this frame's view
  };
  void SetUpCameras(const CameraModel& camera, Frame* f);
  void BuildGeometry(const Eigen::Isometry3d& T_camera_world, Frame* f);
  void SetSceneUniforms(GLuint program, const Frame& f, const Eigen::Matrix4f& vp,
                        const CameraModel& cam);
  void DrawGround(const Frame& f, const Eigen::Matrix4d& view_proj_d, const CameraModel& cam,
                  bool markers, bool ids);
  void GroundPass(Frame* f);
  void ColourPass(Frame* f);
  void DrawVehicles(const Frame& f);
  void DrawShadows(const Frame& f, bool vehicles, bool statics);
  void CopyStaticScene(bool store);
  void StoreStaticScene(Frame* f);
  void RestoreStaticScene();
  void ReadBackColourPass(Frame* f);
  void InstancePass(Frame* f);
  void CoverageQueries(Frame* f);
  RenderResult Output(const Frame& f, std::uint64_t seed);
};

Renderer::Renderer(const RoadGeometry& road, const RenderOptions& options,
                   const std::vector<RoadsideObject>& roadside)
    : impl_(std::make_unique<Impl>(road, options)) {
  impl_->Init(roadside);
}

Renderer::~Renderer() = default;

const RenderOptions& Renderer::options() const { return impl_->options; }

int Renderer::StaticTriangleCount() const { return impl_->static_count / 3; }

const FrameTimings& Renderer::LastFrameTimings() const { return impl_->timings; }

int Renderer::LastTriangleCount() const { return impl_->last_triangles; }

RenderResult Renderer::Render(const WorldState& world, const CameraModel& camera,
                              const Eigen::Isometry3d& T_camera_world, std::uint64_t seed) {
  return impl_->Render(world, camera, T_camera_world, seed);
}

namespace {

const GLenum both[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
const GLenum colour_only[2] = {GL_COLOR_ATTACHMENT0, GL_NONE};
const GLuint zero_id[4] = {0, 0, 0, 0};

void CheckInputs(const WorldState& world, const Eigen::Isometry3d& T_camera_world) {
  if (!T_camera_world.matrix().allFinite()) {
    throw Error("render: T_camera_world has non-finite elements");
  }
  {
    std::unordered_map<std::uint32_t, std::size_t> seen;
    for (std::size_t i = 0; i < world.vehicles.size(); ++i) {
      const std::uint32_t id = world.vehicles[i].id;
      if (id == 0) {
        throw Error("render: vehicle " + std::to_string(i) +
                    " of the WorldState has id 0 (0 means no vehicle in the instance buffer)");
      }
      if (!seen.emplace(id, i).second) {
        throw Error("render: vehicles " + std::to_string(seen[id]) + " and " + std::to_string(i) +
                    " of the WorldState share the id " + std::to_string(id));
      }
    }
  }
}

}  // namespace

RenderResult Renderer::Impl::Render(const WorldState& world, const CameraModel& camera,
                                    const Eigen::Isometry3d& T_camera_world, std::uint64_t seed) {
  Clock::time_point t = Clock::now();
  camera.Validate();
  CheckInputs(world, T_camera_world);
  context->MakeCurrent();
  Frame f;
  f.world = &world;
  f.camera = camera;
  SetUpCameras(camera, &f);
  BuildGeometry(T_camera_world, &f);
  f.fixed_view = !world.ego.has_value() && copy_image;
  f.static_hit = f.fixed_view && static_valid && f.view_proj_d == static_view_proj &&
                 f.colour_view_proj_d == static_colour_view_proj &&
                 f.vignette_k == static_vignette_k;
  timings.meshes_ms = MillisecondsSince(t);
  t = Clock::now();
  timings.ground_ms = 0;
  if (ground_per_pixel) {
    GroundPass(&f);
    timings.ground_ms = MillisecondsSince(t);
    t = Clock::now();
  }
  ColourPass(&f);
  timings.readback_ms = MillisecondsSince(f.readback_start);
  timings.draw_ms = MillisecondsSince(t) - timings.readback_ms;
  t = Clock::now();
  InstancePass(&f);
  timings.instance_ms = MillisecondsSince(t);
  t = Clock::now();
  CoverageQueries(&f);
  timings.coverage_ms = MillisecondsSince(t);
  RenderResult out = Output(f, seed);
  return out;
}

// The framebuffer's camera (the camera itself, or an undistorted one with a margin), the colour
// pass's (the same, supersampled), the framebuffers for them, and the vignetting's scale.
void Renderer::Impl::SetUpCameras(const CameraModel& camera, Frame* f) {
  f->rc = camera;
  if (!camera.distortion.IsZero()) {
    if (!map_camera || !SameCamera(*map_camera, camera)) {
      distortion_map = BuildDistortionMap(
          camera, std::min(context->max_size(), 4 * std::max(camera.width, camera.height)));
      map_camera = camera;
    }
    f->dmap = &distortion_map;
    f->rc = distortion_map.render_camera;
  }
  // The colour pass's camera: the same, supersampled.
  const int ss = options.supersampling;
  f->cc = ss > 1 ? f->rc.Rescaled(f->rc.width * ss, f->rc.height * ss) : f->rc;
  if (f->cc.width > context->max_size() || f->cc.height > context->max_size()) {
    throw Error("render: a " + std::to_string(f->cc.width) + "x" + std::to_string(f->cc.height) +
                " framebuffer exceeds this OpenGL's largest side of " +
                std::to_string(context->max_size()) + " pixels");
  }
  EnsureFramebuffers(f->cc.width, f->cc.height, f->rc.width, f->rc.height);
  f->W = f->rc.width, f->H = f->rc.height, f->CW = f->cc.width, f->CH = f->cc.height;

  // Vignetting normalised by the squared radius of the image corners (undistorted).
  double corner_r2 = 0;
  for (double u : {-0.5, camera.width - 0.5}) {
    for (double v : {-0.5, camera.height - 0.5}) {
      const Eigen::Vector2d d((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy);
      Eigen::Vector2d n = d;
      if (f->dmap && !Undistort(camera.distortion, d, &n)) n = d;
      corner_r2 = std::max(corner_r2, n.squaredNorm());
    }
  }
  f->vignette_k = options.effects.vignetting / std::max(corner_r2, 1e-12);
}

// The frame's triangles: the vehicles in view (or casting a shadow into it) uploaded, and the
// static batches in view sorted into draw lists per kind of surface.
void Renderer::Impl::BuildGeometry(const Eigen::Isometry3d& T_camera_world, Frame* f) {
  Mesh vehicles;
  f->ranges.reserve(f->world->vehicles.size());
  f->view_proj_d = Projection(f->rc) * T_camera_world.matrix();
  f->colour_view_proj_d = Projection(f->cc) * T_camera_world.matrix();
  f->eye = T_camera_world.inverse().translation();
  // Levels of detail follow the output camera, so the instance buffer does not depend on the
  // anti-aliasing options.
  const double focal_px = std::max(f->rc.fx, f->rc.fy);
  f->light = ComputeLighting(options);
  f->shadows = f->light.shadow_alpha > 0 && f->light.sun_dir.z() > kMinShadowSunZ;
  for (const Vehicle& v : f->world->vehicles) {
    const std::size_t first = vehicles.size();
    const std::vector<Eigen::Vector3d> corners = VehicleBoxCorners(v);
    Eigen::Vector3d lo = corners[0], hi = corners[0];
    for (const auto& c : corners) {
      lo = lo.cwiseMin(c);
      hi = hi.cwiseMax(c);
    }
    // A vehicle just outside the view may cast its shadow into it.
    Eigen::Vector3d shadow_lo = lo, shadow_hi = hi;
    if (f->shadows) {
      const Eigen::Vector3d L = f->light.sun_dir.cast<double>();
      for (const auto& c : corners) {
        const Eigen::Vector3d g = c - L * (std::max(c.z(), 0.0) / L.z());
        shadow_lo = shadow_lo.cwiseMin(g);
        shadow_hi = shadow_hi.cwiseMax(g);
      }
    }
    if (BoxInFrustum(f->view_proj_d, shadow_lo, shadow_hi)) {
      // A vehicle under kCoarsePx pixels is drawn as one or two boxes.
      const double size_px = std::max({v.length_m, v.width_m, v.height_m}) * focal_px /
                             std::max(DistanceToBox(f->eye, lo, hi), kNearM);
      const auto& obj = templates[static_cast<int>(v.vehicle_class)];
      if (obj && options.vehicle_style == VehicleStyle::kDetailed) {
        AppendVehicleTemplate(v, *obj, &vehicles);
      } else {
        AppendVehicle(v, options.vehicle_style, &vehicles, size_px < kCoarsePx);
      }
    }
    f->ranges.emplace_back(static_cast<GLint>(first),
                           static_cast<GLsizei>(vehicles.size() - first));
  }
  glBindBuffer(GL_ARRAY_BUFFER, dynamic_vbo);
  if (vehicles.size() > dynamic_capacity) {
    dynamic_capacity = std::max<std::size_t>(vehicles.size() * 3 / 2, 4096);
    glBufferData(GL_ARRAY_BUFFER, dynamic_capacity * sizeof(Vertex), nullptr, GL_STREAM_DRAW);
  }
  if (!vehicles.empty()) {
    glBufferSubData(GL_ARRAY_BUFFER, 0, vehicles.size() * sizeof(Vertex), vehicles.data());
  }
  f->vehicle_count = static_cast<GLsizei>(vehicles.size());

  // Static batches in view; small parts only where they reach a fraction of a pixel.
  for (const StaticBatch& b : batches) {
    const Eigen::Vector3d lo = b.lo.cast<double>(), hi = b.hi.cast<double>();
    if (b.shadow_caster && f->shadows) {  // a caster out of view may cast a shadow into it
      Eigen::Vector3d slo = lo, shi = hi;
      const Eigen::Vector3d L = f->light.sun_dir.cast<double>();
      for (int k = 0; k < 8; ++k) {
        const Eigen::Vector3d c((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(),
                                (k & 4) ? hi.z() : lo.z());
        const Eigen::Vector3d g = c - L * (std::max(c.z(), 0.0) / L.z());
        slo = slo.cwiseMin(g);
        shi = shi.cwiseMax(g);
      }
      if (BoxInFrustum(f->view_proj_d, slo, shi)) f->caster_list.Add(b.first, b.count);
    }
    if (!BoxInFrustum(f->view_proj_d, lo, hi)) continue;
    if (b.detail_size_m > 0 &&
        b.detail_size_m * focal_px < kDetailPx * std::max(DistanceToBox(f->eye, lo, hi), kNearM)) {
      continue;
    }
    f->scene_list.Add(b.first, b.count);
    (b.shading == Material::kRoad      ? f->road_list
     : b.shading == Material::kTerrain ? f->terrain_list
     : b.shading == Material::kMatte   ? f->matte_list
                                       : f->object_list)
        .Add(b.first, b.count);
  }

  last_triangles = f->vehicle_count / 3;
  for (GLsizei c : f->scene_list.count) last_triangles += c / 3;
}

// The scene programs' uniforms for a pass through camera `cam` (its view-projection `vp`).
void Renderer::Impl::SetSceneUniforms(GLuint program, const Frame& f, const Eigen::Matrix4f& vp,
                                      const CameraModel& cam) {
  SetCommonUniforms(program, f.light, vp, f.eye.cast<float>(), cam, f.vignette_k);
  auto loc = [&](const char* name) { return glGetUniformLocation(program, name); };
  glUniform1f(loc("u_lamps"), f.light.lamps);
  SetHeadlightUniforms(loc, *f.world, f.light);
  glUniform1f(loc("u_shadow_alpha"), f.light.shadow_alpha);
  glUniform2f(loc("u_lanes_inner"), cross_section.lanes_inner[0], cross_section.lanes_inner[1]);
  glUniform2f(loc("u_lanes_outer"), cross_section.lanes_outer[0], cross_section.lanes_outer[1]);
  glUniform2f(loc("u_shoulder_outer"), cross_section.shoulder_outer[0],
              cross_section.shoulder_outer[1]);
  glUniform1f(loc("u_median_half"), cross_section.median_half_width);
  glUniform1i(loc("u_lanes"), cross_section.lanes_per_direction);
  glUniform1f(loc("u_wetness"), static_cast<float>(options.road_wetness));
}

// The road, the terrain and the sky where nothing nearer was drawn, through camera `cam` of w x h
// pixels; shaded, or (markers) white with their codes in alpha for the ground-per-pixel
// composite. Leaves the depth test as it found it (GL_GREATER, writing) and, with ids, the ids'
// attachment off.
void Renderer::Impl::DrawGround(const Frame& f, const Eigen::Matrix4d& view_proj_d,
                                const CameraModel& cam, bool markers, bool ids) {
  const Eigen::Matrix4f view_proj = view_proj_d.cast<float>();
  const bool headlights = f.world->ego && f.light.headlights > 0;
  glBindVertexArray(static_vao);
  for (int kind : {1, 2}) {
    const int shaded = kind == 1 && ground_per_pixel ? 3 : kind;  // in the ground pass
    const GLuint program = markers ? ground_marker_program : SceneProgram(shaded, headlights);
    if (markers) {
      glUseProgram(program);
      glUniformMatrix4fv(glGetUniformLocation(program, "u_view_proj"), 1, GL_FALSE,
                         view_proj.data());
      glUniform1i(glGetUniformLocation(program, "u_shadow"), 0);
    } else {
      SetSceneUniforms(program, f, view_proj, cam);
    }
    glUniform1f(glGetUniformLocation(program, "u_alpha"),
                ground_per_pixel ? GroundCode(kind) : 1.0f);
    (kind == 1 ? f.road_list : f.terrain_list).Draw();
  }
  // The sky where nothing was drawn (the cleared depth 0 is infinitely far).
  if (ids) glDrawBuffers(2, colour_only);  // the sky and the shadows after it: no ids
  if (markers) return;                     // the colour pass was cleared to the sky's marker
  glDepthFunc(GL_GEQUAL);
  glDepthMask(GL_FALSE);
  SetCommonUniforms(sky_program, f.light, view_proj, f.eye.cast<float>(), cam, f.vignette_k);
  const Eigen::Matrix4f inv_view_proj = view_proj_d.inverse().cast<float>();
  glUniformMatrix4fv(glGetUniformLocation(sky_program, "u_inv_view_proj"), 1, GL_FALSE,
                     inv_view_proj.data());
  glUniform2f(glGetUniformLocation(sky_program, "u_viewport"), static_cast<float>(cam.width),
              static_cast<float>(cam.height));
  glUniform1f(glGetUniformLocation(sky_program, "u_alpha"),
              ground_per_pixel ? GroundCode(3) : 1.0f);
  glBindVertexArray(empty_vao);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glDepthMask(GL_TRUE);
  glDepthFunc(GL_GREATER);
}

// Ground per pixel: the road, the terrain and the sky shaded once per output pixel, read back
// into f->ground with each pixel's surface code in alpha.
void Renderer::Impl::GroundPass(Frame* f) {
  if (f->static_hit) {  // nothing in it moves
    f->ground = static_ground;
    return;
  }
  glBindFramebuffer(GL_FRAMEBUFFER, ground_fbo);
  glViewport(0, 0, f->W, f->H);
  glDisable(GL_BLEND);
  glDisable(GL_STENCIL_TEST);
  glDepthMask(GL_TRUE);
  glClearDepth(0.0);
  glClear(GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_GREATER);
  DrawGround(*f, f->view_proj_d, f->rc, false, false);
  f->ground.create(f->H, f->W, CV_8UC4);
  glReadPixels(0, 0, f->W, f->H, GL_RGBA, GL_UNSIGNED_BYTE, f->ground.data);
  CheckGl("the ground pass");
}

// The colour pass (multisampled when samples > 1; with the ids too when single_pass), read back
// into f->rgba at the colour pass's size. Through a fixed view the static scene is drawn first
// and kept (StoreStaticScene), later frames through that view start from a copy of it: the
// vehicles then pass the depth test where they are nearer, exactly where drawing them first would
// have kept them, and their shadows darken only the samples no static shadow has (the stencil).
void Renderer::Impl::ColourPass(Frame* f) {
  glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo);
  glViewport(0, 0, f->CW, f->CH);
  glDisable(GL_BLEND);
  glDisable(GL_STENCIL_TEST);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glDepthMask(GL_TRUE);
  glStencilMask(0xFF);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_GREATER);
  if (f->static_hit) {
    RestoreStaticScene();
  } else {
    glClearDepth(0.0);
    glClearStencil(0);
    glClear(GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
    if (ground_per_pixel) {  // the sky's marker wherever nothing is drawn
      const GLfloat sky_marker[4] = {1.0f, 1.0f, 1.0f, GroundCode(3)};
      glDrawBuffers(1, both);
      glClearBufferfv(GL_COLOR, 0, sky_marker);
    }
    if (IdsInColourPass()) {
      glDrawBuffers(2, both);
      glClearBufferuiv(GL_COLOR, 1, zero_id);
    } else {
      glDrawBuffers(1, both);
    }
    // Vehicles and objects first, so that the depth test spares the shading of what they hide;
    // one program per kind of surface (llvmpipe pays for every branch of a shader).
    if (!f->fixed_view) DrawVehicles(*f);
    const bool headlights = f->world->ego && f->light.headlights > 0;
    glBindVertexArray(static_vao);
    for (int kind : {0, 4}) {  // the matte surfaces apart: half the objects' shading
      SetSceneUniforms(SceneProgram(kind, headlights), *f, f->colour_view_proj_d.cast<float>(),
                       f->cc);
      (kind == 0 ? f->object_list : f->matte_list).Draw();
    }
    DrawGround(*f, f->colour_view_proj_d, f->cc, ground_per_pixel, IdsInColourPass());
    if (f->shadows) DrawShadows(*f, !f->fixed_view, true);
    if (f->fixed_view) StoreStaticScene(f);
  }
  if (f->fixed_view) {
    glDrawBuffers(IdsInColourPass() ? 2 : 1, both);
    DrawVehicles(*f);
    glDrawBuffers(2, colour_only);
    if (f->shadows) DrawShadows(*f, true, false);
  }
  glFinish();  // the drawing's cost apart from the copies' (FrameTimings)
  f->readback_start = Clock::now();
  ReadBackColourPass(f);
}

// The vehicles into the colour pass, depth-tested and writing.
void Renderer::Impl::DrawVehicles(const Frame& f) {
  if (f.vehicle_count == 0) return;
  const GLuint objects = SceneProgram(0, f.world->ego && f.light.headlights > 0);
  SetSceneUniforms(objects, f, f.colour_view_proj_d.cast<float>(), f.cc);
  glBindVertexArray(dynamic_vao);
  glDrawArrays(GL_TRIANGLES, 0, f.vehicle_count);
}

// Planar shadows of the vehicles and (or) the static casters: flattened casters darken the
// ground once per sample (stencil), its alpha (the ground's codes) kept.
void Renderer::Impl::DrawShadows(const Frame& f, bool vehicles, bool statics) {
  SetSceneUniforms(shadow_program, f, f.colour_view_proj_d.cast<float>(), f.cc);
  glUniform1i(glGetUniformLocation(shadow_program, "u_shadow"), 1);
  glDepthMask(GL_FALSE);
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_ZERO, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
  glEnable(GL_STENCIL_TEST);
  glStencilFunc(GL_EQUAL, 0, 0xFF);
  glStencilOp(GL_KEEP, GL_KEEP, GL_INCR);
  if (vehicles && f.vehicle_count > 0) {
    glBindVertexArray(dynamic_vao);
    glDrawArrays(GL_TRIANGLES, 0, f.vehicle_count);
  }
  if (statics) {
    glBindVertexArray(static_vao);
    f.caster_list.Draw();
  }
  glDisable(GL_STENCIL_TEST);
  glDisable(GL_BLEND);
  glDepthMask(GL_TRUE);
}

// The colour pass's colour, depth and stencil copied to or from the static scene's
// renderbuffers, made on first use with the same formats and samples. glCopyImageSubData (GL
// 4.3, ARB_copy_image) copies the memory; llvmpipe's glBlitFramebuffer draws the depth and
// stencil through a shader (7.4 against 3.7 ms a frame at 1440x900). Without it the static scene
// is not kept. The ids are not copied: every static surface has id 0, so the restored ids are
// cleared.
void Renderer::Impl::CopyStaticScene(bool store) {
  const std::pair<GLuint, GLuint> pairs[2] = {{msaa_colour, static_colour},
                                              {msaa_depth, static_depth}};
  for (const auto& [pass, kept] : pairs) {
    glCopyImageSubData(store ? pass : kept, GL_RENDERBUFFER, 0, 0, 0, 0, store ? kept : pass,
                       GL_RENDERBUFFER, 0, 0, 0, 0, fb_width, fb_height, 1);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo);
  if (!store && IdsInColourPass()) {
    glDrawBuffers(2, both);
    glClearBufferuiv(GL_COLOR, 1, zero_id);
  }
  CheckGl(store ? "keeping the static scene" : "restoring the static scene");
}

void Renderer::Impl::StoreStaticScene(Frame* f) {
  if (!static_colour) {
    static_colour = Renderbuffer(fb_samples, GL_RGBA8, fb_width, fb_height);
    static_depth = Renderbuffer(fb_samples, GL_DEPTH32F_STENCIL8, fb_width, fb_height);
  }
  CopyStaticScene(true);
  static_view_proj = f->view_proj_d;
  static_colour_view_proj = f->colour_view_proj_d;
  static_vignette_k = f->vignette_k;
  static_ground = f->ground;
  static_valid = true;
}

void Renderer::Impl::RestoreStaticScene() { CopyStaticScene(false); }

// The colour pass's pixels into f->rgba, its ids (single pass or supersampled) into
// f->ids_render.
void Renderer::Impl::ReadBackColourPass(Frame* f) {
  f->ids_render.create(f->H, f->W, CV_32S);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, msaa_fbo);
  if (single_pass) {
    glReadBuffer(GL_COLOR_ATTACHMENT1);
    glReadPixels(0, 0, f->W, f->H, GL_RED_INTEGER, GL_UNSIGNED_INT, f->ids_render.data);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glDrawBuffers(2, both);
  } else if (ss_ids) {
    ss_ids_read.create(f->CH, f->CW, CV_32S);
    glReadBuffer(GL_COLOR_ATTACHMENT1);
    glReadPixels(0, 0, f->CW, f->CH, GL_RED_INTEGER, GL_UNSIGNED_INT, ss_ids_read.data);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glDrawBuffers(2, both);
    const int mid = ss_ids / 2;
    for (int v = 0; v < f->H; ++v) {
      const auto* in = ss_ids_read.ptr<std::uint32_t>(v * ss_ids + mid) + mid;
      auto* out = f->ids_render.ptr<std::uint32_t>(v);
      for (int u = 0; u < f->W; ++u) out[u] = in[u * ss_ids];
    }
  }
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo);
  glBlitFramebuffer(0, 0, f->CW, f->CH, 0, 0, f->CW, f->CH, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo);
  f->rgba.create(f->CH, f->CW, CV_8UC4);
  glReadPixels(0, 0, f->CW, f->CH, GL_RGBA, GL_UNSIGNED_BYTE, f->rgba.data);
  CheckGl("the colour pass");
}

// The instance pass (unless the colour pass drew the ids) into f->ids_render.
void Renderer::Impl::InstancePass(Frame* f) {
  // One sample per pixel: a pixel belongs to the surface covering its centre.
  glBindFramebuffer(GL_FRAMEBUFFER, id_fbo);
  glViewport(0, 0, f->W, f->H);
  glClearBufferfi(GL_DEPTH_STENCIL, 0, 0.0f, 0);
  glUseProgram(id_program);  // also for the coverage queries below
  const Eigen::Matrix4f view_proj = f->view_proj_d.cast<float>();
  glUniformMatrix4fv(glGetUniformLocation(id_program, "u_view_proj"), 1, GL_FALSE,
                     view_proj.data());
  glUniform1i(glGetUniformLocation(id_program, "u_shadow"), 0);
  if (!IdsInColourPass()) {
    glClearBufferuiv(GL_COLOR, 0, zero_id);
    if (f->vehicle_count > 0) {  // the same order as the colour pass
      glBindVertexArray(dynamic_vao);
      glDrawArrays(GL_TRIANGLES, 0, f->vehicle_count);
    }
    glBindVertexArray(static_vao);
    f->object_list.Draw();  // guardrails, gantries and trees hide vehicles too
    f->matte_list.Draw();
    f->road_list.Draw();
    f->terrain_list.Draw();
    glReadPixels(0, 0, f->W, f->H, GL_RED_INTEGER, GL_UNSIGNED_INT, f->ids_render.data);
  }
  CheckGl("the instance pass");
}

// Unoccluded coverage per vehicle (f->unoccluded): each vehicle alone, counted once per pixel by
// the stencil.
void Renderer::Impl::CoverageQueries(Frame* f) {
  f->unoccluded.assign(f->world->vehicles.size(), 0);
  if (f->vehicle_count > 0) {
    if (queries.size() < f->world->vehicles.size()) {
      const std::size_t old = queries.size();
      queries.resize(f->world->vehicles.size());
      glGenQueries(static_cast<GLsizei>(queries.size() - old), queries.data() + old);
    }
    glBindVertexArray(dynamic_vao);
    glDisable(GL_DEPTH_TEST);
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    glEnable(GL_STENCIL_TEST);
    glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
    std::vector<bool> issued(f->world->vehicles.size(), false);
    int ref = 0;
    for (std::size_t i = 0; i < f->world->vehicles.size(); ++i) {
      if (f->ranges[i].second == 0) continue;  // outside the view
      if (++ref > 255) {
        glClearBufferfi(GL_DEPTH_STENCIL, 0, 0.0f, 0);
        ref = 1;
      }
      glStencilFunc(GL_NOTEQUAL, ref, 0xFF);
      glBeginQuery(GL_SAMPLES_PASSED, queries[i]);
      glDrawArrays(GL_TRIANGLES, f->ranges[i].first, f->ranges[i].second);
      glEndQuery(GL_SAMPLES_PASSED);
      issued[i] = true;
    }
    for (std::size_t i = 0; i < f->world->vehicles.size(); ++i) {
      if (issued[i]) glGetQueryObjectuiv(queries[i], GL_QUERY_RESULT, &f->unoccluded[i]);
    }
    glDisable(GL_STENCIL_TEST);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glEnable(GL_DEPTH_TEST);
    CheckGl("the coverage queries");
  }
  glBindVertexArray(0);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

// The output image (filtered down, undistorted, blurred, noisy) and instance buffer, and each
// vehicle's visibility from the instance buffer.
RenderResult Renderer::Impl::Output(const Frame& frame, std::uint64_t seed) {
  const Frame* f = &frame;
  // Output images.
  Clock::time_point t = Clock::now();
  RenderResult out;
  cv::Mat bgr_render;
  if (ground_per_pixel) {
    bgr_render = CompositeGround(f->rgba, f->ground, options.supersampling);
  } else if (options.supersampling > 1) {
    // Box filter: each output pixel averages its ss x ss samples exactly, channel by channel, so
    // filtering before dropping alpha gives the same pixels at 1/ss^2 of the conversion's cost.
    cv::Mat small;
    cv::resize(f->rgba, small, cv::Size(f->W, f->H), 0, 0, cv::INTER_AREA);
    cv::cvtColor(small, bgr_render, cv::COLOR_RGBA2BGR);
  } else {
    cv::cvtColor(f->rgba, bgr_render, cv::COLOR_RGBA2BGR);
  }
  timings.filter_ms = MillisecondsSince(t);
  t = Clock::now();
  if (f->dmap) {
    cv::remap(bgr_render, out.bgr, f->dmap->map, cv::noArray(), cv::INTER_LINEAR,
              cv::BORDER_CONSTANT, cv::Scalar(0, 0, 0));
    out.instance_ids = RemapNearest(f->ids_render, f->dmap->map);
  } else {
    out.bgr = bgr_render;
    out.instance_ids = f->ids_render;
  }
  ApplyBlur(options.effects.blur_px, &out.bgr);
  ApplyNoise(options.effects.noise_sigma, Rng::DeriveSeed(seed, 0x6e6f697365ull), &out.bgr);
  timings.effects_ms = MillisecondsSince(t);
  t = Clock::now();

  // Visibility from the instance buffer.
  std::unordered_map<std::uint32_t, std::size_t> index;
  out.visibility.resize(f->world->vehicles.size());
  for (std::size_t i = 0; i < f->world->vehicles.size(); ++i) {
    out.visibility[i].id = f->world->vehicles[i].id;
    index.emplace(f->world->vehicles[i].id, i);
  }
  std::vector<int> x0(f->world->vehicles.size(), INT32_MAX),
      y0 = x0, x1(f->world->vehicles.size(), -1), y1 = x1;
  auto histogram = [&](const cv::Mat& ids, std::vector<int>* counts, bool boxes) {
    counts->assign(f->world->vehicles.size(), 0);
    std::uint32_t last_id = 0;
    std::size_t last = 0;
    for (int v = 0; v < ids.rows; ++v) {
      const auto* row = ids.ptr<std::uint32_t>(v);
      for (int u = 0; u < ids.cols; ++u) {
        const std::uint32_t id = row[u];
        if (id == 0) continue;
        if (id != last_id) {
          const auto it = index.find(id);
          if (it == index.end()) continue;
          last_id = id;
          last = it->second;
        }
        ++(*counts)[last];
        if (boxes) {
          x0[last] = std::min(x0[last], u);
          x1[last] = std::max(x1[last], u);
          y0[last] = std::min(y0[last], v);
          y1[last] = std::max(y1[last], v);
        }
      }
    }
  };
  std::vector<int> visible, visible_render;
  histogram(out.instance_ids, &visible, true);
  if (f->dmap) {
    histogram(f->ids_render, &visible_render, false);
  } else {
    visible_render = visible;
  }
  for (std::size_t i = 0; i < f->world->vehicles.size(); ++i) {
    VehicleVisibility& vis = out.visibility[i];
    vis.visible_pixels = visible[i];
    const double un = static_cast<double>(f->unoccluded[i]);
    if (un > 0) {
      vis.visible_fraction = std::min(1.0, visible_render[i] / un);
    }
    if (!f->dmap) {
      vis.unoccluded_pixels = static_cast<int>(f->unoccluded[i]);
    } else if (visible_render[i] > 0) {
      vis.unoccluded_pixels =
          static_cast<int>(std::lround(un * visible[i] / static_cast<double>(visible_render[i])));
    } else {
      vis.unoccluded_pixels =
          static_cast<int>(std::lround(un * (f->camera.fx * f->camera.fy) / (f->rc.fx * f->rc.fy)));
    }
    if (x1[i] >= 0) vis.box = cv::Rect(x0[i], y0[i], x1[i] - x0[i] + 1, y1[i] - y0[i] + 1);
  }
  timings.visibility_ms = MillisecondsSince(t);
  return out;
}

Eigen::Isometry3d LookAlong(const Eigen::Vector3d& position_m, double heading_deg,
                            double pitch_down_deg, double roll_deg) {
  const double h = heading_deg * kDegToRad, p = pitch_down_deg * kDegToRad;
  const Eigen::Vector3d forward(std::cos(h) * std::cos(p), std::sin(h) * std::cos(p), -std::sin(p));
  const Eigen::Vector3d right(std::sin(h), -std::cos(h), 0.0);
  const Eigen::Vector3d down = forward.cross(right);
  Eigen::Matrix3d R_world_camera;  // columns: camera x, y, z in the world
  R_world_camera.col(0) = right;
  R_world_camera.col(1) = down;
  R_world_camera.col(2) = forward;
  R_world_camera =
      R_world_camera *
      Eigen::AngleAxisd(roll_deg * kDegToRad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();
  T_world_camera.linear() = R_world_camera;
  T_world_camera.translation() = position_m;
  return T_world_camera.inverse();
}

}  // namespace radcam::render
