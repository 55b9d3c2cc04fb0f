#pragma once

// The paper's evaluation protocols (docs/method.md, "Evaluation protocols") on radcam datasets,
// synthetic or recorded alike, and the report folder they write.

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "radcam/core/camera.h"
#include "radcam/core/config.h"
#include "radcam/core/rotation.h"
#include "radcam/formats/extrinsic_file.h"
#include "radcam/refine/motion_pan.h"
#include "radcam/refine/refine.h"
#include "radcam/refine/verticals.h"

namespace radcam::eval {

// The paper's protocols: a fresh decalibration per sample (random), a few decalibrations each
// applied to every sample (static), and static with estimates averaged over windows of
// consecutive frames (temporal).
enum class Protocol { kRandom, kStatic, kTemporal };
const std::vector<std::pair<Protocol, std::string_view>>& EnumNames(Protocol);

struct EvalOptions {
  Protocol protocol = Protocol::kRandom;
  int decalibrations = 100;  // static and temporal: decalibrations applied to all frames
  std::vector<int> windows = {1, 2, 5, 10, 20, 50};  // temporal: consecutive frames averaged
  std::uint64_t seed = 1;
  int threads = 0;
  double trust_margin_deg = 2.0;  // see train::CascadeModel::trust_margin_deg
  // Opposite pairs of restarts of the cascade, averaged with the first pass
  // (train::CascadeModel::set_restart_pairs); 0: the paper's single pass. Each sample's draws
  // come from `seed` and the sample.
  int restart_pairs = 0;
  // After the cascade, refine each sample's estimate against the lower edges of the moving
  // vehicles in its frame (refine/: a fixed camera, whose background is the median of the test
  // set's frames of its station). Reported as the stage "refined"; the other stages are the
  // cascade's as without it.
  bool refine = false;
  refine::RefineOptions refine_options;
  // The refinement alone: start it from each sample's decalibrated extrinsic instead of the
  // cascade's fine estimate (the stage "refined" is then the geometry without the network).
  bool refine_from_initial = false;
  // A frame's refinement is kept only where it brings the RMS distance of the detections to the
  // lower edges below this fraction of what it was at the start (else the start is kept): one
  // frame's edges can pull a good estimate away, and a worse fit says so. Measured on the
  // a9-gantry model's reports (docs/results.md): 0.9 is never worse than either the cascade or
  // the refinement alone on T1, T2 and T3. 0: keep every refinement. [0, 1].
  double refine_accept_ratio = 0.9;
  // The refinement of a drive (a moving rig, or an imported recording; not with `refine`): each
  // sample's fine estimate turned by the pan its frame's motion asks of it (refine/motion_pan.h:
  // the camera's direction of travel to the next frame against the radar's velocity from its
  // range rates; the pair before it for a frame whose own pair is left out; the fine estimate
  // where neither is usable). One frame pair at a time, what `calibrate --pan-from-motion`
  // takes the median of over a drive. Reported as the stage "refined".
  bool pan_from_motion = false;
  refine::MotionPanOptions motion_pan;
  // Each sample's fine estimate turned about the camera's optical axis until it carries the
  // radar's up in the world (its rig's T_world_radar: a nuScenes import's ego poses) onto the
  // world's up that its own image's verticals show (refine/verticals.h); before the pan from
  // the motion when both are asked for; not with `refine`. A frame with too few verticals, or
  // a roll the trust check would flag, keeps its estimate. Reported as the stage "refined".
  bool roll_from_verticals = false;
  refine::VerticalOptions verticals;
};

// Mean, median and 95th percentile of absolute errors, per axis and total, degrees.
struct Summary {
  RotationError mean, median, p95;
  long count = 0;
};
Summary Summarise(const std::vector<RotationError>& errors);

// A stage's signed errors against the initial ones, per axis: their mean (the bias) and the
// least-squares slope of one on the other (0 where the initial errors do not vary).
struct SignedErrorSummary {
  TiltPanRoll bias, residual_slope;
};
SignedErrorSummary SummariseSigned(const std::vector<TiltPanRoll>& initial,
                                   const std::vector<TiltPanRoll>& stage);

// The stages an evaluation reports, in the cascade's order, then the geometric refinement
// (EvalOptions::refine); named by EnumNames ("initial", "coarse", "fine", "refined") in
// report.json, report.md and thresholds.
enum class EvalStage { kInitial, kCoarse, kFine, kRefined };
const std::vector<std::pair<EvalStage, std::string_view>>& EnumNames(EvalStage);
inline constexpr EvalStage kEvalStages[] = {EvalStage::kInitial, EvalStage::kCoarse,
                                            EvalStage::kFine, EvalStage::kRefined};

// One value per stage, indexed by the stage.
template <class T>
struct PerStage {
  std::array<T, std::size(kEvalStages)> values{};
  T& operator[](EvalStage s) { return values[static_cast<std::size_t>(s)]; }
  const T& operator[](EvalStage s) const { return values[static_cast<std::size_t>(s)]; }
};

// One station (rig) of a test set of several, random protocol: its fine errors, degrees.
struct StationErrors {
  int rig = 0;
  long samples = 0;
  TiltPanRoll bias;    // mean signed error
  RotationError mean;  // mean absolute error
  double initial_total_deg = 0;
  std::vector<DrawnValue> drawn;  // what the scenario drew for it (synthetic data)
};
// How the stations' fine bias follows one of their drawn scenario values: over the stations,
// Pearson's r and the least-squares slope (degrees of bias per unit of the value), per axis.
struct BiasCorrelation {
  std::string path;  // e.g. "station.camera.pose.pitch_deg"
  TiltPanRoll r, slope;
};

// The samples of one range of detection counts, random protocol: their fine errors, degrees.
struct DetectionBin {
  int min_detections = 0, max_detections = 0;  // in the image at the initial extrinsic
  long samples = 0;
  TiltPanRoll bias;    // mean signed error
  RotationError mean;  // mean absolute error
};

struct Report {
  Protocol protocol = Protocol::kRandom;
  std::string dataset, model;
  int fine_stages = 1;  // of the model: its "fine" stage is the product of them all
  long frames = 0, samples = 0;
  // initial, coarse, fine: per sample (random) or per decalibration, the mean over its samples
  // (static, temporal).
  PerStage<std::vector<RotationError>> errors;
  // Signed errors (estimate times truth^-1 as tilt / pan / roll), aligned with `errors`: per
  // sample (random) or the mean over a decalibration's samples (static, temporal).
  PerStage<std::vector<TiltPanRoll>> signed_errors;
  PerStage<Summary> stages;  // count 0: the stage was not evaluated
  // What the mean absolute error does not say: whether a stage's error is a bias, and how much of
  // the initial error it leaves. Per axis, the mean signed error, and the least-squares slope of
  // the signed error on the initial one (1: nothing corrected, 0: corrected whatever its size;
  // a model that undershoots by 10 % has 0.1).
  PerStage<TiltPanRoll> bias, residual_slope;
  // Random protocol: the frame id, rig and trust of each sample, aligned with `errors`.
  std::vector<std::string> sample_frames;
  std::vector<int> sample_rigs;
  std::vector<bool> sample_trusted;
  // Random protocol: the detections in the image at each sample's initial extrinsic (what the
  // network's radar input holds), aligned with `errors`.
  std::vector<int> sample_detections;
  // Random protocol with the refinement: each sample's RMS distance of its detections to the
  // lower edges after it, pixels (near refine_options.truncation_px: it found no edges).
  std::vector<double> sample_refine_rms_px;
  std::vector<double> sample_refine_initial_rms_px;  // the same before it (at the fine estimate)
  // Random protocol, 25 samples or more: the fine errors of each fifth of the samples by
  // detections (fewest first; samples of one count share a bin), and the least-squares line of
  // the fine signed error on the count (degrees per detection; Pearson's r). A model whose
  // estimate moves with how many vehicles a frame holds has a slope here that no station
  // explains.
  std::vector<DetectionBin> by_detections;
  TiltPanRoll detections_slope, detections_r;
  // Random protocol on several stations: each one's errors; when five or more have drawn values,
  // the values their bias follows, the strongest (largest |r| of tilt or pan) first. A model
  // that generalises has no station bias to explain; one that learnt its training stations'
  // views has a bias that follows how far a station's view is from theirs.
  std::vector<StationErrors> stations;
  std::vector<BiasCorrelation> bias_correlations;
  // Static and temporal protocols: each decalibration applied (degrees) and its sample count,
  // aligned with `errors`.
  std::vector<TiltPanRoll> decalibrations;
  std::vector<long> decalibration_samples;
  // Window length -> fine error after averaging, one value per decalibration (the mean over its
  // windows), so window 1 equals the static fine error.
  std::vector<std::pair<int, Summary>> temporal;
  // A few samples drawn as in the paper's Fig. 5: detections through the true extrinsic (blue)
  // and through the initial, coarse and fine ones (yellow), side by side.
  std::vector<cv::Mat> overlays;
  // Samples whose cascade correction implies a decalibration outside the model's trained range
  // (CascadeModel's trust check): what calibrate would refuse to apply.
  long untrusted_samples = 0;
  double trust_margin_deg = 2.0;
  int restart_pairs = 0;  // per sample (EvalOptions::restart_pairs)
  bool refined = false;   // EvalOptions::refine: the stage "refined" was evaluated, with
  refine::RefineOptions refine_options;  // these
  bool refined_from_initial = false;     // EvalOptions::refine_from_initial
  double refine_accept_ratio = 0;        // EvalOptions::refine_accept_ratio
  long refinements_kept = 0;             // random protocol: of the refined samples
  bool refined_by_motion = false;        // EvalOptions::pan_from_motion made the stage "refined"
  bool refined_by_verticals = false;     // EvalOptions::roll_from_verticals, alone or with it
  long rolled_by_verticals = 0;          // random protocol: samples whose roll the verticals set
  refine::MotionPanSummary motion_left_out;  // the drive's frame pairs left out, by why
  // Random protocol: per rig, the height the detections were lowered by, metres (estimated with
  // refine_options.estimate_road_offset, else as given).
  std::vector<double> refine_road_offsets_m;
};

Report Evaluate(const std::vector<std::string>& data, const std::string& model,
                const EvalOptions& options, const std::function<void(const std::string&)>& log);

// report.json, report.md, pictures (histograms.png; static.png and temporal.png for those
// protocols) and one table for plotting: samples.csv (random) or per_decalibration.csv.
void WriteReport(const Report& report, const std::string& folder);

// The online use: runs the cascade over every frame of a station's data starting from the
// current extrinsic, averages the per-frame corrections the model trusts, and returns the
// corrected extrinsic with the frames used, the spread of the per-frame estimates and whether
// the result can be trusted.
struct CalibrateOptions {
  const Eigen::Isometry3d* current = nullptr;  // the extrinsic to correct; null: the dataset's
  // Instead of `current`: correct the dataset's own extrinsic turned by this decalibration
  // (camera side, degrees, as the paper draws them), a known decalibration to measure against.
  // The only way for a drive (a dataset whose frames have rigs of their own: an ego rig, an
  // imported nuScenes scene), where every frame's extrinsic is its own and the averaged
  // correction applies to every frame, as to a car's camera mount.
  const TiltPanRoll* drive_decalibration = nullptr;
  int threads = 0;                // torch threads, 0: all cores
  double trust_margin_deg = 2.0;  // see train::CascadeModel::trust_margin_deg
  int restart_pairs = 0;   // per frame, see train::CascadeModel::set_restart_pairs; 0: one pass
  std::uint64_t seed = 1;  // the restarts' draws
  // After averaging, refine the corrected extrinsic over up to refine_frames of the station's
  // frames at once (spread over the recording) against the lower edges of its moving vehicles
  // (refine/; EvalOptions::refine does it per sample).
  bool refine = false;
  // Over a station's frames at once the search moves along one axis at a time: the diagonal
  // moves that help one frame (refine::RefineOptions::diagonal_moves) did not help a station
  // (score's stations suite, T2 median 0.16 -> 0.22 deg with them; T1 the same).
  refine::RefineOptions refine_options = [] {
    refine::RefineOptions o;
    o.diagonal_moves = false;
    return o;
  }();
  int refine_frames = 400;
  // Refine from the given extrinsic (`current`, or the dataset's) instead of the cascade's
  // averaged correction: the refinement alone, the cascade still run and reported.
  bool refine_from_given = false;
  // A drive: after averaging, take the pan from the car's motion (refine/motion_pan.h: the
  // camera's direction of travel against the radar's, from its range rates), the tilt and roll
  // from the cascade.
  bool pan_from_motion = false;
  refine::MotionPanOptions motion_pan;
  // After averaging and before the pan from the motion, turn the correction in roll by the
  // median over the frames with enough verticals of the roll that carries each frame's radar
  // world up (its rig's T_world_radar) onto the world's up its image's verticals show
  // (refine/verticals.h; EvalOptions::roll_from_verticals does it per sample).
  bool roll_from_verticals = false;
  refine::VerticalOptions verticals;
};
struct Calibration {
  // A drive (CalibrateOptions::drive_decalibration): T_camera_radar and initial are its first
  // frame's; the correction (camera side) applies to every frame's.
  bool drive = false;
  Eigen::Isometry3d T_camera_radar = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d initial = Eigen::Isometry3d::Identity();
  TiltPanRoll correction;  // applied on the camera side, degrees
  long frames_used = 0;    // frames with enough detections in the image, run through the cascade
  double spread_mean_deg = 0, spread_max_deg = 0;  // per-frame corrections around their average
  // The confidence: the averaged correction's standard error per axis (the RMS per-frame
  // deviation from the average over sqrt(frames averaged)), degrees.
  TiltPanRoll standard_error_deg;
  // Per-frame estimates outside the trained range (+ margin), left out of the average (unless
  // every frame's is, and then the average of all is reported, never trusted).
  long frames_outside_trained_range = 0;
  double trust_margin_deg = 2.0;
  // The averaged correction lies within the trained range (+ margin) and at least half of the
  // frames' estimates did; otherwise WriteCalibration refuses unless forced.
  bool trusted = true;
  std::string why_not_trusted;
  bool has_truth = false;  // the dataset's rig is the truth (synthetic data)
  RotationError initial_error, corrected_error;
  CameraModel camera;  // the station's, for file forms that carry it (kitti's P2)
  // What produced it, written with it (kRadcam form): the model folder and the restart pairs.
  std::string model;
  int restart_pairs = 0;
  // CalibrateOptions::refine: what the refinement turned after the cascade's correction (camera
  // side, degrees; `correction` is the whole of it), over how many frames, and the RMS distance
  // of the detections to the lower edges before and after, pixels.
  bool refined = false;
  TiltPanRoll refinement;
  long refine_frames = 0;
  double refine_initial_rms_px = 0, refine_final_rms_px = 0;
  double refine_road_offset_m = 0;  // how far the detections were lowered (estimated or given)
  // CalibrateOptions::roll_from_verticals: the roll it turned after the cascade's average
  // (included in `correction`), degrees, and over how many frames' verticals.
  bool rolled_by_verticals = false;
  double verticals_roll_deg = 0;
  long verticals_frames = 0;
  // CalibrateOptions::pan_from_motion: the pan it turned after the cascade's average (included
  // in `correction`) and over which pairs of frames.
  bool motion_panned = false;
  refine::MotionPanSummary motion_pan;
};
Calibration Calibrate(const std::vector<std::string>& data, const std::string& model,
                      const CalibrateOptions& options,
                      const std::function<void(const std::string&)>& log);
// Throws radcam::Error, writing nothing, when the calibration is not trusted and not forced.
// kRadcam writes everything above; the other forms (formats/extrinsic_file.h) the extrinsic only.
void WriteCalibration(const Calibration& c, const std::string& path, bool force = false,
                      ExtrinsicFormat format = ExtrinsicFormat::kRadcam);

// Every metric worse than its threshold, as "fine.roll 1.62 > 1.50 deg". The YAML names
// stages and axes: {fine: {tilt: 0.5, pan: 0.5, roll: 1.5, total: 2.0}, coarse: {...}}.
std::vector<std::string> CheckThresholds(const Report& report, const std::string& thresholds_path);

}  // namespace radcam::eval
