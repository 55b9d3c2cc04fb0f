#include "radcam/sim/traffic_simulation.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>

#include <gtest/gtest.h>
#include <libsumo/Edge.h>
#include <libsumo/Lane.h>

#include "radcam/core/error.h"

namespace radcam {
namespace {

Scenario TestScenario(const std::string& extra_yaml = "") {
  return ScenarioFile::FromString(
             "name: sim-test\n"
             "road: {length_m: 800, lanes_per_direction: 3, lane_width_m: 3.5}\n"
             "traffic: {flow_forward_veh_h: 3000, flow_backward_veh_h: 2000, warmup_s: 60, "
             "step_length_s: 0.2}\n"
             "station: {station_m: 300}\n"
             "sampling: {seed: 11}\n" +
                 extra_yaml,
             "sim-test.yaml")
      .Episode(0);
}

// The same road with traffic keeping left.
Scenario KeepLeft() {
  ScenarioFile file = ScenarioFile::FromString(
      "name: sim-test\nroad: {length_m: 800, lanes_per_direction: 3, lane_width_m: 3.5}\n"
      "traffic: {flow_forward_veh_h: 3000, flow_backward_veh_h: 2000, warmup_s: 60, "
      "step_length_s: 0.2}\nstation: {station_m: 300}\nsampling: {seed: 11}\n",
      "sim-test.yaml");
  file.Set("road.drive_left=true");
  return file.Episode(0);
}

Scenario Curved(double radius_m, const char* direction) {
  ScenarioFile file = ScenarioFile::FromString(
      "name: curve\nroad: {alignment: arc, length_m: 900, lanes_per_direction: 4}\n"
      "traffic: {warmup_s: 60, step_length_s: 0.2}\nsampling: {seed: 5}\n",
      "curve.yaml");
  file.Set("road.curve_radius_m=" + std::to_string(radius_m));
  file.Set(std::string("road.curve_direction=") + direction);
  return file.Episode(0);
}

// Also with traffic keeping left (road.drive_left): SUMO's lefthand network puts each lane where
// radcam's road draws it, lane 0 the outermost, the forward carriageway at positive offsets.
void ExpectLanesWhereTheRoadSays(const Scenario& s) {
  TrafficSimulation sim(s);
  const RoadGeometry& road = sim.road();
  for (const auto& [edge, carriageway] : {std::pair{kForwardEdgeId, Carriageway::kForward},
                                          std::pair{kBackwardEdgeId, Carriageway::kBackward}}) {
    ASSERT_EQ(libsumo::Edge::getLaneNumber(edge), 3);
    for (int lane = 0; lane < 3; ++lane) {
      const std::string id = std::string(edge) + "_" + std::to_string(lane);
      EXPECT_DOUBLE_EQ(libsumo::Lane::getWidth(id), 3.5) << id;
      // Every shape point of SUMO's lane lies on radcam's lane centre line.
      for (const auto& p : libsumo::Lane::getShape(id).value) {
        const auto [station, lateral] = road.StationAndOffset({p.x, p.y});
        EXPECT_NEAR(lateral, road.LaneCentreOffset(carriageway, lane), 0.01)
            << id << " at " << station;
        EXPECT_EQ(lateral > 0, (carriageway == Carriageway::kForward) == s.road.drive_left) << id;
      }
    }
  }
}

GTEST_TEST(TrafficSimulation, NetworkHasTheConfiguredLanesWhereTheRoadSaysTheyAre) {
  ExpectLanesWhereTheRoadSays(TestScenario());
  ExpectLanesWhereTheRoadSays(KeepLeft());
}

GTEST_TEST(TrafficSimulation, BothDirectionsCarryVehiclesAfterWarmup) {
  TrafficSimulation sim(TestScenario());
  EXPECT_NEAR(sim.time_s(), 60.0, 1e-9);
  const WorldState world = sim.Current();
  int forward = 0, backward = 0;
  for (const Vehicle& v : world.vehicles) {
    (std::cos(v.heading_deg * M_PI / 180) > 0 ? forward : backward)++;
  }
  // 3000 and 2000 veh/h over 800 m at ~30 m/s: about 22 and 15 vehicles.
  EXPECT_GE(forward, 8);
  EXPECT_GE(backward, 5);
  std::set<std::uint32_t> ids;
  for (const Vehicle& v : world.vehicles) {
    EXPECT_TRUE(ids.insert(v.id).second) << "duplicate id " << v.id;
    EXPECT_NE(v.id, 0u);
    EXPECT_GT(v.length_m, 2.5);
    EXPECT_GT(v.speed_mps, 5.0);
    EXPECT_GE(v.colour_rgb.minCoeff(), 0.0f);
    EXPECT_LE(v.colour_rgb.maxCoeff(), 1.0f);
  }
}

// Vehicle centres (from SUMO's front bumper) lie on a lane centre line and point along the lane.
void ExpectVehiclesOnLanes(const Scenario& s) {
  TrafficSimulation sim(s);
  const RoadGeometry& road = sim.road();
  int checked = 0;
  for (int frame = 0; frame < 30; ++frame) {
    const WorldState world = sim.Advance(1.0);
    for (const Vehicle& v : world.vehicles) {
      const auto [station, lateral] = road.StationAndOffset(v.centre_m.head<2>());
      if (station < v.length_m || station > road.length_m() - v.length_m) continue;  // entering
      const Carriageway c =
          (lateral < 0) != s.road.drive_left ? Carriageway::kForward : Carriageway::kBackward;
      double nearest = 1e9;
      for (int lane = 0; lane < s.road.lanes_per_direction; ++lane) {
        nearest = std::min(nearest, std::abs(lateral - road.LaneCentreOffset(c, lane)));
      }
      EXPECT_LT(nearest, 0.5) << "vehicle " << v.id << " at s=" << station
                              << " lateral=" << lateral;
      const double heading_error =
          std::remainder(v.heading_deg - road.TravelHeadingDeg(c, station), 360.0);
      EXPECT_LT(std::abs(heading_error), 2.0) << "vehicle " << v.id << " at s=" << station;
      ++checked;
    }
  }
  EXPECT_GT(checked, 500);
}

GTEST_TEST(TrafficSimulation, VehiclesFollowTheLanesOfAStraightRoad) {
  ExpectVehiclesOnLanes(TestScenario());
}

GTEST_TEST(TrafficSimulation, VehiclesKeepLeftOnALefthandRoad) {
  const Scenario s = KeepLeft();
  ExpectVehiclesOnLanes(s);
  // Travelling towards increasing s means driving on the left of the reference line.
  TrafficSimulation sim(s);
  int forward = 0;
  for (const Vehicle& v : sim.Advance(5.0).vehicles) {
    const auto [station, lateral] = sim.road().StationAndOffset(v.centre_m.head<2>());
    if (std::cos((v.heading_deg - sim.road().HeadingDegAt(station)) * M_PI / 180) < 0) continue;
    EXPECT_GT(lateral, 0) << "vehicle " << v.id;
    ++forward;
  }
  EXPECT_GT(forward, 5);
}

GTEST_TEST(TrafficSimulation, VehiclesFollowTheLanesOfALeftCurve) {
  ExpectVehiclesOnLanes(Curved(600, "left"));
}

GTEST_TEST(TrafficSimulation, VehiclesFollowTheLanesOfARightCurve) {
  ExpectVehiclesOnLanes(Curved(1500, "right"));
}

GTEST_TEST(TrafficSimulation, ClassMixMatchesTheConfiguredShares) {
  const Scenario s = TestScenario("");
  ScenarioFile file = ScenarioFile::FromString(
      "name: mix\nroad: {length_m: 400, lanes_per_direction: 3}\n"
      "traffic:\n  flow_forward_veh_h: 3600\n  flow_backward_veh_h: 3600\n  warmup_s: 0\n"
      "  step_length_s: 0.5\n  classes:\n    car: {share: 0.5}\n    van: {share: 0.2}\n"
      "    truck: {share: 0.1}\n    truck_trailer: {share: 0.15}\n    bus: {share: 0.05}\n"
      "station: {station_m: 100}\nsampling: {seed: 21}\n",
      "mix.yaml");
  TrafficSimulation sim(file.Episode(0));
  std::map<std::uint32_t, VehicleClass> seen;
  for (int t = 0; t < 1500; ++t) {
    for (const Vehicle& v : sim.Advance(1.0).vehicles) seen.emplace(v.id, v.vehicle_class);
  }
  std::map<VehicleClass, int> counts;
  for (const auto& [id, c] : seen) ++counts[c];
  const double n = static_cast<double>(seen.size());
  ASSERT_GT(n, 2000);  // 1500 s at 7200 veh/h, less what is still queued for insertion
  const std::map<VehicleClass, double> shares = {{VehicleClass::kCar, 0.5},
                                                 {VehicleClass::kVan, 0.2},
                                                 {VehicleClass::kTruck, 0.1},
                                                 {VehicleClass::kTruckTrailer, 0.15},
                                                 {VehicleClass::kBus, 0.05}};
  for (const auto& [c, share] : shares) {
    // Sampling error sqrt(p (1 - p) / n) is at most 0.01 here; allow three percentage points.
    EXPECT_NEAR(counts[c] / n, share, 0.03) << ToString(c) << ": " << counts[c] << " of " << n;
    std::cout << ToString(c) << ": " << counts[c] / n << " (configured " << share << ")\n";
  }
}

std::vector<WorldState> Simulate(const Scenario& s, int frames) {
  TrafficSimulation sim(s);
  std::vector<WorldState> out;
  for (int i = 0; i < frames; ++i) out.push_back(sim.Advance(0.5));
  return out;
}

bool Identical(const std::vector<WorldState>& a, const std::vector<WorldState>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].time_s != b[i].time_s || a[i].vehicles.size() != b[i].vehicles.size()) return false;
    for (std::size_t k = 0; k < a[i].vehicles.size(); ++k) {
      const Vehicle &u = a[i].vehicles[k], &v = b[i].vehicles[k];
      if (u.id != v.id || u.vehicle_class != v.vehicle_class || u.centre_m != v.centre_m ||
          u.heading_deg != v.heading_deg || u.length_m != v.length_m ||
          u.speed_mps != v.speed_mps || u.colour_rgb != v.colour_rgb ||
          u.body_variant != v.body_variant) {
        return false;
      }
    }
  }
  return true;
}

