#pragma once

// Lens distortion by resampling: the scene is rendered through an undistorted pinhole camera
// (same focal length, with a margin wide enough for the whole distorted field of view), then each
// output pixel looks up where its ray lies in that render. The map inverts core's Distort().

#include <opencv2/core.hpp>

#include "radcam/core/camera.h"

namespace radcam::render {

struct DistortionMap {
  CameraModel render_camera;  // undistorted pinhole camera of the framebuffer
  // Per output pixel, the render pixel (x, y) its centre shows; (-1, -1) where no ray maps there
  // (beyond the radius where the distortion polynomial is monotonic).
  cv::Mat map;  // CV_32FC2, output size
};

// Inverts Distort(d, n) = target by fixed-point iteration (as cv::undistortPoints does), then
// polishes with Newton steps. False when it does not converge to 1e-9 or n lies beyond the
// monotonic radius.
bool Undistort(const Distortion& d, const Eigen::Vector2d& target, Eigen::Vector2d* n);

// The map for `camera` (which has distortion). The render camera keeps fx, fy unless the margin
// would exceed `max_side` pixels, in which case it is scaled down.
DistortionMap BuildDistortionMap(const CameraModel& camera, int max_side);

// out(v, u) = src(round(map)) (nearest), 0 where the map is (-1, -1). CV_32S.
cv::Mat RemapNearest(const cv::Mat& src, const cv::Mat& map);

}  // namespace radcam::render
