#pragma once

// The radar-to-camera pan of a moving rig from its own motion. Both sensors of a driving car see
// which way it moves: the camera in the direction of travel between two consecutive frames (the
// essential matrix of their matched features), the radar in the range rates of everything that
// stands still (minus the radar's own velocity along each line of sight). The extrinsic that is
// right maps the radar's direction of travel onto the camera's; the rotation about the camera's
// y axis that does so is the pan correction. It needs no ego poses, no labels and no training,
// and it measures the one axis the cascade does not learn on real drives
// (docs/experiments/ego-rigs.md). A 2D radar gives no tilt or roll of its direction.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "radcam/core/camera.h"
#include "radcam/core/dataset.h"

namespace radcam::refine {

struct MotionPanOptions {
  int features = 4000;        // SIFT features per image
  double match_ratio = 0.75;  // Lowe's ratio test
  double ransac_px = 0.7;     // the essential matrix's inlier distance, pixels
  int min_matches = 25;       // pairs with fewer inlier matches are left out
  // Pairs whose camera turns more between the frames are left out; below it the turn is allowed
  // for (the chord turned back by half the turn, the radar's sideways motion taken off).
  double max_turn_deg = 8;
  double max_gap_s = 1.5;      // frames further apart are not one drive's consecutive frames
  double min_speed_mps = 1.0;  // below this the car stands (no direction of travel)
  double inlier_mps = 0.3;     // a stationary detection's range rate agrees within this
  int min_stationary = 8;      // frames with fewer agreeing detections are left out
  bool IsValid(std::string* why) const;
};

// The radar's own velocity in its frame, from the range rates (RadarRecord::vr_mps) of the
// detections that stand still: the largest set that one velocity explains within inlier_mps
// (every pair of detections tried, so no random draws), refitted by least squares. False when
// the scan has no range rates or too few agree.
bool RadarVelocity(const std::vector<RadarRecord>& scan, const MotionPanOptions& o,
                   Eigen::Vector2d* velocity_mps, int* stationary = nullptr);

// The camera's direction of travel from image `a` to image `b` (unit, in `a`'s camera frame)
// and the angle it turned, degrees. False when too few features match.
bool CameraTravel(const cv::Mat& a, const cv::Mat& b, const CameraModel& camera,
                  const MotionPanOptions& o, Eigen::Vector3d* direction, double* turn_deg);

struct MotionPanPair {
  std::string frame;     // the first frame of the pair
  double pan_deg = 0;    // the pan correction this pair asks for
  double speed_mps = 0;  // the radar's
  int stationary = 0;    // detections that agreed on the radar's velocity
  int matches = 0;       // features behind the camera's direction
  double turn_deg = 0;
};

struct MotionPanSummary {
  // The pan correction (degrees, about the camera's y axis, applied on the camera side as
  // radcam's corrections are: R_y(pan) R_camera_radar): the median of the pairs'.
  double pan_deg = 0;
  double standard_error_deg = 0;     // of the median, from the pairs' median absolute deviation
  std::vector<MotionPanPair> pairs;  // the pairs used
  // The pairs left out, by why: further apart than max_gap_s; the radar's range rates agree on
  // no velocity (too few stationary detections) or the car stands; too few features match; the
  // camera turned more than max_turn_deg or did not move ahead.
  int left_out_gap = 0, left_out_radar = 0, left_out_matches = 0, left_out_turning = 0;
  int pairs_left_out() const {
    return left_out_gap + left_out_radar + left_out_matches + left_out_turning;
  }
  std::string Report() const;
};

// One pair of consecutive frames as both sensors measured its motion, before any extrinsic:
// the pan it asks of an extrinsic follows from that extrinsic's rotation alone (PanDeg), so a
// drive is measured once and every estimate of its extrinsic panned from it.
struct PairMotion {
  MotionPanPair pair;  // its pan_deg: the one asked of the extrinsic given to EstimateMotionPan
  Eigen::Vector3d travel_direction = Eigen::Vector3d::UnitZ();   // camera frame, unit
  Eigen::Vector3d turn_rad = Eigen::Vector3d::Zero();            // the camera's turn, axis x angle
  Eigen::Vector2d radar_velocity_mps = Eigen::Vector2d::Zero();  // the radar's, its frame
  Eigen::Vector3d lever_m = Eigen::Vector3d::Zero();  // the radar in the camera frame, metres
  double gap_s = 0;
  // The pan correction (degrees) this pair asks of an extrinsic with this rotation.
  double PanDeg(const Eigen::Matrix3d& R_camera_radar) const;
};

// pairs[k]: frames[k] and frames[k + 1], empty where left out (`left_out` counts why; its pan
// and pairs are unset).
struct DriveMotion {
  std::vector<std::optional<PairMotion>> pairs;
  MotionPanSummary left_out;
  // The pair nearest frame k that was measured: its own (k, k + 1), else (k - 1, k); null when
  // neither.
  const PairMotion* NearFrame(std::size_t k) const;
};

// Over a drive's frames in time order: each pair of consecutive frames (no further apart than
// max_gap_s), the camera's direction of travel (features matched) and the radar's velocity (its
// stationary detections' range rates). Throws radcam::Error for invalid options, and naming the
// folder when no radar file read has range rates.
DriveMotion MeasureDriveMotion(const Dataset& d, const std::vector<FrameEntry>& frames,
                               const MotionPanOptions& o);

// Over a drive's frames in time order: each pair of consecutive frames (no further apart than
// max_gap_s) compares the camera's direction of travel with the radar's velocity mapped into
// the camera by R_camera_radar(frame). Throws radcam::Error when no pair is usable, saying why.
MotionPanSummary EstimateMotionPan(
    const Dataset& d, const std::vector<FrameEntry>& frames,
    const std::function<Eigen::Matrix3d(const FrameEntry&)>& R_camera_radar,
    const MotionPanOptions& o);

}  // namespace radcam::refine
