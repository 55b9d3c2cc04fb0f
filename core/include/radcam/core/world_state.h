#pragma once

// What the simulation hands to the renderer and the radar model for one instant: a plain value,
// never a SUMO handle, so both are testable with a hand-built world.
//
// World frame: x east, y north, z up, metres (SUMO's network coordinates, not normalised away);
// the road surface is the plane z = 0.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace radcam {

enum class VehicleClass { kCar, kVan, kTruck, kTruckTrailer, kBus };
inline constexpr int kNumVehicleClasses = 5;

// "car", "van", "truck", "truck_trailer", "bus".
std::string_view ToString(VehicleClass c);
std::optional<VehicleClass> VehicleClassFromString(std::string_view name);

struct Vehicle {
  // Unique within an episode and stable across its frames; never 0 (0 means "no vehicle" in
  // instance buffers and "clutter" in radar ground truth).
  std::uint32_t id = 1;
  VehicleClass vehicle_class = VehicleClass::kCar;
  // Centre of the footprint on the road surface (the box spans z .. z + height_m), metres.
  Eigen::Vector3d centre_m = Eigen::Vector3d::Zero();
  // Direction of travel, counter-clockwise from +x (east), degrees.
  double heading_deg = 0.0;
  double length_m = 5.0;
  double width_m = 1.8;
  double height_m = 1.5;
  double speed_mps = 0.0;  // along the heading, metres per second
  Eigen::Vector3f colour_rgb = Eigen::Vector3f(0.6f, 0.6f, 0.6f);  // body colour, linear 0..1
  // Which procedural body variant the renderer draws for this vehicle (e.g. a saloon or an
  // estate for a car); any value, taken modulo the number of variants.
  std::uint32_t body_variant = 0;

  Eigen::Vector2d Forward() const;  // unit vector along the heading
  Eigen::Vector2d Left() const;     // unit vector to the vehicle's left
};

struct WorldState {
  double time_s = 0.0;  // simulation time
  std::vector<Vehicle> vehicles;
  // The vehicle that carries the sensors (ego rigs); not in `vehicles`, which the renderer and
  // the radar see.
  std::optional<Vehicle> ego;

  // Every vehicle moved on by dt_s seconds at its speed along its heading (a sensor that samples
  // a little later than the simulation step: the camera after the radar on a moving rig).
  WorldState MovedOn(double dt_s) const;
};

}  // namespace radcam
