#include "radcam/core/road.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "radcam/core/error.h"
#include "radcam/core/format.h"

namespace radcam {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

// +1 when the carriageway's offsets are positive (left of increasing s).
double Side(Carriageway c, bool drive_left) {
  return (c == Carriageway::kForward) == drive_left ? 1.0 : -1.0;
}

}  // namespace

const std::vector<std::pair<Alignment, std::string_view>>& EnumNames(Alignment) {
  static const std::vector<std::pair<Alignment, std::string_view>> names = {
      {Alignment::kStraight, "straight"},
      {Alignment::kArc, "arc"},
      {Alignment::kPolyline, "polyline"}};
  return names;
}

const std::vector<std::pair<CurveDirection, std::string_view>>& EnumNames(CurveDirection) {
  static const std::vector<std::pair<CurveDirection, std::string_view>> names = {
      {CurveDirection::kLeft, "left"}, {CurveDirection::kRight, "right"}};
  return names;
}

const std::vector<std::pair<Carriageway, std::string_view>>& EnumNames(Carriageway) {
  static const std::vector<std::pair<Carriageway, std::string_view>> names = {
      {Carriageway::kForward, "forward"}, {Carriageway::kBackward, "backward"}};
  return names;
}

bool RoadSpec::IsValid(std::string* why) const {
  const Validator v("road.");
  Validate(v);
  return v.Report(why);
}

void RoadSpec::Validate(const Validator& v) const {
  if (lanes_per_direction < 1 || lanes_per_direction > 8) {
    return v.Fail("lanes_per_direction",
                  " must be in [1, 8], got " + std::to_string(lanes_per_direction));
  }
  v.Positive("lane_width_m", lane_width_m, "metres");
  v.NonNegative("inner_edge_strip_m", inner_edge_strip_m, "metres");
  v.NonNegative("median_width_m", median_width_m, "metres");
  v.NonNegative("hard_shoulder_width_m", hard_shoulder_width_m, "metres");
  v.NonNegative("verge_width_m", verge_width_m, "metres");
  if (!v.ok()) return;
  switch (alignment) {
    case Alignment::kStraight:
      return v.Positive("length_m", length_m, "metres");
    case Alignment::kArc: {
      v.Positive("length_m", length_m, "metres");
      v.Positive("curve_radius_m", curve_radius_m, "metres");
      if (!v.ok()) return;
      const double half_width = HalfWidthM();
      if (curve_radius_m <= half_width) {
        return v.Fail("curve_radius_m", " (" + FormatNumber(curve_radius_m) +
                                            ") must exceed the half width of the road (" +
                                            FormatNumber(half_width) + " m)");
      }
      if (length_m / curve_radius_m >= 2 * M_PI) {
        return v.Fail("length_m", " (" + FormatNumber(length_m) +
                                      ") closes a full circle of radius " +
                                      FormatNumber(curve_radius_m));
      }
      return;
    }
    case Alignment::kPolyline: {
      if (polyline_m.size() < 2) {
        return v.Fail("polyline_m",
                      " needs at least 2 points, got " + std::to_string(polyline_m.size()));
      }
      for (std::size_t i = 0; i < polyline_m.size(); ++i) {
        const std::string key = "polyline_m[" + std::to_string(i) + "]";
        if (!polyline_m[i].allFinite()) return v.Fail(key, " is not finite");
        if (i > 0 && (polyline_m[i] - polyline_m[i - 1]).norm() < 1.0)
          return v.Fail(key, " is less than 1 m from the point before");
      }
      return;
    }
  }
}

double RoadSpec::HalfWidthM() const {
  return median_width_m / 2 + inner_edge_strip_m + lanes_per_direction * lane_width_m +
         hard_shoulder_width_m + verge_width_m;
}

RoadGeometry::RoadGeometry(const RoadSpec& spec) : spec_(spec) {
  std::string why;
  if (!spec_.IsValid(&why)) throw Error(why);
  if (spec_.alignment == Alignment::kPolyline) {
    vertex_stations_.push_back(0.0);
    for (std::size_t i = 1; i < spec_.polyline_m.size(); ++i) {
      vertex_stations_.push_back(vertex_stations_.back() +
                                 (spec_.polyline_m[i] - spec_.polyline_m[i - 1]).norm());
    }
    length_m_ = vertex_stations_.back();
  } else {
    length_m_ = spec_.length_m;
  }
}

Eigen::Vector2d RoadGeometry::PointAt(double s, double lateral) const {
  s = std::clamp(s, 0.0, length_m_);
  const double h = HeadingDegAt(s) / kRadToDeg;
  const Eigen::Vector2d left(-std::sin(h), std::cos(h));
  switch (spec_.alignment) {
    case Alignment::kStraight:
      return Eigen::Vector2d(s, 0) + lateral * left;
    case Alignment::kArc: {
      const double R = spec_.curve_radius_m;
      const double turn = s / R;
      const double sign = spec_.curve_direction == CurveDirection::kLeft ? 1.0 : -1.0;
      const Eigen::Vector2d on_line(R * std::sin(turn), sign * R * (1 - std::cos(turn)));
      return on_line + lateral * left;
    }
    case Alignment::kPolyline: {
      const auto it = std::upper_bound(vertex_stations_.begin(), vertex_stations_.end(), s);
      const std::size_t i = std::min<std::size_t>(
          std::max<std::ptrdiff_t>(it - vertex_stations_.begin(), 1), vertex_stations_.size() - 1);
      const double t =
          (s - vertex_stations_[i - 1]) / (vertex_stations_[i] - vertex_stations_[i - 1]);
      const Eigen::Vector2d on_line =
          spec_.polyline_m[i - 1] + t * (spec_.polyline_m[i] - spec_.polyline_m[i - 1]);
      return on_line + lateral * left;
    }
  }
  return Eigen::Vector2d::Zero();
}

