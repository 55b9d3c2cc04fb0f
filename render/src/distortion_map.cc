#include "distortion_map.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "radcam/core/projection.h"

namespace radcam::render {
namespace {

bool RadialIsMonotonic(const Distortion& d, double r2) {
  return 1.0 + r2 * (3.0 * d.k1 + r2 * (5.0 * d.k2 + r2 * 7.0 * d.k3)) > 0.0;
}

}  // namespace

bool Undistort(const Distortion& d, const Eigen::Vector2d& target, Eigen::Vector2d* out) {
  Eigen::Vector2d n = target;
  for (int it = 0; it < 30; ++it) {
    const double x = n.x(), y = n.y(), r2 = x * x + y * y;
    const double radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
    const double dx = 2.0 * d.p1 * x * y + d.p2 * (r2 + 2.0 * x * x);
    const double dy = d.p1 * (r2 + 2.0 * y * y) + 2.0 * d.p2 * x * y;
    if (!(std::abs(radial) > 1e-6)) return false;
    n = Eigen::Vector2d((target.x() - dx) / radial, (target.y() - dy) / radial);
  }
  // Newton polish with a numeric Jacobian.
  for (int it = 0; it < 5; ++it) {
    const Eigen::Vector2d f = Distort(d, n) - target;
    if (f.norm() < 1e-13) break;
    const double h = 1e-7;
    Eigen::Matrix2d J;
    J.col(0) =
        (Distort(d, n + Eigen::Vector2d(h, 0)) - Distort(d, n - Eigen::Vector2d(h, 0))) / (2 * h);
    J.col(1) =
        (Distort(d, n + Eigen::Vector2d(0, h)) - Distort(d, n - Eigen::Vector2d(0, h))) / (2 * h);
    if (std::abs(J.determinant()) < 1e-12) return false;
    n -= J.inverse() * f;
  }
  if (!n.allFinite() || (Distort(d, n) - target).norm() > 1e-9) return false;
  if (!RadialIsMonotonic(d, n.squaredNorm())) return false;
  *out = n;
  return true;
}

DistortionMap BuildDistortionMap(const CameraModel& camera, int max_side) {
  const int W = camera.width, H = camera.height;
  cv::Mat normalised(H, W, CV_64FC2);
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (int v = 0; v < H; ++v) {
    auto* row = normalised.ptr<cv::Vec2d>(v);
    for (int u = 0; u < W; ++u) {
      const Eigen::Vector2d target((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy);
      Eigen::Vector2d n;
      if (Undistort(camera.distortion, target, &n)) {
        row[u] = cv::Vec2d(n.x(), n.y());
        x0 = std::min(x0, n.x());
        x1 = std::max(x1, n.x());
        y0 = std::min(y0, n.y());
        y1 = std::max(y1, n.y());
      } else {
        row[u] = cv::Vec2d(std::nan(""), std::nan(""));
      }
    }
  }
  DistortionMap out;
  CameraModel& rc = out.render_camera;
  rc = camera;
  rc.distortion = Distortion{};
  if (!(x1 >= x0) || !(y1 >= y0)) {  // nothing maps: keep the size, every pixel empty
    out.map = cv::Mat(H, W, CV_32FC2, cv::Scalar(-1, -1));
    return out;
  }
  // Pixels of one (bilinear) sample of margin on every side.
  const double pad = 2.0;
  double scale = 1.0;
  const double span_x = (x1 - x0) * camera.fx + 2 * pad + 1,
               span_y = (y1 - y0) * camera.fy + 2 * pad + 1;
  scale = std::min({1.0, max_side / span_x, max_side / span_y});
  rc.fx = camera.fx * scale;
  rc.fy = camera.fy * scale;
  rc.cx = -x0 * rc.fx + pad;
  rc.cy = -y0 * rc.fy + pad;
  rc.width = std::min(max_side, static_cast<int>(std::ceil((x1 - x0) * rc.fx + 2 * pad + 1)));
  rc.height = std::min(max_side, static_cast<int>(std::ceil((y1 - y0) * rc.fy + 2 * pad + 1)));
  out.map = cv::Mat(H, W, CV_32FC2);
  for (int v = 0; v < H; ++v) {
    const auto* in = normalised.ptr<cv::Vec2d>(v);
    auto* row = out.map.ptr<cv::Vec2f>(v);
    for (int u = 0; u < W; ++u) {
      if (std::isnan(in[u][0])) {
        row[u] = cv::Vec2f(-1, -1);
      } else {
        row[u] = cv::Vec2f(static_cast<float>(rc.fx * in[u][0] + rc.cx),
                           static_cast<float>(rc.fy * in[u][1] + rc.cy));
      }
    }
  }
  return out;
}

cv::Mat RemapNearest(const cv::Mat& src, const cv::Mat& map) {
  cv::Mat out(map.rows, map.cols, CV_32S, cv::Scalar(0));
  for (int v = 0; v < map.rows; ++v) {
    const auto* m = map.ptr<cv::Vec2f>(v);
    auto* row = out.ptr<int>(v);
    for (int u = 0; u < map.cols; ++u) {
      if (m[u][0] < 0) continue;
      const int x = static_cast<int>(std::lround(m[u][0]));
      const int y = static_cast<int>(std::lround(m[u][1]));
      if (x >= 0 && x < src.cols && y >= 0 && y < src.rows) row[u] = src.at<int>(y, x);
    }
  }
  return out;
}

}  // namespace radcam::render
