#include "test_frames.h"

#include <algorithm>
#include <thread>

#include "radcam/core/error.h"
#include "radcam/core/rigid.h"

namespace radcam::eval {

TiltPanRoll Signed(const Eigen::Matrix3d& estimate, const Eigen::Matrix3d& truth) {
  return TiltPanRollFromRotation(estimate * truth.transpose());
}

std::vector<Frame> LoadFrames(const Dataset& d) {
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
    frames.push_back(std::move(f));
  }
  return frames;
}

train::CascadeModel::Input InputOf(const Frame& f, const Eigen::Isometry3d& H_init,
                                   std::uint64_t seed) {
  return train::CascadeModel::Input{&f.image, &f.camera, H_init, &f.points, seed};
}

void RefuseMovingRig(const Dataset& d, const std::string& data) {
  if (d.info().moving_rig) {
    throw Error(data +
                ": --refine needs a fixed station (it compares each frame with the "
                "station's median background), and this dataset's rig moves (dataset.yaml "
                "moving_rig: true, sensors on a vehicle); leave --refine out");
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

std::vector<Eigen::Isometry3d> Refine(const std::vector<Frame>& frames,
                                      const std::vector<refine::LowerEdgeDistance>& edges,
                                      const std::vector<const Frame*>& used,
                                      const std::vector<train::CascadeModel::Input>& inputs,
                                      const std::vector<train::CascadeModel::Estimate>& estimates,
                                      const EvalOptions& o, RefineRms* rms) {
  if (edges.empty()) return {};
  std::vector<Eigen::Isometry3d> out(used.size());
  std::vector<double> final_rms(used.size()), start_rms(used.size());
  std::vector<char> kept(used.size(), 1);
  ParallelFor(used.size(), o.threads, [&](std::size_t i) {
    const Frame& f = *used[i];
    refine::RefineSummary summary;
    const Eigen::Isometry3d& start = o.refine_from_initial ? inputs[i].H_init : estimates[i].H_fine;
    out[i] = refine::RefineRotation(
        f.camera, start, {{&edges[used[i] - frames.data()], &f.points, &f.T_world_radar}},
        o.refine_options, &summary);
    final_rms[i] = summary.final_rms_px;
    start_rms[i] = summary.initial_rms_px;
    if (o.refine_accept_ratio > 0 &&
        !(summary.final_rms_px < o.refine_accept_ratio * summary.initial_rms_px)) {
      out[i] = start;  // the fit did not improve enough to trust this frame's edges
      kept[i] = 0;
    }
  });
  if (rms) {
    *rms = {std::move(start_rms), std::move(final_rms),
            static_cast<long>(std::count(kept.begin(), kept.end(), 1))};
  }
  return out;
}

}  // namespace radcam::eval
