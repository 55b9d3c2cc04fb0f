#include "radcam/render/renderer.h"

#include <cmath>
#include <cstring>
#include <iostream>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "meshes.h"
#include "radcam/core/error.h"
#include "radcam/core/projection.h"

namespace radcam::render {
namespace {

// One renderer for the whole file (context and static scene are built once): a straight 8-lane
// road, no sensor noise so that colours can be compared.
const RoadGeometry& Road() {
  static const RoadGeometry road{RoadSpec{}};
  return road;
}

RenderOptions QuietOptions() {
  RenderOptions o;
  o.effects.noise_sigma = 0.0;
  o.effects.vignetting = 0.0;
  o.gantry_stations_m = {300.0, 560.0};
  return o;
}

Renderer& SharedRenderer() {
  static Renderer renderer(Road(), QuietOptions());
  return renderer;
}

Renderer& BoxRenderer() {
  static Renderer renderer(Road(), [] {
    RenderOptions o = QuietOptions();
    o.vehicle_style = VehicleStyle::kBox;
    return o;
  }());
  return renderer;
}

// The station camera: 9 m above the central reserve at s = 300 m, looking along the forward
// carriageway (+x), pitched down 5 degrees; 25 mm lens on the 1920x1200 sensor.
const CameraModel kNative = CameraModel::FromFocalLength(25.0, 5.86, 1920, 1200);
Eigen::Isometry3d StationPose() { return LookAlong({300.0, -0.5, 9.0}, 0.0, 5.0); }

Vehicle MakeVehicle(std::uint32_t id, VehicleClass c, Carriageway cw, int lane, double s,
                    std::uint32_t variant = 0) {
  Vehicle v;
  v.id = id;
  v.vehicle_class = c;
  v.body_variant = variant;
  switch (c) {
    case VehicleClass::kCar:
      v.length_m = 4.6, v.width_m = 1.8, v.height_m = 1.5;
      break;
    case VehicleClass::kVan:
      v.length_m = 6.0, v.width_m = 2.05, v.height_m = 2.6;
      break;
    case VehicleClass::kTruck:
      v.length_m = 9.0, v.width_m = 2.5, v.height_m = 3.6;
      break;
    case VehicleClass::kTruckTrailer:
      v.length_m = 16.5, v.width_m = 2.55, v.height_m = 4.0;
      break;
    case VehicleClass::kBus:
      v.length_m = 12.0, v.width_m = 2.55, v.height_m = 3.4;
      break;
  }
  const Eigen::Vector2d p = Road().PointAt(s, Road().LaneCentreOffset(cw, lane));
  v.centre_m = {p.x(), p.y(), 0.0};
  v.heading_deg = Road().TravelHeadingDeg(cw, s);
  v.colour_rgb = {0.7f, 0.1f, 0.1f};
  return v;
}

// The pixel whose area contains (u, v): pixel (i, j) covers [i - 0.5, i + 0.5).
cv::Point PixelOf(const Eigen::Vector2d& uv) {
  return {static_cast<int>(std::floor(uv.x() + 0.5)), static_cast<int>(std::floor(uv.y() + 0.5))};
}

int CountId(const cv::Mat& ids, std::uint32_t id) {
  int n = 0;
  for (int v = 0; v < ids.rows; ++v) {
    for (int u = 0; u < ids.cols; ++u) n += ids.at<int>(v, u) == static_cast<int>(id);
  }
  return n;
}

// A spread of every class on both carriageways, placed so that no roof is hidden.
WorldState MixedTraffic() {
  WorldState w;
  const Carriageway F = Carriageway::kForward, B = Carriageway::kBackward;
  w.vehicles = {MakeVehicle(11, VehicleClass::kCar, F, 3, 345.0, 0),
                MakeVehicle(12, VehicleClass::kCar, F, 2, 370.0, 1),
                MakeVehicle(13, VehicleClass::kCar, F, 1, 400.0, 2),
                MakeVehicle(14, VehicleClass::kTruckTrailer, F, 0, 380.0, 1),
                MakeVehicle(15, VehicleClass::kVan, F, 2, 440.0),
                MakeVehicle(16, VehicleClass::kBus, F, 0, 470.0),
                MakeVehicle(17, VehicleClass::kTruck, B, 0, 420.0, 3),
                MakeVehicle(18, VehicleClass::kCar, B, 3, 350.0, 1),
                MakeVehicle(19, VehicleClass::kVan, B, 2, 390.0),
                MakeVehicle(20, VehicleClass::kBus, B, 1, 430.0)};
  return w;
}

// MixedTraffic and far vehicles too, a few pixels tall (the coarse level of detail).
WorldState MixedTrafficWithFarVehicles() {
  WorldState w = MixedTraffic();
  for (int k = 0; k < 8; ++k) {
    w.vehicles.push_back(MakeVehicle(100 + k, k % 2 ? VehicleClass::kCar : VehicleClass::kTruck,
                                     k % 3 ? Carriageway::kForward : Carriageway::kBackward, k % 4,
                                     520.0 + 60.0 * k));
  }
  return w;
}

void ExpectRoofCentresOnTheirVehicles(const CameraModel& camera, const RenderResult& r,
                                      const WorldState& w) {
  ASSERT_EQ(r.instance_ids.size(), cv::Size(camera.width, camera.height));
  ASSERT_EQ(r.visibility.size(), w.vehicles.size());
  for (std::size_t i = 0; i < w.vehicles.size(); ++i) {
    const Vehicle& v = w.vehicles[i];
    const Projection p =
        ProjectPoint(camera, StationPose(), v.centre_m + Eigen::Vector3d(0, 0, v.height_m));
    ASSERT_TRUE(p.in_image) << "vehicle " << v.id;
    const cv::Point px = PixelOf(p.uv);
    EXPECT_EQ(r.instance_ids.at<int>(px), static_cast<int>(v.id))
        << "vehicle " << v.id << " (" << ToString(v.vehicle_class) << ") roof centre at " << px;
    EXPECT_GT(r.visibility[i].visible_pixels, 0);
    EXPECT_EQ(r.visibility[i].id, v.id);
    EXPECT_TRUE(r.visibility[i].box.contains(px)) << "vehicle " << v.id;
  }
}

GTEST_TEST(Renderer, RoofCentreProjectsOntoItsVehicle) {
  const WorldState w = MixedTraffic();
  for (const auto& size : {cv::Size(960, 600), cv::Size(480, 300)}) {
    const CameraModel camera = kNative.Rescaled(size.width, size.height);
    const RenderResult r = SharedRenderer().Render(w, camera, StationPose(), 1);
    ASSERT_EQ(r.bgr.type(), CV_8UC3);
    ASSERT_EQ(r.instance_ids.type(), CV_32S);
    ExpectRoofCentresOnTheirVehicles(camera, r, w);
  }
}

GTEST_TEST(Renderer, RoofCentreProjectsOntoItsVehicleWithDistortion) {
  CameraModel camera = kNative.Rescaled(960, 600);
  camera.distortion = Distortion{-0.35, 0.2, 0.002, -0.001, 0.0};
  // The field of view widens with barrel distortion; shift the principal point off-centre too.
  camera.cx += 12.0;
  camera.cy -= 7.0;
  const WorldState w = MixedTraffic();
  const RenderResult r = SharedRenderer().Render(w, camera, StationPose(), 1);
  ExpectRoofCentresOnTheirVehicles(camera, r, w);
  // The same vehicles land elsewhere than without distortion: the distortion is applied.
  const RenderResult plain =
      SharedRenderer().Render(w, kNative.Rescaled(960, 600), StationPose(), 1);
  EXPECT_NE(cv::norm(r.instance_ids, plain.instance_ids, cv::NORM_L1), 0.0);
}

GTEST_TEST(Renderer, EmptyRoadHasNoVehiclePixels) {
  const CameraModel camera = kNative.Rescaled(240, 150);
  const RenderResult r = SharedRenderer().Render(WorldState{}, camera, StationPose(), 1);
  EXPECT_EQ(cv::countNonZero(r.instance_ids), 0);
  EXPECT_TRUE(r.visibility.empty());
  // The picture is not blank: sky at the top (top row first), road below.
  cv::Scalar stddev, mean;
  cv::meanStdDev(r.bgr, mean, stddev);
  EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 10.0);
  const cv::Scalar top = cv::mean(r.bgr.rowRange(0, 5)),
                   bottom = cv::mean(r.bgr.rowRange(140, 150));
  EXPECT_GT(top[0], bottom[0] + 30.0) << "the bright sky belongs at the top of the image";
  EXPECT_GT(top[0], top[2]) << "the sky is blue (channel 0 of BGR)";
}

// The markings are drawn where core's RoadGeometry puts the lines, on a curved road too: points
// on a dash, on the solid edge lines and in the gaps project onto bright and dark pixels.
GTEST_TEST(Renderer, MarkingsLieOnRoadGeometryLines) {
  RoadSpec spec;
  spec.alignment = Alignment::kArc;
  spec.length_m = 900;
  spec.curve_radius_m = 1500;
  spec.curve_direction = CurveDirection::kRight;
  const RoadGeometry road(spec);
  RenderOptions o = QuietOptions();
  o.trees = false;
  o.gantry_stations_m.clear();
  Renderer renderer(road, o);
  const CameraModel camera = kNative.Rescaled(960, 600);
  const Eigen::Vector2d c = road.PointAt(300.0, -0.5);
  const Eigen::Isometry3d pose = LookAlong({c.x(), c.y(), 9.0}, road.HeadingDegAt(300.0), 5.0);
  const RenderResult r = renderer.Render(WorldState{}, camera, pose, 1);
  auto grey = [&](double s, double lateral) {
    const Eigen::Vector2d p = road.PointAt(s, lateral);
    const Projection q = ProjectPoint(camera, pose, {p.x(), p.y(), 0.0});
    EXPECT_TRUE(q.in_image) << s << " " << lateral;
    if (!q.in_image) return -1000.0;
    const cv::Vec3b b = r.bgr.at<cv::Vec3b>(PixelOf(q.uv));
    return (b[0] + b[1] + b[2]) / 3.0;
  };
  int bright = 0, dark = 0;
  for (Carriageway cw : {Carriageway::kForward, Carriageway::kBackward}) {
    const double side = cw == Carriageway::kForward ? -1.0 : 1.0;
    for (double s : {399.0, 417.0, 453.0}) {  // s mod 18 = 3: in the middle of a dash
      const double boundary = road.LaneCentreOffset(cw, 1) + side * 0.5 * spec.lane_width_m;
      const double centre = road.LaneCentreOffset(cw, 1);
      const double lane_line = grey(s, boundary), lane_centre = grey(s, centre);
      const double gap = grey(s + 9.0, boundary);  // s mod 18 = 12: between two dashes
      const double edge = grey(s, road.LanesOuterEdgeOffset(cw) + side * 0.15);
      const double inner = grey(s, road.LanesInnerEdgeOffset(cw) - side * 0.15);
      EXPECT_GT(lane_line, lane_centre + 60) << "dash at s = " << s;
      EXPECT_GT(edge, lane_centre + 60) << "edge line at s = " << s;
      EXPECT_GT(inner, lane_centre + 60) << "inner edge line at s = " << s;
      EXPECT_LT(gap, lane_centre + 25) << "gap at s = " << s + 9.0;
      bright += 3;
      dark += 2;
    }
  }
  EXPECT_EQ(bright + dark, 30);
}

GTEST_TEST(Renderer, VehicleBehindTruckIsAbsent) {
  const CameraModel camera = kNative.Rescaled(480, 300);
  WorldState w;
  w.vehicles = {MakeVehicle(5, VehicleClass::kTruckTrailer, Carriageway::kForward, 3, 345.0),
                MakeVehicle(6, VehicleClass::kCar, Carriageway::kForward, 3, 358.0)};
  const RenderResult r = SharedRenderer().Render(w, camera, StationPose(), 1);
  EXPECT_GT(CountId(r.instance_ids, 5), 100);
  EXPECT_EQ(CountId(r.instance_ids, 6), 0);
  EXPECT_EQ(r.visibility[1].visible_pixels, 0);
  EXPECT_EQ(r.visibility[1].visible_fraction, 0.0);
  EXPECT_TRUE(r.visibility[1].box.empty());
  EXPECT_GT(r.visibility[1].unoccluded_pixels, 20) << "it would be seen without the truck";
  // Without the truck the car is there.
  WorldState alone;
  alone.vehicles = {w.vehicles[1]};
  const RenderResult r2 = SharedRenderer().Render(alone, camera, StationPose(), 1);
  EXPECT_EQ(CountId(r2.instance_ids, 6), r.visibility[1].unoccluded_pixels);
  EXPECT_EQ(r2.visibility[0].visible_fraction, 1.0);
}

// Roadside objects are part of the static scene: seen from a car on the forward carriageway, a
// building beyond the verge fills the pixels where its facade projects (no vehicle id there),
// hides a car standing behind it, and a street light in front of it shows where it stands.
GTEST_TEST(Renderer, RoadsideObjectsAreDrawnAndHideWhatIsBehindThem) {
  RenderOptions o = QuietOptions();
  o.trees = false;
  o.gantry_stations_m.clear();
  RoadsideObject building;
  building.kind = RoadsideKind::kBuilding;
  building.centre_m = Eigen::Vector2d(360, -29.6);  // facade at y = -24.6, 3 m beyond the verge
  building.length_m = 24;
  building.width_m = 10;
  building.height_m = 12;
  building.road_side = 1;
  building.colour_rgb = {0.5f, 0.42f, 0.3f};
  RoadsideObject pole;
  pole.centre_m = Eigen::Vector2d(330, -21.6);
  pole.height_m = 8;
  const Eigen::Isometry3d pose = LookAlong({300.0, -10.0, 1.5}, -20.0, 0.0);
  const CameraModel camera = kNative.Rescaled(480, 300);
  Renderer plain(Road(), o), town(Road(), o, {building, pole});
  Vehicle hidden = MakeVehicle(3, VehicleClass::kCar, Carriageway::kForward, 0, 362.0);
  hidden.centre_m = Eigen::Vector3d(362, -33, 0);  // behind the facade
  WorldState w;
  w.vehicles = {hidden};
  const RenderResult a = plain.Render(w, camera, pose, 1), b = town.Render(w, camera, pose, 1);
  auto pixel = [&](const RenderResult& r, const Eigen::Vector3d& p) {
    const Projection q = ProjectPoint(camera, pose, p);
    EXPECT_TRUE(q.in_image) << p.transpose();
    return std::pair(r.bgr.at<cv::Vec3b>(PixelOf(q.uv)), r.instance_ids.at<int>(PixelOf(q.uv)));
  };
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(356, -24.6, 6.5), Eigen::Vector3d(330, -21.6, 5)}) {
    const auto [before, id_before] = pixel(a, p);
    const auto [after, id_after] = pixel(b, p);
    EXPECT_GT(cv::norm(cv::Vec3d(before) - cv::Vec3d(after)), 30.0) << p.transpose();
    EXPECT_EQ(id_after, 0);
  }
  EXPECT_GT(a.visibility[0].visible_pixels, 20) << "the car is in view without the building";
  EXPECT_EQ(b.visibility[0].visible_pixels, 0);
  EXPECT_EQ(b.visibility[0].unoccluded_pixels, a.visibility[0].unoccluded_pixels);
  EXPECT_GT(town.StaticTriangleCount(), plain.StaticTriangleCount());
}

