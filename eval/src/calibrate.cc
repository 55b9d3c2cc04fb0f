#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "radcam/core/config.h"
#include "radcam/core/dataset.h"
#include "radcam/core/decalibration.h"
#include "radcam/core/error.h"
#include "radcam/core/file.h"
#include "radcam/core/format.h"
#include "radcam/core/rigid.h"
#include "radcam/eval/evaluate.h"
#include "radcam/refine/refine.h"
#include "radcam/train/model.h"
#include "test_frames.h"

namespace radcam::eval {

namespace fs = std::filesystem;

namespace {

// CalibrateOptions::refine: the corrected extrinsic refined over frames spread over the
// recording, all at once.
void RefineCalibration(const Dataset& d, const std::string& what, const CalibrateOptions& o,
                       const DecalibrationOptions& trained_range, Calibration* c,
                       const std::function<void(const std::string&)>& log) {
  std::string why;
  if (!o.refine_options.IsValid(&why)) throw Error(why);
  if (o.refine_frames < 1)
    throw Error("refine_frames must be >= 1, got " + std::to_string(o.refine_frames));
  const std::vector<FrameEntry>& all = d.frames();
  auto spread = [&](std::size_t n) {
    std::vector<const FrameEntry*> out;
    n = std::min(n, all.size());
    for (std::size_t k = 0; k < n; ++k) out.push_back(&all[k * all.size() / n]);
    return out;
  };
  std::vector<cv::Mat> images;
  for (const FrameEntry* e : spread(o.refine_options.background_frames))
    images.push_back(d.ReadImage(*e));
  const cv::Mat background = refine::MedianBackground(images);
  std::vector<refine::LowerEdgeDistance> edges;
  std::vector<std::vector<Eigen::Vector3d>> points;
  const std::vector<const FrameEntry*> used = spread(o.refine_frames);
  edges.reserve(used.size());
  for (const FrameEntry* e : used) {
    edges.emplace_back(d.ReadImage(*e), background, o.refine_options);
    points.emplace_back();
    for (const RadarRecord& r : d.ReadRadar(*e)) points.back().push_back(r.position_m);
  }
  std::vector<const refine::LowerEdgeDistance*> checked;
  for (const refine::LowerEdgeDistance& e : edges) checked.push_back(&e);
  refine::CheckFixedCamera(checked, o.refine_options, what);
  std::vector<Eigen::Isometry3d> poses;  // where the radar stands: a 2D radar's z = 0 put back
  for (const FrameEntry* e : used) poses.emplace_back(d.rig(e->rig_id).T_world_radar);
  std::vector<refine::RefineFrame> frames;
  for (std::size_t i = 0; i < used.size(); ++i)
    frames.push_back({&edges[i], &points[i], &poses[i]});
  refine::RefineSummary summary;
  c->T_camera_radar =
      refine::RefineRotation(c->camera, c->T_camera_radar, frames, o.refine_options, &summary,
                             WithinTrainedRange(trained_range, c->initial));
  c->refined = true;
  c->refinement = summary.correction;
  c->refine_frames = static_cast<long>(used.size());
  c->refine_initial_rms_px = summary.initial_rms_px;
  c->refine_final_rms_px = summary.final_rms_px;
  c->refine_road_offset_m = summary.road_offset_m;
  c->correction =
      TiltPanRollFromRotation(c->T_camera_radar.linear() * c->initial.linear().transpose());
  log("calibrate: refined over " + std::to_string(used.size()) + " frames by tilt " +
      FormatNumber(summary.correction.tilt_deg) + ", pan " +
      FormatNumber(summary.correction.pan_deg) + ", roll " +
      FormatNumber(summary.correction.roll_deg) + " deg; detections to lower edges " +
      FormatNumber(summary.initial_rms_px) + " -> " + FormatNumber(summary.final_rms_px) +
      " px RMS, lowered " + FormatNumber(summary.road_offset_m) + " m" +
      (o.refine_options.estimate_road_offset ? " (estimated)" : ""));
}

struct CalibrationFile {
  Eigen::Matrix4d T_camera_radar, initial;
  Eigen::Vector3d correction_tilt_pan_roll_deg;
  double frames_used, spread_mean_deg, spread_max_deg;
  std::string model;  // what produced it
  int restart_pairs;
  template <class A>
  void Serialize(A* a) {
    a->Visit("T_camera_radar", &T_camera_radar);
    a->Visit("initial_T_camera_radar", &initial);
    a->Visit("correction_tilt_pan_roll_deg", &correction_tilt_pan_roll_deg);
    a->Visit("frames_used", &frames_used);
    a->Visit("spread_mean_deg", &spread_mean_deg);
    a->Visit("spread_max_deg", &spread_max_deg);
    a->Visit("model", &model);
    a->Visit("restart_pairs", &restart_pairs);
  }
};

// CalibrateOptions::roll_from_verticals: the median over the frames whose image shows enough
// verticals of the roll that carries each frame's radar world up onto them, with `current_of`
// each frame's extrinsic as calibrated so far. *frames: how many had enough.
double DriveRollFromVerticals(const Dataset& d,
                              const std::function<Eigen::Matrix3d(const FrameEntry&)>& current_of,
                              const CalibrateOptions& o, long* frames) {
  std::string why;
  if (!o.verticals.IsValid(&why)) throw Error(why);
  const std::vector<FrameEntry>& all = d.frames();
  std::vector<std::optional<double>> rolls(all.size());
  ParallelFor(all.size(), o.threads, [&](std::size_t k) {
    const RigRecord& rig = d.rig(all[k].rig_id);
    const std::optional<refine::Verticals> v =
        refine::MeasureVerticals(d.ReadImage(all[k]), rig.camera.Model(), o.verticals, k);
    if (!v) return;
    const Eigen::Vector3d up_radar =
        rig.T_world_radar.topLeftCorner<3, 3>().transpose() * Eigen::Vector3d::UnitZ();
    rolls[k] = refine::RollToVerticals(current_of(all[k]), up_radar, v->up_camera);
  });
  std::vector<double> found;
  for (const std::optional<double>& r : rolls)
    if (r) found.push_back(*r);
  *frames = static_cast<long>(found.size());
  if (found.empty()) return 0;
  std::nth_element(found.begin(), found.begin() + found.size() / 2, found.end());
  return found[found.size() / 2];
}

}  // namespace

// One station (one rig), or a drive: a rig of its own per frame (the same camera throughout).
// Returns whether `d` is a drive; throws radcam::Error for options that do not fit it.
bool CheckStationOrDrive(const Dataset& d, const std::string& data, const CalibrateOptions& o) {
  const bool drive = d.info().rigs.size() > 1 || d.info().moving_rig;
  if (drive) {
    if (o.current) {
      throw Error(data + ": a drive (" + std::to_string(d.frames().size()) +
                  " frames with extrinsics of their own) has no one extrinsic to correct: give "
                  "the decalibration to apply to every frame's (--decalibrate), not --extrinsic");
    }
    for (const RigRecord& r : d.info().rigs) {
      if (r.camera.width_px != d.info().rigs.front().camera.width_px ||
          r.camera.fx_px != d.info().rigs.front().camera.fx_px) {
        throw Error(data + ": calibrate needs the frames of one camera, rig " +
                    std::to_string(r.id) + " has another");
      }
    }
    if (o.refine) {
      RefuseMovingRig(d, data);  // the sharper message where the rig itself moves
      throw Error(data +
                  ": --refine needs a fixed station (it compares each frame with the "
                  "station's median background), and this is a drive; leave --refine out");
    }
  }
  if (o.pan_from_motion) RefuseMotionOnAStation(d, data);
  if (o.current && o.drive_decalibration) {
    throw Error(data +
                ": give the extrinsic to correct (--extrinsic) or the decalibration of the "
                "dataset's own (--decalibrate), not both");
  }
  return drive;
}

Calibration Calibrate(const std::vector<std::string>& data, const std::string& model_dir,
                      const CalibrateOptions& o,
                      const std::function<void(const std::string&)>& log) {
  train::CascadeModel model = train::CascadeModel::Load(model_dir, o.threads);
  model.set_trust_margin_deg(o.trust_margin_deg);
  model.set_restart_pairs(o.restart_pairs);
  const Dataset d = Dataset::Open(data);
  if (d.frames().empty()) throw Error(data.front() + ": no frames to calibrate with");
  const bool drive = CheckStationOrDrive(d, data.front(), o);
  Decalibration drive_dec;
  if (o.drive_decalibration) drive_dec.angles = *o.drive_decalibration;
  // The extrinsic to correct of each frame: the station's current one, or the frame's own turned
  // by the drive's decalibration.
  auto current_of = [&](const FrameEntry& e) {
    const Eigen::Isometry3d own =
        ToRigidTransform(d.rig(e.rig_id).T_camera_radar, "T_camera_radar");
    return o.current ? *o.current : o.drive_decalibration ? Decalibrate(drive_dec, own) : own;
  };
  const RigRecord& rig = d.rig(d.frames().front().rig_id);
  Calibration c;
  c.drive = drive;
  c.has_truth = d.info().source == DatasetSource::kSynthetic || o.drive_decalibration != nullptr;
  c.trust_margin_deg = o.trust_margin_deg;
  c.model = model_dir;
  c.restart_pairs = model.restart_pairs();
  const Eigen::Isometry3d truth = ToRigidTransform(rig.T_camera_radar, "T_camera_radar");
  c.initial = current_of(d.frames().front());  // a drive: its first frame's
  const CameraModel camera = rig.camera.Model();
  c.camera = camera;
  const CameraModel net = camera.Rescaled(model.sample().width_px, model.sample().height_px);
  std::vector<Eigen::Quaterniond> trusted, untrusted;
  std::uint64_t seeds = 0;  // one restart seed per frame used, in order
  // A stream of frames, read and run in chunks so a long recording is never all in memory.
  constexpr std::size_t kChunk = 64;
  std::vector<cv::Mat> images;
  std::vector<std::vector<Eigen::Vector3d>> points;
  std::vector<Eigen::Isometry3d> currents;
  auto flush = [&] {
    std::vector<train::CascadeModel::Input> inputs;
    for (std::size_t i = 0; i < images.size(); ++i) {
      inputs.push_back({&images[i], &camera, currents[i], &points[i],
                        DeriveSeed(o.seed, Stream::kRestarts, seeds++)});
    }
    const auto estimates = model.RunBatch(inputs);
    for (std::size_t i = 0; i < estimates.size(); ++i) {
      (estimates[i].within_trained_range ? trusted : untrusted)
          .emplace_back(estimates[i].H_fine.linear() * currents[i].linear().transpose());
    }
    images.clear();
    points.clear();
    currents.clear();
  };
  const bool lift = LiftsFlatFrames(model);
  for (const FrameEntry& e : d.frames()) {
    std::vector<Eigen::Vector3d> p;
    for (const RadarRecord& r : d.ReadRadar(e)) p.push_back(r.position_m);
    p = NetworkPoints(lift, p, Eigen::Isometry3d(d.rig(e.rig_id).T_world_radar));
    const Eigen::Isometry3d current = current_of(e);
    // The network was trained on frames with at least this many.
    if (train::ProjectedDetections(net, current, p) < model.sample().min_projected) continue;
    images.push_back(d.ReadImage(e));
    points.push_back(std::move(p));
    currents.push_back(current);
    if (images.size() == kChunk) flush();
  }
  flush();
  if (trusted.empty() && untrusted.empty()) {
    throw Error(data.front() + ": no frame has " + std::to_string(model.sample().min_projected) +
                " detections in the image with the given extrinsic");
  }
  c.frames_outside_trained_range = static_cast<long>(untrusted.size());
  // With no trusted frame the average of all is still reported, but never trusted.
  const std::vector<Eigen::Quaterniond>& corrections = trusted.empty() ? untrusted : trusted;
  Eigen::Quaterniond avg = AverageRotations(corrections);
  double sq[3] = {0, 0, 0};
  for (const auto& q : corrections) {
    const Eigen::Matrix3d dev = (q * avg.conjugate()).toRotationMatrix();
    const double angle = TotalAngleDeg(Eigen::Quaterniond(dev));
    c.spread_mean_deg += angle / corrections.size();
    c.spread_max_deg = std::max(c.spread_max_deg, angle);
    const TiltPanRoll a = TiltPanRollFromRotation(dev);
    sq[0] += a.tilt_deg * a.tilt_deg, sq[1] += a.pan_deg * a.pan_deg,
        sq[2] += a.roll_deg * a.roll_deg;
  }
  const double n = static_cast<double>(corrections.size());
  c.standard_error_deg = {std::sqrt(sq[0] / n / n), std::sqrt(sq[1] / n / n),
                          std::sqrt(sq[2] / n / n)};
  c.frames_used = static_cast<long>(trusted.size() + untrusted.size());
  if (o.roll_from_verticals) {
    const std::string note = LevelRadarNote(d, data.front());
    if (!note.empty()) log("calibrate: " + note);
    c.verticals_roll_deg = DriveRollFromVerticals(
        d, [&](const FrameEntry& e) { return Eigen::Matrix3d(avg * current_of(e).linear()); }, o,
        &c.verticals_frames);
    c.rolled_by_verticals = true;
    avg = Eigen::Quaterniond(RotationFromTiltPanRoll({0, 0, c.verticals_roll_deg})) * avg;
    log("calibrate: roll from the verticals of " + std::to_string(c.verticals_frames) + " of " +
        std::to_string(d.frames().size()) + " frames: " + FormatNumber(c.verticals_roll_deg) +
        " deg");
  }
  if (o.pan_from_motion) {
    c.motion_pan = refine::EstimateMotionPan(
        d, d.frames(),
        [&](const FrameEntry& e) { return Eigen::Matrix3d(avg * current_of(e).linear()); },
        o.motion_pan);
    c.motion_panned = true;
    avg = Eigen::Quaterniond(RotationFromTiltPanRoll({0, c.motion_pan.pan_deg, 0})) * avg;
    log("calibrate: " + c.motion_pan.Report());
  }
  c.correction = TiltPanRollFromRotation(avg.toRotationMatrix());
  Eigen::Isometry3d correction = Eigen::Isometry3d::Identity();
  correction.linear() = avg.toRotationMatrix();
  c.T_camera_radar = correction * c.initial;
  if (o.refine) {
    if (o.refine_from_given) c.T_camera_radar = c.initial;
    RefineCalibration(d, data.front(), o, model.sample().decalibration, &c, log);
  }
  const DecalibrationOptions& range = model.sample().decalibration;
  const TiltPanRoll implied = ImpliedDecalibration(avg.toRotationMatrix());
  auto range_text = [&] {
    return "tilt [" + FormatNumber(range.tilt_min_deg) + ", " + FormatNumber(range.tilt_max_deg) +
           "], pan [" + FormatNumber(range.pan_min_deg) + ", " + FormatNumber(range.pan_max_deg) +
           "], roll [" + FormatNumber(range.roll_min_deg) + ", " +
           FormatNumber(range.roll_max_deg) + "] deg, + " + FormatNumber(o.trust_margin_deg) +
           " deg";
  };
  if (!WithinRange(range, implied, o.trust_margin_deg) || trusted.empty()) {
    c.trusted = false;
    c.why_not_trusted = "the averaged correction undoes a decalibration of tilt " +
                        FormatNumber(implied.tilt_deg) + ", pan " + FormatNumber(implied.pan_deg) +
                        ", roll " + FormatNumber(implied.roll_deg) +
                        " deg, outside the range the model was trained on (" + range_text() + ")";
  } else if (untrusted.size() > trusted.size()) {
    c.trusted = false;
    c.why_not_trusted = std::to_string(untrusted.size()) + " of " +
                        std::to_string(untrusted.size() + trusted.size()) +
                        " frames' estimates lie outside the range the model was trained on (" +
                        range_text() + ")";
  }
  if (c.has_truth) {
    c.initial_error = RotationErrorDeg(c.initial.linear(), truth.linear());
    c.corrected_error = RotationErrorDeg(c.T_camera_radar.linear(), truth.linear());
  }
  log("calibrate: " + std::to_string(c.frames_used) + " of " + std::to_string(d.frames().size()) +
      " frames used, " + std::to_string(c.frames_outside_trained_range) +
      " of them outside the trained range");
  return c;
}

void WriteCalibration(const Calibration& c, const std::string& path, bool force,
                      ExtrinsicFormat format) {
  if (!c.trusted && !force) {
    throw Error(path + " not written: " + c.why_not_trusted +
                "; the model cannot be trusted here (--force writes it anyway)");
  }
  if (format != ExtrinsicFormat::kRadcam) {
    WriteFileAtomically(path, FormatExtrinsic(c.T_camera_radar, format, &c.camera));
    return;
  }
  CalibrationFile out{
      c.T_camera_radar.matrix(),
      c.initial.matrix(),
      Eigen::Vector3d(c.correction.tilt_deg, c.correction.pan_deg, c.correction.roll_deg),
      static_cast<double>(c.frames_used),
      c.spread_mean_deg,
      c.spread_max_deg,
      c.model,
      c.restart_pairs};
  std::string text = "# radcam calibrate: the corrected radar-to-camera extrinsic\n" + ToYaml(out);
  text +=
      "# the averaged correction's standard error, from the spread of the per-frame estimates\n";
  text += "standard_error_deg: {tilt: " + FormatNumber(c.standard_error_deg.tilt_deg) +
          ", pan: " + FormatNumber(c.standard_error_deg.pan_deg) +
          ", roll: " + FormatNumber(c.standard_error_deg.roll_deg) + "}\n";
  text += "# per-frame estimates outside the model's trained decalibration range (+ " +
          FormatNumber(c.trust_margin_deg) + " deg), left out of the average\n";
  text += "frames_outside_trained_range: " + std::to_string(c.frames_outside_trained_range) + "\n";
  text += std::string("trusted: ") + (c.trusted ? "true" : "false") + "\n";
  if (c.drive) {
    text +=
        "# a drive: every frame has its own extrinsic; T_camera_radar and initial above are the "
        "first frame's, and the correction (camera side) applies to the camera mount, so to "
        "every frame's\n";
    text += "drive: true\n";
  }
  if (c.refined) {
    text +=
        "# after the cascade, refined against the lower edges of the moving vehicles "
        "(radcam calibrate --refine): what it turned (included in the correction above), "
        "over how many frames, and the RMS distance of the detections to the edges before "
        "and after, pixels\n";
    text += "refinement_tilt_pan_roll_deg: [" + FormatNumber(c.refinement.tilt_deg) + ", " +
            FormatNumber(c.refinement.pan_deg) + ", " + FormatNumber(c.refinement.roll_deg) + "]\n";
    text += "refine_frames: " + std::to_string(c.refine_frames) + "\n";
    text += "refine_rms_px: [" + FormatNumber(c.refine_initial_rms_px) + ", " +
            FormatNumber(c.refine_final_rms_px) + "]\n";
    text +=
        "# the height above the road the detections were lowered by onto their vehicles' lower "
        "edges, metres (--refine-height: given, or estimated with the rotation)\n";
    text += "refine_road_offset_m: " + FormatNumber(c.refine_road_offset_m) + "\n";
  }

  if (c.rolled_by_verticals) {
    text +=
        "# the roll taken from the world's verticals in the images (radcam calibrate "
        "--roll-from-verticals; included in the correction above) and the frames behind it\n";
    text += "roll_from_verticals_deg: " + FormatNumber(c.verticals_roll_deg) + "\n";
    text += "roll_from_verticals_frames: " + std::to_string(c.verticals_frames) + "\n";
  }
  if (c.motion_panned) {
    text +=
        "# the pan taken from the car's motion (radcam calibrate --pan-from-motion; included in "
        "the correction above), its standard error and the pairs of frames behind it\n";
    text += "pan_from_motion_deg: " + FormatNumber(c.motion_pan.pan_deg) + "\n";
    text += "pan_from_motion_standard_error_deg: " + FormatNumber(c.motion_pan.standard_error_deg) +
            "\n";
    text += "pan_from_motion_pairs: " + std::to_string(c.motion_pan.pairs.size()) + "\n";
  }
  if (!c.trusted) text += "# not trusted: " + c.why_not_trusted + "\n";
  if (c.has_truth) {
    // Synthetic data knows the truth: say how far both extrinsics are from it.
    auto axes = [](const RotationError& e) {
      return "{tilt: " + FormatNumber(e.tilt_deg) + ", pan: " + FormatNumber(e.pan_deg) +
             ", roll: " + FormatNumber(e.roll_deg) + ", total: " + FormatNumber(e.total_deg) + "}";
    };
    text += "# absolute rotation errors against the dataset's true extrinsic, degrees\n";
    text += "error_initial_deg: " + axes(c.initial_error) + "\n";
    text += "error_corrected_deg: " + axes(c.corrected_error) + "\n";
  }
  WriteFileAtomically(path, text);
}

}  // namespace radcam::eval
