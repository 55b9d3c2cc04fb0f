// The aiMotive importer against a hand-made sequence, checked with OpenCV's own projectPoints
// (the camera is an OpenCV pinhole with distortion) and aiMotive's documented target geometry.

#include <fstream>
#include <iterator>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "../testing/eigen.h"
#include "../testing/temp_dir.h"
#include "radcam/core/dataset.h"
#include "radcam/core/error.h"
#include "radcam/core/projection.h"
#include "radcam/formats/import.h"

namespace radcam {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json Rows(const Eigen::Matrix4d& M) {
  json rows = json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({M(r, 0), M(r, 1), M(r, 2), M(r, 3)});
  return rows;
}

class AimotiveImportTest : public test::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    src_ = dir_ / "seq";
    fs::create_directories(src_ / "sensor/calibration");
    fs::create_directories(src_ / "sensor/radar/F_LRR_C");
    fs::create_directories(src_ / "sensor/camera/F_MIDLONGRANGECAM_CL");
    // Body: x forward, y left, z up. The camera (x right, y down, z forward) 1.9 m ahead and
    // 1.25 m up, slightly yawed; the radar at the bumper, slightly pitched.
    Eigen::Matrix4d body_from_cam = Eigen::Matrix4d::Identity();
    body_from_cam.topLeftCorner<3, 3>() =
        Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
        (Eigen::Matrix3d() << 0, 0, 1, -1, 0, 0, 0, -1, 0).finished();
    body_from_cam.topRightCorner<3, 1>() = Eigen::Vector3d(1.93, 0.11, 1.25);
    body_from_radar_ = Eigen::Matrix4d::Identity();
    body_from_radar_.topLeftCorner<3, 3>() =
        Eigen::AngleAxisd(0.015, Eigen::Vector3d::UnitY()).toRotationMatrix();
    body_from_radar_.topRightCorner<3, 1>() = Eigen::Vector3d(3.81, 0.0, 0.37);
    cam_from_body_ = body_from_cam.inverse();
    json calib = {{"F_MIDLONGRANGECAM_CL",
                   {{"model", "opencv_pinhole"},
                    {"focal_length_px", {1170.8, 1001.2}},
                    {"principal_point_px", {640, 352}},
                    {"image_resolution_px", {1280, 704}},
                    {"distortion_coeffs", {-0.3, 0.084, 0.002, 0.0006, 0}},
                    {"RT_sensor_from_body", Rows(cam_from_body_)},
                    {"RT_body_from_sensor", Rows(body_from_cam)}}},
                  {"F_LRR_C",
                   {{"RT_body_from_sensor", Rows(body_from_radar_)},
                    {"RT_sensor_from_body", Rows(body_from_radar_.inverse())}}}};
    std::ofstream(src_ / "sensor/calibration/calibration.json") << calib.dump(1);
    targets_ = {{0.05, -0.01, 40.0}, {-0.12, 0.0, 75.5}, {0.2, 0.02, 18.0}};  // az, el, range
    json t = json::array();
    for (const auto& [az, el, r] : targets_)
      t.push_back({{"azimuth", az},
                   {"elevation", el},
                   {"range", r},
                   {"speed", -3.5},
                   {"rcs", 4.0},
                   {"power", 1},
                   {"noise", 1}});
    for (const char* frame : {"0033643", "0033644"}) {
      std::ofstream(src_ / "sensor/radar/F_LRR_C" / ("F_LRR_C_" + std::string(frame) + ".json"))
          << json{{"id", "?"}, {"targets", t}}.dump();
      cv::imwrite((src_ / "sensor/camera/F_MIDLONGRANGECAM_CL" /
                   ("F_MIDLONGRANGECAM_CL_" + std::string(frame) + ".jpg"))
                      .string(),
                  cv::Mat(704, 1280, CV_8UC3, cv::Scalar(20, 20, 20)));
    }
    // A radar file without an image: not a frame.
    std::ofstream(src_ / "sensor/radar/F_LRR_C/F_LRR_C_0033645.json")
        << json{{"targets", t}}.dump();
  }
  fs::path src_;
  Eigen::Matrix4d body_from_radar_, cam_from_body_;
  std::vector<std::array<double, 3>> targets_;
};