// At night the car that carries the camera lights the road ahead with its low beams (automatic
// ego_headlights): a road point 15 m ahead in its lane is several times brighter with the ego in
// the world than without it, a point 40 degrees to the side (outside the beam) and the sky are not;
// by day the beams change nothing.
GTEST_TEST(Renderer, TheEgosHeadlightsLightTheRoadAheadAtNight) {
  // A wide lens (86 deg), so that the image also shows road outside the beam.
  const CameraModel camera = CameraModel::FromFocalLength(6.0, 5.86, 1920, 1200).Rescaled(480, 300);
  Vehicle ego;
  ego.id = 99;
  ego.centre_m = Eigen::Vector3d(300, -10, 0);
  ego.heading_deg = 0;
  ego.length_m = 4.8;
  const Eigen::Isometry3d pose = LookAlong({301.0, -10.0, 1.4}, 0.0, 2.0);
  for (const double hour : {23.0, 12.0}) {
    RenderOptions o = QuietOptions();
    o.time_of_day_h = hour;
    Renderer renderer(Road(), o);
    WorldState lit, dark;
    lit.ego = ego;
    const RenderResult a = renderer.Render(lit, camera, pose, 1);
    const RenderResult b = renderer.Render(dark, camera, pose, 1);
    auto grey = [&](const RenderResult& r, const Eigen::Vector3d& p) {
      const Projection q = ProjectPoint(camera, pose, p);
      EXPECT_TRUE(q.in_image) << p.transpose();
      const cv::Vec3b c = r.bgr.at<cv::Vec3b>(PixelOf(q.uv));
      return (c[0] + c[1] + c[2]) / 3.0;
    };
    const Eigen::Vector3d ahead(318, -10, 0), aside(318, 4, 0.0);  // aside: 40 deg off the beam
    if (hour == 23.0) {
      EXPECT_GT(grey(a, ahead), 3 * grey(b, ahead) + 20) << grey(a, ahead) << " " << grey(b, ahead);
      EXPECT_NEAR(grey(a, aside), grey(b, aside), 3.0);
    } else {
      EXPECT_NEAR(grey(a, ahead), grey(b, ahead), 1e-9);
    }
    EXPECT_NEAR(a.bgr.at<cv::Vec3b>(5, 240)[0], b.bgr.at<cv::Vec3b>(5, 240)[0], 1.0);  // sky
  }
}

