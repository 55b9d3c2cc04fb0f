// The nuScenes importer against a hand-made table set, checked with a transform chain written
// here from the nuScenes description (sensor -> ego at the sensor's time -> global), not from
// radcam's importer.

#include <cmath>
#include <cstring>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "../testing/temp_dir.h"
#include "radcam/core/dataset.h"
#include "radcam/core/error.h"
#include "radcam/core/projection.h"
#include "radcam/formats/import.h"

namespace radcam {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct Pose {
  Eigen::Quaterniond q;
  Eigen::Vector3d t;
  json Json(const std::string& token) const {
    return {{"token", token},
            {"translation", {t.x(), t.y(), t.z()}},
            {"rotation", {q.w(), q.x(), q.y(), q.z()}}};
  }
  Eigen::Vector3d operator*(const Eigen::Vector3d& p) const { return q * p + t; }
  Eigen::Vector3d Inverse(const Eigen::Vector3d& p) const { return q.conjugate() * (p - t); }
};

Eigen::Quaterniond Yaw(double deg) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(deg * M_PI / 180, Eigen::Vector3d::UnitZ()));
}

class NuscenesImportTest : public test::TempDirTest {
 protected:
  // One scene of one keyframe sample: CAM_FRONT and RADAR_FRONT 50 ms apart while the car
  // moves 0.5 m and turns 0.5 degrees.
  void SetUp() override {
    TempDirTest::SetUp();
    src_ = dir_ / "nusc";
    fs::create_directories(src_ / "v1.0-mini");
    fs::create_directories(src_ / "samples/CAM_FRONT");
    fs::create_directories(src_ / "samples/RADAR_FRONT");
    Eigen::Matrix3d ego_from_cam;  // camera x right, y down, z forward; ego x forward, z up
    ego_from_cam << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    cam_cs_ = {Eigen::Quaterniond(ego_from_cam), {1.70, 0.02, 1.51}};
    radar_cs_ = {Yaw(1.0), {3.41, 0.0, 0.5}};
    radar_pose_ = {Yaw(30.0), {411.0, 1181.0, 0.0}};
    cam_pose_ = {Yaw(30.5), {411.43, 1181.25, 0.0}};
    Write("sensor", {{{"token", "s-cam"}, {"channel", "CAM_FRONT"}, {"modality", "camera"}},
                     {{"token", "s-radar"}, {"channel", "RADAR_FRONT"}, {"modality", "radar"}}});
    json cam_cs = cam_cs_.Json("cs-cam");
    cam_cs["sensor_token"] = "s-cam";
    cam_cs["camera_intrinsic"] = {{1266.4, 0, 816.3}, {0, 1266.4, 491.5}, {0, 0, 1}};
    json radar_cs = radar_cs_.Json("cs-radar");
    radar_cs["sensor_token"] = "s-radar";
    radar_cs["camera_intrinsic"] = json::array();
    Write("calibrated_sensor", {cam_cs, radar_cs});
    json radar_pose = radar_pose_.Json("ep-radar"), cam_pose = cam_pose_.Json("ep-cam");
    radar_pose["timestamp"] = 1000000;
    cam_pose["timestamp"] = 1050000;
    Write("ego_pose", {radar_pose, cam_pose});
    Write("sample_data", {{{"token", "sd-cam"},
                           {"sample_token", "sample-1"},
                           {"ego_pose_token", "ep-cam"},
                           {"calibrated_sensor_token", "cs-cam"},
                           {"timestamp", 1050000},
                           {"is_key_frame", true},
                           {"filename", "samples/CAM_FRONT/a.png"}},
                          {{"token", "sd-radar"},
                           {"sample_token", "sample-1"},
                           {"ego_pose_token", "ep-radar"},
                           {"calibrated_sensor_token", "cs-radar"},
                           {"timestamp", 1000000},
                           {"is_key_frame", true},
                           {"filename", "samples/RADAR_FRONT/a.pcd"}}});
    Write("sample", {{{"token", "sample-1"},
                      {"timestamp", 1050000},
                      {"prev", ""},
                      {"next", ""},
                      {"scene_token", "scene-1"}}});
    Write("scene",
          {{{"token", "scene-1"}, {"name", "scene-0001"}, {"first_sample_token", "sample-1"}}});
    cv::imwrite((src_ / "samples/CAM_FRONT/a.png").string(),
                cv::Mat(900, 1600, CV_8UC3, cv::Scalar(90, 90, 90)));
    // Three points: valid; invalid_state 1; ambig_state 2 (the devkit's filters drop the last two).
    WritePcd({{30, 2.5, 0, 0, 3}, {45, -4, 0, 1, 3}, {60, 1, 0, 0, 2}});
  }
  void Write(const std::string& table, const json& records) {
    std::ofstream(src_ / "v1.0-mini" / (table + ".json")) << records.dump(1);
  }
  // Each point: x, y, dyn_prop, invalid_state, ambig_state.
  void WritePcd(const std::vector<std::array<double, 5>>& points) {
    std::string s =
        "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z dyn_prop id rcs vx "
        "vy vx_comp vy_comp is_quality_valid ambig_state x_rms y_rms invalid_state pdh0 vx_rms "
        "vy_rms\nSIZE 4 4 4 1 2 4 4 4 4 4 1 1 1 1 1 1 1 1\nTYPE F F F I I F F F F F I I I I I I I "
        "I\nCOUNT 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1\nWIDTH " +
        std::to_string(points.size()) + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " +
        std::to_string(points.size()) + "\nDATA binary\n";
    for (const auto& p : points) {
      char row[43] = {};
      const float xyz[3] = {float(p[0]), float(p[1]), 0.0f};
      std::memcpy(row, xyz, 12);
      row[12] = static_cast<char>(p[2]);  // dyn_prop
      const float rcs = 7.5f, vx = -6.0f, vy = 1.0f, vx_comp = -1.5f, vy_comp = 0.25f;
      std::memcpy(row + 15, &rcs, 4);
      std::memcpy(row + 19, &vx, 4);
      std::memcpy(row + 23, &vy, 4);
      std::memcpy(row + 27, &vx_comp, 4);
      std::memcpy(row + 31, &vy_comp, 4);
      row[36] = static_cast<char>(p[4]);  // ambig_state
      row[39] = static_cast<char>(p[3]);  // invalid_state
      s.append(row, 43);
    }
    std::ofstream(src_ / "samples/RADAR_FRONT/a.pcd", std::ios::binary) << s;
  }
  // Where a radar point lands in the image, through both ego poses or (wrong) the camera's only.
  Eigen::Vector2d Expected(const Eigen::Vector3d& p_radar, bool both_poses) const {
    const Eigen::Vector3d global = (both_poses ? radar_pose_ : cam_pose_) * (radar_cs_ * p_radar);
    const Eigen::Vector3d c = cam_cs_.Inverse(cam_pose_.Inverse(global));
    return {1266.4 * c.x() / c.z() + 816.3, 1266.4 * c.y() / c.z() + 491.5};
  }
  fs::path src_;
  Pose cam_cs_, radar_cs_, radar_pose_, cam_pose_;
};

