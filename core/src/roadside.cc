#include "radcam/core/roadside.h"

#include <algorithm>
#include <cmath>

#include "radcam/core/error.h"
#include "radcam/core/format.h"
#include "radcam/core/random.h"

namespace radcam {
namespace {

constexpr std::uint64_t kPoleStream = 1, kSignStream = 2, kBuildingStream = 3;

// Colours in linear RGB: render and radar share the object, not a material table.
const Eigen::Vector3f kFacades[] = {{0.36f, 0.35f, 0.33f}, {0.50f, 0.42f, 0.30f},
                                    {0.62f, 0.61f, 0.58f}, {0.33f, 0.12f, 0.07f},
                                    {0.16f, 0.20f, 0.25f}, {0.45f, 0.38f, 0.36f}};
const Eigen::Vector3f kPlates[] = {
    {0.02f, 0.10f, 0.35f}, {0.02f, 0.20f, 0.06f}, {0.80f, 0.80f, 0.78f}, {0.55f, 0.35f, 0.02f}};

struct Side {
  Carriageway carriageway;
  double outward;    // +1 when lateral offsets grow away from the road on this side
  double pole_line;  // lateral offset of the poles, metres
};

std::vector<Side> Sides(const RoadGeometry& road, const RoadsideSpec& spec) {
  std::vector<Side> sides;
  for (const Carriageway c : {Carriageway::kForward, Carriageway::kBackward}) {
    const double edge = road.VergeOuterEdgeOffset(c);
    const double outward = edge < 0 ? -1.0 : 1.0;
    sides.push_back({c, outward, edge + outward * spec.pole_offset_m});
  }
  return sides;
}

RoadsideObject At(const RoadGeometry& road, const Side& side, double s_m, double lateral_m) {
  RoadsideObject o;
  o.centre_m = road.PointAt(s_m, lateral_m);
  o.heading_deg = road.HeadingDegAt(s_m);
  // Lateral offsets grow to the left of increasing s: the road is on the object's right when
  // this side's offsets grow outward (to the left).
  o.road_side = -side.outward;
  return o;
}

double Exponential(Rng& rng, double mean) { return -mean * std::log(1.0 - rng.Uniform01()); }

}  // namespace

std::string_view ToString(RoadsideKind kind) {
  switch (kind) {
    case RoadsideKind::kPole:
      return "pole";
    case RoadsideKind::kSign:
      return "sign";
    case RoadsideKind::kBuilding:
      return "building";
  }
  return "?";
}

void RoadsideSpec::Validate(const Validator& v) const {
  v.NonNegative("pole_spacing_m", pole_spacing_m, "metres");
  if (pole_spacing_m > 0 && pole_spacing_m < 5) {
    v.Fail("pole_spacing_m",
           " must be 0 (none) or >= 5 metres, got " + FormatNumber(pole_spacing_m));
  }
  v.InRange("pole_height_m", pole_height_m, 2, 30, "metres");
  v.InRange("pole_offset_m", pole_offset_m, 0, 20, "metres");
  v.InRange("signs_per_km", signs_per_km, 0, 100, "signs per km and side");
  v.InRange("building_frontage", building_frontage, 0, 0.95, "");
  v.InRange("building_length_min_m", building_length_min_m, 3, 500, "metres");
  v.InRange("building_length_max_m", building_length_max_m, building_length_min_m, 500, "metres");
  v.InRange("building_height_min_m", building_height_min_m, 2, 300, "metres");
  v.InRange("building_height_max_m", building_height_max_m, building_height_min_m, 300, "metres");
  v.InRange("building_setback_min_m", building_setback_min_m, 0.5, 200, "metres");
  v.InRange("building_setback_max_m", building_setback_max_m, building_setback_min_m, 200,
            "metres");
  for (const auto& [key, value] :
       {std::pair{"pole_rcs_dbsm", pole_rcs_dbsm}, std::pair{"sign_rcs_dbsm", sign_rcs_dbsm},
        std::pair{"building_rcs_dbsm", building_rcs_dbsm}}) {
    v.InRange(key, value, -40, 60, "dBsm");
  }
  v.InRange("rcs_sigma_db", rcs_sigma_db, 0, 20, "dB");
}

std::vector<RoadsideObject> PlaceRoadside(const RoadGeometry& road, const RoadsideSpec& spec,
                                          std::uint64_t seed) {
  const Validator v("roadside.");
  spec.Validate(v);
  if (!v.ok()) throw Error(v.message());
  std::vector<RoadsideObject> out;
  const double length = road.length_m();
  const std::vector<Side> sides = Sides(road, spec);
  for (std::size_t k = 0; k < sides.size(); ++k) {
    const Side& side = sides[k];
    if (spec.pole_spacing_m > 0) {
      Rng rng(Rng::DeriveSeed(seed, 8 * k + kPoleStream));
      for (double s = rng.Uniform(0, spec.pole_spacing_m); s < length;
           s += spec.pole_spacing_m * rng.Uniform(0.85, 1.15)) {
        RoadsideObject o = At(road, side, s, side.pole_line);
        o.kind = RoadsideKind::kPole;
        o.length_m = o.width_m = 0.25;
        o.height_m = spec.pole_height_m;
        o.rcs_dbsm = rng.Normal(spec.pole_rcs_dbsm, spec.rcs_sigma_db);
        o.colour_rgb = {0.40f, 0.40f, 0.42f};
        out.push_back(o);
      }
    }
    if (spec.signs_per_km > 0) {
      Rng rng(Rng::DeriveSeed(seed, 8 * k + kSignStream));
      const double mean_gap = 1000.0 / spec.signs_per_km;
      for (double s = Exponential(rng, mean_gap); s < length; s += Exponential(rng, mean_gap)) {
        // The plate stands across the road, so its face is what oncoming radars see.
        RoadsideObject o = At(road, side, s, side.pole_line + side.outward * 0.4);
        o.kind = RoadsideKind::kSign;
        o.length_m = 0.1;
        o.width_m = rng.Uniform(0.6, 1.4);
        o.height_m = rng.Uniform(2.4, 3.2);
        o.rcs_dbsm = rng.Normal(spec.sign_rcs_dbsm, spec.rcs_sigma_db);
        o.colour_rgb = kPlates[static_cast<std::size_t>(rng.Uniform(0, 4)) % 4];
        out.push_back(o);
      }
    }
    if (spec.building_frontage > 0) {
      Rng rng(Rng::DeriveSeed(seed, 8 * k + kBuildingStream));
      const double mean_length = 0.5 * (spec.building_length_min_m + spec.building_length_max_m);
      const double mean_gap = mean_length * (1.0 - spec.building_frontage) / spec.building_frontage;
      for (double s = Exponential(rng, mean_gap); s < length;) {
        // The last one ends where the road does (stations beyond it would be clamped).
        const double len = std::min(
            rng.Uniform(spec.building_length_min_m, spec.building_length_max_m), length - s);
        const double depth = rng.Uniform(8.0, 20.0);
        const double setback =
            rng.Uniform(spec.building_setback_min_m, spec.building_setback_max_m);
        const double mid = s + 0.5 * len;
        RoadsideObject o =
            At(road, side, mid, side.pole_line + side.outward * (setback + 0.5 * depth));
        o.kind = RoadsideKind::kBuilding;
        o.length_m = len;
        o.width_m = depth;
        o.height_m = rng.Uniform(spec.building_height_min_m, spec.building_height_max_m);
        o.rcs_dbsm = rng.Normal(spec.building_rcs_dbsm, spec.rcs_sigma_db);
        o.colour_rgb = kFacades[static_cast<std::size_t>(rng.Uniform(0, 6)) % 6];
        out.push_back(o);
        s += len + std::max(2.0, Exponential(rng, mean_gap));
      }
    }
  }
  return out;
}

}  // namespace radcam
