#include "radcam/train/sample.h"

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "../testing/eigen.h"
#include "radcam/core/error.h"
#include "radcam/core/projection.h"

namespace radcam::train {
namespace {

CameraModel Native() { return CameraModel::FromFocalLength(25, 5.86, 1920, 1200); }

// Radar 9 m up looking along the road, camera on the same mount.
Eigen::Isometry3d Extrinsic() {
  Eigen::Isometry3d H = Eigen::Isometry3d::Identity();
  H.linear() << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  return H;
}

// Points spread over the view 60..200 m ahead.
std::vector<Eigen::Vector3d> Points(int n) {
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < n; ++i) p.emplace_back(60 + 7 * i, -8 + 0.8 * (i % 20), -1.0);
  return p;
}

GTEST_TEST(RadarImage, HoldsInverseDepthAtTheProjectedCell) {
  const CameraModel net = Native().Rescaled(240, 150);
  const Eigen::Isometry3d H = Extrinsic();
  const std::vector<Eigen::Vector3d> points = {
      {100, 2, -1}, {100.5, 2, -1}, {50, 300, 0}, {-20, 0, 0}};
  int projected = 0;
  const cv::Mat radar = RadarImage(net, H, points, &projected);
  EXPECT_EQ(radar.type(), CV_32F);
  EXPECT_EQ(radar.cols, 240);
  EXPECT_EQ(projected, 2);  // the third is outside the image, the fourth behind the camera
  const Projection p = ProjectPoint(net, H, points[0]);
  const int u = static_cast<int>(std::lround(p.uv.x())),
            v = static_cast<int>(std::lround(p.uv.y()));
  // Both near points share the cell; the nearer one's inverse depth wins.
  EXPECT_FLOAT_EQ(radar.at<float>(v, u), 1.0f / 100.0f);
  EXPECT_EQ(cv::countNonZero(radar), 1);
}

GTEST_TEST(ProjectedDetections, CountsWhatTheRadarImageCounts) {
  const CameraModel net = Native().Rescaled(240, 150);
  const std::vector<Eigen::Vector3d> points = Points(60);
  // Tilts that push more and more of the detections out of the image.
  std::vector<int> counts;
  for (const double tilt_deg : {0.0, 4.0, 8.0, 30.0}) {
    Decalibration d;
    d.angles.tilt_deg = tilt_deg;
    const Eigen::Isometry3d H = Decalibrate(d, Extrinsic());
    int projected = -1;
    RadarImage(net, H, points, &projected);
    EXPECT_EQ(ProjectedDetections(net, H, points), projected) << tilt_deg;
    counts.push_back(projected);
  }
  EXPECT_GT(counts.front(), counts.back()) << "the tilts should change the count";
}

GTEST_TEST(SampleBuilder, LabelUndoesTheDecalibration) {
  const SampleBuilder builder{SampleOptions{}};
  const cv::Mat image(1200, 1920, CV_8UC3, cv::Scalar(30, 60, 90));
  Rng rng(4);
  for (int i = 0; i < 50; ++i) {
    const auto s = builder.Build(image, Native(), Extrinsic(), Points(60), rng);
    ASSERT_TRUE(s.has_value());
    EXPECT_GE(s->projected, 10);
    EXPECT_EQ(s->image.cols, 240);
    EXPECT_EQ(s->image.rows, 150);
    EXPECT_GE(s->label.w(), 0);
    const Eigen::Isometry3d H_init = Decalibrate(s->decalibration, Extrinsic());
    const Eigen::Matrix3d restored = s->label.toRotationMatrix() * H_init.linear();
    EXPECT_TRUE(test::MatricesNear(restored, Extrinsic().linear(), 1e-12));
    // The radar image is the projection through H_init.
    int projected = 0;
    const cv::Mat expected =
        RadarImage(Native().Rescaled(240, 150), H_init, Points(60), &projected);
    EXPECT_EQ(projected, s->projected);
    EXPECT_EQ(cv::norm(expected, s->radar, cv::NORM_INF), 0);
  }
}

GTEST_TEST(SampleBuilder, FewDetectionsAreRejectedAfterTheAllowedDraws) {
  SampleOptions o;
  const SampleBuilder builder(o);
  Rng rng(1);
  EXPECT_FALSE(builder.Build(cv::Mat(), Native(), Extrinsic(), Points(9), rng).has_value());
  // Detections only at the top of the view: most decalibrations tilting the view push them out,
  // so some samples need several draws, and some frames are dropped.
  std::vector<Eigen::Vector3d> high;
  for (int i = 0; i < 12; ++i) high.emplace_back(150 + 10 * i, -3 + 0.5 * i, 3.0);
  int passed = 0, redrawn = 0;
  for (int i = 0; i < 300; ++i) {
    const auto s = builder.Build(cv::Mat(), Native(), Extrinsic(), high, rng);
    if (!s) continue;
    ++passed;
    redrawn += s->draws > 1;
    EXPECT_LE(s->draws, o.max_draws);
  }
  EXPECT_GT(passed, 0);
  EXPECT_LT(passed, 300);
  EXPECT_GT(redrawn, 0);
}

// The turned image shows each detection where the turned extrinsic projects it: image and
// extrinsic turn together, so a sample drawn from the turned frame is as consistent as one from
// the frame itself.
GTEST_TEST(TurnCamera, ImageAndExtrinsicTurnTogether) {
  const CameraModel net = Native().Rescaled(240, 150);
  const Eigen::Isometry3d H = Extrinsic();
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 6; ++i) points.emplace_back(70 + 25 * i, -6 + 2.5 * i, -1.0);
  // A dark image with a bright 3x3 square at each detection's projection.
  cv::Mat image(150, 240, CV_8UC3, cv::Scalar(20, 20, 20));
  for (const auto& p : points) {
    const Projection pr = ProjectPoint(net, H, p);
    ASSERT_TRUE(pr.in_image);
    cv::rectangle(image,
                  cv::Rect(int(std::lround(pr.uv.x())) - 1, int(std::lround(pr.uv.y())) - 1, 3, 3),
                  cv::Scalar(255, 255, 255), cv::FILLED);
  }
  const TiltPanRoll angles{2.0, -3.0, 1.5};
  cv::Mat turned = image.clone();
  const Eigen::Isometry3d H_turned = TurnCamera(angles, net, H, &turned);
  Decalibration d;
  d.angles = angles;
  EXPECT_TRUE(test::MatricesNear(H_turned.matrix(), Decalibrate(d, H).matrix(), 1e-12));
  int moved = 0;
  for (const auto& p : points) {
    const Projection before = ProjectPoint(net, H, p), after = ProjectPoint(net, H_turned, p);
    ASSERT_TRUE(after.in_image);
    moved += (after.uv - before.uv).norm() > 10;
    const cv::Vec3b& at =
        turned.at<cv::Vec3b>(int(std::lround(after.uv.y())), int(std::lround(after.uv.x())));
    EXPECT_GT(at[0], 200) << "detection at " << after.uv.transpose();
  }
  EXPECT_EQ(moved, 6);  // 3 deg of pan moves every detection by ~28 px at this lens
  // No turn, no change.
  cv::Mat same = image.clone();
  TurnCamera({0, 0, 0}, net, H, &same);
  EXPECT_EQ(cv::norm(same, image, cv::NORM_INF), 0);
  CameraModel distorted = net;
  distorted.distortion.k1 = -0.1;
  EXPECT_THROW(TurnCamera(angles, distorted, H, &same), Error);
}

GTEST_TEST(SampleOptions, ValidationNamesField) {
  SampleOptions o;
  o.max_draws = 0;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "sample.max_draws must be >= 1, got 0");
  o = SampleOptions{};
  o.decalibration.roll_min_deg = 9;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "sample.roll_min_deg (9) is greater than sample.roll_max_deg (5)");
  EXPECT_THROW(SampleBuilder{o}, Error);
}

}  // namespace
}  // namespace radcam::train