TEST_F(NuscenesImportTest, ProjectionsUseBothEgoPoses) {
  const fs::path out = dir_ / "out";
  ImportNuscenes(src_.string(), out.string(), {}, "test");
  const Dataset d = Dataset::Open(out.string());
  ASSERT_EQ(d.frames().size(), 1u);
  const RigRecord& rig = d.rig(d.frames()[0].rig_id);
  const auto radar = d.ReadRadar(d.frames()[0]);
  ASSERT_EQ(radar.size(), 1u);  // the devkit's filters
  EXPECT_EQ(radar[0].rcs_dbsm, 7.5);
  EXPECT_EQ(radar[0].vx_mps, -1.5);
  // The range rate: the raw (uncompensated) velocity along the line of sight to (30, 2.5),
  // stored to the millimetre per second.
  EXPECT_NEAR(radar[0].vr_mps, (-6.0 * 30 + 1.0 * 2.5) / std::hypot(30.0, 2.5), 1e-3);
  const Projection p =
      ProjectPoint(rig.camera.Model(), Eigen::Isometry3d(rig.T_camera_radar), radar[0].position_m);
  ASSERT_TRUE(p.in_image);
  EXPECT_LT((p.uv - Expected({30, 2.5, 0}, true)).norm(), 1e-3);
  // The single-pose chain a careless importer would use puts it pixels away.
  EXPECT_GT((p.uv - Expected({30, 2.5, 0}, false)).norm(), 5.0);
  EXPECT_NEAR(d.frames()[0].time_s, 1.05, 1e-9);  // the camera's timestamp, seconds
  // Each sensor's pose in the global frame at its own time (the attitude eval
  // --roll-from-verticals compares the image's verticals with): a radar point goes to the same
  // global point through the rig's T_world_radar as through the ego pose and the calibration.
  const Eigen::Vector3d p_radar(30, 2.5, 0);
  const Eigen::Vector3d global = radar_pose_ * (radar_cs_ * p_radar);
  EXPECT_LT((Eigen::Isometry3d(rig.T_world_radar) * p_radar - global).norm(), 1e-9);
  EXPECT_LT((Eigen::Isometry3d(rig.T_world_camera) * Eigen::Vector3d(1, 2, 3) -
             cam_pose_ * (cam_cs_ * Eigen::Vector3d(1, 2, 3)))
                .norm(),
            1e-9);
  EXPECT_LT((rig.T_world_camera * rig.T_camera_radar - rig.T_world_radar).cwiseAbs().maxCoeff(),
            1e-9);
}

