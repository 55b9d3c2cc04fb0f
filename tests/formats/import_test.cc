// The importers' parsers (formats/src/import.cc) on bad input, mostly inputs the fuzzers found
// (fuzz/corpus/import_*/finding-*): each must be a radcam::Error naming the file and the field.
// The end-to-end imports are tested through the CLI (tests/apps/import_test.cc).

#include "radcam/formats/import.h"

#include <string>

#include <gtest/gtest.h>

#include "radcam/core/error.h"

namespace radcam {
namespace {

template <class F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

const char* kValidIntrinsic =
    R"({"center_camera-intrinsic": {"param": {"img_dist_w": 64, "img_dist_h": 40,
      "cam_K": {"rows": 3, "cols": 3, "data": [[60, 0, 31.2], [0, 61, 19.7], [0, 0, 1]]},
      "cam_dist": {"rows": 1, "cols": 4, "data": [[-0.12, 0.11, -0.001, 0.0008]]}}}})";

GTEST_TEST(Import, PjlabIntrinsicReadsTheCamera) {
  const CameraRecord c = ParsePjlabIntrinsic(kValidIntrinsic, "intrinsic.json");
  EXPECT_EQ(c.width_px, 64);
  EXPECT_EQ(c.height_px, 40);
  EXPECT_DOUBLE_EQ(c.fy_px, 61);
  EXPECT_DOUBLE_EQ(c.cx_px, 31.2);
  ASSERT_EQ(c.distortion.size(), 4u);
  EXPECT_DOUBLE_EQ(c.distortion[3], 0.0008);
}

// Fuzz finding (import_pjlab): a param without "cam_K" escaped as nlohmann::json::out_of_range
// and ended radcam with std::terminate.
GTEST_TEST(Import, PjlabIntrinsicWithoutCamKIsNamed) {
  const std::string json =
      R"({"center_camera-intrinsic": {"param": {"img_dist_w": 1920, "img_dist_h": 1200,
          "://_K": {"rows": 3, "cols": 3, "data": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}}}})";
  EXPECT_EQ(ErrorOf([&] { ParsePjlabIntrinsic(json, "intrinsic.json"); }),
            "intrinsic.json: param has no \"cam_K\"");
  EXPECT_EQ(ErrorOf([&] {
              ParsePjlabExtrinsic(R"({"radar-extrinsic": {"param": {}}})", "extrinsic.json",
                                  nullptr);
            }),
            "extrinsic.json: param has no \"sensor_calib\"");
  EXPECT_EQ(ErrorOf([&] { ParsePjlabIntrinsic(R"({"c": {"param": 5}})", "intrinsic.json"); }),
            "intrinsic.json: expected {\"<name>\": {\"param\": {...}}}");
}

// Fuzz finding (import_pjlab, 15 crash files): a number beyond double ("1e5516") is
// nlohmann::json::out_of_range, not parse_error, and escaped the importer.
GTEST_TEST(Import, PjlabJsonNumberBeyondDoubleIsNamed) {
  const std::string why = ErrorOf([] { ParsePjlabIntrinsic("\n1e5516", "intrinsic.json"); });
  EXPECT_EQ(why.rfind("intrinsic.json: not valid JSON: ", 0), 0u) << why;
  EXPECT_NE(why.find("1e5516"), std::string::npos) << why;
  EXPECT_EQ(ErrorOf([] {
              ParsePjlabExtrinsic(R"({"e": {"param": {"sensor_calib": 1e400}}})", "e.json",
                                  nullptr);
            }).rfind("e.json: not valid JSON: ", 0),
            0u);
}

