#include "radcam/eval/evaluate.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include <opencv2/imgproc.hpp>

#include "radcam/core/dataset.h"
#include "radcam/core/decalibration.h"
#include "radcam/core/error.h"
#include "radcam/core/format.h"
#include "radcam/core/projection.h"
#include "radcam/core/rigid.h"
#include "radcam/train/model.h"
#include "statistics.h"
#include "test_frames.h"

namespace radcam::eval {

const std::vector<std::pair<EvalStage, std::string_view>>& EnumNames(EvalStage) {
  static const std::vector<std::pair<EvalStage, std::string_view>> names = {
      {EvalStage::kInitial, "initial"},
      {EvalStage::kCoarse, "coarse"},
      {EvalStage::kFine, "fine"},
      {EvalStage::kRefined, "refined"}};
  return names;
}

const std::vector<std::pair<Protocol, std::string_view>>& EnumNames(Protocol) {
  static const std::vector<std::pair<Protocol, std::string_view>> names = {
      {Protocol::kRandom, "random"},
      {Protocol::kStatic, "static"},
      {Protocol::kTemporal, "temporal"}};
  return names;
}

namespace {

using S = EvalStage;

// One sample as the paper's Fig. 5 shows it: initial | coarse | fine, each with the detections
// through the true extrinsic in blue and through that stage's in yellow.
cv::Mat Overlay(const Frame& f, const Eigen::Isometry3d& H_init, const Eigen::Isometry3d& H_coarse,
                const Eigen::Isometry3d& H_fine) {
  std::vector<cv::Mat> panels;
  const int r = std::max(2, f.image.cols / 160);
  for (const auto& [name, H] :
       {std::pair{"initial", H_init}, std::pair{"coarse", H_coarse}, std::pair{"fine", H_fine}}) {
    cv::Mat p = f.image.clone();
    for (const Eigen::Vector3d& x : f.net_points) {
      const Projection truth = ProjectPoint(f.camera, f.H, x), est = ProjectPoint(f.camera, H, x);
      if (truth.in_image)
        cv::circle(p, {int(std::lround(truth.uv.x())), int(std::lround(truth.uv.y()))}, r,
                   cv::Scalar(255, 90, 0), cv::FILLED);
      if (est.in_image)
        cv::circle(p, {int(std::lround(est.uv.x())), int(std::lround(est.uv.y()))}, r,
                   cv::Scalar(0, 220, 255), cv::FILLED);
    }
    cv::putText(p, name, {6, 16}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1,
                cv::LINE_AA);
    panels.push_back(p);
  }
  cv::Mat row;
  cv::hconcat(panels, row);
  return row;
}

// Random protocol: one fresh decalibration per sample, drawn with the paper's filter.
void RunRandom(const train::CascadeModel& model, const std::vector<Frame>& frames,
               const SampleGeometry& geometry, const EvalOptions& o, Report* rep) {
  const train::SampleBuilder builder(model.sample());
  std::vector<const Frame*> used;
  std::vector<int> projected;
  std::vector<train::CascadeModel::Input> inputs;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const Frame& f = frames[i];
    const std::uint64_t seed = DeriveSeed(o.seed, Stream::kEvalSamples, i);
    Rng rng(seed);
    const auto s = builder.Build(cv::Mat(), f.camera, f.H, f.net_points, rng);
    if (!s) continue;
    used.push_back(&f);
    projected.push_back(s->projected);
    inputs.push_back(InputOf(f, Decalibrate(s->decalibration, f.H), seed));
  }
  const auto estimates = model.RunBatch(inputs);
  RefineRms rms;
  const std::vector<Eigen::Isometry3d> refined =
      Refine(frames, geometry, used, inputs, estimates, o, &rms);
  rep->sample_refine_initial_rms_px = std::move(rms.initial_px);
  rep->sample_refine_rms_px = std::move(rms.final_px);
  rep->refinements_kept = rms.kept;
  rep->rolled_by_verticals = rms.rolled;
  for (const auto& [rig, height_m] : rms.road_offset_m)
    rep->refine_road_offsets_m.push_back(height_m);
  auto record = [&](EvalStage stage, const Eigen::Matrix3d& est, const Eigen::Matrix3d& truth) {
    rep->errors[stage].push_back(RotationErrorDeg(est, truth));
    rep->signed_errors[stage].push_back(Signed(est, truth));
  };
  for (std::size_t i = 0; i < used.size(); ++i) {
    const Frame& f = *used[i];
    const Eigen::Isometry3d& H_init = inputs[i].H_init;
    const auto& e = estimates[i];
    if (rep->overlays.size() < 3) rep->overlays.push_back(Overlay(f, H_init, e.H_coarse, e.H_fine));
    record(S::kInitial, H_init.linear(), f.H.linear());
    record(S::kCoarse, e.H_coarse.linear(), f.H.linear());
    record(S::kFine, e.H_fine.linear(), f.H.linear());
    if (!refined.empty()) record(S::kRefined, refined[i].linear(), f.H.linear());
    rep->untrusted_samples += !e.within_trained_range;
    rep->sample_frames.push_back(f.id);
    rep->sample_rigs.push_back(f.rig);
    rep->sample_trusted.push_back(e.within_trained_range);
    rep->sample_detections.push_back(projected[i]);
    ++rep->samples;
  }
}

// Temporal protocol, one decalibration: average the corrections of consecutive frames of one rig
// and apply the average to H_init. Like the static stages, a window length's error is the mean
// over that decalibration's windows, so window 1 reproduces the static fine error.
void AddTemporalWindows(const std::vector<std::pair<int, Eigen::Quaterniond>>& corrections,
                        const Decalibration& dec, const std::vector<int>& lengths,
                        std::map<int, std::vector<RotationError>>* window_errors) {
  for (int w : lengths) {
    std::vector<RotationError> windows;
    for (std::size_t start = 0; start + w <= corrections.size(); start += w) {
      if (corrections[start].first != corrections[start + w - 1].first) continue;
      std::vector<Eigen::Quaterniond> window;
      for (int j = 0; j < w; ++j) window.push_back(corrections[start + j].second);
      const Eigen::Quaterniond avg = AverageRotations(window);
      // avg should undo R_dec: the residual error is avg * R_dec.
      const Eigen::Matrix3d residual = avg.toRotationMatrix() * RotationFromTiltPanRoll(dec.angles);
      windows.push_back(RotationErrorDeg(residual, Eigen::Matrix3d::Identity()));
    }
    if (!windows.empty()) (*window_errors)[w].push_back(Mean(windows));
  }
}

// Static (and temporal) protocol: each decalibration applied to every sample that keeps the
// paper's detections; its error is the mean over its samples (the paper), per axis.
void RunStatic(const train::CascadeModel& model, const std::vector<Frame>& frames,
               const SampleGeometry& geometry, const EvalOptions& o, Report* rep,
               const std::function<void(const std::string&)>& log) {
  const train::SampleOptions& so = model.sample();
  DecalibrationSampler sampler(so.decalibration,
                               DeriveSeed(o.seed, Stream::kEvalDecalibrations, 0));
  std::map<int, std::vector<RotationError>> window_errors;
  for (int k = 0; k < o.decalibrations; ++k) {
    const Decalibration dec = sampler.Sample();
    PerStage<std::vector<RotationError>> per;
    PerStage<std::vector<TiltPanRoll>> per_signed;
    std::vector<std::pair<int, Eigen::Quaterniond>> corrections;  // (rig, total correction)
    std::vector<const Frame*> used;
    std::vector<train::CascadeModel::Input> inputs;
    const std::uint64_t restart_seeds = DeriveSeed(o.seed, Stream::kEvalDecalibrations, 1 + k);
    for (std::size_t i = 0; i < frames.size(); ++i) {
      const Frame& f = frames[i];
      const Eigen::Isometry3d H_init = Decalibrate(dec, f.H);
      const CameraModel net = f.camera.Rescaled(so.width_px, so.height_px);
      if (train::ProjectedDetections(net, H_init, f.net_points) < so.min_projected) continue;
      used.push_back(&f);
      inputs.push_back(InputOf(f, H_init, Rng::DeriveSeed(restart_seeds, i)));
    }
    const auto estimates = model.RunBatch(inputs);
    const std::vector<Eigen::Isometry3d> refined =
        Refine(frames, geometry, used, inputs, estimates, o);
    for (std::size_t i = 0; i < used.size(); ++i) {
      const Frame& f = *used[i];
      const Eigen::Isometry3d& H_init = inputs[i].H_init;
      const auto& e = estimates[i];
      if (!refined.empty()) {
        per[S::kRefined].push_back(RotationErrorDeg(refined[i].linear(), f.H.linear()));
        per_signed[S::kRefined].push_back(Signed(refined[i].linear(), f.H.linear()));
      }
      per[S::kInitial].push_back(RotationErrorDeg(H_init.linear(), f.H.linear()));
      per[S::kCoarse].push_back(RotationErrorDeg(e.H_coarse.linear(), f.H.linear()));
      per[S::kFine].push_back(RotationErrorDeg(e.H_fine.linear(), f.H.linear()));
      per_signed[S::kInitial].push_back(Signed(H_init.linear(), f.H.linear()));
      per_signed[S::kCoarse].push_back(Signed(e.H_coarse.linear(), f.H.linear()));
      per_signed[S::kFine].push_back(Signed(e.H_fine.linear(), f.H.linear()));
      corrections.emplace_back(f.rig,
                               Eigen::Quaterniond(e.H_fine.linear() * H_init.linear().transpose()));
      rep->untrusted_samples += !e.within_trained_range;
      ++rep->samples;
    }
    if (per[S::kInitial].empty()) continue;
    for (EvalStage stage : kEvalStages) {
      if (per[stage].empty()) continue;  // the refinement, when off
      rep->errors[stage].push_back(Mean(per[stage]));
      rep->signed_errors[stage].push_back(MeanOf(per_signed[stage]));
    }
    rep->decalibrations.push_back(dec.angles);
    rep->decalibration_samples.push_back(static_cast<long>(used.size()));
    if (o.protocol == Protocol::kTemporal)
      AddTemporalWindows(corrections, dec, o.windows, &window_errors);
    log("decalibration " + std::to_string(k + 1) + "/" + std::to_string(o.decalibrations) +
        ": fine total " + FormatNumber(rep->errors[S::kFine].back().total_deg) + " deg over " +
        std::to_string(per[S::kFine].size()) + " samples");
  }
  for (const auto& [w, errs] : window_errors) rep->temporal.emplace_back(w, Summarise(errs));
}

// The fine stage's bias and mean absolute error over some of the samples (indices).
std::pair<TiltPanRoll, RotationError> FineErrorsOf(const Report& rep,
                                                   const std::vector<std::size_t>& samples) {
  std::vector<TiltPanRoll> signed_fine;
  std::vector<RotationError> fine;
  for (std::size_t i : samples) {
    signed_fine.push_back(rep.signed_errors[S::kFine][i]);
    fine.push_back(rep.errors[S::kFine][i]);
  }
  return {MeanOf(signed_fine), Mean(fine)};
}

// The fine errors by fifths of the samples ordered by detections in the image, and the line of
// the signed error on the count.
void SummariseDetections(Report* rep) {
  const std::vector<int>& n = rep->sample_detections;
  if (n.size() < 25) return;
  std::vector<std::size_t> order(n.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return n[a] < n[b]; });
  std::size_t begin = 0;
  for (int k = 1; k <= 5 && begin < order.size(); ++k) {
    std::size_t end = k == 5 ? order.size() : order.size() * k / 5;
    while (end < order.size() && end > begin && n[order[end]] == n[order[end - 1]]) ++end;
    if (end <= begin) continue;
    DetectionBin bin;
    bin.min_detections = n[order[begin]];
    bin.max_detections = n[order[end - 1]];
    bin.samples = static_cast<long>(end - begin);
    std::tie(bin.bias, bin.mean) =
        FineErrorsOf(*rep, std::vector<std::size_t>(order.begin() + begin, order.begin() + end));
    rep->by_detections.push_back(bin);
    begin = end;
  }
  const std::vector<double> counts(n.begin(), n.end());
  for (double TiltPanRoll::*axis : kAxes) {
    const LineFit f = FitLine(counts, AxisOf(rep->signed_errors[S::kFine], axis));
    rep->detections_slope.*axis = f.slope;
    rep->detections_r.*axis = f.r;
  }
}

