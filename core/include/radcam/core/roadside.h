#pragma once

// What stands beside the road: street lights, signs and buildings. On a moving car most radar
// returns come from such static things, and the camera sees them too, so one list, placed once
// per episode from a seed, is what the renderer draws and the radar model reflects
// (docs/scenario.md "Roadside").

#include <cstdint>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "radcam/core/road.h"
#include "radcam/core/validator.h"

namespace radcam {

struct RoadsideSpec {
  // Street lights along the outer edge of each verge (beyond the barrier), metres apart, each
  // spacing drawn within +-15 %; 0: none.
  double pole_spacing_m = 0.0;
  double pole_height_m = 8.0;
  double pole_offset_m = 0.6;  // beyond the verge's outer edge, metres
  // Sign posts with one plate facing the traffic, per km and side (Poisson).
  double signs_per_km = 0.0;
  // The share of each side's length lined by buildings, [0, 0.95]; 0: none. Lengths along the
  // road are uniform in [building_length_min_m, building_length_max_m], depths in [8, 20] m,
  // heights uniform in [building_height_min_m, building_height_max_m], each facade set back
  // uniformly in [building_setback_min_m, building_setback_max_m] beyond the pole line.
  double building_frontage = 0.0;
  double building_length_min_m = 10.0;
  double building_length_max_m = 40.0;
  double building_height_min_m = 6.0;
  double building_height_max_m = 20.0;
  double building_setback_min_m = 1.0;
  double building_setback_max_m = 8.0;
  // Radar cross-section of one scattering centre (dBsm, mean of a normal in dB, each object its
  // own draw with rcs_sigma_db): a metal pole, a flat plate facing the road, a facade.
  double pole_rcs_dbsm = 5.0;
  double sign_rcs_dbsm = 10.0;
  double building_rcs_dbsm = 10.0;
  double rcs_sigma_db = 4.0;

  template <class A>
  void Serialize(A* a) {
    a->Visit("pole_spacing_m", &pole_spacing_m);
    a->Visit("pole_height_m", &pole_height_m);
    a->Visit("pole_offset_m", &pole_offset_m);
    a->Visit("signs_per_km", &signs_per_km);
    a->Visit("building_frontage", &building_frontage);
    a->Visit("building_length_min_m", &building_length_min_m);
    a->Visit("building_length_max_m", &building_length_max_m);
    a->Visit("building_height_min_m", &building_height_min_m);
    a->Visit("building_height_max_m", &building_height_max_m);
    a->Visit("building_setback_min_m", &building_setback_min_m);
    a->Visit("building_setback_max_m", &building_setback_max_m);
    a->Visit("pole_rcs_dbsm", &pole_rcs_dbsm);
    a->Visit("sign_rcs_dbsm", &sign_rcs_dbsm);
    a->Visit("building_rcs_dbsm", &building_rcs_dbsm);
    a->Visit("rcs_sigma_db", &rcs_sigma_db);
  }

  bool empty() const { return pole_spacing_m <= 0 && signs_per_km <= 0 && building_frontage <= 0; }
  // The checks, with keys relative to this struct (core/validator.h).
  void Validate(const Validator& v) const;
};

enum class RoadsideKind { kPole, kSign, kBuilding };
std::string_view ToString(RoadsideKind kind);  // "pole", "sign", "building"

// One object: a box on the ground (a pole's or a sign's box is its post's), in world x, y.
struct RoadsideObject {
  RoadsideKind kind = RoadsideKind::kPole;
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();
  double heading_deg = 0.0;  // its length runs along this (the road's heading where it stands)
  double length_m = 0.2;
  double width_m = 0.2;
  double height_m = 8.0;
  // Which of its long sides faces the road: +1 its left (+y of its heading), -1 its right.
  double road_side = 1.0;
  double rcs_dbsm = 5.0;  // this object's mean RCS per scattering centre
  Eigen::Vector3f colour_rgb = Eigen::Vector3f(0.5f, 0.5f, 0.5f);  // linear 0..1
};

// The objects beside `road` (both sides, over its whole length), drawn from `seed`: the same
// spec, road and seed give the same list. Throws radcam::Error for an invalid spec.
std::vector<RoadsideObject> PlaceRoadside(const RoadGeometry& road, const RoadsideSpec& spec,
                                          std::uint64_t seed);

}  // namespace radcam
