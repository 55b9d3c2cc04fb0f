#pragma once

// Geometric refinement after the cascade, the paper's closing proposal ("the final results
// could be revised by solving a classic ... optimization problem"). At a fixed station the
// moving vehicles stand out from the station's background, and a traffic radar reports each
// vehicle at its nearest face, a known height above the road: lowered to the road, a detection
// belongs on the lower edge of its vehicle in the image. The refinement turns the extrinsic on
// the camera side until the detections lie on lower edges, starting from the cascade's
// estimate, which puts them within a few pixels. It needs no labels, no vehicle detector and no
// training, only frames of a camera that does not move.

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "radcam/core/camera.h"
#include "radcam/core/rotation.h"

namespace radcam {
class Validator;
}

namespace radcam::refine {

struct RefineOptions {
  // Frames of a station whose per-pixel median is its background (spread over its recording).
  int background_frames = 101;
  // A pixel is part of a moving object when one of its channels differs from the background by
  // at least this much (8-bit grey levels).
  int foreground_threshold = 10;
  // The foreground is closed by a square of close_px pixels (odd; 1: as thresholded) before its
  // lower edges are taken: sensor noise leaves holes in a vehicle's mask (pixels that differ from
  // the road by less than the threshold), and the upper rim of every hole would be a lower edge
  // inside the vehicle, a place where a detection fits as well as under it.
  int close_px = 3;
  // How far above the road the radar reports a detection, metres (the radar model's
  // reflection_height_m; docs/radar-model.md): each detection is lowered by it along the radar's
  // z axis.
  double road_offset_m = 0.5;
  // A real radar does not promise radcam's 0.5 m: estimate the offset jointly with the rotation,
  // as a fourth axis of the search within [0, max_road_offset_m] metres, starting from
  // road_offset_m (RefineSummary::road_offset_m says where it ended). Heights separate from
  // tilt by range: a height moves a near detection by more pixels than a far one, a tilt moves
  // them alike, so a station's detections over many ranges pin both.
  bool estimate_road_offset = false;
  double max_road_offset_m = 1.5;
  double first_offset_step_m = 0.2;  // the offset's first step, halved with the angles'
  // A detection further than this from every lower edge counts as this far (pixels of the
  // stored image): clutter, and detections of vehicles the background hides, cost the same
  // wherever they land.
  double truncation_px = 4.0;
  // The search's first `wide_steps` step sizes truncate at wide_truncation_factor times
  // truncation_px, so that detections a few pixels off still pull.
  int wide_steps = 3;
  double wide_truncation_factor = 2.0;
  // Pattern search over tilt, pan and roll: the first and last step, degrees; roll's steps are
  // twice as long (a degree of roll moves a detection far less than one of tilt or pan).
  double first_step_deg = 0.8;
  double last_step_deg = 0.025;
  // The search runs again from `roll_starts` rolls, roll_start_spacing_deg apart and centred on
  // the start (odd; 1: the start alone), and keeps the lowest cost: a cascade that learnt no roll
  // leaves the paper's whole +-5 deg, and one frame's few detections pull roll only from near
  // its minimum (started at the truth, the search stays within ~1 deg of roll; started from the
  // cascade, it stopped 2.5 deg away on unseen stations). Each start costs a search.
  int roll_starts = 7;
  double roll_start_spacing_deg = 1.5;
  // The winner is polished by one more search from steps of polish_first_step_deg down to
  // last_step_deg with the distances truncated at polish_truncation_px (0: no polish): the
  // wider truncation lets detections a few pixels off pull the search to their edges; once they
  // are there, a tighter one lets the detections that fit nothing (clutter, vehicles the
  // background hides) count for less. Measured: the stations model per frame T1 / T2 / T3 /
  // validation 0.49 / 0.72 / 0.84 / 1.35 -> 0.40 / 0.66 / 0.73 / 1.28 deg.
  double polish_truncation_px = 2.0;
  double polish_first_step_deg = 0.4;
  // Where no single axis lowers the cost, try the moves along two and then three of the angles
  // at once (the 20 diagonals of the step's neighbourhood) before halving the step: under a long
  // lens a frame's lower edges pin neither pan nor roll alone, and their trade runs along a valley
  // where moves along one axis stall (the validation stations per frame 1.28 -> 1.21 deg).
  bool diagonal_moves = true;
  // A station whose frames differ from its median background in more than this share of their
  // pixels, on average, is not a fixed camera (or its traffic stands still): CheckFixedCamera
  // refuses it. Moving traffic covers 3-11 % on the built-in stations.
  double max_foreground_share = 0.3;

