#include "radcam/refine/refine.h"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "radcam/core/decalibration.h"
#include "radcam/core/error.h"
#include "radcam/core/projection.h"
#include "radcam/core/rotation.h"
#include "radcam/refine/motion_pan.h"
#include "radcam/refine/verticals.h"

namespace radcam::refine {
namespace {

constexpr double kRadarHeightM = 7.5;  // above the road; the road is z = -7.5 in the radar frame

CameraModel Camera() {
  return CameraModel::FromFocalLength(25, 5.86, 1920, 1200).Rescaled(240, 150);
}

// Radar x forward, y left, z up; the camera 0.4 m above it, pitched 7 degrees down.
Eigen::Isometry3d TrueExtrinsic() {
  Eigen::Matrix3d axes;
  axes << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  Eigen::Isometry3d H = Eigen::Isometry3d::Identity();
  H.linear() = Eigen::AngleAxisd(7 * M_PI / 180, Eigen::Vector3d::UnitX()) * axes;
  H.translation() = H.linear() * Eigen::Vector3d(0.2, 0.3, -0.4);
  return H;
}

cv::Mat Background() {
  cv::Mat b(150, 240, CV_8UC3);
  for (int y = 0; y < b.rows; ++y)
    for (int x = 0; x < b.cols; ++x)
      b.at<cv::Vec3b>(y, x) = cv::Vec3b(90 + (x % 7), 100 + (y % 5), 110);
  return b;
}

// A frame of box-shaped vehicles receding from the radar (nearest face at `near_m` ahead,
// centred `lateral_m` left), drawn through the true extrinsic, and the radar detection of each,
// at the middle of its nearest face 0.5 m above the road.
struct Scene {
  cv::Mat image;
  std::vector<Eigen::Vector3d> detections;
};
Scene Draw(const std::vector<std::pair<double, double>>& vehicles, double reflection_m = 0.5) {
  const CameraModel cam = Camera();
  const Eigen::Isometry3d H = TrueExtrinsic();
  Scene s{Background(), {}};
  for (const auto& [near_m, lateral_m] : vehicles) {
    std::vector<cv::Point> corners;
    for (double dx : {0.0, 4.5})
      for (double dy : {-0.9, 0.9})
        for (double dz : {0.0, 1.5}) {
          const Projection p = ProjectPoint(
              cam, H, Eigen::Vector3d(near_m + dx, lateral_m + dy, -kRadarHeightM + dz));
          corners.emplace_back(static_cast<int>(std::lround(p.uv.x())),
                               static_cast<int>(std::lround(p.uv.y())));
        }
    std::vector<cv::Point> hull;
    cv::convexHull(corners, hull);
    cv::fillConvexPoly(s.image, hull, cv::Scalar(40, 40, 200));
    s.detections.emplace_back(near_m, lateral_m, -kRadarHeightM + reflection_m);
  }
  return s;
}

std::vector<Scene> Traffic(double reflection_m = 0.5) {
  std::vector<Scene> scenes;
  const double lanes[] = {-9, -5.5, -2, 1.5, 5};
  for (int f = 0; f < 6; ++f) {
    std::vector<std::pair<double, double>> v;
    for (int k = 0; k < 8; ++k) v.emplace_back(45 + 17 * k + 3 * f, lanes[(k + f) % 5]);
    scenes.push_back(Draw(v, reflection_m));
  }
  return scenes;
}

// A station's frames ready for the refinement: their lower edges against the median background
// and the frames pointing at them (and at the scenes' detections).
struct Station {
  std::vector<LowerEdgeDistance> edges;
  std::vector<RefineFrame> frames;
};
Station Prepare(const std::vector<Scene>& scenes) {
  std::vector<cv::Mat> images;
  for (const Scene& s : scenes) images.push_back(s.image);
  const cv::Mat background = MedianBackground(images);
  Station st;
  st.edges.reserve(scenes.size());
  for (const Scene& s : scenes) st.edges.emplace_back(s.image, background, RefineOptions{});
  for (std::size_t i = 0; i < scenes.size(); ++i)
    st.frames.push_back({&st.edges[i], &scenes[i].detections});
  return st;
}

// The start of every refinement here: the truth turned by tilt 0.7, pan -0.6, roll 1.5 degrees.
Eigen::Isometry3d DecalibratedStart() {
  Decalibration dec;
  dec.angles = {0.7, -0.6, 1.5};
  return Decalibrate(dec, TrueExtrinsic());
}

GTEST_TEST(MedianBackground, LeavesOutWhatMoves) {
  const std::vector<Scene> scenes = Traffic();
  std::vector<cv::Mat> images;
  for (const Scene& s : scenes) images.push_back(s.image);
  const cv::Mat median = MedianBackground(images);
  // Where a vehicle covers a pixel in fewer than half of the frames, the median is the road.
  const cv::Mat road = Background();
  cv::Mat covered(150, 240, CV_32S, cv::Scalar(0));
  for (const cv::Mat& m : images) {
    cv::Mat diff, moving;
    cv::absdiff(m, road, diff);
    cv::cvtColor(diff, moving, cv::COLOR_BGR2GRAY);
    cv::add(covered, cv::Scalar(1), covered, moving > 0);
  }
  long checked = 0, wrong = 0;
  for (int y = 0; y < 150; ++y)
    for (int x = 0; x < 240; ++x) {
      if (covered.at<int>(y, x) >= 3) continue;
      ++checked;
      wrong += median.at<cv::Vec3b>(y, x) != road.at<cv::Vec3b>(y, x);
    }
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(checked, 150 * 240 * 9 / 10);
  EXPECT_THROW(MedianBackground({}), Error);
  EXPECT_THROW(MedianBackground({images[0], cv::Mat(10, 10, CV_8UC3)}), Error);
}

GTEST_TEST(LowerEdgeDistance, IsZeroOnTheLowerEdgeOfWhatMovesAndGrowsBelowIt) {
  cv::Mat frame = Background();
  cv::rectangle(frame, cv::Rect(100, 40, 30, 20), cv::Scalar(40, 40, 200), cv::FILLED);
  const LowerEdgeDistance d(frame, Background(), RefineOptions{});
  EXPECT_EQ(cv::countNonZero(d.foreground()), 30 * 20);
  EXPECT_NEAR(d.At(115, 59), 0.0, 1e-6);  // the box's last row
  EXPECT_NEAR(d.At(115, 65), 6.0, 0.05);
  EXPECT_NEAR(d.At(115, 45), 14.0, 0.05);   // inside, above the edge: not an edge
  EXPECT_NEAR(d.At(115, 62.5), 3.5, 0.05);  // bilinear between rows
}

// Noise leaves pixels inside a vehicle that differ from the road by less than the threshold; a
// row of them would put a lower edge across the vehicle's middle. Closed, the mask has its one
// edge at the bottom again.
GTEST_TEST(LowerEdgeDistance, HolesThatNoiseLeavesInAVehicleAreNoLowerEdges) {
  cv::Mat frame = Background();
  cv::rectangle(frame, cv::Rect(100, 40, 30, 20), cv::Scalar(40, 40, 200), cv::FILLED);
  for (int x = 100; x < 130; x += 2) frame.at<cv::Vec3b>(48, x) = Background().at<cv::Vec3b>(48, x);
  RefineOptions as_thresholded;
  as_thresholded.close_px = 1;
  const LowerEdgeDistance holed(frame, Background(), as_thresholded);
  EXPECT_EQ(cv::countNonZero(holed.foreground()), 30 * 20 - 15);
  EXPECT_NEAR(holed.At(100, 47), 0.0, 1e-6);  // above a hole: a lower edge inside the vehicle
  const LowerEdgeDistance closed(frame, Background(), RefineOptions{});
  EXPECT_EQ(cv::countNonZero(closed.foreground()), 30 * 20);
  EXPECT_NEAR(closed.At(100, 47), 12.0, 0.05);  // the bottom row, 59, is the nearest edge
  EXPECT_NEAR(closed.At(115, 59), 0.0, 1e-6);
}

GTEST_TEST(RefineRotation, TurnsADecalibratedExtrinsicBackOntoTheLowerEdges) {
  const std::vector<Scene> scenes = Traffic();
  const Station station = Prepare(scenes);
  const std::vector<RefineFrame>& frames = station.frames;
  const Eigen::Isometry3d start = DecalibratedStart();
  RefineSummary summary;
  const Eigen::Isometry3d refined =
      RefineRotation(Camera(), start, frames, RefineOptions{}, &summary);
  const RotationError before = RotationErrorDeg(start.linear(), TrueExtrinsic().linear());
  const RotationError after = RotationErrorDeg(refined.linear(), TrueExtrinsic().linear());
  EXPECT_GT(before.total_deg, 1.7);
  EXPECT_LT(after.tilt_deg, 0.1);
  // Pan is the weak axis: a lower edge is horizontal, and a detection may slide along it.
  EXPECT_LT(after.pan_deg, 0.35);
  EXPECT_LT(after.roll_deg, 0.3);
  EXPECT_EQ(summary.detections, 48);
  // (Not below 1.0 px: the closing merges vehicles less than close_px apart in the image, and a
  // far one's lower edge is then inside the pair.)
  EXPECT_LT(summary.final_rms_px, 1.1);
  EXPECT_GT(summary.initial_rms_px, 3.0);
  // The correction reported is the one applied: undoing it gives the start back.
  Decalibration back;
  back.angles = summary.correction;
  EXPECT_TRUE(Decalibrate(back, start).isApprox(refined, 1e-12));

  // Without the road offset, the detections are aimed 0.5 m too high: the tilt comes out off.
  RefineOptions level;
  level.road_offset_m = 0;
  const Eigen::Isometry3d unlowered = RefineRotation(Camera(), start, frames, level);
  EXPECT_GT(RotationErrorDeg(unlowered.linear(), TrueExtrinsic().linear()).tilt_deg, 0.15);
}

// The caller bounds the search (eval and calibrate: to the model's trained range): the start's
// roll is 1.5 deg off, the search may turn it by at most 0.5 deg, and the result is at the bound,
// not past it. A start the bound itself refuses is refined without it.
GTEST_TEST(RefineRotation, NeverStepsWhereTheCallerWouldNotBelieveIt) {
  const std::vector<Scene> scenes = Traffic();
  const Station station = Prepare(scenes);
  const Eigen::Isometry3d start = DecalibratedStart();
  auto turned_roll = [&](const Eigen::Isometry3d& T) {
    return TiltPanRollFromRotation(T.linear() * start.linear().transpose()).roll_deg;
  };
  long refused = 0;
  const Admissible within = [&](const Eigen::Isometry3d& T) {
    const bool ok = std::abs(turned_roll(T)) <= 0.5;
    refused += !ok;
    return ok;
  };
  const Eigen::Isometry3d free = RefineRotation(Camera(), start, station.frames, RefineOptions{});
  EXPECT_LT(RotationErrorDeg(free.linear(), TrueExtrinsic().linear()).roll_deg, 0.3);
  EXPECT_LT(turned_roll(free), -1.0);
  const Eigen::Isometry3d bounded =
      RefineRotation(Camera(), start, station.frames, RefineOptions{}, nullptr, within);
  EXPECT_GT(refused, 0);
  EXPECT_GE(turned_roll(bounded), -0.5 - 1e-9);
  EXPECT_LT(turned_roll(bounded), -0.4);  // as far as it may go
  EXPECT_GT(RotationErrorDeg(bounded.linear(), TrueExtrinsic().linear()).roll_deg, 0.9);
  const Eigen::Isometry3d refused_start =
      RefineRotation(Camera(), start, station.frames, RefineOptions{}, nullptr,
                     [](const Eigen::Isometry3d&) { return false; });
  EXPECT_TRUE(refused_start.isApprox(free, 1e-12));
}

// A radar that reflects 1.1 m above the road, not the 0.5 m the refinement assumes: told the
// wrong height it aims every detection 0.6 m too high and leaves a tilt; estimating the height
// with the rotation finds both (nearer detections move more pixels per metre than far ones,
// while a tilt moves them alike).
GTEST_TEST(RefineRotation, EstimatesAReflectionHeightItWasNotTold) {
  const std::vector<Scene> scenes = Traffic(1.1);
  const Station station = Prepare(scenes);
  const std::vector<RefineFrame>& frames = station.frames;
  const Eigen::Isometry3d start = DecalibratedStart();

  const Eigen::Isometry3d told = RefineRotation(Camera(), start, frames, RefineOptions{});
  EXPECT_GT(RotationErrorDeg(told.linear(), TrueExtrinsic().linear()).tilt_deg, 0.15);

  RefineOptions estimate;
  estimate.estimate_road_offset = true;
  RefineSummary summary;
  const Eigen::Isometry3d found = RefineRotation(Camera(), start, frames, estimate, &summary);
  const RotationError after = RotationErrorDeg(found.linear(), TrueExtrinsic().linear());
  EXPECT_LT(after.tilt_deg, 0.1);
  EXPECT_LT(after.pan_deg, 0.35);
  EXPECT_LT(after.roll_deg, 0.3);
  EXPECT_NEAR(summary.road_offset_m, 1.1, 0.15);
  // (Not below 1.0 px: the closing merges vehicles less than close_px apart in the image, and a
  // far one's lower edge is then inside the pair; and the RMS is at truncation_px, which the
  // final polish at 2 px does not minimise.)
  EXPECT_LT(summary.final_rms_px, 1.2);

  // On the radar it assumes, estimating changes nothing that matters.
  const std::vector<Scene> usual = Traffic();
  const Station usual_station = Prepare(usual);
  RefineSummary usual_summary;
  const Eigen::Isometry3d kept =
      RefineRotation(Camera(), start, usual_station.frames, estimate, &usual_summary);
  EXPECT_LT(RotationErrorDeg(kept.linear(), TrueExtrinsic().linear()).tilt_deg, 0.1);
  EXPECT_NEAR(usual_summary.road_offset_m, 0.5, 0.15);

  estimate.road_offset_m = 2;
  std::string why;
  EXPECT_FALSE(estimate.IsValid(&why));
  EXPECT_NE(why.find("refine.road_offset_m"), std::string::npos) << why;
}

// A 2D radar that stores z = 0 in its own frame (nuScenes' storage) keeps only range and
// azimuth: lowered from the radar's own height its detections land far from their vehicles.
// Given where the radar stands, the refinement puts each back on the reflection plane at its
// range and azimuth, and refines as well as from the 3D detections.
GTEST_TEST(RefineRotation, PutsA2DRadarsDetectionsBackOnTheirPlane) {
  const std::vector<Scene> scenes = Traffic();
  const Station station = Prepare(scenes);
  const std::vector<LowerEdgeDistance>& edges = station.edges;
  std::vector<std::vector<Eigen::Vector3d>> flat(scenes.size());
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    for (const Eigen::Vector3d& d : scenes[i].detections) {
      const double range = d.norm(), azimuth = std::atan2(d.y(), d.x());
      flat[i].emplace_back(range * std::cos(azimuth), range * std::sin(azimuth), 0.0);
    }
  }
  Eigen::Isometry3d T_world_radar = Eigen::Isometry3d::Identity();
  T_world_radar.translation() = Eigen::Vector3d(0, 0, kRadarHeightM);
  std::vector<RefineFrame> placed, unplaced;
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    placed.push_back({&edges[i], &flat[i], &T_world_radar});
    unplaced.push_back({&edges[i], &flat[i]});
  }
  const Eigen::Isometry3d start = DecalibratedStart();
  const Eigen::Isometry3d refined = RefineRotation(Camera(), start, placed, RefineOptions{});
  const RotationError after = RotationErrorDeg(refined.linear(), TrueExtrinsic().linear());
  EXPECT_LT(after.tilt_deg, 0.1);
  EXPECT_LT(after.pan_deg, 0.35);
  EXPECT_LT(after.roll_deg, 0.3);
  const Eigen::Isometry3d lost = RefineRotation(Camera(), start, unplaced, RefineOptions{});
  EXPECT_GT(RotationErrorDeg(lost.linear(), TrueExtrinsic().linear()).total_deg, 1.0);
}

