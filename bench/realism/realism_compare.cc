// The radar statistics of two datasets side by side, as a Markdown table and a picture of their
// histograms: detections per frame, detections inside the image per frame (through each frame's
// own extrinsic), range, azimuth, RCS, motion-compensated speed and the static share.
//   radcam_realism_compare REAL_DATASET SYNTHETIC_DATASET OUT_PNG [REAL_LABEL SYNTH_LABEL]

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "radcam/core/dataset.h"
#include "radcam/core/error.h"
#include "radcam/core/projection.h"

namespace {

using namespace radcam;

struct Stats {
  std::vector<double> per_frame, in_image, range, azimuth, rcs, speed, moving_speed;
  long static_count = 0, with_velocity = 0;
  long dyn_prop[8] = {}, with_dyn_prop = 0;  // the radar's own classes, where it reports them
};

Stats Measure(const std::string& folder) {
  const Dataset d = Dataset::Open(folder);
  Stats s;
  for (const FrameEntry& f : d.frames()) {
    const RigRecord& rig = d.rig(f.rig_id);
    const CameraModel camera = rig.camera.Model();
    const Eigen::Isometry3d H(rig.T_camera_radar);
    const std::vector<RadarRecord> radar = d.ReadRadar(f);
    int inside = 0;
    for (const RadarRecord& r : radar) {
      if (ProjectPoint(camera, H, r.position_m).in_image) ++inside;
      s.range.push_back(r.position_m.head<2>().norm());
      s.azimuth.push_back(std::atan2(r.position_m.y(), r.position_m.x()) * 180 / M_PI);
      if (std::isfinite(r.rcs_dbsm)) s.rcs.push_back(r.rcs_dbsm);
      if (std::isfinite(r.dyn_prop)) {
        ++s.dyn_prop[static_cast<int>(r.dyn_prop)];
        ++s.with_dyn_prop;
      }
      if (std::isfinite(r.vx_mps) && std::isfinite(r.vy_mps)) {
        const double v = std::hypot(r.vx_mps, r.vy_mps);
        s.speed.push_back(v);
        ++s.with_velocity;
        if (v < 1.0) ++s.static_count;  // nuScenes' dyn_prop "stationary" is about this
        if (v >= 1.0) s.moving_speed.push_back(v);
      }
    }
    s.per_frame.push_back(static_cast<double>(radar.size()));
    s.in_image.push_back(inside);
  }
  return s;
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double at = q * (v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(at);
  return i + 1 < v.size() ? v[i] + (at - i) * (v[i + 1] - v[i]) : v[i];
}
double Mean(const std::vector<double>& v) {
  double sum = 0;
  for (double x : v) sum += x;
  return v.empty() ? NAN : sum / v.size();
}

void Row(const char* what, double real, double synth, double tolerance) {
  const double ratio = synth / real;
  const bool met = std::abs(ratio - 1) <= tolerance;
  std::printf("| %s | %.1f | %.1f | %.2f | within %.0f %%: %s |\n", what, real, synth, ratio,
              100 * tolerance, std::isfinite(ratio) ? (met ? "yes" : "**no**") : "n/a");
}

// One panel: the two histograms (real grey, synthetic blue) of `values` over [lo, hi).
void Panel(cv::Mat& canvas, int x0, const std::string& title, const std::vector<double>& real,
           const std::vector<double>& synth, double lo, double hi) {
  constexpr int kBins = 30, kW = 300, kH = 200, kTop = 30;
  std::vector<double> h[2];
  double peak = 1e-9;
  for (int k = 0; k < 2; ++k) {
    h[k].assign(kBins, 0.0);
    const auto& v = k == 0 ? real : synth;
    for (double x : v) {
      const int b = static_cast<int>((x - lo) / (hi - lo) * kBins);
      if (b >= 0 && b < kBins) h[k][b] += 1.0 / v.size();
    }
    for (double c : h[k]) peak = std::max(peak, c);
  }
  cv::putText(canvas, title, {x0 + 5, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0}, 1,
              cv::LINE_AA);
  for (int b = 0; b < kBins; ++b) {
    for (int k = 0; k < 2; ++k) {
      const int bar = static_cast<int>(h[k][b] / peak * (kH - 10));
      const int x = x0 + 10 + b * (kW - 20) / kBins + k * 4;
      cv::rectangle(canvas, {x, kTop + kH - bar}, {x + 4, kTop + kH},
                    k == 0 ? cv::Scalar(120, 120, 120) : cv::Scalar(200, 90, 20), cv::FILLED);
    }
  }
  char range[64];
  std::snprintf(range, sizeof(range), "%g .. %g", lo, hi);
  cv::putText(canvas, range, {x0 + 10, kTop + kH + 18}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0}, 1,
              cv::LINE_AA);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: %s REAL SYNTHETIC OUT_PNG [REAL_LABEL SYNTH_LABEL]\n", argv[0]);
    return 2;
  }
  try {
    const Stats real = Measure(argv[1]), synth = Measure(argv[2]);
    const std::string rl = argc > 4 ? argv[4] : "real", sl = argc > 5 ? argv[5] : "synthetic";
    std::printf("| %s vs %s | %s | %s | ratio | goal |\n|---|---|---|---|---|\n", sl.c_str(),
                rl.c_str(), rl.c_str(), sl.c_str());
    Row("detections per frame", Mean(real.per_frame), Mean(synth.per_frame), 0.25);
    Row("in the image per frame", Mean(real.in_image), Mean(synth.in_image), 0.25);
    Row("range median, m", Quantile(real.range, 0.5), Quantile(synth.range, 0.5), 0.20);
    Row("range 90 %, m", Quantile(real.range, 0.9), Quantile(synth.range, 0.9), 0.20);
    Row("azimuth 10 %, deg", Quantile(real.azimuth, 0.1), Quantile(synth.azimuth, 0.1), 0.20);
    Row("azimuth 90 %, deg", Quantile(real.azimuth, 0.9), Quantile(synth.azimuth, 0.9), 0.20);
    Row("RCS median, dBsm", Quantile(real.rcs, 0.5), Quantile(synth.rcs, 0.5), 0.20);
    Row("moving (>= 1 m/s): speed median, m/s", Quantile(real.moving_speed, 0.5),
        Quantile(synth.moving_speed, 0.5), 0.20);
    auto share = [](const Stats& s) {
      return s.with_velocity ? 100.0 * s.static_count / s.with_velocity : NAN;
    };
    Row("static share (< 1 m/s), %", share(real), share(synth), 0.20);
    // The radar's own classification (an ARS408's dyn_prop), where both sets have it.
    if (real.with_dyn_prop > 0 && synth.with_dyn_prop > 0) {
      const char* names[8] = {
          "moving",  "stationary",          "oncoming",        "stationary candidate",
          "unknown", "crossing stationary", "crossing moving", "stopped"};
      for (int k = 0; k < 8; ++k) {
        if (real.dyn_prop[k] == 0 && synth.dyn_prop[k] == 0) continue;
        Row(("dyn_prop " + std::to_string(k) + " (" + names[k] + "), %").c_str(),
            100.0 * real.dyn_prop[k] / real.with_dyn_prop,
            100.0 * synth.dyn_prop[k] / synth.with_dyn_prop, 0.20);
      }
    }
    std::printf("\n%zu and %zu frames.\n", real.per_frame.size(), synth.per_frame.size());

    cv::Mat canvas(260, 4 * 320, CV_8UC3, cv::Scalar(255, 255, 255));
    Panel(canvas, 0, "range (m)", real.range, synth.range, 0, 250);
    Panel(canvas, 320, "azimuth (deg)", real.azimuth, synth.azimuth, -90, 90);
    Panel(canvas, 640, "RCS (dBsm)", real.rcs, synth.rcs, -20, 40);
    Panel(canvas, 960, "compensated speed (m/s)", real.speed, synth.speed, 0, 30);
    cv::putText(canvas, "grey: " + rl + "   blue: " + sl, {10, 252}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
                {0, 0, 0}, 1, cv::LINE_AA);
    if (!cv::imwrite(argv[3], canvas)) throw Error(std::string(argv[3]) + ": cannot write");
  } catch (const Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
