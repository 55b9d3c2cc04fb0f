#include "radcam/core/world_state.h"

#include <cmath>

namespace radcam {
namespace {

constexpr std::string_view kClassNames[kNumVehicleClasses] = {"car", "van", "truck",
                                                              "truck_trailer", "bus"};

}  // namespace

std::string_view ToString(VehicleClass c) { return kClassNames[static_cast<int>(c)]; }

std::optional<VehicleClass> VehicleClassFromString(std::string_view name) {
  for (int i = 0; i < kNumVehicleClasses; ++i) {
    if (kClassNames[i] == name) return static_cast<VehicleClass>(i);
  }
  return std::nullopt;
}

Eigen::Vector2d Vehicle::Forward() const {
  const double h = heading_deg * M_PI / 180.0;
  return {std::cos(h), std::sin(h)};
}

Eigen::Vector2d Vehicle::Left() const {
  const Eigen::Vector2d f = Forward();
  return {-f.y(), f.x()};
}

WorldState WorldState::MovedOn(double dt_s) const {
  WorldState w = *this;
  w.time_s += dt_s;
  auto move = [dt_s](Vehicle& v) { v.centre_m.head<2>() += v.Forward() * (v.speed_mps * dt_s); };
  for (Vehicle& v : w.vehicles) move(v);
  if (w.ego) move(*w.ego);
  return w;
}

}  // namespace radcam
