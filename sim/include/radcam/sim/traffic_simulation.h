#pragma once

// SUMO highway traffic for one scenario episode, run in-process through libsumo. libsumo is one
// global simulation per process, so at most one TrafficSimulation exists at a time.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "radcam/core/road.h"
#include "radcam/core/world_state.h"
#include "radcam/scenarios/scenario.h"

namespace radcam {

// The SUMO edge ids of the two carriageways (lane i of edge E is "E_i", 0 the outermost).
inline constexpr const char* kForwardEdgeId = "forward";
inline constexpr const char* kBackwardEdgeId = "backward";
// The SUMO route ids of the forward and backward flows, and the ego's.
inline constexpr const char* kForwardRouteId = "r_forward";
inline constexpr const char* kBackwardRouteId = "r_backward";
inline constexpr const char* kEgoRouteId = "r_ego";
// The ego vehicle of an ego rig (its SUMO id and vType) and its radcam id, outside every flow's.
inline constexpr const char* kEgoVehicleId = "ego";
inline constexpr std::uint32_t kEgoId = 0xFFFFFFFFu;
// Parked cars (traffic.parked_per_km) are kParkedIdBase + k, outside every flow's ids too.
inline constexpr std::uint32_t kParkedIdBase = 0xF0000000u;

// The parked cars of an episode: drawn once from the scenario's seed, the same every frame.
std::vector<Vehicle> ParkedCars(const Scenario& scenario, std::uint64_t seed);

// The seed of an episode's traffic, from the scenario's seed and the episode index.
std::uint64_t TrafficSeed(const Scenario& scenario);

// Writes SUMO's plain XML network (nodes, edges) and route file (vehicle types drawn from the
// class distributions, Poisson flows per carriageway) into `dir`, and runs netconvert there.
// Returns the paths of the .net.xml and .rou.xml files. Throws radcam::Error with netconvert's
// own message when it fails.
struct SumoInputs {
  std::string net_file;
  std::string route_file;
};
SumoInputs WriteSumoInputs(const Scenario& scenario, const std::string& dir, std::uint64_t seed);

class TrafficSimulation {
 public:
  // Builds the network in a fresh work folder (removed again by the destructor), loads it into
  // libsumo and simulates traffic.warmup_s. Throws radcam::Error for SUMO failures, or when
  // another TrafficSimulation is alive.
  explicit TrafficSimulation(const Scenario& scenario);
  ~TrafficSimulation();
  TrafficSimulation(const TrafficSimulation&) = delete;
  TrafficSimulation& operator=(const TrafficSimulation&) = delete;

  // Simulates dt_s more seconds (rounded to whole SUMO steps) and returns the world then.
  WorldState Advance(double dt_s);
  // The world at the current time; with an ego rig, WorldState::ego is its vehicle (throws
  // radcam::Error once it has left the simulation).
  WorldState Current() const;

  double time_s() const;
  const RoadGeometry& road() const { return road_; }
  const std::string& work_dir() const { return work_dir_; }

 private:
  void WaitForEgo();
  Vehicle ReadEgo() const;

  Scenario scenario_;
  RoadGeometry road_;
  std::uint64_t seed_;
  std::vector<Vehicle> parked_;
  std::string work_dir_;
  mutable std::map<std::string, VehicleClass> class_of_type_;  // SUMO vType id -> class
};

}  // namespace radcam
