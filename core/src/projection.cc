#include "radcam/core/projection.h"

namespace radcam {
namespace {

// d/dr of r (1 + k1 r^2 + k2 r^4 + k3 r^6) > 0: the radial map is still one-to-one at radius r.
bool RadialIsMonotonic(const Distortion& d, double r2) {
  return 1.0 + r2 * (3.0 * d.k1 + r2 * (5.0 * d.k2 + r2 * 7.0 * d.k3)) > 0.0;
}

}  // namespace

Eigen::Vector2d Distort(const Distortion& d, const Eigen::Vector2d& n) {
  const double x = n.x(), y = n.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
  return {x * radial + 2.0 * d.p1 * x * y + d.p2 * (r2 + 2.0 * x * x),
          y * radial + d.p1 * (r2 + 2.0 * y * y) + 2.0 * d.p2 * x * y};
}

Projection ProjectPoint(const CameraModel& camera, const Eigen::Isometry3d& T_camera_radar,
                        const Eigen::Vector3d& p_radar) {
  const Eigen::Vector3d p = T_camera_radar * p_radar;
  Projection out;
  out.z_c = p.z();
  out.in_front = p.z() > 0;
  if (!out.in_front) return out;
  Eigen::Vector2d n(p.x() / p.z(), p.y() / p.z());
  bool monotonic = true;
  if (!camera.distortion.IsZero()) {
    monotonic = RadialIsMonotonic(camera.distortion, n.squaredNorm());
    n = Distort(camera.distortion, n);
  }
  out.uv = {camera.fx * n.x() + camera.cx, camera.fy * n.y() + camera.cy};
  out.in_image = monotonic && out.uv.x() >= 0 && out.uv.x() < camera.width && out.uv.y() >= 0 &&
                 out.uv.y() < camera.height;
  return out;
}

std::vector<Projection> ProjectPoints(const CameraModel& camera,
                                      const Eigen::Isometry3d& T_camera_radar,
                                      const std::vector<Eigen::Vector3d>& points_radar) {
  std::vector<Projection> out;
  out.reserve(points_radar.size());
  for (const auto& p : points_radar) out.push_back(ProjectPoint(camera, T_camera_radar, p));
  return out;
}

}  // namespace radcam
