// SUMO throughput on a scenario (default: the built-in a9-gantry): simulated steps per second,
// the vehicles in the network, and the cost of reading a WorldState out of libsumo.
//   radcam_bench_sim [SCENARIO] [SIMULATED_SECONDS]

#include <chrono>
#include <cstdio>
#include <string>

#include "radcam/sim/traffic_simulation.h"

int main(int argc, char** argv) {
  using Clock = std::chrono::steady_clock;
  const std::string name = argc > 1 ? argv[1] : "a9-gantry";
  const double seconds = argc > 2 ? std::stod(argv[2]) : 600.0;
  const radcam::Scenario scenario = radcam::ScenarioFile::Open(name).Episode(0);
  const double step = scenario.traffic.step_length_s;

  const auto t0 = Clock::now();
  radcam::TrafficSimulation sim(scenario);
  const double setup_s = std::chrono::duration<double>(Clock::now() - t0).count();

  const int steps = static_cast<int>(seconds / step);
  long vehicles = 0, samples = 0;
  double read_s = 0;
  const auto t1 = Clock::now();
  for (int i = 0; i < steps; ++i) {
    sim.Advance(step);
    if (i % static_cast<int>(1.0 / step) == 0) {  // one WorldState per simulated second
      const auto r0 = Clock::now();
      vehicles += static_cast<long>(sim.Current().vehicles.size());
      read_s += std::chrono::duration<double>(Clock::now() - r0).count();
      ++samples;
    }
  }
  const double run_s = std::chrono::duration<double>(Clock::now() - t1).count() - read_s;

  std::printf("scenario            %s (%d lanes per direction, %.0f m, step %.2f s)\n",
              scenario.name.c_str(), scenario.road.lanes_per_direction, scenario.road.length_m,
              step);
  std::printf("setup + warm-up     %.2f s wall for %.0f s simulated (netconvert, load, warm-up)\n",
              setup_s, scenario.traffic.warmup_s);
  std::printf("steps per second    %.0f  (%.0f simulated seconds per wall second)\n", steps / run_s,
              steps * step / run_s);
  std::printf("vehicles in scene   %.1f on average over %ld samples\n",
              static_cast<double>(vehicles) / samples, samples);
  std::printf("WorldState read     %.3f ms per frame\n", 1e3 * read_s / samples);
  return 0;
}
