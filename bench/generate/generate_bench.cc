// Dataset generation through synth/ (exactly what `radcam generate` runs), on the default
// scenario at three sizes and on the ego-nuscenes rig at nuScenes' 1600x900: the cost of each
// stage (simulation, rendering, radar, encoding and writing) measured one after the other, the
// renderer's phases, then synth::Generate end to end (which overlaps rendering with encoding on
// a second thread) with its CPU time and the bytes per frame.
//   radcam_bench_generate [FRAMES]

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "radcam/core/dataset.h"
#include "radcam/scenarios/scenario.h"
#include "radcam/synth/episode.h"
#include "radcam/synth/generate.h"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

static double Seconds(Clock::time_point a) {
  return std::chrono::duration<double>(Clock::now() - a).count();
}

static double CpuSeconds() {  // this process, all threads (llvmpipe's and the encoder's)
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + 1e-6 * u.ru_utime.tv_usec + u.ru_stime.tv_sec +
         1e-6 * u.ru_stime.tv_usec;
}

int main(int argc, char** argv) {
  const int frames = argc > 1 ? std::atoi(argv[1]) : 60;
  const fs::path tmp =
      fs::temp_directory_path() / ("radcam_bench_generate_" + std::to_string(::getpid()));
  std::printf("%d frames per case\n\n", frames);
  std::printf("%-26s %6s %7s %6s %6s %6s | %10s %8s %9s\n", "scenario, size", "sim ms", "render",
              "radar", "write", "sum", "end-to-end", "CPU", "KiB/frame");
  struct Case {
    const char* scenario;
    int width, height;
  };
  const Case cases[] = {{"a9-gantry", 240, 150},
                        {"a9-gantry", 480, 300},
                        {"a9-gantry", 1920, 1200},
                        {"ego-nuscenes", 1600, 900}};
  std::string phases;
  for (const Case& c : cases) {
    const int w = c.width, h = c.height;
    radcam::ScenarioFile file = radcam::ScenarioFile::Open(c.scenario);
    file.Set("sampling.image_width_px=" + std::to_string(w));
    file.Set("sampling.image_height_px=" + std::to_string(h));
    file.Set("sampling.episodes=1");
    file.Set("sampling.frames_per_episode=" + std::to_string(frames));
    const radcam::Scenario s = file.Episode(0);
    const std::string name =
        std::string(c.scenario) + " " + std::to_string(w) + "x" + std::to_string(h) + " ss" +
        std::to_string(
            std::max(1, std::min(s.sampling.supersampling, s.station.camera.width_px / w)));

    // Stage by stage, one after the other (a block: libsumo runs one simulation per process).
    radcam::synth::StageTimes t;
    double t_write = 0;
    {
      radcam::DatasetInfo info;
      info.fingerprint = "bench";
      info.moving_rig = s.ego.enabled;
      const fs::path out = tmp / ("stages-" + std::to_string(w));
      radcam::DatasetWriter writer(out.string(), info);
      writer.PutRig(radcam::synth::RigFor(s));
      radcam::synth::EpisodeGenerator episode(s, 0);
      for (int f = 0; f < frames; ++f) {
        episode.Advance();
        const radcam::synth::SynthFrame frame = episode.Make();
        const auto t0 = Clock::now();
        writer.WriteFrame(frame.entry, frame.image, frame.radar, &frame.truth);
        t_write += Seconds(t0);
      }
      t = episode.times();
    }

    // End to end, as the command runs it (set-up and warm-up included).
    const fs::path e2e = tmp / ("e2e-" + std::to_string(w));
    const double cpu0 = CpuSeconds();
    const auto t0 = Clock::now();
    const radcam::synth::GenerateSummary g = radcam::synth::Generate(file, e2e.string(), {});
    const double t_e2e = Seconds(t0), cpu = CpuSeconds() - cpu0;
    std::uintmax_t bytes = 0;
    for (const auto& e : fs::recursive_directory_iterator(e2e)) {
      if (e.is_regular_file()) bytes += e.file_size();
    }
    const double ms = 1e3 / frames;
    std::printf("%-26s %6.1f %7.1f %6.2f %6.1f %6.1f | %6.1f fps%s %6.0f %% %9.1f\n", name.c_str(),
                t.sim_s * ms, t.render_s * ms, t.radar_s * ms, t_write * ms,
                (t.sim_s + t.render_s + t.radar_s + t_write) * ms, frames / t_e2e,
                g.in_all == frames ? "" : " (incomplete)", 100 * cpu / t_e2e,
                bytes / 1024.0 / frames);
    const radcam::render::FrameTimings& p = t.render_phases;
    const double per = 1.0 / frames;
    char row[256];
    std::snprintf(row, sizeof(row),
                  "%-26s %6.1f %6.1f %6.1f %6.1f %6.1f %6.1f %6.1f %6.1f %6.1f | %6.1f\n",
                  name.c_str(), p.meshes_ms * per, p.ground_ms * per, p.draw_ms * per,
                  p.readback_ms * per, p.instance_ms * per, p.coverage_ms * per, p.filter_ms * per,
                  p.effects_ms * per, p.visibility_ms * per, p.total_ms() * per);
    phases += row;
  }
  std::printf("\nthe renderer's phases, milliseconds per frame (FrameTimings, the stage runs):\n");
  std::printf("%-26s %6s %6s %6s %6s %6s %6s %6s %6s %6s | %6s\n", "scenario, size", "meshes",
              "ground", "draw", "read", "ids", "cover", "filter", "effect", "visib", "sum");
  std::printf("%s", phases.c_str());
  std::printf(
      "\nstages in milliseconds per frame, measured one after the other on this machine (sim\n"
      "includes the warm-up spread over the frames); end-to-end = synth::Generate wall\n"
      "time including set-up (netconvert, SUMO warm-up, GL context) with rendering and PNG\n"
      "encoding overlapped on two threads; CPU = its CPU time over its wall time (200 %%: both\n"
      "cores busy). ssN: the scenario's supersampling at that size.\n");
  fs::remove_all(tmp);
  return 0;
}
