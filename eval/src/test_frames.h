#pragma once

// A test set's frames as every protocol and the refinement use them, and the refinement's run
// over a set's samples.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "radcam/core/camera.h"
#include "radcam/core/dataset.h"
#include "radcam/core/decalibration.h"
#include "radcam/core/rotation.h"
#include "radcam/eval/evaluate.h"
#include "radcam/refine/refine.h"
#include "radcam/train/model.h"

namespace radcam::eval {

struct Frame {
  std::string id;
  cv::Mat image;
  CameraModel camera;
  Eigen::Isometry3d H;
  std::vector<Eigen::Vector3d> points;      // as stored: the refinement's
  std::vector<Eigen::Vector3d> net_points;  // what the network takes (NetworkPoints)
  int rig = 0;
  Eigen::Isometry3d T_world_radar = Eigen::Isometry3d::Identity();  // the refinement's 2D radars
};

TiltPanRoll Signed(const Eigen::Matrix3d& estimate, const Eigen::Matrix3d& truth);

// Each frame's net_points as NetworkPoints gives them to `model`.
std::vector<Frame> LoadFrames(const Dataset& d, const train::CascadeModel& model);

// Whether `model` is given a flat frame's detections (a 2D radar storing z = 0,
// core/flat_radar.h) put back on their plane: it saw hardly any in training
// (Normalisation::flat_radar_share < 0.05). A network trained on radcam's station radar, whose
// detections lie on the plane of their reflections, reads flat ones as metres off their
// vehicles (refine-radars' 2D radar: the cascade 5.2 deg from 7.8). A model that does not record
// the share gets them as stored.
bool LiftsFlatFrames(const train::CascadeModel& model);

// A frame's detections as `model` takes them: as stored, or, where LiftsFlatFrames and they are
// all flat and the rig's pose over the road (T_world_radar) is known, on the plane 0.5 m above
// the road that radcam's radar reflects in (its reflection_height_m).
std::vector<Eigen::Vector3d> NetworkPoints(bool lift, const std::vector<Eigen::Vector3d>& points,
                                           const Eigen::Isometry3d& T_world_radar);

train::CascadeModel::Input InputOf(const Frame& f, const Eigen::Isometry3d& H_init,
                                   std::uint64_t seed);

// The refinement needs a fixed station: its background is the median of the station's frames.
void RefuseMovingRig(const Dataset& d, const std::string& data);

// The pan from the motion needs a drive: a moving rig, a rig of its own per frame, or a recording
// imported with one calibration whose radar says it moves (aiMotive's); radcam's own fixed
// stations are known not to move.
void RefuseMotionOnAStation(const Dataset& d, const std::string& data);

// The refinement's view of a test set (EvalOptions::refine): per frame, the distance to the
// lower edges of what moves in it, against its station's median background (up to
// background_frames of the station's frames, spread over them). Empty when it is off.
std::vector<refine::LowerEdgeDistance> LowerEdgesOf(const std::vector<Frame>& frames,
                                                    const EvalOptions& o, const std::string& data);

// Where a refinement from a sample decalibrated to H_init may go: to extrinsics that undo a
// decalibration within the model's trained range (no margin). The cascade was trained for no
// larger one, and one frame's dozen detections can fit a roll far beyond it (on the validation
// stations 5 % of the frames ended > 6 deg off).
refine::Admissible WithinTrainedRange(const DecalibrationOptions& trained_range,
                                      const Eigen::Isometry3d& H_init);

// What --roll-from-verticals takes the radar's world up from, for the log: "" when some rig has
// a world pose, else a sentence saying that the radar is taken as level with the world (a
// recording without poses, or a nuScenes scene imported before the importer wrote them).
std::string LevelRadarNote(const Dataset& d, const std::string& data);

// fn(i) for i in [0, n), on `threads` threads (0: every core); fn must be safe to run at once.
void ParallelFor(std::size_t n, int threads, const std::function<void(std::size_t)>& fn);

// Each refined sample's RMS distance of its detections to the lower edges, pixels: before and
// after the refinement.
struct RefineRms {
  std::vector<double> initial_px, final_px;
  long kept = 0;                        // refinements kept (EvalOptions::refine_accept_ratio)
  std::map<int, double> road_offset_m;  // per rig, the height the detections were lowered by
  long rolled = 0;                      // samples whose roll the verticals set
};

// What eval's per-sample refinement runs on: a fixed station's lower edges (EvalOptions::refine),
// or a drive's motion between consecutive frames (pan_from_motion; frames[k]'s pairs are
// motion->pairs[k - 1 .. k]); neither: no refinement.
struct SampleGeometry {
  std::vector<refine::LowerEdgeDistance> edges;
  std::optional<refine::DriveMotion> motion;
  // EvalOptions::roll_from_verticals: per frame (frames' order), the world's up its image shows.
  std::vector<std::optional<refine::Verticals>> verticals;
  // The model's trust check (its trained range, widened by the margin): a pan from the motion
  // whose estimate it would flag is not taken (one pair of frames can be wrong by tens of
  // degrees at night, where an estimate within the range is not).
  DecalibrationOptions trained_range;
  double trust_margin_deg = 2;
};

// The geometry `o` asks for, of the test set `d` whose frames LoadFrames read (Evaluate refuses
// --refine on a moving rig before it reads them). Throws radcam::Error naming `data` where it
// does not fit: the pan from the motion on one of radcam's fixed stations, both at once.
SampleGeometry GeometryOf(const Dataset& d, const std::vector<Frame>& frames, const EvalOptions& o,
                          const std::string& data);

// The cascade's fine estimate of each sample (`used`: the samples' frames, elements of
// `frames`), refined in its frame; empty when the refinement is off. *rms (if given) gets each
// one's RMS distances to the lower edges (the pan from the motion: zeros) and the count kept.
std::vector<Eigen::Isometry3d> Refine(const std::vector<Frame>& frames,
                                      const SampleGeometry& geometry,
                                      const std::vector<const Frame*>& used,
                                      const std::vector<train::CascadeModel::Input>& inputs,
                                      const std::vector<train::CascadeModel::Estimate>& estimates,
                                      const EvalOptions& o, RefineRms* rms = nullptr);

}  // namespace radcam::eval