// Per-station errors and, over five or more stations, the drawn values their bias follows.
void SummariseStations(const Dataset& d, Report* rep) {
  std::map<int, std::vector<std::size_t>> by_rig;
  for (std::size_t i = 0; i < rep->sample_rigs.size(); ++i)
    by_rig[rep->sample_rigs[i]].push_back(i);
  if (by_rig.size() < 2) return;
  for (const auto& [rig, samples] : by_rig) {
    StationErrors st;
    st.rig = rig;
    st.samples = static_cast<long>(samples.size());
    for (std::size_t i : samples)
      st.initial_total_deg += rep->errors[S::kInitial][i].total_deg / samples.size();
    std::tie(st.bias, st.mean) = FineErrorsOf(*rep, samples);
    st.drawn = d.rig(rig).drawn;
    rep->stations.push_back(std::move(st));
  }
  if (rep->stations.size() < 5) return;
  // Every drawn value that is a number at each station and not the same at all of them.
  std::map<std::string, std::vector<double>> values;
  for (const StationErrors& st : rep->stations) {
    for (const DrawnValue& v : st.drawn) {
      char* end = nullptr;
      const double x = std::strtod(v.value.c_str(), &end);
      if (end != v.value.c_str() && *end == '\0' && std::isfinite(x)) values[v.path].push_back(x);
    }
  }
  std::vector<TiltPanRoll> biases;
  for (const StationErrors& st : rep->stations) biases.push_back(st.bias);
  for (const auto& [path, xs] : values) {
    if (xs.size() != rep->stations.size()) continue;
    BiasCorrelation c;
    c.path = path;
    bool varies = true;
    for (double TiltPanRoll::*axis : kAxes) {
      const LineFit f = FitLine(xs, AxisOf(biases, axis));
      varies = f.x_varies;
      c.slope.*axis = f.slope;
      c.r.*axis = f.r;
    }
    if (varies) rep->bias_correlations.push_back(c);
  }
  const auto strength = [](const BiasCorrelation& c) {
    return std::max(std::abs(c.r.tilt_deg), std::abs(c.r.pan_deg));
  };
  std::stable_sort(rep->bias_correlations.begin(), rep->bias_correlations.end(),
                   [&](const auto& a, const auto& b) { return strength(a) > strength(b); });
}

}  // namespace