GTEST_TEST(CheckFixedCamera, RefusesFramesThatAreNotTheirBackground) {
  const std::vector<Scene> scenes = Traffic();
  std::vector<cv::Mat> images;
  for (const Scene& s : scenes) images.push_back(s.image);
  const cv::Mat background = MedianBackground(images);
  const LowerEdgeDistance traffic(scenes[0].image, background, RefineOptions{});
  EXPECT_GT(traffic.foreground_share(), 0.01);
  EXPECT_LT(traffic.foreground_share(), 0.3);
  EXPECT_NO_THROW(CheckFixedCamera({&traffic}, RefineOptions{}, "station"));
  // A camera that turned: most of the frame differs from the background.
  cv::Mat other(150, 240, CV_8UC3, cv::Scalar(200, 30, 30));
  const LowerEdgeDistance moved(other, background, RefineOptions{});
  EXPECT_GT(moved.foreground_share(), 0.9);
  try {
    CheckFixedCamera({&traffic, &moved}, RefineOptions{}, "data/T9");
    ADD_FAILURE() << "a moving camera passed";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("data/T9: its frames differ from their median background"),
              std::string::npos)
        << e.what();
  }
}

// Poles standing along a street, seen by a camera pitched 4 deg down and rolled 3 deg: their
// image lines meet where the world's up points, and MeasureVerticals finds that direction. The
// roll that carries a level radar's up onto it undoes the camera's roll; an image without
// verticals gives no measurement.
GTEST_TEST(MeasureVerticals, FindsTheWorldsUpWherePolesMeet) {
  CameraModel camera = CameraModel::FromFocalLength(6, 3.0, 1280, 720);
  Eigen::Matrix3d axes;  // world x right, y ahead, z up; camera x right, y down, z ahead
  axes << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  const Eigen::Matrix3d R_camera_world = RotationFromTiltPanRoll({-4, 0, 3}) * axes;
  const Eigen::Vector3d up = R_camera_world * Eigen::Vector3d::UnitZ();
  cv::Mat image(camera.height, camera.width, CV_8UC3, cv::Scalar(90, 100, 110));
  int poles = 0;
  for (double ahead_m : {8.0, 11.0, 15.0, 20.0, 26.0, 33.0}) {
    for (double side_m : {-6.0, 5.0}) {
      const Eigen::Vector3d foot = R_camera_world * Eigen::Vector3d(side_m, ahead_m, -1.5);
      const Eigen::Vector3d top = foot + 5.0 * up;
      auto pixel = [&](const Eigen::Vector3d& p) {
        const Eigen::Vector3d q = camera.K() * p;
        return cv::Point2d(q.x() / q.z(), q.y() / q.z());
      };
      cv::line(image, pixel(foot), pixel(top), cv::Scalar(230, 230, 230), 3, cv::LINE_AA);
      ++poles;
    }
  }
  const std::optional<Verticals> seen = MeasureVerticals(image, camera, VerticalOptions{}, 1);
  ASSERT_TRUE(seen.has_value());
  EXPECT_GE(seen->lines, 8);
  EXPECT_LE(seen->lines, 2 * poles);  // each pole's two sides at most
  EXPECT_LT(std::acos(std::min(1.0, seen->up_camera.dot(up))) * 180 / M_PI, 0.2);

  // A radar level in the world, the extrinsic right but for 3 deg of roll on the camera side: the
  // roll to the verticals is minus that, and applied it leaves none.
  const Eigen::Matrix3d R_camera_radar = R_camera_world;  // radar axes = world axes here
  const Eigen::Matrix3d wrong = RotationFromTiltPanRoll({0, 0, 3}) * R_camera_radar;
  const double roll = RollToVerticals(wrong, Eigen::Vector3d::UnitZ(), seen->up_camera);
  EXPECT_NEAR(roll, -3.0, 0.2);
  const Eigen::Matrix3d mended = RotationFromTiltPanRoll({0, 0, roll}) * wrong;
  EXPECT_NEAR(RollToVerticals(mended, Eigen::Vector3d::UnitZ(), seen->up_camera), 0.0, 1e-9);
  EXPECT_LT(RotationErrorDeg(mended, R_camera_radar).roll_deg, 0.2);

  cv::Mat flat(camera.height, camera.width, CV_8UC3, cv::Scalar(90, 100, 110));
  for (int y = 100; y < 700; y += 60)
    cv::line(flat, {100, y}, {1100, y + 20}, cv::Scalar(230, 230, 230), 3, cv::LINE_AA);
  EXPECT_FALSE(MeasureVerticals(flat, camera, VerticalOptions{}, 1).has_value());
  EXPECT_THROW(MeasureVerticals(cv::Mat(10, 10, CV_8UC3), camera, VerticalOptions{}, 1), Error);
  VerticalOptions bad;
  bad.min_lines = 1;
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("verticals.min_lines must be >= 2, got 1"), std::string::npos) << why;
}