GTEST_TEST(TrafficSimulation, SameSeedSameWorldsOtherSeedOtherWorlds) {
  const Scenario s = TestScenario();
  const auto first = Simulate(s, 20);
  const auto second = Simulate(s, 20);
  EXPECT_TRUE(Identical(first, second));
  Scenario other = s;
  other.sampling.seed = 12;
  EXPECT_FALSE(Identical(first, Simulate(other, 20)));
}

GTEST_TEST(TrafficSimulation, OneSimulationAtATimeAndWorkFolderCleanedUp) {
  std::string dir;
  {
    TrafficSimulation sim(TestScenario());
    dir = sim.work_dir();
    EXPECT_TRUE(std::filesystem::exists(dir + "/road.net.xml"));
    EXPECT_THROW(TrafficSimulation second(TestScenario()), Error);
  }
  EXPECT_FALSE(std::filesystem::exists(dir));
  TrafficSimulation again(TestScenario());  // the slot is free again
}

GTEST_TEST(TrafficSimulation, RunsOnAUserSuppliedNetwork) {
  // A user's network: here one netconvert built from another road, in a folder of its own.
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("radcam_user_net_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const Scenario base = TestScenario();
  const SumoInputs inputs = WriteSumoInputs(base, dir.string(), 7);
  ScenarioFile file = ScenarioFile::FromString(
      "name: user-net\nroad: {length_m: 800, lanes_per_direction: 3, lane_width_m: 3.5}\n"
      "sumo_net_file: " +
          inputs.net_file +
          "\ntraffic: {flow_forward_veh_h: 3000, flow_backward_veh_h: 0, forward_route: [forward], "
          "warmup_s: 40}\nsampling: {seed: 3}\n",
      "user-net.yaml");
  {
    TrafficSimulation sim(file.Episode(0));
    const WorldState world = sim.Current();
    EXPECT_GT(world.vehicles.size(), 5u);
    for (const Vehicle& v : world.vehicles) EXPECT_LT(v.centre_m.y(), 0.0);  // forward only
  }
  file.Set("traffic.forward_route=[]");
  EXPECT_THROW(file.Episode(0), Error);
  file.Set("sumo_net_file=" + (dir / "missing.net.xml").string());
  EXPECT_THROW(file.Episode(0), Error);
  std::filesystem::remove_all(dir);
}

// An ego rig on a user's network: the ego drives its route and is reported apart from the
// traffic; one that drives off the end of its route stops the episode with the time; a route
// through an edge the network does not have is SUMO's error, named as such.
GTEST_TEST(TrafficSimulation, AnEgoOnAUserNetworkIsReportedUntilItLeaves) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("radcam_ego_net_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const SumoInputs inputs = WriteSumoInputs(TestScenario(), dir.string(), 7);
  const std::string head =
      "name: ego-net\nroad: {length_m: 800, lanes_per_direction: 3, lane_width_m: 3.5}\n"
      "sumo_net_file: " +
      inputs.net_file +
      "\ntraffic: {flow_forward_veh_h: 1500, flow_backward_veh_h: 0, warmup_s: 20, "
      "forward_route: ";
  const std::string ego =
      "}\nego: {enabled: true, desired_speed_kmh: 120, depart_m: 50}\n"
      "sampling: {seed: 3, frame_interval_s: 0.5, frames_per_episode: 10}\n";
  {
    TrafficSimulation sim(ScenarioFile::FromString(head + "[forward]" + ego, "e.yaml").Episode(0));
    const WorldState w = sim.Advance(5.0);
    ASSERT_TRUE(w.ego.has_value());
    EXPECT_EQ(w.ego->id, kEgoId);
    EXPECT_GT(w.ego->speed_mps, 5.0);
    for (const Vehicle& v : w.vehicles) EXPECT_NE(v.id, kEgoId);
    try {
      sim.Advance(120.0);  // 800 m at up to 33 m/s: gone long before
      FAIL() << "the ego drove on past the end of its route";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("ego-net: the ego vehicle left the simulation at t = "),
                std::string::npos)
          << e.what();
    }
  }
  try {
    TrafficSimulation sim(ScenarioFile::FromString(head + "[nowhere]" + ego, "e.yaml").Episode(0));
    FAIL() << "a route through a missing edge was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("SUMO failed while loading the network"),
              std::string::npos)
        << e.what();
  }
  std::filesystem::remove_all(dir);
}

