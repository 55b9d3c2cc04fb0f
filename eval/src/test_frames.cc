#include "test_frames.h"

#include <algorithm>
#include <map>
#include <thread>

#include "radcam/core/error.h"
#include "radcam/core/flat_radar.h"
#include "radcam/core/rigid.h"

namespace radcam::eval {

TiltPanRoll Signed(const Eigen::Matrix3d& estimate, const Eigen::Matrix3d& truth) {
  return TiltPanRollFromRotation(estimate * truth.transpose());
}

namespace {

// A rig whose T_world_radar is the identity has no world pose (a recording without one).
bool HasWorldPose(const Eigen::Matrix4d& T_world_radar) { return !T_world_radar.isIdentity(1e-12); }

}  // namespace

bool LiftsFlatFrames(const train::CascadeModel& model) {
  const double share = model.normalisation().flat_radar_share;
  return share >= 0 && share < 0.05;
}

std::vector<Eigen::Vector3d> NetworkPoints(bool lift, const std::vector<Eigen::Vector3d>& points,
                                           const Eigen::Isometry3d& T_world_radar) {
  constexpr double kReflectionHeightM = 0.5;  // radar::RadarOptions::reflection_height_m
  if (!lift || !AllFlat(points) || !HasWorldPose(T_world_radar.matrix())) return points;
  return OnPlane(points, T_world_radar, kReflectionHeightM);
}

std::vector<Frame> LoadFrames(const Dataset& d, const train::CascadeModel& model) {
  const bool lift = LiftsFlatFrames(model);
  std::vector<Frame> frames;
  for (const FrameEntry& e : d.frames()) {
    Frame f;
    f.id = e.id;
    const RigRecord& rig = d.rig(e.rig_id);
    f.camera = rig.camera.Model();
    f.H = ToRigidTransform(rig.T_camera_radar, "T_camera_radar");
    f.image = d.ReadImage(e);
    for (const RadarRecord& r : d.ReadRadar(e)) f.points.push_back(r.position_m);
    f.rig = e.rig_id;
    f.T_world_radar = Eigen::Isometry3d(rig.T_world_radar);
    f.net_points = NetworkPoints(lift, f.points, f.T_world_radar);
    frames.push_back(std::move(f));
  }
  return frames;
}

train::CascadeModel::Input InputOf(const Frame& f, const Eigen::Isometry3d& H_init,
                                   std::uint64_t seed) {
  return train::CascadeModel::Input{&f.image, &f.camera, H_init, &f.net_points, seed};
}

void RefuseMovingRig(const Dataset& d, const std::string& data) {
  if (d.info().moving_rig) {
    throw Error(data +
                ": --refine needs a fixed station (it compares each frame with the "
                "station's median background), and this dataset's rig moves (dataset.yaml "
                "moving_rig: true, sensors on a vehicle); leave --refine out");
  }
}

void RefuseMotionOnAStation(const Dataset& d, const std::string& data) {
  const DatasetInfo& info = d.info();
  if (!info.moving_rig && info.rigs.size() <= 1 && info.source == DatasetSource::kSynthetic) {
    throw Error(data +
                ": --pan-from-motion needs a drive (frames of a moving car); a fixed station "
                "does not move (--refine is its refinement)");
  }
}

std::vector<refine::LowerEdgeDistance> LowerEdgesOf(const std::vector<Frame>& frames,
                                                    const EvalOptions& o, const std::string& data) {
  std::vector<refine::LowerEdgeDistance> edges;
  if (!o.refine) return edges;
  std::string why;
  if (!o.refine_options.IsValid(&why)) throw Error(why);
  std::map<int, std::vector<std::size_t>> by_rig;  // frame indices
  for (std::size_t i = 0; i < frames.size(); ++i) by_rig[frames[i].rig].push_back(i);
  std::map<int, cv::Mat> background;
  for (const auto& [rig, of_rig] : by_rig) {
    const std::size_t n = std::min<std::size_t>(o.refine_options.background_frames, of_rig.size());
    std::vector<cv::Mat> images;
    for (std::size_t k = 0; k < n; ++k)
      images.push_back(frames[of_rig[k * of_rig.size() / n]].image);
    background[rig] = refine::MedianBackground(images);
  }
  edges.reserve(frames.size());
  for (const Frame& f : frames) edges.emplace_back(f.image, background[f.rig], o.refine_options);
  for (const auto& [rig, of_rig] : by_rig) {
    std::vector<const refine::LowerEdgeDistance*> e;
    for (std::size_t i : of_rig) e.push_back(&edges[i]);
    refine::CheckFixedCamera(e, o.refine_options, data + ", rig " + std::to_string(rig));
  }
  return edges;
}

refine::Admissible WithinTrainedRange(const DecalibrationOptions& trained_range,
                                      const Eigen::Isometry3d& H_init) {
  const Eigen::Matrix3d init_inverse = H_init.linear().transpose();
  return [trained_range, init_inverse](const Eigen::Isometry3d& T) {
    return WithinRange(trained_range, ImpliedDecalibration(T.linear() * init_inverse), 0);
  };
}

std::string LevelRadarNote(const Dataset& d, const std::string& data) {
  for (const RigRecord& rig : d.info().rigs) {
    if (HasWorldPose(rig.T_world_radar)) return "";
  }
  return data +
         ": no rig has a world pose (T_world_radar), so --roll-from-verticals takes the radar as "
         "level with the world; a car rolls on its road by degrees (re-import a nuScenes scene "
         "imported before 2026-12-25 to get its ego poses)";
}

void ParallelFor(std::size_t n, int threads, const std::function<void(std::size_t)>& fn) {
  const std::size_t workers = std::min<std::size_t>(
      n, threads > 0 ? threads : std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (std::size_t w = 0; w < workers; ++w)
    pool.emplace_back([&, w] {
      for (std::size_t i = w; i < n; i += workers) fn(i);
    });
  for (std::thread& t : pool) t.join();
}

namespace {

// The used samples' refinements, each frame refined alone from its start.
struct PerFrameRefinement {
  const std::vector<Frame>& frames;
  const std::vector<refine::LowerEdgeDistance>& edges;
  const std::vector<const Frame*>& used;
  std::vector<Eigen::Isometry3d> starts;
  std::vector<refine::Admissible> bounds;  // per sample: within the model's trained range
  int threads = 0;

  // Samples `which` (indices into used) at `options`' fixed height: results and summaries.
  void Run(const std::vector<std::size_t>& which, const refine::RefineOptions& options,
           std::vector<Eigen::Isometry3d>* out,
           std::vector<refine::RefineSummary>* summaries) const {
    ParallelFor(which.size(), threads, [&](std::size_t j) {
      const std::size_t i = which[j];
      const Frame& f = *used[i];
      (*out)[i] = refine::RefineRotation(
          f.camera, starts[i], {{&edges[used[i] - frames.data()], &f.points, &f.T_world_radar}},
          options, &(*summaries)[i], bounds[i]);
    });
  }

  // The reflection height of one rig's samples (refine.estimate_road_offset): one frame's few
  // detections do not separate the height from the tilt (a frame refined with both free lands
  // anywhere on that ridge), but a station's frames share their radar's height, so it is the
  // height under which the frames, each refined on its own, fit their edges best: a grid of
  // first_offset_step_m / 2 over [0, max_road_offset_m], then a quarter of that around the
  // best.
  double SharedRoadOffset(const std::vector<std::size_t>& which,
                          refine::RefineOptions options) const {
    options.estimate_road_offset = false;
    std::vector<Eigen::Isometry3d> out(used.size());
    std::vector<refine::RefineSummary> summaries(used.size());
    auto cost = [&](double height_m) {
      options.road_offset_m = height_m;
      Run(which, options, &out, &summaries);
      double sum = 0;
      for (std::size_t i : which) {
        sum += summaries[i].final_rms_px * summaries[i].final_rms_px * summaries[i].detections;
      }
      return sum;
    };
    const double max_m = options.max_road_offset_m, step_m = options.first_offset_step_m / 2;
    double best_m = 0, best = cost(0);
    for (double grid_m = step_m; grid_m <= max_m + 1e-9; grid_m += step_m) {
      const double h = std::min(grid_m, max_m);
      const double c = cost(h);
      if (c < best) best = c, best_m = h;
    }
    const double centre_m = best_m;
    for (int k : {-3, -2, -1, 1, 2, 3}) {
      const double h = centre_m + k * step_m / 4;
      if (h < 0 || h > max_m) continue;
      const double c = cost(h);
      if (c < best) best = c, best_m = h;
    }
    return best_m;
  }
};

// Each sample's fine estimate turned about the optical axis until the radar's world up lands on
// its image's verticals, then by the pan its frame's pair of frames asks of it; each turn only
// where the trust check would not flag the estimate it makes (one pair of frames can be off by
// tens of degrees at night, a frame's few verticals by degrees).
std::vector<Eigen::Isometry3d> TurnByDrive(
    const std::vector<Frame>& frames, const SampleGeometry& geometry,
    const std::vector<const Frame*>& used, const std::vector<train::CascadeModel::Input>& inputs,
    const std::vector<train::CascadeModel::Estimate>& estimates, RefineRms* rms) {
  std::vector<Eigen::Isometry3d> out(used.size());
  long kept = 0, rolled = 0;
  for (std::size_t i = 0; i < used.size(); ++i) {
    out[i] = estimates[i].H_fine;
    const std::size_t k = static_cast<std::size_t>(used[i] - frames.data());
    auto take = [&](const TiltPanRoll& angles) {
      Eigen::Isometry3d turn = Eigen::Isometry3d::Identity();
      turn.linear() = RotationFromTiltPanRoll(angles);
      const Eigen::Isometry3d turned = turn * out[i];
      const TiltPanRoll implied =
          ImpliedDecalibration(turned.linear() * inputs[i].H_init.linear().transpose());
      if (!WithinRange(geometry.trained_range, implied, geometry.trust_margin_deg)) return false;
      out[i] = turned;
      return true;
    };
    if (!geometry.verticals.empty() && geometry.verticals[k]) {
      const Eigen::Vector3d up_radar =
          used[i]->T_world_radar.linear().transpose() * Eigen::Vector3d::UnitZ();
      rolled += take(
          {0, 0,
           refine::RollToVerticals(out[i].linear(), up_radar, geometry.verticals[k]->up_camera)});
    }
    if (geometry.motion) {
      const refine::PairMotion* pair = geometry.motion->NearFrame(k);
      if (pair) kept += take({0, pair->PanDeg(out[i].linear()), 0});
    }
  }
  if (rms) {
    *rms = {std::vector<double>(used.size(), 0.0),
            std::vector<double>(used.size(), 0.0),
            geometry.motion ? kept : rolled,
            {},
            rolled};
  }
  return out;
}

}  // namespace

SampleGeometry GeometryOf(const Dataset& d, const std::vector<Frame>& frames, const EvalOptions& o,
                          const std::string& data) {
  SampleGeometry g;
  if (o.refine && (o.pan_from_motion || o.roll_from_verticals)) {
    throw Error(data + ": --refine and --" +
                (o.pan_from_motion ? "pan-from-motion" : "roll-from-verticals") +
                " are one refinement each, for a fixed station and for a drive; give one");
  }
  if (o.roll_from_verticals) {
    std::string why;
    if (!o.verticals.IsValid(&why)) throw Error(why);
    g.verticals.resize(frames.size());
    ParallelFor(frames.size(), o.threads, [&](std::size_t k) {
      g.verticals[k] = refine::MeasureVerticals(frames[k].image, frames[k].camera, o.verticals, k);
    });
  }
  if (o.pan_from_motion) {
    RefuseMotionOnAStation(d, data);
    g.motion = refine::MeasureDriveMotion(d, d.frames(), o.motion_pan);
  }
  g.edges = LowerEdgesOf(frames, o, data);  // empty without --refine
  return g;
}

std::vector<Eigen::Isometry3d> Refine(const std::vector<Frame>& frames,
                                      const SampleGeometry& geometry,
                                      const std::vector<const Frame*>& used,
                                      const std::vector<train::CascadeModel::Input>& inputs,
                                      const std::vector<train::CascadeModel::Estimate>& estimates,
                                      const EvalOptions& o, RefineRms* rms) {
  if (geometry.motion || !geometry.verticals.empty()) {
    return TurnByDrive(frames, geometry, used, inputs, estimates, rms);
  }
  const std::vector<refine::LowerEdgeDistance>& edges = geometry.edges;
  if (edges.empty()) return {};
  PerFrameRefinement job{frames,
                         edges,
                         used,
                         std::vector<Eigen::Isometry3d>(used.size()),
                         std::vector<refine::Admissible>(used.size()),
                         o.threads};
  for (std::size_t i = 0; i < used.size(); ++i) {
    job.starts[i] = o.refine_from_initial ? inputs[i].H_init : estimates[i].H_fine;
    job.bounds[i] = WithinTrainedRange(geometry.trained_range, inputs[i].H_init);
  }
  std::map<int, std::vector<std::size_t>> by_rig;
  for (std::size_t i = 0; i < used.size(); ++i) by_rig[used[i]->rig].push_back(i);
  std::vector<Eigen::Isometry3d> out(used.size());
  std::vector<refine::RefineSummary> summaries(used.size());
  std::map<int, double> offsets_m;
  for (const auto& [rig, which] : by_rig) {
    refine::RefineOptions options = o.refine_options;
    if (options.estimate_road_offset) {
      options.road_offset_m = job.SharedRoadOffset(which, options);
      options.estimate_road_offset = false;
    }
    offsets_m[rig] = options.road_offset_m;
    job.Run(which, options, &out, &summaries);
  }
  std::vector<double> final_rms(used.size()), start_rms(used.size());
  long kept = 0;
  for (std::size_t i = 0; i < used.size(); ++i) {
    final_rms[i] = summaries[i].final_rms_px;
    start_rms[i] = summaries[i].initial_rms_px;
    if (o.refine_accept_ratio > 0 &&
        !(summaries[i].final_rms_px < o.refine_accept_ratio * summaries[i].initial_rms_px)) {
      out[i] = job.starts[i];  // the fit did not improve enough to trust this frame's edges
    } else {
      ++kept;
    }
  }
  if (rms) *rms = {std::move(start_rms), std::move(final_rms), kept, std::move(offsets_m)};
  return out;
}

}  // namespace radcam::eval
