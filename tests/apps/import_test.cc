// radcam import on fixtures the test writes itself, checked through `radcam inspect --json`
// against an independent projection (OpenCV, or the KITTI P2 matrix directly).

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "../testing/process.h"
#include "../testing/temp_dir.h"
#include "radcam/core/dataset.h"

namespace radcam {
namespace {

namespace fs = std::filesystem;

class ImportTest : public test::TempDirTest {
 protected:
  static std::string Capture(const std::string& args, int* rc) {
    std::string out;
    *rc = test::Shell(RADCAM_BINARY " " + args, &out);
    return out;
  }
  static void Write(const fs::path& p, const std::string& text) {
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
  }
  static nlohmann::json Detections(const fs::path& dataset, const std::string& frame) {
    int rc = 0;
    const std::string out =
        Capture("inspect '" + dataset.string() + "' --frame " + frame + " --json", &rc);
    EXPECT_EQ(rc, 0) << out;
    return nlohmann::json::parse(out.substr(out.find('{')));
  }
};

// A radar looking along the camera's optical axis, 0.3 m beside and 0.5 m below it, turned 2 deg.
Eigen::Matrix4d Extrinsic() {
  Eigen::Matrix3d axes;
  axes << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  Eigen::Matrix4d H = Eigen::Matrix4d::Identity();
  H.topLeftCorner<3, 3>() =
      Eigen::AngleAxisd(0.035, Eigen::Vector3d::UnitY()).toRotationMatrix() * axes;
  H.topRightCorner<3, 1>() = Eigen::Vector3d(0.3, 0.5, -0.2);
  return H;
}

TEST_F(ImportTest, PjlabSampleProjectsLikeOpenCv) {
  const fs::path src = dir_ / "pjlab";
  const Eigen::Matrix4d H = Extrinsic();
  auto matrix_json = [](const Eigen::MatrixXd& m) {
    nlohmann::json rows = nlohmann::json::array();
    for (int r = 0; r < m.rows(); ++r) {
      nlohmann::json row = nlohmann::json::array();
      for (int c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
      rows.push_back(row);
    }
    return nlohmann::json{{"rows", m.rows()}, {"cols", m.cols()}, {"data", rows}};
  };
  Eigen::Matrix3d K;
  K << 60, 0, 31.2, 0, 61, 19.7, 0, 0, 1;
  Eigen::MatrixXd dist(1, 4);
  dist << -0.12, 0.11, -0.001, 0.0008;
  Write(src / "center_camera-intrinsic.json",
        nlohmann::json{{"center_camera-intrinsic",
                        {{"param",
                          {{"img_dist_w", 64},
                           {"img_dist_h", 40},
                           {"cam_K", matrix_json(K)},
                           {"cam_dist", matrix_json(dist)}}}}}}
            .dump(2));
  Write(
      src / "radar-to-center_camera-extrinsic.json",
      nlohmann::json{{"radar-extrinsic", {{"param", {{"sensor_calib", matrix_json(H)}}}}}}.dump(2));
  // Two scans 70 ms apart; the second has three detections.
  Write(src / "front_radar.csv",
        "time_ns,track_id,velocity_x,velocity_y,position_x,position_y,rcs\n"
        "1000000000,0,0.5,0,40.2,1.5,12\n"
        "1000000500,1,-3,0.2,25.0,-2.0,8.5\n"
        "1070000000,0,0.5,0,40.1,1.5,12\n"
        "1070000400,1,-3,0.2,24.8,-2.1,8.5\n"
        "1070000900,2,0,0,60.5,3.0,3\n");
  cv::imwrite((src / "0.png").string(), cv::Mat(40, 64, CV_8UC3, cv::Scalar(90, 90, 90)));

  const fs::path out = dir_ / "dataset";
  int rc = 0;
  const std::string log = Capture(
      "import --from pjlab-ars408 '" + src.string() + "' --out '" + out.string() + "'", &rc);
  ASSERT_EQ(rc, 0) << log;
  const Dataset d = Dataset::Open(out.string());
  ASSERT_EQ(d.frames().size(), 2u);
  EXPECT_EQ(d.info().source, DatasetSource::kRecorded);
  EXPECT_NEAR(d.frames()[1].time_s, 0.07, 1e-9);

  const nlohmann::json j = Detections(out, "scan0001");
  ASSERT_EQ(j["detections"].size(), 3u);
  std::vector<cv::Point3d> points;
  for (const auto& det : j["detections"]) points.emplace_back(det["x"], det["y"], det["z"]);
  cv::Mat R(3, 3, CV_64F), rvec, tvec(3, 1, CV_64F);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R.at<double>(r, c) = H(r, c);
    tvec.at<double>(r) = H(r, 3);
  }
  cv::Rodrigues(R, rvec);
  const cv::Mat Kcv = (cv::Mat_<double>(3, 3) << 60, 0, 31.2, 0, 61, 19.7, 0, 0, 1);
  const cv::Mat dcv = (cv::Mat_<double>(1, 4) << -0.12, 0.11, -0.001, 0.0008);
  std::vector<cv::Point2d> expected;
  cv::projectPoints(points, rvec, tvec, Kcv, dcv, expected);
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(j["detections"][i]["u"].get<double>(), expected[i].x, 1e-6);
    EXPECT_NEAR(j["detections"][i]["v"].get<double>(), expected[i].y, 1e-6);
  }
  EXPECT_EQ(j["detections"][0]["z"].get<double>(), 0.0);  // a 2D radar: the radar plane
}

TEST_F(ImportTest, KittiRadarProjectsLikeItsP2Matrix) {
  const fs::path src = dir_ / "vod";
  const Eigen::Matrix4d H = Extrinsic();
  // P2 = K [I | t] with a small baseline t, as rectified KITTI cameras have.
  Eigen::Matrix<double, 3, 4> P2;
  P2 << 60, 0, 32, 3.0, 0, 60, 20, 0.6, 0, 0, 1, 0.002;
  auto line = [](const char* key, const double* v, int n) {
    std::string s = std::string(key) + ":";
    char buffer[40];
    for (int i = 0; i < n; ++i) {
      std::snprintf(buffer, sizeof(buffer), " %.12e", v[i]);
      s += buffer;
    }
    return s + "\n";
  };
  const Eigen::Matrix<double, 3, 4, Eigen::RowMajor> P2r = P2;
  const Eigen::Matrix<double, 3, 4, Eigen::RowMajor> Tr = H.topRows<3>();
  for (const char* id : {"00001", "00002"}) {
    Write(src / "calib" / (std::string(id) + ".txt"), line("P0", P2r.data(), 12) +
                                                          line("P2", P2r.data(), 12) +
                                                          line("Tr_velo_to_cam", Tr.data(), 12));
    fs::create_directories(src / "image_2");
    cv::imwrite((src / "image_2" / (std::string(id) + ".png")).string(),
                cv::Mat(40, 64, CV_8UC3, cv::Scalar(50, 60, 70)));
    const float rows[3][7] = {
        {30, 1, 0.5, 5, -2, -1.9, 0}, {55.5, -4, 1.0, 10, 3, 2.8, 0}, {12, 0.2, -0.3, 1, 0, 0, 0}};
    Write(src / "velodyne" / (std::string(id) + ".bin"),
          std::string(reinterpret_cast<const char*>(rows), sizeof(rows)));
  }
  const fs::path out = dir_ / "dataset";
  int rc = 0;
  const std::string log =
      Capture("import --from kitti-radar '" + src.string() + "' --out '" + out.string() + "'", &rc);
  ASSERT_EQ(rc, 0) << log;
  const Dataset d = Dataset::Open(out.string());
  ASSERT_EQ(d.frames().size(), 2u);
  EXPECT_EQ(d.info().rigs.size(), 1u);  // the same calibration twice is one rig
  const auto radar = d.ReadRadar(d.frames()[0]);
  ASSERT_EQ(radar.size(), 3u);
  EXPECT_FLOAT_EQ(static_cast<float>(radar[1].vr_mps), 3.0f);

  const nlohmann::json j = Detections(out, "00002");
  ASSERT_EQ(j["detections"].size(), 3u);
  for (const auto& det : j["detections"]) {
    const Eigen::Vector4d x(det["x"].get<double>(), det["y"].get<double>(), det["z"].get<double>(),
                            1);
    const Eigen::Vector3d p = P2 * (H * x);  // KITTI's own projection: P2 Tr_velo_to_cam x
    EXPECT_NEAR(det["u"].get<double>(), p.x() / p.z(), 1e-6);
    EXPECT_NEAR(det["v"].get<double>(), p.y() / p.z(), 1e-6);
    EXPECT_NEAR(det["depth"].get<double>(), p.z(), 1e-3);
  }
}

TEST_F(ImportTest, BadRecordingsAreNamed) {
  const fs::path src = dir_ / "vod";
  Write(src / "calib/1.txt",
        "P2: 60 0 32 0 0 60 20 0 0 0 1\nTr_velo_to_cam: 1 0 0 0 0 1 0 0 0 0 1 0\n");
  fs::create_directories(src / "image_2");
  cv::imwrite((src / "image_2/1.png").string(), cv::Mat(40, 64, CV_8UC3, cv::Scalar(1, 2, 3)));
  Write(src / "velodyne/1.bin", std::string(28, '\0'));
  int rc = 0;
  std::string log = Capture(
      "import --from kitti-radar '" + src.string() + "' --out '" + (dir_ / "o").string() + "'",
      &rc);
  EXPECT_EQ(rc, 1);
  EXPECT_NE(log.find("calib/1.txt:1: P2 has 11 values, expected 12"), std::string::npos) << log;
  Write(src / "calib/1.txt",
        "P2: 60 0 32 0 0 60 20 0 0 0 1 0\nTr_velo_to_cam: 1 0 0 0 0 1 0 0 0 0 1 0\n");
  Write(src / "velodyne/1.bin", std::string(30, '\0'));
  log = Capture(
      "import --from kitti-radar '" + src.string() + "' --out '" + (dir_ / "o").string() + "'",
      &rc);
  EXPECT_EQ(rc, 1);
  EXPECT_NE(log.find("velodyne/1.bin: 30 bytes is not a whole number of 7-float rows"),
            std::string::npos)
      << log;
  log = Capture("import --from waymo '" + src.string() + "' --out x", &rc);
  EXPECT_EQ(rc, 2);  // not a format radcam reads: a usage error
  log = Capture(
      "import --from nuscenes '" + src.string() + "' --out '" + (dir_ / "n").string() + "'", &rc);
  EXPECT_EQ(rc, 1);
  EXPECT_NE(log.find("v1.0-mini: missing folder"), std::string::npos) << log;
}

}  // namespace
}  // namespace radcam
