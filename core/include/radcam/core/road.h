#pragma once

// The road, as both SUMO's network (sim/) and the renderer's meshes (render/) see it, so that
// simulated vehicles drive on the lanes that are drawn.
//
// The reference line runs along the centre of the central reserve, starting at the world origin
// heading east (+x) for straight and arc alignments. Stations s run along it from 0 to length.
// Traffic keeps right: the forward carriageway (travelling towards increasing s) lies to the
// right of the reference line, at negative lateral offsets; lateral offsets are positive to the
// left of increasing s. With drive_left (Singapore, the UK, Japan) the carriageways swap sides:
// the forward one lies to the left, at positive offsets, and lane 0 is still its outermost.

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "radcam/core/validator.h"

namespace radcam {

enum class Alignment { kStraight, kArc, kPolyline };
enum class CurveDirection { kLeft, kRight };
enum class Carriageway { kForward, kBackward };

// Names in config files: straight/arc/polyline, left/right, forward/backward.
const std::vector<std::pair<Alignment, std::string_view>>& EnumNames(Alignment);
const std::vector<std::pair<CurveDirection, std::string_view>>& EnumNames(CurveDirection);
const std::vector<std::pair<Carriageway, std::string_view>>& EnumNames(Carriageway);

struct RoadSpec {
  Alignment alignment = Alignment::kStraight;
  double length_m = 1200.0;        // straight and arc: length of the reference line
  double curve_radius_m = 2000.0;  // arc: radius of the reference line
  CurveDirection curve_direction = CurveDirection::kLeft;
  std::vector<Eigen::Vector2d> polyline_m;  // polyline: reference line vertices, world x y

  // Cross-section, after the German RQ 43.5 (RAA 2008) for an 8-lane Autobahn.
  int lanes_per_direction = 4;
  double lane_width_m = 3.75;
  double inner_edge_strip_m = 0.75;  // paved strip between the innermost lane and the reserve
  double median_width_m = 2.5;       // unpaved central reserve between the inner edge strips
  bool median_barrier = true;        // a double guardrail along the reference line
  double hard_shoulder_width_m = 2.5;
  double verge_width_m = 1.5;  // unpaved, beyond the hard shoulder
  bool outer_barriers = true;  // guardrails at the outer edge of each verge
  bool drive_left = false;     // traffic keeps left (SUMO's lefthand network)

  template <class A>
  void Serialize(A* a) {
    a->Visit("alignment", &alignment);
    a->Visit("length_m", &length_m);
    a->Visit("curve_radius_m", &curve_radius_m);
    a->Visit("curve_direction", &curve_direction);
    a->Visit("polyline_m", &polyline_m);
    a->Visit("lanes_per_direction", &lanes_per_direction);
    a->Visit("lane_width_m", &lane_width_m);
    a->Visit("inner_edge_strip_m", &inner_edge_strip_m);
    a->Visit("median_width_m", &median_width_m);
    a->Visit("median_barrier", &median_barrier);
    a->Visit("hard_shoulder_width_m", &hard_shoulder_width_m);
    a->Visit("verge_width_m", &verge_width_m);
    a->Visit("outer_barriers", &outer_barriers);
    a->Visit("drive_left", &drive_left);
  }

  // From the reference line to the outer edge of a verge, metres.
  double HalfWidthM() const;

  bool IsValid(std::string* why) const;
  // The checks behind IsValid, with keys relative to this struct (core/validator.h).
  void Validate(const Validator& v) const;
};

class RoadGeometry {
 public:
  // Throws radcam::Error when the spec is invalid.
  explicit RoadGeometry(const RoadSpec& spec);

  const RoadSpec& spec() const { return spec_; }
  double length_m() const { return length_m_; }

  // Stations outside [0, length] are clamped.
  Eigen::Vector2d PointAt(double s_m, double lateral_m = 0.0) const;
  // Direction of increasing s, counter-clockwise from +x, degrees.
  double HeadingDegAt(double s_m) const;

  // Lateral offsets (metres, positive to the left of increasing s) of the cross-section's lines.
  // Lane 0 is the outermost lane of its carriageway, as in SUMO's lane indices.
  double LaneCentreOffset(Carriageway c, int lane) const;
  double LanesInnerEdgeOffset(Carriageway c) const;  // edge of the innermost lane
  double LanesOuterEdgeOffset(Carriageway c) const;  // edge of the outermost lane
  double ShoulderOuterEdgeOffset(Carriageway c) const;
  double VergeOuterEdgeOffset(Carriageway c) const;  // where the outer barrier stands
  // Direction of travel on a carriageway at station s, degrees.
  double TravelHeadingDeg(Carriageway c, double s_m) const;

  // Stations from 0 to length, at most max_spacing_m apart, including every polyline vertex.
  std::vector<double> SampleStations(double max_spacing_m) const;

  // The station and lateral offset of the reference-line point nearest to p.
  std::pair<double, double> StationAndOffset(const Eigen::Vector2d& p) const;

 private:
  RoadSpec spec_;
  double length_m_ = 0.0;
  std::vector<double> vertex_stations_;  // polyline only
};

}  // namespace radcam