// get<int>() truncated 64.5, overflowed (undefined behaviour) on 1e300 and wrapped 2^32 + 64;
// get<std::size_t>() of "cols" threw nlohmann::json::type_error for a string.
GTEST_TEST(Import, PjlabIntegersMustBeIntegersInRange) {
  auto with = [](const std::string& from, const std::string& to) {
    std::string json = kValidIntrinsic;
    json.replace(json.find(from), from.size(), to);
    return json;
  };
  EXPECT_EQ(ErrorOf([&] {
              ParsePjlabIntrinsic(with("\"img_dist_w\": 64", "\"img_dist_w\": 64.5"), "i.json");
            }),
            "i.json: img_dist_w must be an integer in [1, 65536], got 64.5");
  EXPECT_EQ(ErrorOf([&] {
              ParsePjlabIntrinsic(with("\"img_dist_h\": 40", "\"img_dist_h\": 1e300"), "i.json");
            }),
            "i.json: img_dist_h must be an integer in [1, 65536], got 1e+300");
  EXPECT_EQ(ErrorOf([&] {
              ParsePjlabIntrinsic(with("\"img_dist_w\": 64", "\"img_dist_w\": 4294967360"),
                                  "i.json");
            }),
            "i.json: img_dist_w must be an integer in [1, 65536], got 4294967360");
  // A non-negative integer below the range (JSON's unsigned) was let through.
  EXPECT_EQ(ErrorOf([&] {
              ParsePjlabIntrinsic(with("\"img_dist_w\": 64", "\"img_dist_w\": 0"), "i.json");
            }),
            "i.json: img_dist_w must be an integer in [1, 65536], got 0");
  EXPECT_EQ(ErrorOf([&] {
              ParsePjlabIntrinsic(
                  with("\"cols\": 4, \"data\": [[-0.12", "\"cols\": \"4\", \"data\": [[-0.12"),
                  "i.json");
            }),
            "i.json: cam_dist.cols must be an integer in [4, 5], got \"4\"");
  EXPECT_NE(ErrorOf([&] {
              ParsePjlabIntrinsic(with("[0, 0, 1]]}", "[0, 0]]}"), "i.json");
            }).find("i.json: cam_K must be a 3x3 matrix of finite numbers"),
            std::string::npos);
}

GTEST_TEST(Import, PjlabRadarScansAndErrorsNameTheLine) {
  const auto frames = ParsePjlabRadar(
      "time_ns,velocity_x,velocity_y,position_x,position_y,rcs\n"
      "1000000000,0.5,0,40.2,1.5,12\n"
      "1000000500,-3,0.2,25.0,-2.0,8.5\n"
      "1070000000,0.5,0,40.1,1.5,12\n",
      "radar.csv", "images/0.png");
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].second.size(), 2u);
  EXPECT_EQ(frames[1].first.id, "scan0001");
  EXPECT_NEAR(frames[1].first.time_s, 0.07, 1e-12);
  EXPECT_EQ(ErrorOf([] {
              ParsePjlabRadar(
                  "time_ns,velocity_x,velocity_y,position_x,position_y,rcs\n"
                  "2000,0,0,1,1,1\n1000,0,0,1,1,1\n",
                  "radar.csv", "images/0.png");
            }),
            "radar.csv:3: time_ns goes backwards");
}

GTEST_TEST(Import, KittiCalibrationAndRadar) {
  const KittiCalibration c = ParseKittiCalibration(
      "P2: 60 0 32 0 0 60 20 0 0 0 1 0\nTr_velo_to_cam: 1 0 0 0 0 1 0 0 0 0 1 0\n", "1.txt",
      nullptr);
  EXPECT_DOUBLE_EQ(c.K(0, 2), 32);
  EXPECT_EQ(
      ErrorOf([] { ParseKittiCalibration("P2: 60 0 32 0 0 60 20 0 0 0 1\n", "1.txt", nullptr); }),
      "1.txt:1: P2 has 11 values, expected 12");
  EXPECT_EQ(ErrorOf([] { ParseKittiRadar(std::string(30, '\0'), "1.bin"); }),
            "1.bin: 30 bytes is not a whole number of 7-float rows (28 bytes)");
  EXPECT_EQ(ParseKittiRadar(std::string(56, '\0'), "1.bin").size(), 2u);
}

}  // namespace
}  // namespace radcam
