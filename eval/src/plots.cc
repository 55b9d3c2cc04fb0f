#include "plots.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "radcam/core/error.h"
#include "radcam/core/file.h"
#include "radcam/core/format.h"

namespace radcam::eval {

namespace fs = std::filesystem;
using S = EvalStage;

namespace {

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

}  // namespace

void WritePng(const cv::Mat& img, const fs::path& path) {
  std::vector<uchar> png;
  cv::imencode(".png", img, png);
  WriteFileAtomically(path.string(), std::string(png.begin(), png.end()));
}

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

}  // namespace radcam::eval
