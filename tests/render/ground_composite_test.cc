#include "ground_composite.h"

#include <gtest/gtest.h>

#include "radcam/core/error.h"

namespace radcam::render {
namespace {

// RGBA samples (ss x the ground's size), every one the unshadowed marker of surface `code`.
cv::Mat Markers(int w, int h, int ss, int code) {
  return cv::Mat(h * ss, w * ss, CV_8UC4, cv::Scalar(255, 255, 255, code));
}

cv::Vec3b Bgr(const cv::Mat& out, int u, int v) { return out.at<cv::Vec3b>(v, u); }

GTEST_TEST(CompositeGround, PlainGroundIsTheGroundPassPixel) {
  cv::Mat ground(2, 3, CV_8UC4, cv::Scalar(10, 20, 30, 0));  // RGBA, the road's code
  ground.at<cv::Vec4b>(1, 2) = cv::Vec4b(200, 150, 100, 0);
  const cv::Mat out = CompositeGround(Markers(3, 2, 3, 0), ground, 3);
  ASSERT_EQ(out.type(), CV_8UC3);
  ASSERT_EQ(out.size(), cv::Size(3, 2));
  EXPECT_EQ(Bgr(out, 0, 0), cv::Vec3b(30, 20, 10));
  EXPECT_EQ(Bgr(out, 2, 1), cv::Vec3b(100, 150, 200));
}

GTEST_TEST(CompositeGround, ObjectSamplesAndShadowsAverageAsTheBoxFilterDoes) {
  cv::Mat ground(1, 1, CV_8UC4, cv::Scalar(100, 100, 100, 0));
  cv::Mat samples = Markers(1, 1, 3, 0);
  // Three samples of a shaded object (alpha 255), two ground samples in half shadow.
  for (int i = 0; i < 3; ++i) samples.at<cv::Vec4b>(0, i) = cv::Vec4b(250, 40, 10, 255);
  samples.at<cv::Vec4b>(1, 0) = cv::Vec4b(128, 128, 128, 0);
  samples.at<cv::Vec4b>(1, 1) = cv::Vec4b(128, 128, 128, 0);
  const cv::Mat out = CompositeGround(samples, ground, 3);
  // Red (3 * 250 + 2 * 100 * 128 / 255 + 4 * 100) / 9 = 138.9, green (3 * 40 + 100.4 + 400) / 9
  // = 68.9, blue (3 * 10 + 100.4 + 400) / 9 = 58.9.
  EXPECT_EQ(Bgr(out, 0, 0), cv::Vec3b(59, 69, 139));
}

GTEST_TEST(CompositeGround, ASampleOfAnotherSurfaceTakesItsNeighbourInItsDirection) {
  // The horizon: the sky (code 2) above, the terrain (code 1) below; the lower row's pixel centres
  // are terrain, but the top samples of its middle pixel still show the sky.
  cv::Mat ground(2, 3, CV_8UC4);
  for (int u = 0; u < 3; ++u) {
    ground.at<cv::Vec4b>(0, u) = cv::Vec4b(200, 210, 220, 2);
    ground.at<cv::Vec4b>(1, u) = cv::Vec4b(20, 40, 10, 1);
  }
  ground.at<cv::Vec4b>(0, 2) = cv::Vec4b(90, 90, 90, 2);  // another sky colour up and right
  cv::Mat samples = Markers(3, 2, 3, 1);
  samples.rowRange(0, 3).setTo(cv::Scalar(255, 255, 255, 2));
  samples.at<cv::Vec4b>(3, 3) = cv::Vec4b(255, 255, 255, 2);  // middle pixel, top-left sample
  samples.at<cv::Vec4b>(3, 5) = cv::Vec4b(255, 255, 255, 2);  // middle pixel, top-right sample
  const cv::Mat out = CompositeGround(samples, ground, 3);
  // Top-left takes the sky straight up or up-left (200, 210, 220), top-right the one up-right
  // (90): (200 + 90 + 7 * 20) / 9 = 47.8 red, (210 + 90 + 7 * 40) / 9 = 64.4 green,
  // (220 + 90 + 7 * 10) / 9 = 42.2 blue.
  EXPECT_EQ(Bgr(out, 1, 1), cv::Vec3b(42, 64, 48));
  EXPECT_EQ(Bgr(out, 0, 1), cv::Vec3b(10, 40, 20));  // all terrain
}

GTEST_TEST(CompositeGround, MismatchedSizesAreAClearError) {
  const cv::Mat ground(2, 3, CV_8UC4, cv::Scalar(0, 0, 0, 0));
  EXPECT_THROW(CompositeGround(Markers(3, 2, 2, 0), ground, 3), Error);
  EXPECT_THROW(CompositeGround(cv::Mat(6, 9, CV_8UC3), ground, 3), Error);
}

}  // namespace
}  // namespace radcam::render