// A wet road (rain) under an overcast sky: seen steeply from above the asphalt darkens (water
// fills its pores, little is mirrored at near-normal incidence); seen at a grazing angle from a
// car it mirrors the bright sky; the grass beside it is as it was.
GTEST_TEST(Renderer, AWetRoadDarkensBelowAndMirrorsTheSkyFarAhead) {
  const CameraModel camera = CameraModel::FromFocalLength(6.0, 5.86, 1920, 1200).Rescaled(480, 300);
  RenderOptions dry_options = WithPreset(QuietOptions(), Preset::kOvercast);
  dry_options.trees = false;
  dry_options.gantry_stations_m.clear();
  RenderOptions wet_options = dry_options;
  wet_options.road_wetness = 1.0;
  Renderer dry(Road(), dry_options), wet(Road(), wet_options);
  const WorldState empty;
  const Eigen::Vector2d lane =
      Road().PointAt(300, Road().LaneCentreOffset(Carriageway::kForward, 1));
  auto grey = [&](const RenderResult& r, const Eigen::Isometry3d& pose, const Eigen::Vector3d& p) {
    const Projection q = ProjectPoint(camera, pose, p);
    EXPECT_TRUE(q.in_image) << p.transpose();
    const cv::Vec3b c = r.bgr.at<cv::Vec3b>(PixelOf(q.uv));
    return (c[0] + c[1] + c[2]) / 3.0;
  };
  // From 9 m above the lane, looking 60 deg down at it.
  const Eigen::Isometry3d above = LookAlong({lane.x() - 5.2, lane.y(), 9.0}, 0.0, 60.0);
  const Eigen::Vector3d below(lane.x(), lane.y(), 0.0);
  const double dry_below = grey(dry.Render(empty, camera, above, 1), above, below);
  const double wet_below = grey(wet.Render(empty, camera, above, 1), above, below);
  EXPECT_LT(wet_below, dry_below - 3) << wet_below << " against " << dry_below;
  // From a car's camera 1.4 m above the lane, 150 m ahead along it; and the verge's grass.
  const Eigen::Isometry3d car = LookAlong({lane.x() - 150, lane.y(), 1.4}, 0.0, 1.0);
  const RenderResult d = dry.Render(empty, camera, car, 1), w = wet.Render(empty, camera, car, 1);
  EXPECT_GT(grey(w, car, below), grey(d, car, below) + 20)
      << grey(w, car, below) << " against " << grey(d, car, below);
  const double verge = Road().ShoulderOuterEdgeOffset(Carriageway::kForward) - 2.0;
  const Eigen::Vector2d g = Road().PointAt(300 - 120, verge);
  EXPECT_NEAR(grey(w, car, {g.x(), g.y(), 0.0}), grey(d, car, {g.x(), g.y(), 0.0}), 1.0);
  wet_options.road_wetness = 1.5;
  std::string why;
  EXPECT_FALSE(wet_options.IsValid(&why));
  EXPECT_EQ(why, "render.road_wetness must be in [0, 1], got 1.5");
}

