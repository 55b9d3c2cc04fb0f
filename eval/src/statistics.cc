#include "statistics.h"

#include <algorithm>
#include <cmath>

#include "radcam/eval/evaluate.h"

namespace radcam::eval {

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

TiltPanRoll MeanOf(const std::vector<TiltPanRoll>& v) {
  TiltPanRoll m;
  for (const TiltPanRoll& x : v)
    m.tilt_deg += x.tilt_deg, m.pan_deg += x.pan_deg, m.roll_deg += x.roll_deg;
  const double n = std::max<std::size_t>(1, v.size());
  m.tilt_deg /= n, m.pan_deg /= n, m.roll_deg /= n;
  return m;
}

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

SignedErrorSummary SummariseSigned(const std::vector<TiltPanRoll>& initial,
                                   const std::vector<TiltPanRoll>& stage) {
  SignedErrorSummary s;
  s.bias = MeanOf(stage);
  for (double TiltPanRoll::*axis : kAxes)
    s.residual_slope.*axis = FitLine(AxisOf(initial, axis), AxisOf(stage, axis)).slope;
  return s;
}

std::vector<double> AxisOf(const std::vector<TiltPanRoll>& v, double TiltPanRoll::*axis) {
  std::vector<double> out;
  for (const TiltPanRoll& x : v) out.push_back(x.*axis);
  return out;
}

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

}  // namespace radcam::eval
