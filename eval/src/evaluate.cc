#include "radcam/eval/evaluate.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>
#include <thread>
#include <tuple>
#include <utility>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "radcam/core/config.h"
#include "radcam/core/csv.h"
#include "radcam/core/dataset.h"
#include "radcam/core/decalibration.h"
#include "radcam/core/error.h"
#include "radcam/core/format.h"
#include "radcam/core/projection.h"
#include "radcam/core/rigid.h"
#include "radcam/train/model.h"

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

namespace fs = std::filesystem;
using S = EvalStage;

struct Frame {
  std::string id;
  cv::Mat image;
  CameraModel camera;
  Eigen::Isometry3d H;
  std::vector<Eigen::Vector3d> points;
  int rig = 0;
};

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(v.size() - 1, lo + 1);
  return v[lo] + (pos - lo) * (v[hi] - v[lo]);
}

RotationError Mean(const std::vector<RotationError>& e) {
  RotationError m;
  for (const auto& x : e)
    m.tilt_deg += x.tilt_deg, m.pan_deg += x.pan_deg, m.roll_deg += x.roll_deg,
        m.total_deg += x.total_deg;
  const double n = std::max<std::size_t>(1, e.size());
  m.tilt_deg /= n, m.pan_deg /= n, m.roll_deg /= n, m.total_deg /= n;
  return m;
}

TiltPanRoll Signed(const Eigen::Matrix3d& estimate, const Eigen::Matrix3d& truth) {
  return TiltPanRollFromRotation(estimate * truth.transpose());
}

// One sample as the paper's Fig. 5 shows it: initial | coarse | fine, each with the detections
// through the true extrinsic in blue and through that stage's in yellow.
cv::Mat Overlay(const Frame& f, const Eigen::Isometry3d& H_init, const Eigen::Isometry3d& H_coarse,
                const Eigen::Isometry3d& H_fine) {
  std::vector<cv::Mat> panels;
  const int r = std::max(2, f.image.cols / 160);
  for (const auto& [name, H] :
       {std::pair{"initial", H_init}, std::pair{"coarse", H_coarse}, std::pair{"fine", H_fine}}) {
    cv::Mat p = f.image.clone();
    for (const Eigen::Vector3d& x : f.points) {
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

}  // namespace

Summary Summarise(const std::vector<RotationError>& errors) {
  Summary s;
  s.count = static_cast<long>(errors.size());
  s.mean = Mean(errors);
  for (const auto& [q, out] : {std::pair{0.5, &s.median}, std::pair{0.95, &s.p95}}) {
    std::vector<double> t, p, r, a;
    for (const auto& e : errors)
      t.push_back(e.tilt_deg), p.push_back(e.pan_deg), r.push_back(e.roll_deg),
          a.push_back(e.total_deg);
    out->tilt_deg = Quantile(t, q);
    out->pan_deg = Quantile(p, q);
    out->roll_deg = Quantile(r, q);
    out->total_deg = Quantile(a, q);
  }
  return s;
}

namespace {

TiltPanRoll MeanOf(const std::vector<TiltPanRoll>& v) {
  TiltPanRoll m;
  for (const TiltPanRoll& x : v)
    m.tilt_deg += x.tilt_deg, m.pan_deg += x.pan_deg, m.roll_deg += x.roll_deg;
  const double n = std::max<std::size_t>(1, v.size());
  m.tilt_deg /= n, m.pan_deg /= n, m.roll_deg /= n;
  return m;
}

constexpr double TiltPanRoll::*kAxes[] = {&TiltPanRoll::tilt_deg, &TiltPanRoll::pan_deg,
                                          &TiltPanRoll::roll_deg};

std::vector<double> AxisOf(const std::vector<TiltPanRoll>& v, double TiltPanRoll::*axis) {
  std::vector<double> out;
  for (const TiltPanRoll& x : v) out.push_back(x.*axis);
  return out;
}

// Least-squares line of y on x: slope and Pearson's r, both 0 where x does not vary.
struct LineFit {
  bool x_varies = false;
  double slope = 0, r = 0;
};
LineFit FitLine(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = std::min(x.size(), y.size());
  LineFit f;
  if (n == 0) return f;
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) mx += x[i] / n, my += y[i] / n;
  double sxx = 0, sxy = 0, syy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
    syy += (y[i] - my) * (y[i] - my);
  }
  f.x_varies = sxx > 1e-12 * (1 + mx * mx);
  if (!f.x_varies) return f;
  f.slope = sxy / sxx;
  f.r = syy > 0 ? sxy / std::sqrt(sxx * syy) : 0;
  return f;
}

}  // namespace

