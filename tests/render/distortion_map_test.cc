#include "distortion_map.h"

#include <gtest/gtest.h>

#include "radcam/core/projection.h"
#include "radcam/core/random.h"

namespace radcam::render {
namespace {

GTEST_TEST(RenderDistortionMap, UndistortInvertsDistort) {
  const Distortion d{-0.3, 0.1, 0.001, -0.002, 0.01};
  Rng rng(5);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector2d n(rng.Uniform(-0.5, 0.5), rng.Uniform(-0.35, 0.35));
    Eigen::Vector2d back;
    ASSERT_TRUE(Undistort(d, Distort(d, n), &back));
    EXPECT_NEAR((back - n).norm(), 0.0, 1e-9);
  }
}

// Each output pixel's map entry is where the render camera sees the ray that the distorted
// camera sees at that pixel; the render camera covers the whole distorted image.
GTEST_TEST(RenderDistortionMap, MapSendsEveryPixelToItsRay) {
  for (const Distortion& d : {Distortion{-0.28, 0.07, 0.0008, -0.0004, 0.0},
                              Distortion{0.15, 0.02, -0.001, 0.0005, 0.0}}) {
    CameraModel camera = CameraModel::FromFocalLength(8.0, 5.86, 1920, 1200).Rescaled(240, 150);
    camera.distortion = d;
    const DistortionMap m = BuildDistortionMap(camera, 4096);
    ASSERT_EQ(m.map.size(), cv::Size(240, 150));
    EXPECT_TRUE(m.render_camera.distortion.IsZero());
    // Barrel distortion widens the view, pincushion narrows it.
    if (d.k1 < 0) {
      EXPECT_GT(m.render_camera.width, camera.width);
    } else {
      EXPECT_LT(m.render_camera.width, camera.width);
    }
    int checked = 0;
    for (int v = 0; v < 150; v += 7) {
      for (int u = 0; u < 240; u += 5) {
        const cv::Vec2f r = m.map.at<cv::Vec2f>(v, u);
        ASSERT_GE(r[0], 0.0f);
        ASSERT_LT(r[0], m.render_camera.width - 1.0f);
        ASSERT_LT(r[1], m.render_camera.height - 1.0f);
        // The ray through render pixel r, projected with the distorted camera.
        const Eigen::Vector3d ray((r[0] - m.render_camera.cx) / m.render_camera.fx,
                                  (r[1] - m.render_camera.cy) / m.render_camera.fy, 1.0);
        const Projection p = ProjectPoint(camera, Eigen::Isometry3d::Identity(), ray * 30.0);
        EXPECT_NEAR(p.uv.x(), u, 2e-3);
        EXPECT_NEAR(p.uv.y(), v, 2e-3);
        ++checked;
      }
    }
    EXPECT_GT(checked, 900);
  }
}

GTEST_TEST(RenderDistortionMap, RemapNearestPicksTheNearestPixel) {
  cv::Mat src(3, 3, CV_32S);
  for (int i = 0; i < 9; ++i) src.at<int>(i / 3, i % 3) = i + 1;
  cv::Mat map(1, 3, CV_32FC2);
  map.at<cv::Vec2f>(0, 0) = {0.4f, 1.6f};    // (x 0, y 2) -> 7
  map.at<cv::Vec2f>(0, 1) = {-1.0f, -1.0f};  // nothing
  map.at<cv::Vec2f>(0, 2) = {2.2f, 0.0f};    // (2, 0) -> 3
  const cv::Mat out = RemapNearest(src, map);
  EXPECT_EQ(out.at<int>(0, 0), 7);
  EXPECT_EQ(out.at<int>(0, 1), 0);
  EXPECT_EQ(out.at<int>(0, 2), 3);
}

}  // namespace
}  // namespace radcam::render