double RoadGeometry::HeadingDegAt(double s) const {
  s = std::clamp(s, 0.0, length_m_);
  switch (spec_.alignment) {
    case Alignment::kStraight:
      return 0.0;
    case Alignment::kArc: {
      const double sign = spec_.curve_direction == CurveDirection::kLeft ? 1.0 : -1.0;
      return sign * s / spec_.curve_radius_m * kRadToDeg;
    }
    case Alignment::kPolyline: {
      auto segment_heading = [&](std::size_t i) {  // segment from vertex i-1 to i
        const Eigen::Vector2d d = spec_.polyline_m[i] - spec_.polyline_m[i - 1];
        return std::atan2(d.y(), d.x());
      };
      const std::size_t n = vertex_stations_.size();
      const auto it = std::lower_bound(vertex_stations_.begin(), vertex_stations_.end(), s);
      const std::size_t i = it - vertex_stations_.begin();
      if (i < n && vertex_stations_[i] == s && i > 0 && i < n - 1) {
        // At an inner vertex: the bisector, so offset lines meet there.
        const double a = segment_heading(i), b = segment_heading(i + 1);
        const double mid = a + std::remainder(b - a, 2 * M_PI) / 2;
        return mid * kRadToDeg;
      }
      return segment_heading(std::clamp<std::size_t>(i, 1, n - 1)) * kRadToDeg;
    }
  }
  return 0.0;
}

double RoadGeometry::LanesInnerEdgeOffset(Carriageway c) const {
  return Side(c, spec_.drive_left) * (spec_.median_width_m / 2 + spec_.inner_edge_strip_m);
}

double RoadGeometry::LanesOuterEdgeOffset(Carriageway c) const {
  return LanesInnerEdgeOffset(c) +
         Side(c, spec_.drive_left) * spec_.lanes_per_direction * spec_.lane_width_m;
}

double RoadGeometry::LaneCentreOffset(Carriageway c, int lane) const {
  return LanesOuterEdgeOffset(c) - Side(c, spec_.drive_left) * (lane + 0.5) * spec_.lane_width_m;
}

double RoadGeometry::ShoulderOuterEdgeOffset(Carriageway c) const {
  return LanesOuterEdgeOffset(c) + Side(c, spec_.drive_left) * spec_.hard_shoulder_width_m;
}

double RoadGeometry::VergeOuterEdgeOffset(Carriageway c) const {
  return ShoulderOuterEdgeOffset(c) + Side(c, spec_.drive_left) * spec_.verge_width_m;
}

double RoadGeometry::TravelHeadingDeg(Carriageway c, double s) const {
  const double h = HeadingDegAt(s);
  return c == Carriageway::kForward ? h : std::remainder(h + 180.0, 360.0);
}

std::vector<double> RoadGeometry::SampleStations(double max_spacing_m) const {
  if (!(max_spacing_m > 0)) {
    throw Error("SampleStations: spacing must be > 0 metres, got " + FormatNumber(max_spacing_m));
  }
  std::vector<double> breaks = {0.0, length_m_};
  if (spec_.alignment == Alignment::kPolyline) breaks = vertex_stations_;
  std::vector<double> stations;
  for (std::size_t i = 0; i + 1 < breaks.size(); ++i) {
    const double span = breaks[i + 1] - breaks[i];
    const int pieces = std::max(1, static_cast<int>(std::ceil(span / max_spacing_m)));
    for (int k = 0; k < pieces; ++k) stations.push_back(breaks[i] + span * k / pieces);
  }
  stations.push_back(length_m_);
  return stations;
}

std::pair<double, double> RoadGeometry::StationAndOffset(const Eigen::Vector2d& p) const {
  switch (spec_.alignment) {
    case Alignment::kStraight: {
      return {std::clamp(p.x(), 0.0, length_m_), p.y()};
    }
    case Alignment::kArc: {
      const double R = spec_.curve_radius_m;
      const double sign = spec_.curve_direction == CurveDirection::kLeft ? 1.0 : -1.0;
      const Eigen::Vector2d centre(0, sign * R);
      const Eigen::Vector2d d = p - centre;
      // Angle turned from the start, measured in the direction of travel.
      const double turn = std::atan2(d.x(), -sign * d.y());
      const double s = std::clamp(turn * R, 0.0, length_m_);
      const double lateral = sign * (R - d.norm());
      if (s == turn * R) return {s, lateral};
      break;  // beyond an end: fall through to the general search
    }
    case Alignment::kPolyline:
      break;
  }
  // General case: the nearest point over sampled segments, refined on the best one.
  double best_s = 0, best_d2 = std::numeric_limits<double>::infinity();
  const std::vector<double> stations = SampleStations(5.0);
  for (std::size_t i = 0; i + 1 < stations.size(); ++i) {
    const Eigen::Vector2d a = PointAt(stations[i]), b = PointAt(stations[i + 1]);
    const Eigen::Vector2d ab = b - a;
    const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    const double d2 = (a + t * ab - p).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best_s = stations[i] + t * (stations[i + 1] - stations[i]);
    }
  }
  const double h = HeadingDegAt(best_s) / kRadToDeg;
  const Eigen::Vector2d left(-std::sin(h), std::cos(h));
  return {best_s, (p - PointAt(best_s)).dot(left)};
}

}  // namespace radcam
