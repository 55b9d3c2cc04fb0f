#include "radcam/refine/verticals.h"

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Eigenvalues>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>

#include "radcam/core/error.h"
#include "radcam/core/validator.h"

namespace radcam::refine {

bool VerticalOptions::IsValid(std::string* why) const {
  const Validator v("verticals.");
  Validate(v);
  return v.Report(why);
}

void VerticalOptions::Validate(const Validator& v) const {
  v.Positive("min_length_px", min_length_px, "pixels");
  v.InRange("max_off_vertical_deg", max_off_vertical_deg, 0.1, 45, "degrees");
  v.InRange("agree_deg", agree_deg, 0.01, 10, "degrees");
  if (min_lines < 2) return v.Fail("min_lines", " must be >= 2, got " + std::to_string(min_lines));
  if (ransac_draws < 1) {
    return v.Fail("ransac_draws", " must be >= 1, got " + std::to_string(ransac_draws));
  }
}

std::optional<Verticals> MeasureVerticals(const cv::Mat& image, const CameraModel& camera,
                                          const VerticalOptions& options, std::uint64_t seed) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(why);
  if (image.cols != camera.width || image.rows != camera.height) {
    throw Error("an image of " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                " for a camera of " + std::to_string(camera.width) + "x" +
                std::to_string(camera.height));
  }
  cv::Mat gray = image;
  if (image.channels() == 3) cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  std::vector<cv::Vec4f> segments;
  cv::createLineSegmentDetector()->detect(gray, segments);
  const double max_tan = std::tan(options.max_off_vertical_deg * M_PI / 180);
  std::vector<cv::Point2f> ends;
  std::vector<double> lengths;
  for (const cv::Vec4f& s : segments) {
    const double dx = s[2] - s[0], dy = s[3] - s[1], length = std::hypot(dx, dy);
    if (length < options.min_length_px || std::abs(dx) > max_tan * std::abs(dy)) continue;
    ends.emplace_back(s[0], s[1]);
    ends.emplace_back(s[2], s[3]);
    lengths.push_back(length);
  }
  if (static_cast<int>(lengths.size()) < options.min_lines) return std::nullopt;
  // Each segment's plane through the camera centre, by the normal of its undistorted ends' rays.
  cv::Mat K;
  cv::eigen2cv(camera.K(), K);
  const Distortion& k = camera.distortion;
  std::vector<cv::Point2f> rays;
  cv::undistortPoints(ends, rays, K, std::vector<double>{k.k1, k.k2, k.p1, k.p2, k.k3});
  std::vector<Eigen::Vector3d> normals;
  for (std::size_t i = 0; i < lengths.size(); ++i) {
    const Eigen::Vector3d a(rays[2 * i].x, rays[2 * i].y, 1),
        b(rays[2 * i + 1].x, rays[2 * i + 1].y, 1);
    normals.push_back(a.cross(b).normalized());
  }
  const double agree = std::sin(options.agree_deg * M_PI / 180);
  auto agreeing = [&](const Eigen::Vector3d& d, double* weight) {
    std::vector<int> in;
    *weight = 0;
    for (std::size_t i = 0; i < normals.size(); ++i) {
      if (std::abs(normals[i].dot(d)) < agree)
        in.push_back(static_cast<int>(i)), *weight += lengths[i];
    }
    return in;
  };
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, normals.size() - 1);
  std::vector<int> best;
  double best_weight = -1;
  for (int draw = 0; draw < options.ransac_draws; ++draw) {
    const std::size_t i = pick(rng), j = pick(rng);
    const Eigen::Vector3d d = normals[i].cross(normals[j]);
    if (i == j || d.norm() < 1e-9) continue;
    double weight = 0;
    std::vector<int> in = agreeing(d.normalized(), &weight);
    if (weight > best_weight) best_weight = weight, best = std::move(in);
  }
  if (static_cast<int>(best.size()) < options.min_lines) return std::nullopt;
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (int i : best) scatter += lengths[i] * lengths[i] * normals[i] * normals[i].transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(scatter);
  Eigen::Vector3d up = eigen.eigenvectors().col(0);  // the smallest eigenvalue's
  if (up.y() > 0) up = -up;                          // up is -y in the camera frame
  return Verticals{up, static_cast<int>(best.size())};
}

double RollToVerticals(const Eigen::Matrix3d& R_camera_radar, const Eigen::Vector3d& up_radar,
                       const Eigen::Vector3d& up_camera) {
  const Eigen::Vector3d predicted = R_camera_radar * up_radar;
  // An up vector's image angle atan2(x, -y) (y down): a turn about z by +roll adds roll to it.
  const double seen = std::atan2(up_camera.x(), -up_camera.y());
  const double now = std::atan2(predicted.x(), -predicted.y());
  return std::remainder(seen - now, 2 * M_PI) * 180 / M_PI;
}

}  // namespace radcam::refine