GTEST_TEST(RefineOptions, IsValidNamesTheFieldAndValue) {
  std::string why;
  EXPECT_TRUE(RefineOptions{}.IsValid(&why)) << why;
  RefineOptions o;
  o.truncation_px = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("refine.truncation_px"), std::string::npos) << why;
  EXPECT_NE(why.find("got 0"), std::string::npos) << why;
  o = {};
  o.first_step_deg = 0.01;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("refine.first_step_deg"), std::string::npos) << why;
  o = {};
  o.background_frames = 2;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("refine.background_frames must be >= 3"), std::string::npos) << why;
  o = {};
  o.close_px = 2;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("refine.close_px must be odd"), std::string::npos) << why;
  EXPECT_NE(why.find("got 2"), std::string::npos) << why;
  o = {};
  o.roll_starts = 4;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("refine.roll_starts must be odd"), std::string::npos) << why;
  EXPECT_NE(why.find("got 4"), std::string::npos) << why;
}

}  // namespace
// A moving radar's stationary detections have range rate -u . v (u the line of sight, v the
// radar's velocity); traffic does not. The velocity most of them agree on is found exactly,
// whatever the traffic does, and a scan without range rates or with too few agreeing is refused.
GTEST_TEST(RadarVelocity, IsWhatTheStationaryDetectionsAgreeOn) {
  const Eigen::Vector2d v(12.5, -0.8);  // metres per second, in the radar frame
  std::vector<RadarRecord> scan;
  for (int k = 0; k < 30; ++k) {
    RadarRecord r;
    const double azimuth = -0.7 + 0.05 * k, range = 10 + 3 * k;
    r.position_m = {range * std::cos(azimuth), range * std::sin(azimuth), 0};
    r.vr_mps = -r.position_m.head<2>().normalized().dot(v);
    if (k % 3 == 0) r.vr_mps += 4 + k;  // a third of them move
    scan.push_back(r);
  }
  const MotionPanOptions o;
  Eigen::Vector2d found;
  int stationary = 0;
  ASSERT_TRUE(RadarVelocity(scan, o, &found, &stationary));
  EXPECT_EQ(stationary, 20);
  EXPECT_LT((found - v).norm(), 1e-9);
  std::vector<RadarRecord> few(scan.begin(), scan.begin() + 9);  // 6 stationary of 9
  EXPECT_FALSE(RadarVelocity(few, o, &found));
  for (RadarRecord& r : scan) r.vr_mps = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(RadarVelocity(scan, o, &found));
}