  void Validate(const Validator& v) const;
  bool IsValid(std::string* why) const;  // messages name "refine.KEY" and the value
};

// The per-pixel median of images of one fixed camera (8-bit BGR, all of one size): its view
// without the traffic. Throws radcam::Error for no images or images of different sizes.
cv::Mat MedianBackground(const std::vector<cv::Mat>& images);

// The distance from every pixel of a frame to the nearest lower edge of a moving object (a
// foreground pixel whose pixel below is background), pixels; a frame without moving objects is
// far from everything.
class LowerEdgeDistance {
 public:
  LowerEdgeDistance(const cv::Mat& image, const cv::Mat& background, const RefineOptions& options);
  // Bilinear, clamped to the image.
  double At(double u, double v) const;
  const cv::Mat& foreground() const { return foreground_; }  // CV_8U, 255 on moving objects
  const cv::Mat& distance() const { return distance_; }      // CV_32F
  double foreground_share() const;                           // of the pixels, 0-1

 private:
  cv::Mat foreground_, distance_;
};

// Throws radcam::Error naming `what` (the station) when its frames' mean foreground share is
// above options.max_foreground_share: the median is then no background, and the lower edges
// mean nothing.
void CheckFixedCamera(const std::vector<const LowerEdgeDistance*>& frames,
                      const RefineOptions& options, const std::string& what);

// One frame's share of the refinement: its edges and its radar detections (radar frame, metres,
// as reported: the refinement lowers them).
struct RefineFrame {
  const LowerEdgeDistance* edges = nullptr;
  const std::vector<Eigen::Vector3d>* points_radar = nullptr;
  // Where the radar stands above the road (world z = 0), or null. Needed for a 2D radar that
  // stores z = 0 in its own frame (nuScenes' storage; a frame whose detections all have z = 0):
  // each detection is then put back at its range and azimuth on the plane road_offset_m above the
  // road before it is lowered onto it, instead of being lowered from the radar's own height.
  const Eigen::Isometry3d* T_world_radar = nullptr;
};

struct RefineSummary {
  TiltPanRoll correction;    // applied on the camera side to the starting extrinsic, degrees
  double road_offset_m = 0;  // how far the detections were lowered: estimated or as given
  // Root mean square of the truncated distances of the detections to the lower edges, pixels
  // (detections outside the image count as truncated), before and after.
  double initial_rms_px = 0, final_rms_px = 0;
  long detections = 0;  // over all frames
  int evaluations = 0;  // of the cost
  int roll_start = 0;   // the roll start that won, in spacings from the start (0: the start)
};

// Where the search may go: whether an extrinsic (T_camera_radar) is one the caller would
// believe. Empty: anywhere.
using Admissible = std::function<bool(const Eigen::Isometry3d& T_camera_radar)>;

// Turns H (T_camera_radar) on the camera side, as the cascade's corrections and the paper's
// decalibrations do (R H: its translation turns with it), to minimise the summed squared
// truncated distances of the lowered detections of all `frames` to their lower edges.
// `camera` describes the frames' images as stored. The search never steps to, nor starts again
// from, an extrinsic that `admissible` refuses (eval and calibrate: one that would undo more
// decalibration than the model was trained for; one frame's few detections can fit a roll far
// outside it), unless H itself is refused: then it is not bounded. Throws radcam::Error for
// invalid options.
Eigen::Isometry3d RefineRotation(const CameraModel& camera, const Eigen::Isometry3d& H,
                                 const std::vector<RefineFrame>& frames,
                                 const RefineOptions& options, RefineSummary* summary = nullptr,
                                 const Admissible& admissible = {});

}  // namespace radcam::refine
