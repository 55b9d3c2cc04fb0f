#include "radcam/core/roadside.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "radcam/core/error.h"

namespace radcam {
namespace {

RoadsideSpec Town() {
  RoadsideSpec spec;
  spec.pole_spacing_m = 30;
  spec.signs_per_km = 10;
  spec.building_frontage = 0.6;
  return spec;
}

// On an arc, so that "beside the road" is not just "|y| large": every object stands beyond the
// verge's outer edge on its side, with its road-facing side towards the road; poles come every
// 30 m +-15 %, and buildings line about the share of each side asked for without overlapping.
GTEST_TEST(Roadside, ObjectsStandBesideTheRoadAsTheSpecAsks) {
  RoadSpec road_spec;
  road_spec.alignment = Alignment::kArc;
  road_spec.curve_radius_m = 900;
  road_spec.length_m = 2000;
  const RoadGeometry road(road_spec);
  const std::vector<RoadsideObject> objects = PlaceRoadside(road, Town(), 5);
  std::map<RoadsideKind, int> n;
  std::map<double, std::vector<std::pair<double, double>>> frontage;  // side -> [s0, s1]
  std::map<double, std::vector<double>> pole_stations;
  for (const RoadsideObject& o : objects) {
    ++n[o.kind];
    const auto [s, lateral] = road.StationAndOffset(o.centre_m);
    const double side = lateral < 0 ? -1.0 : 1.0;
    const double edge = std::abs(road.VergeOuterEdgeOffset(Carriageway::kForward));
    // The near face (half the depth towards the road) is beyond the verge and the pole line.
    EXPECT_GT(std::abs(lateral) - 0.5 * o.width_m, edge) << ToString(o.kind) << " at s " << s;
    // road_side points from the object towards the road: towards decreasing |lateral|.
    const double heading = o.heading_deg * M_PI / 180.0;
    const Eigen::Vector2d left(-std::sin(heading), std::cos(heading));
    const Eigen::Vector2d towards = o.centre_m + o.road_side * left;
    EXPECT_LT(std::abs(road.StationAndOffset(towards).second), std::abs(lateral));
    if (o.kind == RoadsideKind::kPole) pole_stations[side].push_back(s);
    if (o.kind == RoadsideKind::kBuilding) {
      EXPECT_GE(o.height_m, 6.0);
      EXPECT_LE(o.height_m, 20.0);
      frontage[side].push_back({s - 0.5 * o.length_m, s + 0.5 * o.length_m});
    }
  }
  EXPECT_GT(n[RoadsideKind::kSign], 20);
  EXPECT_LT(n[RoadsideKind::kSign], 70);
  for (auto& [side, stations] : pole_stations) {
    std::sort(stations.begin(), stations.end());
    for (std::size_t i = 1; i < stations.size(); ++i) {
      EXPECT_GE(stations[i] - stations[i - 1], 30 * 0.85 - 0.5);
      EXPECT_LE(stations[i] - stations[i - 1], 30 * 1.15 + 0.5);
    }
    EXPECT_NEAR(static_cast<double>(stations.size()), 2000.0 / 30, 5);
  }
  ASSERT_EQ(frontage.size(), 2u);
  for (auto& [side, spans] : frontage) {
    std::sort(spans.begin(), spans.end());
    double lined = 0;
    for (std::size_t i = 0; i < spans.size(); ++i) {
      lined += std::min(spans[i].second, 2000.0) - spans[i].first;
      if (i > 0) {
        EXPECT_GE(spans[i].first, spans[i - 1].second + 1.9);
      }
    }
    EXPECT_NEAR(lined / 2000, 0.6, 0.15) << "side " << side;
  }
}

GTEST_TEST(Roadside, TheSameSeedGivesTheSameObjectsAndNoneByDefault) {
  const RoadGeometry road{RoadSpec{}};
  const auto a = PlaceRoadside(road, Town(), 7), b = PlaceRoadside(road, Town(), 7);
  const auto c = PlaceRoadside(road, Town(), 8);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].centre_m, b[i].centre_m);
    EXPECT_EQ(a[i].rcs_dbsm, b[i].rcs_dbsm);
  }
  EXPECT_TRUE(a.size() != c.size() || a[0].centre_m != c[0].centre_m);
  EXPECT_TRUE(RoadsideSpec{}.empty());
  EXPECT_TRUE(PlaceRoadside(road, RoadsideSpec{}, 7).empty());
}

GTEST_TEST(Roadside, InvalidSpecsNameTheKeyAndValue) {
  const RoadGeometry road{RoadSpec{}};
  RoadsideSpec spec = Town();
  spec.building_frontage = 1.5;
  try {
    PlaceRoadside(road, spec, 1);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("roadside.building_frontage"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("1.5"), std::string::npos) << e.what();
  }
  spec = Town();
  spec.building_height_max_m = 3;  // below the minimum
  EXPECT_THROW(PlaceRoadside(road, spec, 1), Error);
  spec = Town();
  spec.pole_spacing_m = 2;
  EXPECT_THROW(PlaceRoadside(road, spec, 1), Error);
}

}  // namespace
}  // namespace radcam