// A pair's motion asks of each extrinsic the pan that maps the radar's velocity onto the camera's
// direction of travel: none of the true one, -3 deg of one panned by 3 deg (tilt and roll do not
// change it); on a turn, the radar's sideways omega x lever is taken off first. A frame without a
// pair of its own borrows the one before it.
GTEST_TEST(PairMotion, AsksOfAnExtrinsicThePanThatUndoesIt) {
  const Eigen::Matrix3d R = TrueExtrinsic().linear();
  PairMotion m;
  m.radar_velocity_mps = {12.0, 1.5};
  m.gap_s = 0.5;
  m.travel_direction = (R * Eigen::Vector3d(12.0, 1.5, 0)).normalized();
  EXPECT_NEAR(m.PanDeg(R), 0.0, 1e-9);
  EXPECT_NEAR(m.PanDeg(RotationFromTiltPanRoll({0, 3, 0}) * R), -3.0, 1e-6);
  EXPECT_NEAR(m.PanDeg(RotationFromTiltPanRoll({0.5, 3, 0}) * R), -3.0, 0.05);

  // Turning at 0.2 rad/s about the camera's y axis with the radar 2 m ahead: the radar moves
  // sideways by 0.4 m/s more than the camera.
  PairMotion turning = m;
  turning.turn_rad = Eigen::Vector3d(0, 0.1, 0);
  turning.lever_m = Eigen::Vector3d(0, 0, 2);
  const Eigen::Vector3d camera_velocity =
      R * Eigen::Vector3d(12.0, 1.5, 0) - (turning.turn_rad / turning.gap_s).cross(turning.lever_m);
  turning.travel_direction = camera_velocity.normalized();
  EXPECT_NEAR(turning.PanDeg(R), 0.0, 1e-9);
  EXPECT_GT(std::abs(m.PanDeg(R) - PairMotion{m.pair, camera_velocity.normalized(),
                                              Eigen::Vector3d::Zero(), m.radar_velocity_mps,
                                              Eigen::Vector3d::Zero(), m.gap_s}
                                       .PanDeg(R)),
            1.0);

  DriveMotion drive;
  drive.pairs = {m, std::nullopt, std::nullopt, turning};
  EXPECT_EQ(drive.NearFrame(0), &*drive.pairs[0]);
  EXPECT_EQ(drive.NearFrame(1), &*drive.pairs[0]);  // its own left out: the one before
  EXPECT_EQ(drive.NearFrame(2), nullptr);
  EXPECT_EQ(drive.NearFrame(3), &*drive.pairs[3]);
  EXPECT_EQ(drive.NearFrame(4), &*drive.pairs[3]);  // the last frame: the pair before it
  EXPECT_EQ(drive.NearFrame(5), nullptr);
}

}  // namespace radcam::refine
