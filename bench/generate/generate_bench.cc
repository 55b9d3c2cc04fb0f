// Dataset generation on the default scenario: the cost of each stage (simulation, rendering,
// radar, encoding and writing) measured one after the other, then `radcam generate` end to end
// (which overlaps rendering with encoding on a second thread), with the bytes per frame.
//   radcam_bench_generate [FRAMES]

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "radcam/core/dataset.h"
#include "radcam/radar_model/barriers.h"
#include "radcam/radar_model/radar_model.h"
#include "radcam/render/renderer.h"
#include "radcam/scenarios/scenario.h"
#include "radcam/sim/traffic_simulation.h"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

static double Seconds(Clock::time_point a) {
  return std::chrono::duration<double>(Clock::now() - a).count();
}

int main(int argc, char** argv) {
  const int frames = argc > 1 ? std::atoi(argv[1]) : 60;
  const fs::path tmp =
      fs::temp_directory_path() / ("radcam_bench_generate_" + std::to_string(::getpid()));
  std::printf("default scenario a9-gantry, %d frames per resolution, 1 s apart\n\n", frames);
  std::printf("%-10s %8s %8s %8s %8s %8s | %12s %10s\n", "size", "sim ms", "render", "radar",
              "write", "sum", "end-to-end", "KiB/frame");
  for (const auto& [w, h] : {std::pair{240, 150}, std::pair{480, 300}, std::pair{1920, 1200}}) {
    radcam::ScenarioFile file = radcam::ScenarioFile::Open("a9-gantry");
    file.Set("sampling.image_width_px=" + std::to_string(w));
    file.Set("sampling.image_height_px=" + std::to_string(h));
    const radcam::Scenario s = file.Episode(0);
    const radcam::RoadGeometry road(s.road);
    const radcam::CameraModel camera = s.station.camera.Model().Rescaled(w, h);
    const Eigen::Isometry3d T_camera_world = s.T_world_camera().inverse();
    const radcam::radar::RadarModel radar(s.station.radar.model, s.T_world_radar(),
                                          radcam::radar::BarrierSegments(road));
    radcam::render::Renderer renderer(road, radcam::render::RenderOptions{});
    radcam::DatasetInfo info;
    info.fingerprint = "bench";
    radcam::RigRecord rig;
    rig.camera = radcam::CameraRecord::From(camera);
    const fs::path out = tmp / ("stages-" + std::to_string(w));
    radcam::DatasetWriter writer(out.string(), info);
    writer.PutRig(rig);
    radcam::TrafficSimulation sim(s);
    double t_sim = 0, t_render = 0, t_radar = 0, t_write = 0;
    for (int f = 0; f < frames; ++f) {
      auto t0 = Clock::now();
      const radcam::WorldState world = sim.Advance(1.0);
      t_sim += Seconds(t0);
      t0 = Clock::now();
      const radcam::render::RenderResult image = renderer.Render(world, camera, T_camera_world, f);
      t_render += Seconds(t0);
      t0 = Clock::now();
      const auto detections = radar.Scan(world, static_cast<std::uint64_t>(f));
      t_radar += Seconds(t0);
      t0 = Clock::now();
      std::vector<radcam::RadarRecord> records(detections.size());
      for (std::size_t i = 0; i < detections.size(); ++i)
        records[i].position_m = detections[i].position_m;
      char id[16];
      std::snprintf(id, sizeof(id), "%06d", f);
      writer.WriteFrame({id, world.time_s, 0, "", "", "", ""}, image.bgr, records, nullptr);
      t_write += Seconds(t0);
    }

    // The real command, end to end (its own setup and warm-up included).
    const fs::path e2e = tmp / ("e2e-" + std::to_string(w));
    const std::string command =
        std::string(RADCAM_BINARY) + " generate --scenario a9-gantry --out " + e2e.string() +
        " --frames " + std::to_string(frames) +
        " --set sampling.image_width_px=" + std::to_string(w) +
        " --set sampling.image_height_px=" + std::to_string(h) + " > /dev/null 2>&1";
    const auto t0 = Clock::now();
    const int rc = std::system(command.c_str());
    const double t_e2e = Seconds(t0);
    std::uintmax_t bytes = 0;
    for (const auto& e : fs::recursive_directory_iterator(e2e)) {
      if (e.is_regular_file()) bytes += e.file_size();
    }
    const double ms = 1e3 / frames;
    std::printf("%4dx%-5d %8.1f %8.1f %8.2f %8.1f %8.1f | %7.1f fps%s %10.1f\n", w, h, t_sim * ms,
                t_render * ms, t_radar * ms, t_write * ms,
                (t_sim + t_render + t_radar + t_write) * ms, frames / t_e2e,
                rc == 0 ? "" : " (failed)", bytes / 1024.0 / frames);
  }
  std::printf(
      "\nstages in milliseconds per frame, measured one after the other on this machine;\n"
      "end-to-end = radcam generate wall time including setup (netconvert, SUMO warm-up,\n"
      "GL context) with rendering and PNG encoding overlapped on two threads.\n");
  fs::remove_all(tmp);
  return 0;
}
