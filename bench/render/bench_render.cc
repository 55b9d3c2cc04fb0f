// Frames per second of the off-screen renderer for the default-like station (default_scene.h)
// at the network's 240x150, at 480x300 and at the camera's native 1920x1200: first with the
// default options (no anti-aliasing), then with 4x multisampling, with 2x2 supersampling and
// with the 3x3 that scenarios use at the small sizes. Prints figures, asserts nothing.
// Usage: radcam_bench_render [SECONDS_PER_CASE] [FILTER: only the cases whose label, e.g.
// "480x300 ss3" or "1920x1200 s1 ss1", contains it]

#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "default_scene.h"
#include "radcam/render/renderer.h"

namespace {

double CpuSeconds() {  // this process, all threads (llvmpipe's included)
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + 1e-6 * u.ru_utime.tv_usec + u.ru_stime.tv_sec +
         1e-6 * u.ru_stime.tv_usec;
}

std::string LoadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string one;
  in >> one;
  return one.empty() ? "?" : one;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace radcam;
  using namespace radcam::render;
  using Clock = std::chrono::steady_clock;
  const double seconds = argc > 1 ? std::atof(argv[1]) : 3.0;
  const std::string filter = argc > 2 ? argv[2] : "";
  try {
    const DefaultStation st = MakeDefaultStation(1);
    const RoadGeometry road(st.road_spec);
    struct Case {
      int width, height, samples, supersampling;
    };
    const std::vector<Case> cases = {{240, 150, 1, 1}, {480, 300, 1, 1}, {1920, 1200, 1, 1},
                                     {240, 150, 4, 1}, {480, 300, 4, 1}, {1920, 1200, 4, 1},
                                     {240, 150, 1, 2}, {480, 300, 1, 2}, {240, 150, 1, 3},
                                     {480, 300, 1, 3}};
    const char* threads = std::getenv("LP_NUM_THREADS");
    std::printf(
        "radcam_bench_render: default station, %zu vehicles in the world, "
        "LP_NUM_THREADS=%s, load average %s\n",
        st.world.vehicles.size(), threads ? threads : "unset (the renderer pins 2)",
        LoadAverage().c_str());
    int last_samples = -1, last_ss = -1;
    std::unique_ptr<Renderer> renderer;
    for (const Case& c : cases) {
      const std::string label = std::to_string(c.width) + "x" + std::to_string(c.height) + " s" +
                                std::to_string(c.samples) + " ss" + std::to_string(c.supersampling);
      if (label.find(filter) == std::string::npos) continue;
      if (c.samples != last_samples || c.supersampling != last_ss) {
        RenderOptions o = st.options;
        o.samples = c.samples;
        o.supersampling = c.supersampling;
        renderer.reset();
        const auto t0 = Clock::now();
        renderer = std::make_unique<Renderer>(road, o);
        const double setup = std::chrono::duration<double>(Clock::now() - t0).count();
        std::printf(
            "renderer samples=%d supersampling=%d: set-up %.3f s (context, shaders, %d "
            "static triangles)\n",
            c.samples, c.supersampling, setup, renderer->StaticTriangleCount());
        last_samples = c.samples;
        last_ss = c.supersampling;
      }
      const CameraModel camera = st.camera.Rescaled(c.width, c.height);
      const auto w0 = Clock::now();
      RenderResult r = renderer->Render(st.world, camera, st.T_camera_world, 0);  // warm-up
      const double first_s = std::chrono::duration<double>(Clock::now() - w0).count();
      int frames = 0;
      const double cpu0 = CpuSeconds();
      const auto t0 = Clock::now();
      double elapsed = 0;
      FrameTimings t;  // summed over the frames
      while (elapsed < seconds || frames < 3) {
        r = renderer->Render(st.world, camera, st.T_camera_world,
                             static_cast<std::uint64_t>(frames + 1));
        t += renderer->LastFrameTimings();
        ++frames;
        elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
      }
      const double cpu = CpuSeconds() - cpu0;
      int visible = 0, drawn = 0;
      for (const auto& v : r.visibility) {
        visible += v.visible_pixels > 0;
        drawn += v.unoccluded_pixels > 0;
      }
      std::printf(
          "  %4dx%-4d %6.2f fps  %6.1f ms/frame wall, %6.1f ms CPU (%d frames); %d of %zu "
          "vehicles drawn, %d visible, %d triangles; the first frame %.3f s\n"
          "             per frame: meshes %.1f, ground %.1f, draw %.1f, read-back %.1f, instance "
          "%.1f, "
          "coverage %.1f, filter %.1f, effects %.1f, visibility %.1f ms\n",
          c.width, c.height, frames / elapsed, 1000.0 * elapsed / frames, 1000.0 * cpu / frames,
          frames, drawn, st.world.vehicles.size(), visible, renderer->LastTriangleCount(), first_s,
          t.meshes_ms / frames, t.ground_ms / frames, t.draw_ms / frames, t.readback_ms / frames,
          t.instance_ms / frames, t.coverage_ms / frames, t.filter_ms / frames,
          t.effects_ms / frames, t.visibility_ms / frames);
    }
    std::printf("load average at the end %s (2 cores shared: other work slows the figures)\n",
                LoadAverage().c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "radcam_bench_render: %s\n", e.what());
    return 1;
  }
  return 0;
}