GTEST_TEST(Renderer, VisibleFractionOfPartlyHiddenVehicle) {
  const CameraModel camera = kNative.Rescaled(480, 300);
  WorldState w;
  // A van behind a truck one lane further out: partly hidden.
  w.vehicles = {MakeVehicle(1, VehicleClass::kTruck, Carriageway::kForward, 2, 340.0),
                MakeVehicle(2, VehicleClass::kVan, Carriageway::kForward, 1, 352.0)};
  const RenderResult r = SharedRenderer().Render(w, camera, StationPose(), 1);
  const VehicleVisibility& van = r.visibility[1];
  EXPECT_GT(van.visible_fraction, 0.05);
  EXPECT_LT(van.visible_fraction, 0.95);
  EXPECT_EQ(van.visible_pixels, CountId(r.instance_ids, 2));
  EXPECT_NEAR(van.visible_fraction, double(van.visible_pixels) / van.unoccluded_pixels, 1e-12);
  WorldState alone;
  alone.vehicles = {w.vehicles[1]};
  const RenderResult r2 = SharedRenderer().Render(alone, camera, StationPose(), 1);
  EXPECT_EQ(r2.visibility[0].visible_pixels, van.unoccluded_pixels);
  EXPECT_EQ(r2.visibility[0].unoccluded_pixels, van.unoccluded_pixels);
  // Its box is the box of its pixels.
  const cv::Mat mask = r.instance_ids == 2;
  EXPECT_EQ(cv::boundingRect(mask), van.box);
  EXPECT_EQ(r.visibility[0].visible_fraction, 1.0);
}

