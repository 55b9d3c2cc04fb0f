#include "radcam/core/flat_radar.h"

#include <algorithm>
#include <cmath>

namespace radcam {

double PlaneElevation(const Eigen::Isometry3d& T_world_radar, double height_m, double range_m,
                      double azimuth_rad, bool* reachable) {
  // t_z + r (a cos el + b sin el) = h, with a, b from the world z row of R.
  const Eigen::Matrix3d& R = T_world_radar.linear();
  const double a = R(2, 0) * std::cos(azimuth_rad) + R(2, 1) * std::sin(azimuth_rad);
  const double b = R(2, 2);
  const double amplitude = std::hypot(a, b);
  if (reachable) *reachable = false;
  if (!(amplitude > 1e-12 && range_m > 0)) return 0.0;
  const double c = (height_m - T_world_radar.translation().z()) / range_m;
  const double phi = std::atan2(b, a);
  if (reachable) *reachable = std::abs(c) <= amplitude;
  const double delta = std::acos(std::clamp(c / amplitude, -1.0, 1.0));
  double best = 0.0, best_abs = 1e9;
  for (double candidate : {phi + delta, phi - delta}) {
    candidate = std::remainder(candidate, 2.0 * M_PI);
    if (std::abs(candidate) <= 0.5 * M_PI + 1e-12 && std::abs(candidate) < best_abs) {
      best = candidate;
      best_abs = std::abs(candidate);
    }
  }
  return best;
}

bool AllFlat(const std::vector<Eigen::Vector3d>& points_radar) {
  return !points_radar.empty() && std::all_of(points_radar.begin(), points_radar.end(),
                                              [](const Eigen::Vector3d& p) { return p.z() == 0; });
}

Eigen::Vector3d OnPlane(const Eigen::Vector3d& flat, const Eigen::Isometry3d& T_world_radar,
                        double height_m) {
  const double range = flat.head<2>().norm(), azimuth = std::atan2(flat.y(), flat.x());
  const double el = PlaneElevation(T_world_radar, height_m, range, azimuth);
  return range * Eigen::Vector3d(std::cos(el) * std::cos(azimuth), std::cos(el) * std::sin(azimuth),
                                 std::sin(el));
}

std::vector<Eigen::Vector3d> OnPlane(const std::vector<Eigen::Vector3d>& flat,
                                     const Eigen::Isometry3d& T_world_radar, double height_m) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(flat.size());
  for (const Eigen::Vector3d& p : flat) out.push_back(OnPlane(p, T_world_radar, height_m));
  return out;
}

}  // namespace radcam
