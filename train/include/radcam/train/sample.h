#pragma once

// One training or test sample (docs/method.md, "Samples"): a camera image, the radar
// detections of the same instant projected through a freshly decalibrated extrinsic
// H_init = Phi_dec H_gt at the network's resolution, and the label Phi_dec^-1. No torch here: the
// torch dataset wraps these buffers.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "radcam/core/camera.h"
#include "radcam/core/decalibration.h"
#include "radcam/core/random.h"
#include "radcam/core/validator.h"

namespace radcam::train {

struct SampleOptions {
  int width_px = 240;  // network input size
  int height_px = 150;
  int min_projected = 10;  // the paper's filter: fewer projected detections reject the draw
  int max_draws = 5;       // decalibrations tried before the frame is dropped (follow-up code)
  DecalibrationOptions decalibration;

  template <class A>
  void Serialize(A* a) {
    a->Visit("width_px", &width_px);
    a->Visit("height_px", &height_px);
    a->Visit("min_projected", &min_projected);
    a->Visit("max_draws", &max_draws);
    a->Visit("tilt_min_deg", &decalibration.tilt_min_deg);
    a->Visit("tilt_max_deg", &decalibration.tilt_max_deg);
    a->Visit("pan_min_deg", &decalibration.pan_min_deg);
    a->Visit("pan_max_deg", &decalibration.pan_max_deg);
    a->Visit("roll_min_deg", &decalibration.roll_min_deg);
    a->Visit("roll_max_deg", &decalibration.roll_max_deg);
    a->Visit("translation_m", &decalibration.translation_m);
  }
  bool IsValid(std::string* why) const;
  // The checks behind IsValid, with keys relative to this struct (core/validator.h).
  void Validate(const Validator& v) const;
};

struct Sample {
  cv::Mat image;  // CV_8UC3 BGR, width_px x height_px (resized with INTER_AREA)
  cv::Mat radar;  // CV_32F, width_px x height_px: 1 / z_c at each projected detection, else 0
  Decalibration decalibration;  // Phi_dec of this sample
  Eigen::Quaterniond label;     // rotation of Phi_dec^-1, canonical (w >= 0)
  int projected = 0;            // detections in the radar image
  int draws = 0;                // decalibrations drawn until one passed the filter
};

// The sparse radar input for extrinsic H: one cell per detection in front of the camera and
// inside the image (the nearest detection wins a shared cell). *projected (if given) counts
// the detections that landed in the image.
cv::Mat RadarImage(const CameraModel& network_camera, const Eigen::Isometry3d& H,
                   const std::vector<Eigen::Vector3d>& points_radar, int* projected = nullptr);

// The count RadarImage reports, without the image: what the paper's filter compares with
// min_projected wherever only the decision is needed (restarts, eval, calibrate).
int ProjectedDetections(const CameraModel& network_camera, const Eigen::Isometry3d& H,
                        const std::vector<Eigen::Vector3d>& points_radar);

// Turns the camera of a frame about its centre by `angles` (tilt, pan, roll, applied on the
// camera side as decalibrations are): warps `image`, which `camera` describes (undistorted), by
// K R K^-1, exact for a pure rotation (no parallax), and returns the extrinsic turned with it,
// R H, so every radar detection projects onto the new image where the old one showed it. The
// border the turn uncovers is filled by reflection. Throws radcam::Error for a distorted camera.
Eigen::Isometry3d TurnCamera(const TiltPanRoll& angles, const CameraModel& camera,
                             const Eigen::Isometry3d& H, cv::Mat* image);

class SampleBuilder {
 public:
  // Throws radcam::Error for invalid options.
  explicit SampleBuilder(const SampleOptions& options);

  // Draws decalibrations from rng until the detections projected through Phi_dec H_gt leave at
  // least min_projected in the image, at most max_draws times; nullopt when none passed.
  // `camera` describes `image` as stored; it is rescaled to the network size.
  std::optional<Sample> Build(const cv::Mat& image, const CameraModel& camera,
                              const Eigen::Isometry3d& H_gt,
                              const std::vector<Eigen::Vector3d>& points_radar, Rng& rng) const;

  const SampleOptions& options() const { return options_; }

 private:
  SampleOptions options_;
};

}  // namespace radcam::train
