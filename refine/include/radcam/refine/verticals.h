#pragma once

// A camera's roll from the world's verticals. Poles, building edges and sign posts stand
// vertical, and their image lines meet at the vertical vanishing point: the world's up in the
// camera frame, from one image, with no motion, no labels and no training. The car's motion
// measures pan (motion_pan.h), not roll, and radcam's car models do not correct roll on real
// frames. Measured on nuScenes scene-0061 against its ego poses: 0.37 deg median absolute
// deviation per frame (docs/experiments/ego-rigs.md, "Roll on a real drive"). It gives the
// world's up, so the radar's attitude in the world must be known (the rig's T_world_radar: the
// ego poses of a nuScenes import; identity, a level radar, where a recording has none).

#include <cstdint>
#include <optional>
#include <string>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "radcam/core/camera.h"

namespace radcam {
class Validator;
}

namespace radcam::refine {

struct VerticalOptions {
  double min_length_px = 40;         // shorter segments are left out
  double max_off_vertical_deg = 15;  // segments further from the image's vertical are left out
  double agree_deg = 0.5;            // a segment agrees with a direction within this, degrees
  int min_lines = 8;                 // fewer agreeing segments: no measurement
  int ransac_draws = 500;            // pairs of segments tried (a seeded draw)
  void Validate(const Validator& v) const;
  bool IsValid(std::string* why) const;  // messages name "verticals.KEY" and the value
};

struct Verticals {
  Eigen::Vector3d up_camera = -Eigen::Vector3d::UnitY();  // unit, camera frame (y down)
  int lines = 0;                                          // segments that agree with it
};

// The world's up in the camera frame from an 8-bit image's line segments (OpenCV's LSD), the
// segments' ends undistorted through `camera`: the direction most of the near-vertical segments'
// planes through the camera centre contain (a seeded RANSAC over pairs, then the length-weighted
// least squares of those that agree). Empty with fewer than min_lines agreeing. Throws
// radcam::Error for invalid options or an image that is not `camera`'s size.
std::optional<Verticals> MeasureVerticals(const cv::Mat& image, const CameraModel& camera,
                                          const VerticalOptions& options, std::uint64_t seed);

// The roll (degrees, about the camera's optical axis, applied on the camera side as the
// cascade's corrections are: R' = Rz(roll) R) that turns the extrinsic's image of the radar
// frame's `up_radar` onto `up_camera` in the image plane.
double RollToVerticals(const Eigen::Matrix3d& R_camera_radar, const Eigen::Vector3d& up_radar,
                       const Eigen::Vector3d& up_camera);

}  // namespace radcam::refine
