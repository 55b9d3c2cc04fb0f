#pragma once

// Rotation conventions of docs/method.md: quaternions are (w, x, y, z) with the
// canonical sign w >= 0; tilt, pan and roll are rotations about the camera's x, y and z axes
// (OpenCV camera frame: x right, y down, z along the optical axis), composed as
//   R = R_z(roll) * R_x(tilt) * R_y(pan).
// Angles are in degrees at every interface.

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace radcam {

struct TiltPanRoll {
  double tilt_deg = 0.0;  // about camera x
  double pan_deg = 0.0;   // about camera y
  double roll_deg = 0.0;  // about camera z (the optical axis)
};

Eigen::Matrix3d RotationFromTiltPanRoll(const TiltPanRoll& angles);

// The exact inverse of RotationFromTiltPanRoll for |tilt| < 90 degrees; pan and roll in
// (-180, 180]. R must be a rotation matrix.
TiltPanRoll TiltPanRollFromRotation(const Eigen::Matrix3d& rotation);

// Normalised, with w >= 0 (q and -q are the same rotation). When w == 0 the first non-zero of
// x, y, z is made positive so that the result is unique.
Eigen::Quaterniond CanonicalQuaternion(const Eigen::Quaterniond& q);

Eigen::Vector4d ToWxyz(const Eigen::Quaterniond& q);
// Normalises; throws radcam::Error for a zero or non-finite vector.
Eigen::Quaterniond FromWxyz(const Eigen::Vector4d& wxyz);

// Rotation angle of q in degrees, 2 acos(|w|) in [0, 180]: the |w| makes q and -q agree.
double TotalAngleDeg(const Eigen::Quaterniond& q);

// Absolute per-axis and total error of an estimated rotation against the truth, both acting on
// the camera side: E = estimate * truth^T is decomposed with the same convention as sampling.
struct RotationError {
  double tilt_deg = 0.0;
  double pan_deg = 0.0;
  double roll_deg = 0.0;
  double total_deg = 0.0;
};
RotationError RotationErrorDeg(const Eigen::Matrix3d& estimate, const Eigen::Matrix3d& truth);

// The rotation that best represents a set of rotations: the eigenvector of largest eigenvalue of
// sum_i w_i q_i q_i^T (Markley et al. 2007), insensitive to the sign of each q_i. Weights are
// optional (empty = all 1) and must be non-negative; throws radcam::Error on empty input.
Eigen::Quaterniond AverageRotations(const std::vector<Eigen::Quaterniond>& rotations,
                                    const std::vector<double>& weights = {});

}  // namespace radcam
