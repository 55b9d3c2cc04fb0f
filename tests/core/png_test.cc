#include "radcam/core/png.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "../../core/src/huffman.h"
#include "radcam/core/error.h"

namespace radcam {
namespace {

cv::Mat Decode(const std::string& png) {
  const std::vector<uchar> bytes(png.begin(), png.end());
  return cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
}

void ExpectSamePixels(const cv::Mat& image, const std::string& what) {
  const cv::Mat back = Decode(EncodePng(image, what));
  ASSERT_FALSE(back.empty()) << what << ": libpng cannot read the file";
  ASSERT_EQ(back.type(), image.type()) << what;
  ASSERT_EQ(back.size(), image.size()) << what;
  EXPECT_EQ(cv::norm(back, image, cv::NORM_INF), 0.0) << what;
}

// A rendered frame's kind of content: smooth shading, edges, and sensor noise on top.
cv::Mat FrameLike(int width, int height, uint64_t seed) {
  cv::Mat image(height, width, CV_8UC3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const bool sky = y < height / 3;
      const int base = sky ? 180 - y / 4 : 60 + (x * 7 + y * 3) % 40 + ((x / 37 + y / 23) % 2) * 50;
      image.at<cv::Vec3b>(y, x) =
          cv::Vec3b(cv::saturate_cast<uchar>(base + 20), cv::saturate_cast<uchar>(base + 5),
                    cv::saturate_cast<uchar>(base));
    }
  }
  cv::Mat noise(image.size(), CV_16SC3);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::NORMAL, 0, 3);
  cv::Mat noisy;
  cv::add(image, noise, noisy, cv::noArray(), CV_8UC3);
  return noisy;
}

GTEST_TEST(EncodePng, DecodesToTheSamePixelsForEveryChannelCountAndSize) {
  cv::RNG rng(7);
  for (const int type : {CV_8UC1, CV_8UC3, CV_8UC4}) {
    for (const cv::Size size :
         {cv::Size(1, 1), cv::Size(7, 3), cv::Size(257, 129), cv::Size(1600, 90)}) {
      cv::Mat noise(size, type);
      rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
      ExpectSamePixels(noise, "noise " + std::to_string(type) + " " + std::to_string(size.width));
      cv::Mat flat(size, type, cv::Scalar::all(93));  // one byte value: a lone used symbol
      ExpectSamePixels(flat, "flat " + std::to_string(type) + " " + std::to_string(size.width));
    }
  }
}

GTEST_TEST(EncodePng, DecodesAFrameOfManyBlocksAndARegionOfALargerImage) {
  const cv::Mat frame = FrameLike(640, 400, 3);  // ~12 blocks of rows
  ExpectSamePixels(frame, "frame");
  ExpectSamePixels(frame(cv::Rect(13, 20, 301, 250)), "region");  // rows not contiguous
}

double KraftSum(const std::vector<uint8_t>& lengths) {
  double sum = 0;
  for (uint8_t l : lengths) sum += l > 0 ? std::ldexp(1.0, -l) : 0.0;
  return sum;
}

GTEST_TEST(LimitedHuffmanLengths, KeepsACompleteCodeWithinTheLimitWhereTheTreeIsDeeper) {
  // Fibonacci counts make the deepest Huffman tree: 24 symbols, 23 levels unlimited.
  std::vector<uint64_t> freq = {0, 1, 1};
  while (freq.size() < 25) freq.push_back(freq[freq.size() - 1] + freq[freq.size() - 2]);
  const std::vector<uint8_t> unlimited = LimitedHuffmanLengths(freq, 30);
  EXPECT_EQ(int{*std::max_element(unlimited.begin(), unlimited.end())}, 23);
  const std::vector<uint8_t> lengths = LimitedHuffmanLengths(freq, 15);
  ASSERT_EQ(lengths.size(), freq.size());
  EXPECT_EQ(int{lengths[0]}, 0) << "an unused symbol got a code";
  EXPECT_LE(int{*std::max_element(lengths.begin(), lengths.end())}, 15);
  EXPECT_EQ(KraftSum(lengths), 1.0);
  for (std::size_t s = 2; s < freq.size(); ++s) EXPECT_LE(lengths[s], lengths[s - 1]) << s;
  const std::vector<uint8_t> lone = LimitedHuffmanLengths({0, 0, 9}, 15);
  EXPECT_EQ(KraftSum(lone), 1.0);
  EXPECT_EQ(int{lone[2]}, 1);
}

GTEST_TEST(EncodePng, IsAboutAsSmallAsZlibsHuffmanCodingOfAFrame) {
  const cv::Mat frame = FrameLike(960, 540, 11);
  std::vector<uchar> reference;
  ASSERT_TRUE(cv::imencode(".png", frame, reference,
                           {cv::IMWRITE_PNG_STRATEGY, cv::IMWRITE_PNG_STRATEGY_HUFFMAN_ONLY}));
  const std::string ours = EncodePng(frame, "frame");
  EXPECT_LT(static_cast<double>(ours.size()), 1.03 * reference.size())
      << ours.size() << " bytes against zlib's " << reference.size();
  EXPECT_LT(static_cast<double>(ours.size()), 0.8 * frame.total() * frame.elemSize())
      << "hardly compressed";
}

GTEST_TEST(EncodePng, RefusesOtherTypesNamingTheImage) {
  try {
    EncodePng(cv::Mat(4, 4, CV_16UC3, cv::Scalar::all(0)), "out/images/f1.png");
    FAIL() << "a 16-bit image was taken";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("out/images/f1.png"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("8-bit"), std::string::npos) << e.what();
  }
  EXPECT_THROW(EncodePng(cv::Mat(), "empty"), Error);
}

}  // namespace
}  // namespace radcam