TEST_F(NuscenesImportTest, FiltersScenesAndErrorsAreNamed) {
  NuscenesOptions all;
  all.devkit_filters = false;
  ImportNuscenes(src_.string(), (dir_ / "all").string(), all, "test");
  const Dataset d = Dataset::Open((dir_ / "all").string());
  EXPECT_EQ(d.ReadRadar(d.frames()[0]).size(), 3u);

  NuscenesOptions other;
  other.scene = "scene-0002";
  try {
    ImportNuscenes(src_.string(), (dir_ / "none").string(), other, "test");
    FAIL() << "an absent scene was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("scene.json: no scene named scene-0002"),
              std::string::npos)
        << e.what();
  }
  Write("calibrated_sensor", json::array());
  try {
    ImportNuscenes(src_.string(), (dir_ / "bad").string(), {}, "test");
    FAIL() << "a dangling calibrated_sensor_token was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("refers to calibrated_sensor token cs-"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(ParseNuscenesRadarPcd("VERSION 0.7\nDATA ascii\n", "x.pcd", true), Error);
}

// A header of the nine fields the reader needs, one byte each, then `data`.
std::string TinyPcd(const std::string& sizes, const std::string& types, const std::string& points,
                    const std::string& extra, const std::string& data_line, std::size_t bytes) {
  return "VERSION 0.7\nFIELDS x y z rcs vx_comp vy_comp dyn_prop ambig_state invalid_state\nSIZE " +
         sizes + "\nTYPE " + types + "\n" + extra + "POINTS " + points + "\n" + data_line +
         std::string(bytes, '\0');
}

// Each crafted header of fuzz/corpus/nuscenes_pcd/finding-*: the old reader formed a pointer
// outside the file (DATA at the end of the file: offset -1; POINTS x row wrapping around) or read
// fields at the wrong offsets; each must now be an error naming the file and the field.
GTEST_TEST(NuscenesPcd, CraftedHeadersAreNamedErrors) {
  const std::string ones = "1 1 1 1 1 1 1 1 1", ints = "I I I I I I I I I";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {TinyPcd(ones, ints, "1", "", "DATA binary", 0), "POINTS 1 needs"},
      {TinyPcd(ones, ints, "2049638230412172401", "", "DATA binary\n", 32), "POINTS"},
      {TinyPcd(ones, ints, "4", "", "DATA binary\n", 35), "POINTS 4 needs 4 x 9 bytes"},
      {TinyPcd("2 1 1 1 1 1 1 1 1", "F I I I I I I I I", "1", "", "DATA binary\n", 10),
       "field x has TYPE 'F' and SIZE 2"},
      {TinyPcd(ones, ints, "1", "COUNT 2 1 1 1 1 1 1 1 1\n", "DATA binary\n", 10), "COUNT"},
      {TinyPcd(ones, ints, "1", "WIDTH 3\nHEIGHT 1\n", "DATA binary\n", 27), "WIDTH x HEIGHT"},
      {TinyPcd(ones, ints, "-1", "", "DATA binary\n", 9), "POINTS has the value '-1'"},
      {TinyPcd("1 1 1 1 1 1 1 1 16", ints, "1", "", "DATA binary\n", 9), "SIZE has the value '16'"},
      {TinyPcd(ones, ints, "1x", "", "DATA binary\n", 9), "POINTS has the value '1x'"},
      {TinyPcd(ones, "I I I I I I I I Q", "1", "", "DATA binary\n", 9),
       "field invalid_state has TYPE 'Q'"},
  };
  for (const auto& [bytes, expected] : cases) {
    try {
      ParseNuscenesRadarPcd(bytes, "crafted.pcd", false);
      ADD_FAILURE() << "accepted a header wanting '" << expected << "'";
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind("crafted.pcd: ", 0), 0u) << what;
      EXPECT_NE(what.find(expected), std::string::npos) << what;
    }
  }
  // A well-formed header with the same fields reads exactly its points, unsigned and wider types
  // at their own offsets.
  std::string ok = TinyPcd("4 1 1 2 1 1 1 1 1", "F I I U I I I I I", "2", "", "DATA binary\n", 0);
  for (int p = 0; p < 2; ++p) {
    char row[13] = {};  // x 0-3, y 4, z 5, rcs 6-7, vx/vy_comp 8-9, dyn 10, ambig 11, inv 12
    const float x = 10.0f + p;
    std::memcpy(row, &x, 4);
    row[4] = static_cast<char>(-3);
    const std::uint16_t rcs = 40000;
    std::memcpy(row + 6, &rcs, 2);
    row[11] = 3;  // ambig_state
    ok.append(row, 13);
  }
  const std::vector<RadarRecord> points = ParseNuscenesRadarPcd(ok, "ok.pcd", true);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[1].position_m, Eigen::Vector3d(11, -3, 0));
  EXPECT_EQ(points[1].rcs_dbsm, 40000);
}

}  // namespace
}  // namespace radcam