TEST_F(AimotiveImportTest, ProjectionsMatchOpenCvThroughTheBodyFrame) {
  const fs::path out = dir_ / "out";
  const ImportSummary s = ImportAimotive(src_.string(), out.string(), {}, "test");
  EXPECT_EQ(s.frames, 2u);
  const Dataset d = Dataset::Open(out.string());
  ASSERT_EQ(d.frames().size(), 2u);
  EXPECT_NEAR(d.frames()[0].time_s, 33643 / 15.0, 1e-3);  // frames.csv keeps milliseconds
  const RigRecord& rig = d.rig(0);
  const auto radar = d.ReadRadar(d.frames()[0]);
  ASSERT_EQ(radar.size(), targets_.size());
  // The targets where aiMotive's loader puts them (the dataset stores 0.1 mm), and OpenCV
  // projecting those points with the calibration as the files give it.
  std::vector<cv::Point3d> in_radar;
  for (std::size_t i = 0; i < targets_.size(); ++i) {
    const auto& [az, el, r] = targets_[i];
    const Eigen::Vector3d p(r * std::cos(el) * std::cos(az), r * std::cos(el) * std::sin(az),
                            r * std::sin(el));
    EXPECT_TRUE(test::MatricesNear(radar[i].position_m, p, 0.5e-4 + 1e-12)) << i;
    in_radar.emplace_back(radar[i].position_m.x(), radar[i].position_m.y(),
                          radar[i].position_m.z());
  }
  const Eigen::Matrix4d H = cam_from_body_ * body_from_radar_;
  cv::Mat R(3, 3, CV_64F), rvec, tvec = (cv::Mat_<double>(3, 1) << H(0, 3), H(1, 3), H(2, 3));
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R.at<double>(r, c) = H(r, c);
  cv::Rodrigues(R, rvec);
  const cv::Mat K = (cv::Mat_<double>(3, 3) << 1170.8, 0, 640, 0, 1001.2, 352, 0, 0, 1);
  const cv::Mat dist = (cv::Mat_<double>(1, 5) << -0.3, 0.084, 0.002, 0.0006, 0);
  std::vector<cv::Point2d> expected;
  cv::projectPoints(in_radar, rvec, tvec, K, dist, expected);
  for (std::size_t i = 0; i < radar.size(); ++i) {
    EXPECT_NEAR(radar[i].rcs_dbsm, 4.0, 1e-12);
    EXPECT_NEAR(radar[i].vr_mps, -3.5, 1e-12);
    const Projection p = ProjectPoint(rig.camera.Model(), Eigen::Isometry3d(rig.T_camera_radar),
                                      radar[i].position_m);
    ASSERT_TRUE(p.in_front);
    EXPECT_NEAR(p.uv.x(), expected[i].x, 1e-3) << i;
    EXPECT_NEAR(p.uv.y(), expected[i].y, 1e-3) << i;
  }
}

TEST_F(AimotiveImportTest, BadInputIsNamed) {
  std::ofstream(src_ / "sensor/radar/F_LRR_C/F_LRR_C_0033644.json")
      << R"({"targets": [{"azimuth": 0.1, "elevation": 0, "range": "far"}]})";
  try {
    ImportAimotive(src_.string(), (dir_ / "out").string(), {}, "test");
    FAIL() << "a target with a text range was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("F_LRR_C_0033644.json: target 0: \"range\" must be a "
                                         "finite number"),
              std::string::npos)
        << e.what();
  }
  // The image size in whole pixels: 1e300 was cast to int (undefined), 64.5 truncated.
  for (const char* size : {"[1e300, 704]", "[1280.5, 704]", "[0, 704]"}) {
    std::ifstream in(src_ / "sensor/calibration/calibration.json");
    std::string calib((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    json j = json::parse(calib);
    j["F_MIDLONGRANGECAM_CL"]["image_resolution_px"] = json::parse(size);
    std::ofstream(src_ / "sensor/calibration/calibration.json") << j.dump(1);
    try {
      ImportAimotive(src_.string(), (dir_ / "out-size").string(), {}, "test");
      ADD_FAILURE() << "image_resolution_px " << size << " was accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("image_resolution_px[0] must be an integer in [1, "
                                           "65536]"),
                std::string::npos)
          << e.what();
    }
    j["F_MIDLONGRANGECAM_CL"]["image_resolution_px"] = {1280, 704};
    std::ofstream(src_ / "sensor/calibration/calibration.json") << j.dump(1);
  }
  AimotiveOptions other;
  other.camera = "B_MIDRANGECAM_C";
  EXPECT_THROW(ImportAimotive(src_.string(), (dir_ / "out2").string(), other, "test"), Error);
}

}  // namespace
}  // namespace radcam
