#pragma once

// The radar-to-camera extrinsic in the file forms other tools read, so a calibration radcam
// computes (calibrate) or knows (a scenario's truth) can be used without radcam:
//   opencv  OpenCV FileStorage YAML with R (3x3) and T (3x1, metres): x_camera = R x_radar + T
//   kitti   a KITTI calib file: P2 (the pinhole camera, no distortion), R0_rect (identity) and
//           Tr_velo_to_cam (the radar as KITTI's "velo"), as View-of-Delft writes them
//   ros     a geometry_msgs/TransformStamped in YAML: parent frame the camera (optical frame:
//           x right, y down, z forward), child the radar; translation in metres, rotation as a
//           unit quaternion (x, y, z, w), plus the static_transform_publisher line in a comment

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "radcam/core/camera.h"

namespace radcam {

enum class ExtrinsicFormat { kRadcam, kOpenCv, kKitti, kRos };
const std::vector<std::pair<ExtrinsicFormat, std::string_view>>& EnumNames(ExtrinsicFormat);

// The file text of T_camera_radar in `format` (kRadcam: a YAML with T_camera_radar as 4 rows).
// kitti needs the camera (its P2); the others ignore it. Throws radcam::Error when kitti gets
// no camera.
std::string FormatExtrinsic(const Eigen::Isometry3d& T_camera_radar, ExtrinsicFormat format,
                            const CameraModel* camera = nullptr);

// Reads radcam's form back (what `calibrate --extrinsic` takes: a YAML whose T_camera_radar is 4
// rows of 4 numbers; strict, as every radcam config: other keys are refused). `name` is the file
// the text came from. Throws radcam::Error naming name:line and the key for a missing or
// malformed matrix and for one that is not a rigid transform.
Eigen::Isometry3d ParseExtrinsicFile(const std::string& yaml, const std::string& name);

// An extrinsic in any of the forms FormatExtrinsic and `calibrate --format` write, as another
// tool's answer may come (radcam score): radcam's (T_camera_radar; other keys, such as the
// confidence `calibrate` adds, are allowed), opencv (R, T), kitti (its Tr_velo_to_cam line) or ros
// (transform.translation and a unit quaternion). The form is told by its keys; *form (if given)
// says which. Throws radcam::Error naming `name`, the form and what is missing or malformed, and
// for a matrix that is not a rigid transform (a quaternion is normalised only when within 1e-3).
Eigen::Isometry3d ParseExtrinsicAnyForm(const std::string& text, const std::string& name,
                                        ExtrinsicFormat* form = nullptr);

}  // namespace radcam