SignedErrorSummary SummariseSigned(const std::vector<TiltPanRoll>& initial,
                                   const std::vector<TiltPanRoll>& stage) {
  SignedErrorSummary s;
  s.bias = MeanOf(stage);
  for (double TiltPanRoll::*axis : kAxes)
    s.residual_slope.*axis = FitLine(AxisOf(initial, axis), AxisOf(stage, axis)).slope;
  return s;
}

namespace {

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
    frames.push_back(std::move(f));
  }
  return frames;
}

train::CascadeModel::Input InputOf(const Frame& f, const Eigen::Isometry3d& H_init,
                                   std::uint64_t seed) {
  return train::CascadeModel::Input{&f.image, &f.camera, H_init, &f.points, seed};
}

// The refinement needs a fixed station: its background is the median of the station's frames.
void RefuseMovingRig(const Dataset& d, const std::string& data) {
  if (d.info().moving_rig) {
    throw Error(data +
                ": --refine needs a fixed station (it compares each frame with the "
                "station's median background), and this dataset's rig moves (dataset.yaml "
                "moving_rig: true, sensors on a vehicle); leave --refine out");
  }
}

// The refinement's view of a test set (EvalOptions::refine): per frame, the distance to the
// lower edges of what moves in it, against its station's median background (up to
// background_frames of the station's frames, spread over them). Empty when it is off.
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

// fn(i) for i in [0, n), on `threads` threads (0: every core); fn must be safe to run at once.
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

// The cascade's fine estimate of each sample (`used`: the samples' frames, elements of
// `frames`), refined in its frame; empty when the refinement is off (no edges). *rms (if given)
// gets each one's final RMS distance to the lower edges, pixels.
std::vector<Eigen::Isometry3d> Refine(const std::vector<Frame>& frames,
                                      const std::vector<refine::LowerEdgeDistance>& edges,
                                      const std::vector<const Frame*>& used,
                                      const std::vector<train::CascadeModel::Input>& inputs,
                                      const std::vector<train::CascadeModel::Estimate>& estimates,
                                      const EvalOptions& o, std::vector<double>* rms = nullptr) {
  if (edges.empty()) return {};
  std::vector<Eigen::Isometry3d> out(used.size());
  std::vector<double> final_rms(used.size());
  ParallelFor(used.size(), o.threads, [&](std::size_t i) {
    const Frame& f = *used[i];
    refine::RefineSummary summary;
    const Eigen::Isometry3d& start = o.refine_from_initial ? inputs[i].H_init : estimates[i].H_fine;
    out[i] = refine::RefineRotation(f.camera, start, {{&edges[used[i] - frames.data()], &f.points}},
                                    o.refine_options, &summary);
    final_rms[i] = summary.final_rms_px;
  });
  if (rms) *rms = std::move(final_rms);
  return out;
}

