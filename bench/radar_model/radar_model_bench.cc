// Scans per second of the statistical radar with 200 vehicles in view (a dense 8-lane Autobahn
// ahead of a gantry radar), guardrails and default clutter. Prints figures; asserts nothing.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "radcam/core/random.h"
#include "radcam/core/road.h"
#include "radcam/radar_model/barriers.h"
#include "radcam/radar_model/radar_model.h"

int main() {
  using radcam::Vehicle;
  using radcam::VehicleClass;
  radcam::Rng placement(1);
  radcam::WorldState world;
  const radcam::RoadGeometry road{radcam::RoadSpec{}};
  // 200 vehicles 20..200 m ahead in the 8 lanes, inside the +-16 degree field of view.
  while (world.vehicles.size() < 200) {
    const int lane = static_cast<int>(placement.Uniform(0, 4));
    const auto way = placement.Uniform01() < 0.5 ? radcam::Carriageway::kForward
                                                 : radcam::Carriageway::kBackward;
    const double x = placement.Uniform(20, 200);
    const double y = road.LaneCentreOffset(way, lane);
    if (std::abs(std::atan2(y, x)) > 15.0 * M_PI / 180.0) continue;
    Vehicle v;
    v.id = static_cast<std::uint32_t>(world.vehicles.size() + 1);
    const double u = placement.Uniform01();
    v.vehicle_class = u < 0.8   ? VehicleClass::kCar
                      : u < 0.9 ? VehicleClass::kTruckTrailer
                                : VehicleClass::kVan;
    v.length_m = v.vehicle_class == VehicleClass::kTruckTrailer ? 16.5 : 5.0;
    v.width_m = v.vehicle_class == VehicleClass::kTruckTrailer ? 2.55 : 1.8;
    v.height_m = v.vehicle_class == VehicleClass::kTruckTrailer ? 4.0 : 1.5;
    v.centre_m = Eigen::Vector3d(x, y, 0);
    v.heading_deg = road.TravelHeadingDeg(way, x);
    v.speed_mps = placement.Uniform(20, 36);
    world.vehicles.push_back(v);
  }
  Eigen::Isometry3d T_world_radar = Eigen::Isometry3d::Identity();
  T_world_radar.translation() = Eigen::Vector3d(0, 0, 8);
  T_world_radar.linear() =
      Eigen::AngleAxisd(4 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const radcam::radar::RadarModel model(radcam::radar::RadarOptions{}, T_world_radar,
                                        radcam::radar::BarrierSegments(road));

  radcam::Rng rng(2);
  std::size_t detections = 0;
  for (int i = 0; i < 50; ++i) detections += model.Scan(world, rng).size();  // warm-up
  detections = 0;
  int scans = 0;
  const auto start = std::chrono::steady_clock::now();
  double elapsed_s = 0;
  while (elapsed_s < 2.0) {
    for (int i = 0; i < 50; ++i, ++scans) detections += model.Scan(world, rng).size();
    elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  std::printf(
      "radar_model: %zu vehicles in view, %d scans in %.2f s: %.0f scans/s, %.1f us/scan, "
      "%.1f detections/scan\n",
      world.vehicles.size(), scans, elapsed_s, scans / elapsed_s, 1e6 * elapsed_s / scans,
      static_cast<double>(detections) / scans);

  // What the scans contain (dense traffic, so occlusion hides many vehicles).
  double per_class[radcam::kNumVehicleClasses] = {}, vehicles[radcam::kNumVehicleClasses] = {};
  double clutter = 0;
  const int stat_scans = 500;
  for (const Vehicle& v : world.vehicles) vehicles[static_cast<int>(v.vehicle_class)] += 1;
  for (int i = 0; i < stat_scans; ++i) {
    for (const auto& d : model.Scan(world, rng)) {
      if (d.vehicle_id == 0) {
        clutter += 1;
      } else {
        per_class[static_cast<int>(world.vehicles[d.vehicle_id - 1].vehicle_class)] += 1;
      }
    }
  }
  std::printf("radar_model: per scan %.2f clutter;", clutter / stat_scans);
  for (int c = 0; c < radcam::kNumVehicleClasses; ++c) {
    if (vehicles[c] == 0) continue;
    std::printf(" %s %.2f detections/vehicle (%g vehicles);",
                std::string(radcam::ToString(static_cast<VehicleClass>(c))).c_str(),
                per_class[c] / stat_scans / vehicles[c], vehicles[c]);
  }
  std::printf("\n");
  return 0;
}
