#include "radcam/train/sample.h"

#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>

#include "radcam/core/error.h"
#include "radcam/core/projection.h"

namespace radcam::train {

bool SampleOptions::IsValid(std::string* why) const {
  const Validator v("sample.");
  Validate(v);
  return v.Report(why);
}

void SampleOptions::Validate(const Validator& v) const {
  if (width_px < 8 || height_px < 8 || width_px > 4096 || height_px > 4096) {
    return v.Fail("width_px", "/height_px must be in [8, 4096] pixels, got " +
                                  std::to_string(width_px) + "x" + std::to_string(height_px));
  }
  if (min_projected < 0)
    return v.Fail("min_projected", " must be >= 0, got " + std::to_string(min_projected));
  if (max_draws < 1) return v.Fail("max_draws", " must be >= 1, got " + std::to_string(max_draws));
  // The decalibration ranges are keys of sample itself (sample.tilt_min_deg, ...).
  decalibration.Validate(v);
}

cv::Mat RadarImage(const CameraModel& camera, const Eigen::Isometry3d& H,
                   const std::vector<Eigen::Vector3d>& points, int* projected) {
  cv::Mat radar = cv::Mat::zeros(camera.height, camera.width, CV_32F);
  int count = 0;
  for (const Eigen::Vector3d& p : points) {
    const Projection pr = ProjectPoint(camera, H, p);
    if (!pr.in_image) continue;
    // Pixel (i, j) covers [i - 0.5, i + 0.5): round to the nearest centre.
    const int u = std::min(camera.width - 1, static_cast<int>(std::lround(pr.uv.x())));
    const int v = std::min(camera.height - 1, static_cast<int>(std::lround(pr.uv.y())));
    float& cell = radar.at<float>(v, u);
    cell = std::max(cell, static_cast<float>(1.0 / pr.z_c));
    ++count;
  }
  if (projected) *projected = count;
  return radar;
}

int ProjectedDetections(const CameraModel& camera, const Eigen::Isometry3d& H,
                        const std::vector<Eigen::Vector3d>& points) {
  int count = 0;
  for (const Eigen::Vector3d& p : points) count += ProjectPoint(camera, H, p).in_image;
  return count;
}

Eigen::Isometry3d TurnCamera(const TiltPanRoll& angles, const CameraModel& camera,
                             const Eigen::Isometry3d& H, cv::Mat* image) {
  if (!camera.distortion.IsZero())
    throw Error("turning a camera needs an undistorted image; this camera has distortion");
  if (image->cols != camera.width || image->rows != camera.height) {
    throw Error("turning a camera: the image is " + std::to_string(image->cols) + "x" +
                std::to_string(image->rows) + ", its camera " + std::to_string(camera.width) + "x" +
                std::to_string(camera.height));
  }
  Decalibration turn;
  turn.angles = angles;
  const Eigen::Matrix3d K = camera.K();
  cv::Mat m;
  cv::eigen2cv(Eigen::Matrix3d(K * turn.Transform().linear() * K.inverse()), m);
  cv::Mat turned;
  cv::warpPerspective(*image, turned, m, image->size(), cv::INTER_LINEAR, cv::BORDER_REFLECT_101);
  *image = turned;
  return Decalibrate(turn, H);
}

SampleBuilder::SampleBuilder(const SampleOptions& options) : options_(options) {
  std::string why;
  if (!options_.IsValid(&why)) throw Error(why);
}

std::optional<Sample> SampleBuilder::Build(const cv::Mat& image, const CameraModel& camera,
                                           const Eigen::Isometry3d& H_gt,
                                           const std::vector<Eigen::Vector3d>& points,
                                           Rng& rng) const {
  const CameraModel net = camera.Rescaled(options_.width_px, options_.height_px);
  DecalibrationSampler sampler(options_.decalibration, rng.NextU64());
  for (int draw = 1; draw <= options_.max_draws; ++draw) {
    const Decalibration d = sampler.Sample();
    int projected = 0;
    cv::Mat radar = RadarImage(net, Decalibrate(d, H_gt), points, &projected);
    if (projected < options_.min_projected) continue;
    Sample s;
    s.radar = std::move(radar);
    s.decalibration = d;
    s.label = d.CorrectionQuaternion();
    s.projected = projected;
    s.draws = draw;
    if (!image.empty()) {
      cv::resize(image, s.image, cv::Size(options_.width_px, options_.height_px), 0, 0,
                 image.cols >= options_.width_px ? cv::INTER_AREA : cv::INTER_LINEAR);
    }
    return s;
  }
  return std::nullopt;
}

}  // namespace radcam::train