// Random protocol: one fresh decalibration per sample, drawn with the paper's filter.
void RunRandom(const train::CascadeModel& model, const std::vector<Frame>& frames,
               const std::vector<refine::LowerEdgeDistance>& edges, const EvalOptions& o,
               Report* rep) {
  const train::SampleBuilder builder(model.sample());
  std::vector<const Frame*> used;
  std::vector<int> projected;
  std::vector<train::CascadeModel::Input> inputs;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const Frame& f = frames[i];
    const std::uint64_t seed = DeriveSeed(o.seed, Stream::kEvalSamples, i);
    Rng rng(seed);
    const auto s = builder.Build(cv::Mat(), f.camera, f.H, f.points, rng);
    if (!s) continue;
    used.push_back(&f);
    projected.push_back(s->projected);
    inputs.push_back(InputOf(f, Decalibrate(s->decalibration, f.H), seed));
  }
  const auto estimates = model.RunBatch(inputs);
  const std::vector<Eigen::Isometry3d> refined =
      Refine(frames, edges, used, inputs, estimates, o, &rep->sample_refine_rms_px);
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
               const std::vector<refine::LowerEdgeDistance>& edges, const EvalOptions& o,
               Report* rep, const std::function<void(const std::string&)>& log) {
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
      if (train::ProjectedDetections(net, H_init, f.points) < so.min_projected) continue;
      used.push_back(&f);
      inputs.push_back(InputOf(f, H_init, Rng::DeriveSeed(restart_seeds, i)));
    }
    const auto estimates = model.RunBatch(inputs);
    const std::vector<Eigen::Isometry3d> refined =
        Refine(frames, edges, used, inputs, estimates, o);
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
  if (o.refine) RefuseMovingRig(d, data.front());
  const std::vector<Frame> frames = LoadFrames(d);
  Report rep;
  rep.protocol = o.protocol;
  rep.dataset = data.front();
  rep.model = model_dir;
  rep.fine_stages = model.fine_stages();
  rep.frames = static_cast<long>(frames.size());
  rep.trust_margin_deg = model.trust_margin_deg();
  rep.restart_pairs = model.restart_pairs();
  rep.refined = o.refine;
  rep.refine_options = o.refine_options;
  rep.refined_from_initial = o.refine && o.refine_from_initial;
  const std::vector<refine::LowerEdgeDistance> edges = LowerEdgesOf(frames, o, data.front());
  if (o.protocol == Protocol::kRandom) {
    RunRandom(model, frames, edges, o, &rep);
    SummariseStations(d, &rep);
    SummariseDetections(&rep);
  } else {
    RunStatic(model, frames, edges, o, &rep, log);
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

namespace {

nlohmann::json Json(const RotationError& e) {
  return {{"tilt", e.tilt_deg}, {"pan", e.pan_deg}, {"roll", e.roll_deg}, {"total", e.total_deg}};
}

nlohmann::json Json(const TiltPanRoll& e) {
  return {{"tilt", e.tilt_deg}, {"pan", e.pan_deg}, {"roll", e.roll_deg}};
}

void WritePng(const cv::Mat& img, const fs::path& path) {
  std::vector<uchar> png;
  cv::imencode(".png", img, png);
  WriteFileAtomically(path.string(), std::string(png.begin(), png.end()));
}

// Three panels (tilt, pan, roll) of two overlaid histograms: before (grey) and after (blue).
void HistogramPanels(const std::vector<double> before[3], const std::vector<double> after[3],
                     const double lo[3], const double hi[3], const std::string& caption,
                     const fs::path& path) {
  const int panel_w = 300, panel_h = 200, pad = 30, bins = 48;
  cv::Mat img(panel_h + 2 * pad, 3 * panel_w, CV_8UC3, cv::Scalar(255, 255, 255));
  const char* axes[] = {"tilt", "pan", "roll"};
  for (int a = 0; a < 3; ++a) {
    std::vector<int> counts[2] = {std::vector<int>(bins), std::vector<int>(bins)};
    int peak = 1;
    for (int s = 0; s < 2; ++s) {
      for (double v : (s == 0 ? before : after)[a]) {
        const int b = static_cast<int>((v - lo[a]) / (hi[a] - lo[a]) * bins);
        if (b >= 0 && b < bins) peak = std::max(peak, ++counts[s][b]);
      }
    }
    const int x0 = a * panel_w + 10, y0 = pad + panel_h;
    for (int s = 0; s < 2; ++s) {
      for (int b = 0; b < bins; ++b) {
        const int h = counts[s][b] * (panel_h - 10) / peak;
        const int x = x0 + b * (panel_w - 20) / bins;
        cv::rectangle(img, {x + s * 2, y0 - h}, {x + (panel_w - 20) / bins - 1, y0},
                      s == 0 ? cv::Scalar(170, 170, 170) : cv::Scalar(200, 90, 20), cv::FILLED);
      }
    }
    cv::line(img, {x0, y0}, {x0 + panel_w - 20, y0}, cv::Scalar(0, 0, 0));
    cv::putText(img,
                std::string(axes[a]) + " error, " + FormatNumber(lo[a]) + ".." +
                    FormatNumber(hi[a]) + " deg",
                {x0, pad - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
  }
  cv::putText(img, caption, {10, panel_h + 2 * pad - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  WritePng(img, path);
}

// Signed error per axis of every sample, initial against fine, like the paper's Fig. 3.
void Histograms(const Report& rep, const fs::path& path) {
  std::vector<double> before[3], after[3];
  for (int s = 0; s < 2; ++s) {
    for (const TiltPanRoll& e : rep.signed_errors[s == 0 ? S::kInitial : S::kFine]) {
      auto* out = s == 0 ? before : after;
      out[0].push_back(e.tilt_deg), out[1].push_back(e.pan_deg), out[2].push_back(e.roll_deg);
    }
  }
  const double lo[3] = {-12, -12, -6}, hi[3] = {12, 12, 6};
  HistogramPanels(before, after, lo, hi,
                  "signed error per sample; grey: initial, blue: after the cascade", path);
}

// Static protocol: the distribution of the per-decalibration mean errors.
void StaticDistribution(const Report& rep, const fs::path& path) {
  std::vector<double> before[3], after[3];
  for (const auto& e : rep.errors[S::kInitial])
    before[0].push_back(e.tilt_deg), before[1].push_back(e.pan_deg),
        before[2].push_back(e.roll_deg);
  for (const auto& e : rep.errors[S::kFine])
    after[0].push_back(e.tilt_deg), after[1].push_back(e.pan_deg), after[2].push_back(e.roll_deg);
  const double lo[3] = {0, 0, 0}, hi[3] = {10, 10, 5};
  HistogramPanels(before, after, lo, hi,
                  "mean absolute error per decalibration; grey: initial, blue: after the cascade",
                  path);
}

// Temporal protocol: mean error against window length.
void TemporalCurve(const Report& rep, const fs::path& path) {
  const int W = 640, H = 320, pad = 50;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  double top = 1e-6;
  for (const auto& [w, s] : rep.temporal) top = std::max({top, s.mean.total_deg, s.mean.roll_deg});
  const std::size_t n = rep.temporal.size();
  auto pt = [&](std::size_t i, double v) {
    return cv::Point(pad + static_cast<int>((W - 2 * pad) * (n > 1 ? i / double(n - 1) : 0.5)),
                     H - pad - static_cast<int>((H - 2 * pad) * v / top));
  };
  cv::rectangle(img, {pad, pad}, {W - pad, H - pad}, cv::Scalar(0, 0, 0));
  const struct {
    const char* name;
    double RotationError::*field;
    cv::Scalar colour;
  } series[] = {{"tilt", &RotationError::tilt_deg, {200, 90, 20}},
                {"pan", &RotationError::pan_deg, {40, 160, 40}},
                {"roll", &RotationError::roll_deg, {40, 40, 200}},
                {"total", &RotationError::total_deg, {0, 0, 0}}};
  for (int k = 0; k < 4; ++k) {
    for (std::size_t i = 0; i + 1 < n; ++i) {
      cv::line(img, pt(i, rep.temporal[i].second.mean.*series[k].field),
               pt(i + 1, rep.temporal[i + 1].second.mean.*series[k].field), series[k].colour, 2,
               cv::LINE_AA);
    }
    cv::putText(img, series[k].name, {W - pad - 60, pad + 18 + 16 * k}, cv::FONT_HERSHEY_SIMPLEX,
                0.45, series[k].colour, 1, cv::LINE_AA);
  }
  for (std::size_t i = 0; i < n; ++i) {
    cv::putText(img, std::to_string(rep.temporal[i].first), pt(i, 0) + cv::Point(-6, 18),
                cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  cv::putText(img, "mean error (0.." + FormatNumber(top) + " deg) against window length (frames)",
              {pad, 30}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  WritePng(img, path);
}

// For a cascade of several fine stages, which of them the "fine" row is after.
std::string FineStagesNote(int fine_stages) {
  if (fine_stages < 2) return "";
  std::string names = "fine";
  for (int k = 2; k <= fine_stages; ++k)
    names += (k == fine_stages ? " and fine" : ", fine") + std::to_string(k);
  return "; the fine row is after the cascade's " + std::to_string(fine_stages) + " fine stages (" +
         names + ")";
}

nlohmann::json ReportJson(const Report& rep) {
  nlohmann::json j;
  j["protocol"] = std::string(EnumName(rep.protocol));
  j["dataset"] = rep.dataset;
  j["model"] = rep.model;
  j["fine_stages"] = rep.fine_stages;
  j["frames"] = rep.frames;
  j["samples"] = rep.samples;
  j["untrusted_samples"] = rep.untrusted_samples;
  j["trust_margin_deg"] = rep.trust_margin_deg;
  j["restart_pairs"] = rep.restart_pairs;
  if (rep.refined) {
    const refine::RefineOptions& r = rep.refine_options;
    j["refine"] = {{"background_frames", r.background_frames},
                   {"foreground_threshold", r.foreground_threshold},
                   {"road_offset_m", r.road_offset_m},
                   {"truncation_px", r.truncation_px},
                   {"wide_steps", r.wide_steps},
                   {"wide_truncation_factor", r.wide_truncation_factor},
                   {"first_step_deg", r.first_step_deg},
                   {"last_step_deg", r.last_step_deg},
                   {"from", rep.refined_from_initial ? "initial" : "fine"}};
  }
  for (EvalStage stage : kEvalStages) {
    const Summary& s = rep.stages[stage];
    if (s.count == 0) continue;
    const std::string name(EnumName(stage));
    j["stages"][name] = Json(s.mean);
    j["medians"][name] = Json(s.median);
    j["p95"][name] = Json(s.p95);
    j["counts"][name] = s.count;
    j["bias"][name] = Json(rep.bias[stage]);
    j["residual_slope"][name] = Json(rep.residual_slope[stage]);
  }
  for (const auto& [w, s] : rep.temporal)
    j["temporal"].push_back({{"window", w}, {"fine", Json(s.mean)}});
  for (const StationErrors& st : rep.stations) {
    j["stations"].push_back({{"rig", st.rig},
                             {"samples", st.samples},
                             {"initial_total", st.initial_total_deg},
                             {"fine", Json(st.mean)},
                             {"fine_bias", Json(st.bias)}});
  }
  for (const BiasCorrelation& c : rep.bias_correlations)
    j["bias_correlations"].push_back(
        {{"path", c.path}, {"r", Json(c.r)}, {"slope", Json(c.slope)}});
  for (const DetectionBin& b : rep.by_detections) {
    j["by_detections"]["bins"].push_back({{"min_detections", b.min_detections},
                                          {"max_detections", b.max_detections},
                                          {"samples", b.samples},
                                          {"fine", Json(b.mean)},
                                          {"fine_bias", Json(b.bias)}});
  }
  if (!rep.by_detections.empty()) {
    j["by_detections"]["slope"] = Json(rep.detections_slope);
    j["by_detections"]["r"] = Json(rep.detections_r);
  }
  return j;
}

std::string ReportMarkdown(const Report& rep) {
  std::ostringstream md;
  char line[256];
  md << "# radcam evaluation: " << EnumName(rep.protocol) << " protocol\n\n";
  md << "Dataset `" << rep.dataset << "`, model `" << rep.model << "`: " << rep.frames
     << " frames, " << rep.samples << " samples"
     << (rep.protocol == Protocol::kRandom ? ""
                                           : ", errors per decalibration = mean over its samples")
     << FineStagesNote(rep.fine_stages)
     << (rep.restart_pairs > 0
             ? "; each sample's estimate is the average of the cascade from its initial "
               "extrinsic and from " +
                   std::to_string(rep.restart_pairs) +
                   " opposite pairs of restarts around the first estimate"
             : "")
     << (!rep.refined               ? ""
         : rep.refined_from_initial ? "; \"refined\" is the refinement alone, from each sample's "
                                      "decalibrated extrinsic, against the lower edges of the "
                                      "moving vehicles in its frame (radcam eval --refine "
                                      "--refine-from initial)"
                                    : "; \"refined\" is the fine estimate refined in its frame "
                                      "against the lower edges of the moving vehicles (radcam "
                                      "eval --refine)")
     << ".\n\nMean absolute error, degrees:\n\n| stage | tilt | pan | roll | total "
        "|\n|---|---|---|---|---|\n";
  for (EvalStage stage : kEvalStages) {
    if (rep.stages[stage].count == 0) continue;
    const RotationError& m = rep.stages[stage].mean;
    std::snprintf(line, sizeof(line), "| %s | %.2f | %.2f | %.2f | %.2f |\n",
                  std::string(EnumName(stage)).c_str(), m.tilt_deg, m.pan_deg, m.roll_deg,
                  m.total_deg);
    md << line;
  }
  std::snprintf(line, sizeof(line),
                "\n%ld of %ld samples (%.1f %%) got a correction outside the model's trained "
                "decalibration range (+ %.1f deg): `radcam calibrate` would not trust them.\n",
                rep.untrusted_samples, rep.samples,
                100.0 * rep.untrusted_samples / std::max(1L, rep.samples), rep.trust_margin_deg);
  md << line;
  md << "\nThe paper (test set T1, random protocol): initial 4.45 / 4.95 / 2.52 / 7.90, coarse "
        "0.46 / 0.81 / "
        "2.43 / 2.78, fine 0.21 / 0.32 / 1.32 / 1.45; static protocol, fine: 0.21 / 0.35 / "
        "1.33.\n\n";
  md << "Median and 95th percentile:\n\n| stage | median tilt / pan / roll / total | p95 tilt / "
        "pan / roll / total |\n|---|---|---|\n";
  for (EvalStage stage : kEvalStages) {
    const Summary& s = rep.stages[stage];
    if (s.count == 0) continue;
    std::snprintf(line, sizeof(line),
                  "| %s | %.2f / %.2f / %.2f / %.2f | %.2f / %.2f / %.2f / %.2f |\n",
                  std::string(EnumName(stage)).c_str(), s.median.tilt_deg, s.median.pan_deg,
                  s.median.roll_deg, s.median.total_deg, s.p95.tilt_deg, s.p95.pan_deg,
                  s.p95.roll_deg, s.p95.total_deg);
    md << line;
  }
  md << "\nMean signed error (bias, degrees) and the share of the initial error each stage "
        "leaves (the slope of its signed error on the initial one; 0: all corrected):\n\n"
        "| stage | bias tilt / pan / roll | left tilt / pan / roll |\n|---|---|---|\n";
  for (EvalStage stage : {S::kCoarse, S::kFine, S::kRefined}) {
    if (rep.stages[stage].count == 0) continue;
    const TiltPanRoll &b = rep.bias[stage], &k = rep.residual_slope[stage];
    std::snprintf(line, sizeof(line), "| %s | %+.2f / %+.2f / %+.2f | %.2f / %.2f / %.2f |\n",
                  std::string(EnumName(stage)).c_str(), b.tilt_deg, b.pan_deg, b.roll_deg,
                  k.tilt_deg, k.pan_deg, k.roll_deg);
    md << line;
  }
  if (!rep.temporal.empty()) {
    md << "\nTemporal averaging (fine corrections of consecutive frames averaged), mean error:\n\n"
          "| window | tilt | pan | roll | total |\n|---|---|---|---|---|\n";
    for (const auto& [w, s] : rep.temporal) {
      std::snprintf(line, sizeof(line), "| %d | %.2f | %.2f | %.2f | %.2f |\n", w, s.mean.tilt_deg,
                    s.mean.pan_deg, s.mean.roll_deg, s.mean.total_deg);
      md << line;
    }
  }
  if (!rep.stations.empty()) {
    md << "\nPer station (rig), fine stage (all of them in `stations.csv`, with their drawn "
          "scenario values):\n\n| rig | samples | initial total | bias tilt / pan / roll | mean "
          "tilt / pan / roll / total |\n|---|---|---|---|---|\n";
    for (std::size_t k = 0; k < rep.stations.size() && k < 30; ++k) {
      const StationErrors& st = rep.stations[k];
      std::snprintf(line, sizeof(line),
                    "| %d | %ld | %.2f | %+.2f / %+.2f / %+.2f | %.2f / %.2f / %.2f / %.2f |\n",
                    st.rig, st.samples, st.initial_total_deg, st.bias.tilt_deg, st.bias.pan_deg,
                    st.bias.roll_deg, st.mean.tilt_deg, st.mean.pan_deg, st.mean.roll_deg,
                    st.mean.total_deg);
      md << line;
    }
    if (rep.stations.size() > 30) md << "| ... | | | | |\n";
  }
  if (!rep.bias_correlations.empty()) {
    md << "\nWhat the stations' fine bias follows, over " << rep.stations.size()
       << " stations (Pearson's r; slope in degrees of bias per unit of the value):\n\n"
          "| drawn value | tilt r | tilt slope | pan r | pan slope | roll r |\n"
          "|---|---|---|---|---|---|\n";
    for (std::size_t k = 0; k < rep.bias_correlations.size() && k < 8; ++k) {
      const BiasCorrelation& c = rep.bias_correlations[k];
      std::snprintf(line, sizeof(line), "| %s | %+.2f | %+.3f | %+.2f | %+.3f | %+.2f |\n",
                    c.path.c_str(), c.r.tilt_deg, c.slope.tilt_deg, c.r.pan_deg, c.slope.pan_deg,
                    c.r.roll_deg);
      md << line;
    }
  }
  if (!rep.by_detections.empty()) {
    const TiltPanRoll &k = rep.detections_slope, &r = rep.detections_r;
    std::snprintf(line, sizeof(line),
                  "\nFine stage against the detections in the image (each fifth of the samples; "
                  "the signed error's slope per detection: tilt %+.3f (r %+.2f), pan %+.3f "
                  "(r %+.2f), roll %+.3f (r %+.2f) deg):\n\n",
                  k.tilt_deg, r.tilt_deg, k.pan_deg, r.pan_deg, k.roll_deg, r.roll_deg);
    md << line
       << "| detections | samples | bias tilt / pan / roll | mean tilt / pan / roll / "
          "total |\n|---|---|---|---|\n";
    for (const DetectionBin& b : rep.by_detections) {
      std::snprintf(line, sizeof(line),
                    "| %d-%d | %ld | %+.2f / %+.2f / %+.2f | %.2f / %.2f / %.2f / %.2f |\n",
                    b.min_detections, b.max_detections, b.samples, b.bias.tilt_deg, b.bias.pan_deg,
                    b.bias.roll_deg, b.mean.tilt_deg, b.mean.pan_deg, b.mean.roll_deg,
                    b.mean.total_deg);
      md << line;
    }
  }
  if (rep.protocol == Protocol::kRandom) md << "\n![Error histograms](histograms.png)\n";
  if (rep.protocol != Protocol::kRandom) md << "\n![Errors per decalibration](static.png)\n";
  if (!rep.temporal.empty()) md << "\n![Error against window length](temporal.png)\n";
  for (std::size_t i = 0; i < rep.overlays.size(); ++i) {
    md << "\n![Sample " << i << ": initial, coarse, fine](overlay-" << i << ".png)\n";
  }
  return md.str();
}

// The tables for plotting: per_decalibration.csv (static, temporal) or samples.csv (random), and
// stations.csv for a test set of several stations.
void WriteTables(const Report& rep, const fs::path& dir) {
  if (rep.protocol != Protocol::kRandom) {
    // One row per decalibration: its errors, then the decalibration applied and the fine
    // stage's mean signed error, so a plot can show what is left of each angle.
    std::string csv =
        "decalibration,initial_total_deg,coarse_total_deg,fine_total_deg,fine_tilt_deg,fine_pan_"
        "deg,fine_roll_deg,samples,applied_tilt_deg,applied_pan_deg,applied_roll_deg,fine_tilt_"
        "signed_deg,fine_pan_signed_deg,fine_roll_signed_deg\n";
    const auto& fine = rep.errors[S::kFine];
    for (std::size_t k = 0; k < fine.size(); ++k) {
      const TiltPanRoll& a = rep.decalibrations[k];
      const TiltPanRoll& s = rep.signed_errors[S::kFine][k];
      char line[320];
      std::snprintf(line, sizeof(line),
                    "%zu,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%ld,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f\n", k,
                    rep.errors[S::kInitial][k].total_deg, rep.errors[S::kCoarse][k].total_deg,
                    fine[k].total_deg, fine[k].tilt_deg, fine[k].pan_deg, fine[k].roll_deg,
                    rep.decalibration_samples[k], a.tilt_deg, a.pan_deg, a.roll_deg, s.tilt_deg,
                    s.pan_deg, s.roll_deg);
      csv += line;
    }
    WriteFileAtomically((dir / "per_decalibration.csv").string(), csv);
  } else {
    // Every sample's signed error per stage, for analyses the report does not make.
    std::string csv =
        "frame,rig,detections,initial_tilt_deg,initial_pan_deg,initial_roll_deg,coarse_tilt_deg,"
        "coarse_pan_deg,coarse_roll_deg,fine_tilt_deg,fine_pan_deg,fine_roll_deg,"
        "fine_total_deg,trusted";
    csv +=
        rep.refined ? ",refined_tilt_deg,refined_pan_deg,refined_roll_deg,refined_rms_px\n" : "\n";
    for (std::size_t i = 0; i < rep.sample_frames.size(); ++i) {
      csv += rep.sample_frames[i] + "," + std::to_string(rep.sample_rigs[i]) + "," +
             std::to_string(rep.sample_detections[i]);
      char line[256];
      for (EvalStage stage : {S::kInitial, S::kCoarse, S::kFine}) {
        const TiltPanRoll& e = rep.signed_errors[stage][i];
        std::snprintf(line, sizeof(line), ",%.4f,%.4f,%.4f", e.tilt_deg, e.pan_deg, e.roll_deg);
        csv += line;
      }
      std::snprintf(line, sizeof(line), ",%.4f,%d", rep.errors[S::kFine][i].total_deg,
                    rep.sample_trusted[i] ? 1 : 0);
      csv += line;
      if (rep.refined) {
        const TiltPanRoll& e = rep.signed_errors[S::kRefined][i];
        std::snprintf(line, sizeof(line), ",%.4f,%.4f,%.4f,%.3f", e.tilt_deg, e.pan_deg, e.roll_deg,
                      rep.sample_refine_rms_px[i]);
        csv += line;
      }
      csv += "\n";
    }
    WriteFileAtomically((dir / "samples.csv").string(), csv);
  }
  if (!rep.stations.empty()) {
    // The drawn values as columns, in the first station's order (every synthetic station of one
    // scenario draws the same ones).
    std::vector<std::string> paths;
    for (const DrawnValue& v : rep.stations.front().drawn) paths.push_back(v.path);
    std::string csv =
        "rig,samples,initial_total_deg,fine_tilt_deg,fine_pan_deg,fine_roll_deg,"
        "fine_total_deg,fine_tilt_bias_deg,fine_pan_bias_deg,fine_roll_bias_deg";
    for (const std::string& p : paths) csv += "," + p;
    csv += "\n";
    for (const StationErrors& st : rep.stations) {
      char line[320];
      std::snprintf(line, sizeof(line), "%d,%ld,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f", st.rig,
                    st.samples, st.initial_total_deg, st.mean.tilt_deg, st.mean.pan_deg,
                    st.mean.roll_deg, st.mean.total_deg, st.bias.tilt_deg, st.bias.pan_deg,
                    st.bias.roll_deg);
      csv += line;
      for (const std::string& p : paths) {
        std::string value;
        for (const DrawnValue& v : st.drawn)
          if (v.path == p) value = v.value;
        // radcam's CSV has no quoting: a drawn text value never holds a comma, but be sure.
        std::replace(value.begin(), value.end(), ',', ';');
        csv += "," + value;
      }
      csv += "\n";
    }
    WriteFileAtomically((dir / "stations.csv").string(), csv);
  }
}

}  // namespace

void WriteReport(const Report& rep, const std::string& folder) {
  const fs::path dir(folder);
  fs::create_directories(dir);
  WriteFileAtomically((dir / "report.json").string(), ReportJson(rep).dump(2) + "\n");
  WriteFileAtomically((dir / "report.md").string(), ReportMarkdown(rep));
  if (rep.protocol == Protocol::kRandom) Histograms(rep, dir / "histograms.png");
  for (std::size_t i = 0; i < rep.overlays.size(); ++i) {
    WritePng(rep.overlays[i], dir / ("overlay-" + std::to_string(i) + ".png"));
  }
  if (rep.protocol != Protocol::kRandom) StaticDistribution(rep, dir / "static.png");
  if (!rep.temporal.empty()) TemporalCurve(rep, dir / "temporal.png");
  WriteTables(rep, dir);
}

namespace {

// CalibrateOptions::refine: the corrected extrinsic refined over frames spread over the
// recording, all at once.
void RefineCalibration(const Dataset& d, const std::string& what, const CalibrateOptions& o,
                       Calibration* c, const std::function<void(const std::string&)>& log) {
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
  std::vector<refine::RefineFrame> frames;
  for (std::size_t i = 0; i < used.size(); ++i) frames.push_back({&edges[i], &points[i]});
  refine::RefineSummary summary;
  c->T_camera_radar =
      refine::RefineRotation(c->camera, c->T_camera_radar, frames, o.refine_options, &summary);
  c->refined = true;
  c->refinement = summary.correction;
  c->refine_frames = static_cast<long>(used.size());
  c->refine_initial_rms_px = summary.initial_rms_px;
  c->refine_final_rms_px = summary.final_rms_px;
  c->correction =
      TiltPanRollFromRotation(c->T_camera_radar.linear() * c->initial.linear().transpose());
  log("calibrate: refined over " + std::to_string(used.size()) + " frames by tilt " +
      FormatNumber(summary.correction.tilt_deg) + ", pan " +
      FormatNumber(summary.correction.pan_deg) + ", roll " +
      FormatNumber(summary.correction.roll_deg) + " deg; detections to lower edges " +
      FormatNumber(summary.initial_rms_px) + " -> " + FormatNumber(summary.final_rms_px) +
      " px RMS");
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
  for (const FrameEntry& e : d.frames()) {
    std::vector<Eigen::Vector3d> p;
    for (const RadarRecord& r : d.ReadRadar(e)) p.push_back(r.position_m);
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
  const Eigen::Quaterniond avg = AverageRotations(corrections);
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
  c.correction = TiltPanRollFromRotation(avg.toRotationMatrix());
  Eigen::Isometry3d correction = Eigen::Isometry3d::Identity();
  correction.linear() = avg.toRotationMatrix();
  c.T_camera_radar = correction * c.initial;
  if (o.refine) {
    if (o.refine_from_given) c.T_camera_radar = c.initial;
    RefineCalibration(d, data.front(), o, &c, log);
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

namespace {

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

}  // namespace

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

namespace {

struct Axes {
  double tilt = -1, pan = -1, roll = -1, total = -1;  // -1: not checked
  template <class A>
  void Serialize(A* a) {
    a->Visit("tilt", &tilt);
    a->Visit("pan", &pan);
    a->Visit("roll", &roll);
    a->Visit("total", &total);
  }
};
struct Thresholds {
  Axes initial, coarse, fine, refined;
  template <class A>
  void Serialize(A* a) {
    a->Visit("initial", &initial);
    a->Visit("coarse", &coarse);
    a->Visit("fine", &fine);
    a->Visit("refined", &refined);
  }
};

}  // namespace

std::vector<std::string> CheckThresholds(const Report& rep, const std::string& path) {
  Thresholds t;
  ConfigDocument::FromFile(path).Read(&t);
  std::vector<std::string> worse;
  for (const auto& [stage, axes] :
       {std::pair{S::kInitial, t.initial}, std::pair{S::kCoarse, t.coarse},
        std::pair{S::kFine, t.fine}, std::pair{S::kRefined, t.refined}}) {
    if (rep.stages[stage].count == 0) continue;
    const RotationError& m = rep.stages[stage].mean;
    for (const auto& [axis, limit, value] :
         {std::tuple{"tilt", axes.tilt, m.tilt_deg}, std::tuple{"pan", axes.pan, m.pan_deg},
          std::tuple{"roll", axes.roll, m.roll_deg},
          std::tuple{"total", axes.total, m.total_deg}}) {
      if (limit >= 0 && value > limit) {
        char line[128];
        std::snprintf(line, sizeof(line), "%s.%s %.3f > %.3f deg",
                      std::string(EnumName(stage)).c_str(), axis, value, limit);
        worse.push_back(line);
      }
    }
  }
  return worse;
}

}  // namespace radcam::eval