// The projected box corners agree with the drawn silhouette within 1 px at 1920x1200.
GTEST_TEST(Renderer, BoxSilhouetteMatchesProjectedCornersAtNativeResolution) {
  WorldState w;
  w.vehicles = {MakeVehicle(1, VehicleClass::kCar, Carriageway::kForward, 2, 352.0),
                MakeVehicle(2, VehicleClass::kTruck, Carriageway::kForward, 0, 400.0),
                MakeVehicle(3, VehicleClass::kVan, Carriageway::kBackward, 1, 380.0),
                MakeVehicle(4, VehicleClass::kCar, Carriageway::kBackward, 3, 420.0)};
  w.vehicles[0].heading_deg = 12.0;  // changing lanes
  w.vehicles[2].heading_deg = 171.0;
  const RenderResult r = BoxRenderer().Render(w, kNative, StationPose(), 3);
  for (std::size_t i = 0; i < w.vehicles.size(); ++i) {
    const Vehicle& v = w.vehicles[i];
    std::vector<cv::Point2f> corners;
    for (const Eigen::Vector3d& c : VehicleBoxCorners(v)) {
      const Projection p = ProjectPoint(kNative, StationPose(), c);
      ASSERT_TRUE(p.in_image) << "vehicle " << v.id;
      corners.emplace_back(static_cast<float>(p.uv.x()), static_cast<float>(p.uv.y()));
    }
    std::vector<cv::Point2f> hull;
    cv::convexHull(corners, hull);
    const cv::Rect bounds = cv::boundingRect(hull);
    int checked = 0, wrong = 0;
    for (int y = bounds.y - 4; y <= bounds.y + bounds.height + 4; ++y) {
      for (int x = bounds.x - 4; x <= bounds.x + bounds.width + 4; ++x) {
        const double d = cv::pointPolygonTest(hull, cv::Point2f(float(x), float(y)), true);
        if (std::abs(d) <= 1.0) continue;
        ++checked;
        const bool mine = r.instance_ids.at<int>(y, x) == static_cast<int>(v.id);
        wrong += (d > 1.0) != mine;
      }
    }
    EXPECT_GT(checked, 1000) << "vehicle " << v.id;
    EXPECT_EQ(wrong, 0) << "vehicle " << v.id << ": pixels more than 1 px from the silhouette";
    // The box of visible pixels is the box of the corners, within 1 px.
    const cv::Rect box = r.visibility[i].box;
    float cx0 = 1e9f, cy0 = 1e9f, cx1 = -1e9f, cy1 = -1e9f;
    for (const cv::Point2f& p : hull) {
      cx0 = std::min(cx0, p.x), cx1 = std::max(cx1, p.x);
      cy0 = std::min(cy0, p.y), cy1 = std::max(cy1, p.y);
    }
    // The drawn edges lie half a pixel outside the outermost covered pixel centres.
    EXPECT_NEAR(box.x - 0.5, cx0, 1.0);
    EXPECT_NEAR(box.y - 0.5, cy0, 1.0);
    EXPECT_NEAR(box.x + box.width - 0.5, cx1, 1.0);
    EXPECT_NEAR(box.y + box.height - 0.5, cy1, 1.0);
    EXPECT_EQ(r.visibility[i].visible_fraction, 1.0);
  }
}

