#pragma once

// The error statistics every report uses (the public summaries are in evaluate.h).

#include <vector>

#include "radcam/core/rotation.h"

namespace radcam::eval {

double Quantile(std::vector<double> v, double q);

RotationError Mean(const std::vector<RotationError>& e);

TiltPanRoll MeanOf(const std::vector<TiltPanRoll>& v);

inline constexpr double TiltPanRoll::*kAxes[] = {&TiltPanRoll::tilt_deg, &TiltPanRoll::pan_deg,
                                                 &TiltPanRoll::roll_deg};

std::vector<double> AxisOf(const std::vector<TiltPanRoll>& v, double TiltPanRoll::*axis);

// Least-squares line of y on x: slope and Pearson's r, both 0 where x does not vary.
struct LineFit {
  bool x_varies = false;
  double slope = 0, r = 0;
};
LineFit FitLine(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace radcam::eval