Report Evaluate(const std::vector<std::string>& data, const std::string& model_dir,
                const EvalOptions& o, const std::function<void(const std::string&)>& log) {
  if (o.decalibrations < 1)
    throw Error("--decalibrations must be >= 1, got " + std::to_string(o.decalibrations));
  train::CascadeModel model = train::CascadeModel::Load(model_dir, o.threads);
  model.set_trust_margin_deg(o.trust_margin_deg);
  model.set_restart_pairs(o.restart_pairs);
  const Dataset d = Dataset::Open(data);
  if (d.frames().empty()) throw Error(data.front() + ": no frames to evaluate");
  if (o.refine) RefuseMovingRig(d, data.front());  // before the frames are read
  const std::vector<Frame> frames = LoadFrames(d, model);
  Report rep;
  rep.protocol = o.protocol;
  rep.dataset = data.front();
  rep.model = model_dir;
  rep.fine_stages = model.fine_stages();
  rep.frames = static_cast<long>(frames.size());
  rep.trust_margin_deg = model.trust_margin_deg();
  rep.restart_pairs = model.restart_pairs();
  rep.refined = o.refine || o.pan_from_motion || o.roll_from_verticals;
  rep.refined_by_motion = o.pan_from_motion;
  rep.refined_by_verticals = o.roll_from_verticals;
  rep.refine_options = o.refine_options;
  rep.refined_from_initial = o.refine && o.refine_from_initial;
  rep.refine_accept_ratio = o.refine ? o.refine_accept_ratio : 0;
  if (o.roll_from_verticals) {
    const std::string note = LevelRadarNote(d, data.front());
    if (!note.empty()) log("eval: " + note);
  }
  SampleGeometry geometry = GeometryOf(d, frames, o, data.front());
  geometry.trained_range = model.sample().decalibration;
  geometry.trust_margin_deg = model.trust_margin_deg();
  if (geometry.motion) rep.motion_left_out = geometry.motion->left_out;
  if (o.protocol == Protocol::kRandom) {
    RunRandom(model, frames, geometry, o, &rep);
    SummariseStations(d, &rep);
    SummariseDetections(&rep);
  } else {
    RunStatic(model, frames, geometry, o, &rep, log);
  }
  if (rep.samples == 0) {
    throw Error(data.front() + ": no sample keeps " + std::to_string(model.sample().min_projected) +
                " detections in the image under any decalibration tried");
  }
  for (EvalStage stage : kEvalStages) {
    if (rep.errors[stage].empty()) continue;  // the refinement, when off
    rep.stages[stage] = Summarise(rep.errors[stage]);
    const SignedErrorSummary signed_summary =
        SummariseSigned(rep.signed_errors[S::kInitial], rep.signed_errors[stage]);
    rep.bias[stage] = signed_summary.bias;
    rep.residual_slope[stage] = signed_summary.residual_slope;
  }
  return rep;
}

}  // namespace radcam::eval