// With lens distortion, the box of a vehicle's pixels is the box of its projected edges.
GTEST_TEST(Renderer, BoxSilhouetteMatchesProjectedEdgesWithDistortion) {
  CameraModel camera = kNative.Rescaled(960, 600);
  camera.distortion = Distortion{-0.5, 0.2, 0.0015, 0.001, 0.0};
  WorldState w;
  w.vehicles = {MakeVehicle(1, VehicleClass::kTruck, Carriageway::kForward, 0, 375.0),
                MakeVehicle(2, VehicleClass::kVan, Carriageway::kBackward, 0, 380.0),
                MakeVehicle(3, VehicleClass::kCar, Carriageway::kForward, 3, 360.0)};
  const RenderResult r = BoxRenderer().Render(w, camera, StationPose(), 3);
  for (std::size_t i = 0; i < w.vehicles.size(); ++i) {
    const std::vector<Eigen::Vector3d> c = VehicleBoxCorners(w.vehicles[i]);
    const int edges[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                              {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
    double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9, plain_x0 = 1e9, plain_x1 = -1e9;
    for (const auto& e : edges) {
      for (int k = 0; k <= 400; ++k) {
        const Eigen::Vector3d p = c[e[0]] + (c[e[1]] - c[e[0]]) * (k / 400.0);
        const Projection q = ProjectPoint(camera, StationPose(), p);
        ASSERT_TRUE(q.in_image);
        const Projection plain = ProjectPoint(kNative.Rescaled(960, 600), StationPose(), p);
        plain_x0 = std::min(plain_x0, plain.uv.x()), plain_x1 = std::max(plain_x1, plain.uv.x());
        x0 = std::min(x0, q.uv.x()), x1 = std::max(x1, q.uv.x());
        y0 = std::min(y0, q.uv.y()), y1 = std::max(y1, q.uv.y());
      }
    }
    const cv::Rect box = r.visibility[i].box;
    ASSERT_FALSE(box.empty());
    EXPECT_NEAR(box.x - 0.5, x0, 1.0) << "vehicle " << i;
    EXPECT_NEAR(box.y - 0.5, y0, 1.0) << "vehicle " << i;
    EXPECT_NEAR(box.x + box.width - 0.5, x1, 1.0) << "vehicle " << i;
    EXPECT_NEAR(box.y + box.height - 0.5, y1, 1.0) << "vehicle " << i;
    // The distortion moves the box by more than the tolerance, so the check means something.
    if (i < 2) {  // the two near the image's sides
      EXPECT_GT(std::abs(x0 - plain_x0) + std::abs(x1 - plain_x1), 4.0) << "vehicle " << i;
    }
  }
}

GTEST_TEST(Renderer, SameInputRendersByteIdenticalImages) {
  const CameraModel camera = kNative.Rescaled(240, 150);
  RenderOptions o = QuietOptions();
  o.effects.noise_sigma = 3.0;
  o.effects.blur_px = 0.7;
  const WorldState w = MixedTraffic();
  Renderer a(Road(), o);
  const RenderResult r1 = a.Render(w, camera, StationPose(), 42);
  const RenderResult r2 = a.Render(w, camera, StationPose(), 42);
  Renderer b(Road(), o);
  const RenderResult r3 = b.Render(w, camera, StationPose(), 42);
  for (const RenderResult* r : {&r2, &r3}) {
    ASSERT_EQ(r->bgr.size(), r1.bgr.size());
    EXPECT_EQ(std::memcmp(r->bgr.data, r1.bgr.data, r1.bgr.total() * r1.bgr.elemSize()), 0);
    EXPECT_EQ(std::memcmp(r->instance_ids.data, r1.instance_ids.data,
                          r1.instance_ids.total() * r1.instance_ids.elemSize()),
              0);
  }
  // Another seed: other sensor noise, the same geometry.
  const RenderResult r4 = a.Render(w, camera, StationPose(), 43);
  EXPECT_GT(cv::norm(r4.bgr, r1.bgr, cv::NORM_L1), 0.0);
  EXPECT_EQ(cv::norm(r4.instance_ids, r1.instance_ids, cv::NORM_L1), 0.0);
}

// Through a fixed view the static scene is drawn once and each later frame starts from a copy of
// it: every frame of a sequence (vehicles moving, none, another view and back) is the frame a
// fresh renderer draws whole, byte for byte, with supersampling (ground per pixel), with the ids
// drawn in the colour pass, and with multisampling; by low sun, so that the vehicles' shadows
// meet the trees' and the gantries'.
GTEST_TEST(Renderer, FramesThroughAKeptStaticSceneAreTheFramesDrawnWhole) {
  const CameraModel camera = kNative.Rescaled(240, 150);
  const WorldState a = MixedTrafficWithFarVehicles();
  WorldState b = a;
  for (Vehicle& v : b.vehicles) v.centre_m.x() += 7.0;  // a moment later
  const WorldState empty;
  const Eigen::Isometry3d other = LookAlong({420.0, -0.5, 7.0}, 1.0, 4.0);
  const std::vector<std::pair<const WorldState*, Eigen::Isometry3d>> sequence = {
      {&a, StationPose()}, {&b, StationPose()}, {&empty, StationPose()},
      {&a, other},         {&b, StationPose()}, {&a, StationPose()}};
  struct Case {
    const char* name;
    int supersampling, samples;
  };
  for (const Case& c : {Case{"supersampled", 3, 1}, Case{"ids in the colour pass", 1, 1},
                        Case{"multisampled", 1, 4}}) {
    RenderOptions o = QuietOptions();
    o.time_of_day_h = 8.0;
    o.supersampling = c.supersampling;
    o.samples = c.samples;
    Renderer kept(Road(), o);
    for (std::size_t k = 0; k < sequence.size(); ++k) {
      const auto& [world, pose] = sequence[k];
      const RenderResult r = kept.Render(*world, camera, pose, 7);
      Renderer fresh(Road(), o);
      const RenderResult whole = fresh.Render(*world, camera, pose, 7);
      ASSERT_EQ(r.bgr.size(), whole.bgr.size());
      EXPECT_EQ(cv::norm(r.bgr, whole.bgr, cv::NORM_L1), 0.0) << c.name << ", frame " << k;
      EXPECT_EQ(cv::norm(r.instance_ids, whole.instance_ids, cv::NORM_L1), 0.0)
          << c.name << ", frame " << k;
      ASSERT_EQ(r.visibility.size(), whole.visibility.size());
      for (std::size_t i = 0; i < r.visibility.size(); ++i) {
        EXPECT_EQ(r.visibility[i].visible_pixels, whole.visibility[i].visible_pixels);
        EXPECT_EQ(r.visibility[i].unoccluded_pixels, whole.visibility[i].unoccluded_pixels);
      }
    }
  }
}

// Anti-aliasing changes the colour image only: the instance buffer stays the pixel-centre one.
GTEST_TEST(Renderer, AntiAliasingKeepsTheInstanceBuffer) {
  CameraModel camera = kNative.Rescaled(240, 150);
  const WorldState w = MixedTrafficWithFarVehicles();
  const RenderResult plain = SharedRenderer().Render(w, camera, StationPose(), 1);
  for (int variant = 0; variant < 2; ++variant) {
    RenderOptions o = QuietOptions();
    (variant == 0 ? o.samples : o.supersampling) = variant == 0 ? 4 : 2;
    Renderer r(Road(), o);
    const RenderResult aa = r.Render(w, camera, StationPose(), 1);
    EXPECT_EQ(cv::norm(aa.instance_ids, plain.instance_ids, cv::NORM_L1), 0.0) << variant;
    const double diff = cv::norm(aa.bgr, plain.bgr, cv::NORM_L1) / aa.bgr.total();
    EXPECT_GT(diff, 0.2) << variant;   // edges and textures are smoothed
    EXPECT_LT(diff, 20.0) << variant;  // but it is the same picture
    // With distortion as well.
    camera.distortion = Distortion{-0.2, 0.05, 0, 0, 0};
    const RenderResult d1 = SharedRenderer().Render(w, camera, StationPose(), 1);
    const RenderResult d2 = r.Render(w, camera, StationPose(), 1);
    EXPECT_EQ(cv::norm(d1.instance_ids, d2.instance_ids, cv::NORM_L1), 0.0) << variant;
    camera.distortion = Distortion{};
  }
}

// With an odd supersampling factor the ids come from the colour pass's middle samples, which lie
// on the output pixels' centres: the same instance buffer but for the rasteriser's rounding at a
// few edge pixels (the same geometry at 3x the size), and the same visibility within a pixel.
GTEST_TEST(Renderer, OddSupersamplingPicksTheInstanceIdsAtThePixelCentres) {
  const CameraModel camera = kNative.Rescaled(240, 150);
  const WorldState w = MixedTrafficWithFarVehicles();
  const RenderResult plain = SharedRenderer().Render(w, camera, StationPose(), 1);
  RenderOptions o = QuietOptions();
  o.supersampling = 3;
  Renderer r(Road(), o);
  const RenderResult ss = r.Render(w, camera, StationPose(), 1);
  int vehicle_pixels = 0, differ = 0;
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      vehicle_pixels += plain.instance_ids.at<int>(v, u) != 0;
      differ += ss.instance_ids.at<int>(v, u) != plain.instance_ids.at<int>(v, u);
    }
  }
  ASSERT_GT(vehicle_pixels, 500);
  EXPECT_LE(differ, vehicle_pixels / 100) << differ << " of " << vehicle_pixels;
  ASSERT_EQ(ss.visibility.size(), plain.visibility.size());
  for (std::size_t i = 0; i < ss.visibility.size(); ++i) {
    const VehicleVisibility &a = ss.visibility[i], &b = plain.visibility[i];
    EXPECT_NEAR(a.visible_pixels, b.visible_pixels, 2 + 0.05 * b.visible_pixels) << i;
    EXPECT_EQ(a.unoccluded_pixels, b.unoccluded_pixels) << i;
    EXPECT_NEAR(a.box.x, b.box.x, 1) << i;
    EXPECT_NEAR(a.box.br().y, b.box.br().y, 1) << i;
  }
}