// A road whose traffic backs up to its start: SUMO inserts one edge's vehicles in the order they
// are due, so the flow's queued vehicles held the ego back however free its own place was, and
// generation failed after a minute ("could not insert the ego vehicle"; episode 144 of a
// 160-episode ego-nuscenes set). The flow's waiting vehicles are dropped and the ego departs, and
// says so; the same scenario still gives the same episode.
GTEST_TEST(TrafficSimulation, AnEgoHeldBackByTrafficQueuedAtTheRoadsStartDeparts) {
  const std::string yaml =
      "name: jam\nroad: {length_m: 600, lanes_per_direction: 1, lane_width_m: 3.5}\n"
      "traffic: {flow_forward_veh_h: 4000, flow_backward_veh_h: 0, warmup_s: 30, "
      "classes: {car: {desired_speed_kmh: 8, desired_speed_sd_kmh: 0}, "
      "van: {desired_speed_kmh: 8, desired_speed_sd_kmh: 0}, "
      "truck: {desired_speed_kmh: 8, desired_speed_sd_kmh: 0}, "
      "truck_trailer: {desired_speed_kmh: 8, desired_speed_sd_kmh: 0}, "
      "bus: {desired_speed_kmh: 8, desired_speed_sd_kmh: 0}}}\n"
      "ego: {enabled: true, desired_speed_kmh: 30, depart_m: 150}\n"
      "sampling: {seed: 3, frame_interval_s: 0.5, frames_per_episode: 10}\n";
  double ego_x = 0;
  for (int run = 0; run < 2; ++run) {
    testing::internal::CaptureStderr();
    TrafficSimulation sim(ScenarioFile::FromString(yaml, "jam.yaml").Episode(0));
    const std::string said = testing::internal::GetCapturedStderr();
    EXPECT_NE(said.find("jam: episode 0: the ego could not depart for 60 s (traffic queued at the "
                        "road's start); "),
              std::string::npos)
        << said;
    const WorldState w = sim.Advance(1.0);
    ASSERT_TRUE(w.ego.has_value());
    if (run == 0) {
      ego_x = w.ego->centre_m.x();
    } else {
      EXPECT_EQ(w.ego->centre_m.x(), ego_x);  // the same episode
    }
  }
}

GTEST_TEST(TrafficSimulation, SumoErrorsBecomeRadcamErrorsWithContext) {
  const Scenario s = TestScenario("");
  Scenario bad = s;
  bad.traffic.car_follow_model = "NoSuchModel";
  try {
    TrafficSimulation sim(bad);
    FAIL() << "SUMO accepted an unknown car-following model";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("SUMO failed while loading the network"),
              std::string::npos)
        << e.what();
  }
  TrafficSimulation after(s);  // a failed start leaves no simulation behind
}

}  // namespace
}  // namespace radcam
