#include "default_scene.h"

#include <cmath>

#include "radcam/core/random.h"
#include "radcam/render/renderer.h"

namespace radcam::render {

DefaultStation MakeDefaultStation(std::uint64_t seed) {
  DefaultStation st;
  const RoadGeometry road(st.road_spec);
  const double camera_station_m = 300.0;
  st.camera = CameraModel::FromFocalLength(25.0, 5.86, 1920, 1200);
  const Eigen::Vector2d p = road.PointAt(camera_station_m, -0.5);
  st.T_camera_world =
      LookAlong(Eigen::Vector3d(p.x(), p.y(), 9.0),
                road.TravelHeadingDeg(Carriageway::kForward, camera_station_m), 5.0);
  st.options.gantry_stations_m = {camera_station_m, camera_station_m + 260.0};

  // Near the camera, one of each class by hand on both carriageways; beyond, each lane gets
  // vehicles at random gaps, heavy vehicles keeping to the right.
  Rng rng(seed);
  const Eigen::Vector3f palette[] = {
      {0.8f, 0.8f, 0.8f},    {0.02f, 0.02f, 0.025f}, {0.25f, 0.26f, 0.28f}, {0.5f, 0.52f, 0.55f},
      {0.55f, 0.04f, 0.03f}, {0.03f, 0.08f, 0.3f},   {0.9f, 0.9f, 0.88f},   {0.1f, 0.2f, 0.12f},
      {0.6f, 0.45f, 0.2f},   {0.35f, 0.03f, 0.05f}};
  std::uint32_t id = 1;
  struct Placed {
    VehicleClass cls;
    Carriageway c;
    int lane;
    double ahead_m, length_m, width_m, height_m;
    Eigen::Vector3f colour;
    std::uint32_t variant;
  };
  const Carriageway F = Carriageway::kForward, B = Carriageway::kBackward;
  const Placed placed[] = {
      {VehicleClass::kTruckTrailer, F, 0, 70, 16.5, 2.55, 4.0, {0.6f, 0.05f, 0.04f}, 0},
      {VehicleClass::kCar, F, 1, 55, 4.7, 1.82, 1.45, {0.03f, 0.05f, 0.2f}, 0},
      {VehicleClass::kVan, F, 2, 85, 6.2, 2.05, 2.6, {0.85f, 0.85f, 0.83f}, 0},
      {VehicleClass::kCar, F, 3, 105, 4.5, 1.8, 1.5, {0.35f, 0.36f, 0.38f}, 1},
      {VehicleClass::kBus, F, 0, 135, 12.0, 2.55, 3.5, {0.8f, 0.78f, 0.7f}, 0},
      {VehicleClass::kCar, F, 2, 150, 4.8, 1.9, 1.7, {0.02f, 0.02f, 0.02f}, 2},
      {VehicleClass::kTruck, B, 0, 80, 9.5, 2.5, 3.6, {0.9f, 0.9f, 0.9f}, 1},
      {VehicleClass::kCar, B, 1, 62, 4.6, 1.8, 1.45, {0.7f, 0.7f, 0.72f}, 1},
      {VehicleClass::kCar, B, 3, 95, 4.4, 1.78, 1.48, {0.5f, 0.03f, 0.02f}, 0},
      {VehicleClass::kBus, B, 1, 125, 13.5, 2.55, 3.6, {0.1f, 0.25f, 0.15f}, 0},
      {VehicleClass::kTruckTrailer, B, 0, 150, 16.5, 2.55, 4.0, {0.05f, 0.1f, 0.35f}, 3},
      {VehicleClass::kVan, B, 2, 170, 5.8, 2.0, 2.4, {0.8f, 0.55f, 0.1f}, 0},
  };
  for (const Placed& p : placed) {
    Vehicle v;
    v.id = id++;
    v.vehicle_class = p.cls;
    v.length_m = p.length_m, v.width_m = p.width_m, v.height_m = p.height_m;
    v.colour_rgb = p.colour;
    v.body_variant = p.variant;
    const double s = camera_station_m + p.ahead_m;
    const Eigen::Vector2d q = road.PointAt(s, road.LaneCentreOffset(p.c, p.lane));
    v.centre_m = Eigen::Vector3d(q.x(), q.y(), 0.0);
    v.heading_deg = road.TravelHeadingDeg(p.c, s);
    v.speed_mps = p.lane == 0 ? 23.0 : 33.0;
    st.world.vehicles.push_back(v);
  }
  for (Carriageway c : {Carriageway::kForward, Carriageway::kBackward}) {
    for (int lane = 0; lane < st.road_spec.lanes_per_direction; ++lane) {
      double s = camera_station_m + rng.Uniform(200.0, 260.0);
      while (s < camera_station_m + 700.0) {
        Vehicle v;
        v.id = id++;
        const double r = rng.Uniform01();
        const double heavy = lane == 0 ? 0.55 : (lane == 1 ? 0.2 : 0.03);
        if (r < heavy * 0.45) {
          v.vehicle_class = VehicleClass::kTruckTrailer;
          v.length_m = 16.5;
          v.width_m = 2.55;
          v.height_m = 4.0;
        } else if (r < heavy * 0.75) {
          v.vehicle_class = VehicleClass::kTruck;
          v.length_m = rng.Uniform(7.5, 10.5);
          v.width_m = 2.5;
          v.height_m = rng.Uniform(3.2, 3.8);
        } else if (r < heavy) {
          v.vehicle_class = VehicleClass::kBus;
          v.length_m = 12.0 + (rng.Uniform01() < 0.5 ? 2.0 : 0.0);
          v.width_m = 2.55;
          v.height_m = 3.6;
        } else if (r < heavy + 0.15) {
          v.vehicle_class = VehicleClass::kVan;
          v.length_m = rng.Uniform(5.5, 6.8);
          v.width_m = 2.05;
          v.height_m = rng.Uniform(2.3, 2.8);
        } else {
          v.vehicle_class = VehicleClass::kCar;
          v.length_m = rng.Uniform(4.2, 5.0);
          v.width_m = rng.Uniform(1.75, 1.9);
          v.height_m = rng.Uniform(1.42, 1.7);
        }
        v.body_variant = static_cast<std::uint32_t>(rng.NextU64() % 12);
        if (v.vehicle_class == VehicleClass::kCar && v.body_variant % 3 == 2) v.height_m += 0.1;
        v.colour_rgb = palette[rng.NextU64() % 10];
        if (v.vehicle_class == VehicleClass::kBus) v.colour_rgb = {0.75f, 0.75f, 0.72f};
        const double lateral = road.LaneCentreOffset(c, lane) + rng.Uniform(-0.25, 0.25);
        const Eigen::Vector2d q = road.PointAt(s, lateral);
        v.centre_m = Eigen::Vector3d(q.x(), q.y(), 0.0);
        v.heading_deg = road.TravelHeadingDeg(c, s);
        v.speed_mps = lane == 0 ? 23.0 : 33.0;
        st.world.vehicles.push_back(v);
        s += v.length_m + rng.Uniform(30.0, 160.0);
      }
    }
  }
  return st;
}

}  // namespace radcam::render