// Ground per pixel (the default with supersampling) shades the road, the terrain and the sky
// once per output pixel: the picture that shading every sample gives, within about a grey level
// (RMS), no darker or brighter on average, nearly as close to the camera's native frame scaled
// down, and the same ids; by day with shadows, on a wet road, at night, and through a lens with
// distortion (the figures it prints: docs/renderer.md, "Ground per pixel").
GTEST_TEST(Renderer, GroundPerPixelIsTheSupersampledPictureWithinAGreyLevel) {
  const WorldState w = MixedTrafficWithFarVehicles();
  auto rms = [](const cv::Mat& x, const cv::Mat& y) {
    return cv::norm(x, y, cv::NORM_L2) / std::sqrt(static_cast<double>(x.total() * 3));
  };
  struct Case {
    const char* name;
    int width;
    double road_wetness, time_of_day_h, k1;
  };
  for (const Case& c :
       {Case{"day 240", 240, 0, 11, 0}, Case{"day 480", 480, 0, 11, 0}, Case{"wet", 240, 1, 11, 0},
        Case{"night", 240, 0, 23, 0}, Case{"distorted", 240, 0, 11, -0.2}}) {
    CameraModel camera = kNative.Rescaled(c.width, c.width * 5 / 8);
    camera.distortion = Distortion{c.k1, 0, 0, 0, 0};
    RenderOptions o = QuietOptions();
    o.road_wetness = c.road_wetness;
    o.time_of_day_h = c.time_of_day_h;
    o.supersampling = 3;
    o.ground_per_pixel = false;
    Renderer every_sample(Road(), o);
    o.ground_per_pixel = true;
    Renderer per_pixel(Road(), o);
    const RenderResult a = every_sample.Render(w, camera, StationPose(), 1);
    const RenderResult b = per_pixel.Render(w, camera, StationPose(), 1);
    const double difference = rms(a.bgr, b.bgr);
    EXPECT_GT(difference, 0.0) << c.name;  // it is another path
    // The wet road's mirrored sky changes fastest across a pixel (Fresnel at grazing angles).
    EXPECT_LT(difference, c.road_wetness > 0 ? 2.0 : 1.5) << c.name;
    std::cout << c.name << ": RMS " << difference << " grey levels against every sample\n";
    const cv::Scalar mean_a = cv::mean(a.bgr), mean_b = cv::mean(b.bgr);
    for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(mean_a[ch], mean_b[ch], 0.3) << c.name;
    EXPECT_EQ(cv::norm(a.instance_ids, b.instance_ids, cv::NORM_L1), 0.0) << c.name;
    if (c.k1 == 0 && c.time_of_day_h == 11 && c.road_wetness == 0) {
      RenderOptions native_options = QuietOptions();
      Renderer native_renderer(Road(), native_options);
      const cv::Mat native = native_renderer.Render(w, kNative, StationPose(), 1).bgr;
      cv::Mat reference;
      cv::resize(native, reference, a.bgr.size(), 0, 0, cv::INTER_AREA);
      EXPECT_LT(rms(b.bgr, reference), rms(a.bgr, reference) + 0.4) << c.name;
      std::cout << c.name << ": against the native frame " << rms(a.bgr, reference)
                << " (every sample), " << rms(b.bgr, reference) << " (per pixel)\n";
    }
  }
}

GTEST_TEST(Renderer, ColoursComeOutInBgrOrder) {
  const CameraModel camera = kNative.Rescaled(240, 150);
  WorldState w;
  w.vehicles = {MakeVehicle(1, VehicleClass::kTruck, Carriageway::kForward, 2, 330.0)};
  w.vehicles[0].colour_rgb = {0.9f, 0.02f, 0.02f};  // red
  const RenderResult r = BoxRenderer().Render(w, camera, StationPose(), 1);
  const cv::Scalar mean = cv::mean(r.bgr, r.instance_ids == 1);
  EXPECT_GT(mean[2], mean[0] + 40.0);
  EXPECT_GT(mean[2], mean[1] + 40.0);
}

GTEST_TEST(Renderer, ZeroResolutionIsAClearError) {
  CameraModel camera = kNative.Rescaled(240, 150);
  camera.width = 0;
  try {
    SharedRenderer().Render(WorldState{}, camera, StationPose(), 1);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("camera.width"), std::string::npos) << e.what();
  }
  camera = kNative.Rescaled(240, 150);
  camera.height = 0;
  EXPECT_THROW(SharedRenderer().Render(WorldState{}, camera, StationPose(), 1), Error);
  // Beyond the GL's largest framebuffer.
  camera = kNative.Rescaled(240, 150);
  camera.width = 100000;
  EXPECT_THROW(SharedRenderer().Render(WorldState{}, camera, StationPose(), 1), Error);
}

GTEST_TEST(Renderer, VehicleIdsMustBeNonZeroAndUnique) {
  const CameraModel camera = kNative.Rescaled(240, 150);
  WorldState w;
  w.vehicles = {MakeVehicle(4, VehicleClass::kCar, Carriageway::kForward, 1, 350.0),
                MakeVehicle(4, VehicleClass::kVan, Carriageway::kForward, 2, 360.0)};
  try {
    SharedRenderer().Render(w, camera, StationPose(), 1);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "render: vehicles 0 and 1 of the WorldState share the id 4");
  }
  w.vehicles[1].id = 0;
  EXPECT_THROW(SharedRenderer().Render(w, camera, StationPose(), 1), Error);
}

GTEST_TEST(Renderer, ContextThatCannotBeCreatedIsAClearError) {
  RenderOptions o = QuietOptions();
  o.gl_major_version = 9;  // no OpenGL 9.0 anywhere
  o.gl_minor_version = 0;
  try {
    Renderer r(Road(), o);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("OSMesa could not create an OpenGL 9.0"),
              std::string::npos)
        << e.what();
  }
}

GTEST_TEST(Renderer, InvalidOptionsAreAClearError) {
  RenderOptions o;
  o.samples = 0;
  try {
    Renderer r(Road(), o);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "render.samples must be in [1, 16], got 0");
  }
  o.samples = 16;  // valid, but more than llvmpipe offers
  try {
    Renderer r(Road(), o);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("GL_MAX_SAMPLES"), std::string::npos) << e.what();
  }
}

// Planar shadows darken the ground only: vehicle pixels and the instance buffer stay the same.
GTEST_TEST(Renderer, ShadowsDarkenTheGroundOnly) {
  const CameraModel camera = kNative.Rescaled(240, 150);
  const WorldState w = MixedTraffic();
  RenderOptions o = QuietOptions();
  o.trees = false;
  o.gantry_stations_m.clear();
  Renderer with(Road(), o);
  o.shadows = false;
  Renderer without(Road(), o);
  const RenderResult a = with.Render(w, camera, StationPose(), 1);
  const RenderResult b = without.Render(w, camera, StationPose(), 1);
  EXPECT_EQ(cv::norm(a.instance_ids, b.instance_ids, cv::NORM_L1), 0.0);
  const cv::Mat vehicles = a.instance_ids != 0;
  EXPECT_EQ(cv::norm(a.bgr, b.bgr, cv::NORM_L1, vehicles), 0.0);
  cv::Mat darker;
  cv::Mat ga, gb;
  cv::cvtColor(a.bgr, ga, cv::COLOR_BGR2GRAY);
  cv::cvtColor(b.bgr, gb, cv::COLOR_BGR2GRAY);
  darker = gb > ga + 15;
  EXPECT_GT(cv::countNonZero(darker), 100) << "shadow pixels";
  cv::Mat lighter = ga > gb;
  EXPECT_EQ(cv::countNonZero(lighter), 0);
}

GTEST_TEST(Renderer, PresetsChangeThePicture) {
  const CameraModel camera = kNative.Rescaled(240, 150);
  const WorldState w = MixedTraffic();
  auto mean_of = [&](Preset p) {
    Renderer r(Road(), WithPreset(QuietOptions(), p));
    const RenderResult res = r.Render(w, camera, StationPose(), 1);
    const cv::Scalar m = cv::mean(res.bgr);
    return (m[0] + m[1] + m[2]) / 3.0;
  };
  const double day = mean_of(Preset::kDay), night = mean_of(Preset::kNight);
  EXPECT_GT(day, night + 50.0);
}

}  // namespace
}  // namespace radcam::render
