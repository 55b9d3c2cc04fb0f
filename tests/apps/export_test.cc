// radcam export end to end: export, then read back with radcam's importer and with an
// independent reader written from the format's public description (kitti_reader.py).

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "../testing/eigen.h"
#include "../testing/process.h"
#include "../testing/temp_dir.h"
#include "radcam/core/csv.h"
#include "radcam/core/dataset.h"
#include "radcam/core/projection.h"

namespace radcam {
namespace {

namespace fs = std::filesystem;

class ExportTest : public test::TempDirTest {
 protected:
  static int Shell(const std::string& command, std::string* output = nullptr) {
    return test::Shell(command, output);
  }
  // Export then import, frame by frame: the imported rig's extrinsic is the source's (1e-12)
  // and its camera the source's without distortion; every detection lies within
  // `position_tolerance_m` of the source's and projects through the imported rig where it does
  // through the source's extrinsic and distortion-free camera (1e-6 px). Returns how many
  // detections in front of the camera were compared.
  static long ExpectSameDetectionsAndProjections(const Dataset& a, const Dataset& b,
                                                 double position_tolerance_m) {
    EXPECT_EQ(a.frames().size(), b.frames().size());
    CameraModel pinhole = a.rig(0).camera.Model();
    pinhole.distortion = Distortion{};
    const Eigen::Isometry3d Ha(a.rig(0).T_camera_radar);
    long compared = 0;
    for (std::size_t i = 0; i < std::min(a.frames().size(), b.frames().size()); ++i) {
      const FrameEntry& fa = a.frames()[i];
      const RigRecord& rb = b.rig(b.frames()[i].rig_id);
      EXPECT_TRUE(test::MatricesNear(rb.T_camera_radar, a.rig(0).T_camera_radar, 1e-12));
      const CameraModel cb = rb.camera.Model();
      EXPECT_TRUE(cb.distortion.IsZero());
      EXPECT_EQ(cb.width, pinhole.width);
      EXPECT_NEAR(cb.fx, pinhole.fx, 1e-9);
      EXPECT_NEAR(cb.cy, pinhole.cy, 1e-9);
      const auto ra = a.ReadRadar(fa), rbr = b.ReadRadar(b.frames()[i]);
      EXPECT_EQ(ra.size(), rbr.size()) << fa.id;
      for (std::size_t k = 0; k < std::min(ra.size(), rbr.size()); ++k) {
        EXPECT_LE((rbr[k].position_m - ra[k].position_m).norm(), position_tolerance_m);
        const Projection pa = ProjectPoint(pinhole, Ha, rbr[k].position_m);
        const Projection pb =
            ProjectPoint(cb, Eigen::Isometry3d(rb.T_camera_radar), rbr[k].position_m);
        EXPECT_EQ(pa.in_front, pb.in_front);
        if (!pa.in_front || !pb.in_front) continue;
        EXPECT_LT((pa.uv - pb.uv).norm(), 1e-6) << fa.id << " detection " << k;
        ++compared;
      }
    }
    return compared;
  }
  // A reader's projections of the source's frame `index` ("u v" or "u v depth" per detection in
  // file order; "behind", or a depth <= 0, for a point behind the camera) against radcam inspect
  // --json's: equal within 1e-3 px, every detection accounted for.
  static void ExpectProjectionsMatchInspect(const fs::path& src, std::size_t index,
                                            const std::string& reader) {
    const Dataset d = Dataset::Open(src.string());
    std::string json;
    ASSERT_EQ(Shell(std::string(RADCAM_BINARY) + " inspect " + src.string() + " --frame " +
                        d.frames()[index].id + " --json",
                    &json),
              0)
        << json;
    const nlohmann::json j = nlohmann::json::parse(json.substr(json.find('{')));
    std::istringstream lines(reader);
    std::string line;
    std::size_t k = 0;
    int compared = 0;
    while (std::getline(lines, line)) {
      ASSERT_LT(k, j["detections"].size()) << line;
      const auto& det = j["detections"][k++];
      if (line == "behind") continue;
      double u = 0, v = 0, depth = 1;
      std::istringstream(line) >> u >> v >> depth;
      if (depth <= 0) continue;
      EXPECT_NEAR(u, det["u"].get<double>(), 1e-3) << line;
      EXPECT_NEAR(v, det["v"].get<double>(), 1e-3) << line;
      ++compared;
    }
    EXPECT_EQ(k, j["detections"].size());
    EXPECT_GT(compared, 5);
  }
  // The exported images (as the importer reads them back) against the source's, undistorted
  // here by OpenCV's cv::undistort alone: a pinhole camera's are the source's; a distorted one's
  // are the undistorted source, nearer to it than to the distorted one by half a grey level on
  // average (an exporter that copied the images unchanged fails: the other way round). Mean
  // absolute differences in grey levels over the whole image.
  static void ExpectImagesUndistorted(const Dataset& a, const Dataset& b, bool distorted,
                                      double tolerance) {
    for (std::size_t i = 0; i < a.frames().size(); ++i) {
      const cv::Mat src = a.ReadImage(a.frames()[i]), out = b.ReadImage(b.frames()[i]);
      ASSERT_EQ(src.size(), out.size());
      const CameraModel m = a.rig(a.frames()[i].rig_id).camera.Model();
      const cv::Mat K = (cv::Mat_<double>(3, 3) << m.fx, 0, m.cx, 0, m.fy, m.cy, 0, 0, 1);
      const Distortion& d = m.distortion;
      const cv::Mat D = (cv::Mat_<double>(1, 5) << d.k1, d.k2, d.p1, d.p2, d.k3);
      cv::Mat expected;
      if (distorted) {
        cv::undistort(src, expected, K, D);
      } else {
        expected = src;
      }
      auto mean_abs = [&](const cv::Mat& x, const cv::Mat& y) {
        return cv::norm(x, y, cv::NORM_L1) / (x.total() * 3.0);
      };
      const double to_expected = mean_abs(out, expected), to_source = mean_abs(out, src);
      EXPECT_LT(to_expected, tolerance) << "frame " << i;
      if (distorted) {
        EXPECT_LT(to_expected, to_source - 0.5) << "frame " << i << ": still distorted?";
      }
    }
  }
  fs::path Generate(const std::string& name, const std::string& extra = "") {
    const fs::path out = dir_ / name;
    EXPECT_EQ(
        Shell(std::string(RADCAM_BINARY) + " generate --scenario a9-gantry --out " + out.string() +
              " --frames 3 --set sampling.image_width_px=240 --set "
              "sampling.image_height_px=150 --set sampling.supersampling=1 " +
              extra),
        0);
    return out;
  }
};

// Export then import gives the source's detections (the layout's float32 holds the dataset's
// 0.1 mm positions exactly below 512 m) and its calibration, so every detection projects where it
// did: exactly for a pinhole camera, and for a distorted one where the same camera without
// distortion puts it (the images are undistorted to the same K, since P2 has no distortion terms).
TEST_F(ExportTest, KittiRadarRoundTripsDetectionsAndProjections) {
  for (const std::string distortion : {"", "[-0.2, 0.05, 0.001, -0.001, 0]"}) {
    SCOPED_TRACE(distortion.empty() ? "pinhole" : "distorted");
    const std::string tag = distortion.empty() ? "pinhole" : "distorted";
    const fs::path src = Generate(
        tag, distortion.empty() ? "" : "--set 'station.camera.distortion=" + distortion + "'");
    const fs::path kitti = dir_ / (tag + "-kitti"), back = dir_ / (tag + "-back");
    std::string output;
    ASSERT_EQ(Shell(std::string(RADCAM_BINARY) + " export " + src.string() +
                        " --to kitti-radar --out " + kitti.string(),
                    &output),
              0)
        << output;
    EXPECT_EQ(output.find("undistorted") != std::string::npos, !distortion.empty()) << output;
    ASSERT_EQ(Shell(std::string(RADCAM_BINARY) + " import --from kitti-radar " + kitti.string() +
                        " --out " + back.string(),
                    &output),
              0)
        << output;
    const Dataset a = Dataset::Open(src.string()), b = Dataset::Open(back.string());
    ASSERT_EQ(a.frames().size(), b.frames().size());
    const CsvTable index = CsvTable::Read((kitti / "index.csv").string());
    ASSERT_EQ(index.rows(), a.frames().size());
    EXPECT_EQ(a.rig(0).camera.Model().distortion.IsZero(), distortion.empty());
    for (std::size_t i = 0; i < a.frames().size(); ++i) {
      EXPECT_EQ(index.Text(i, 1), a.frames()[i].id);
      EXPECT_EQ(index.Text(i, 0), b.frames()[i].id);  // the importer names frames by KITTI index
    }
    ExpectImagesUndistorted(a, b, !distortion.empty(), 1.0);
    // Datasets store 0.1 mm; float32 resolves that below 512 m, so nothing is lost.
    const long compared = ExpectSameDetectionsAndProjections(a, b, 0.0);
    EXPECT_GT(compared, 20);
  }
}

// kitti_reader.py knows nothing of radcam: its projections of the exported points match radcam
// inspect's of the source's (to float32 rounding of the points, ~1e-4 px here).
TEST_F(ExportTest, AnIndependentKittiReaderProjectsLikeRadcamInspect) {
  const fs::path src = Generate("src"), kitti = dir_ / "kitti";
  ASSERT_EQ(Shell(std::string(RADCAM_BINARY) + " export " + src.string() +
                  " --to kitti-radar --out " + kitti.string()),
            0);
  std::string reader;
  ASSERT_EQ(Shell("python3 " KITTI_READER " " + kitti.string() + " 000001", &reader), 0) << reader;
  ExpectProjectionsMatchInspect(src, 1, reader);
}

// Export to nuScenes then import gives the source's detections back to float32 rounding (the PCD
// holds float32; the importer writes 0.1 mm again), its extrinsic to 1e-12 through the devkit's
// chain of four poses, its frame times to the microsecond, and the same projections: exactly for
// a pinhole camera, and for a distorted one where the same camera without distortion puts them
// (nuScenes images are undistorted; so are the exported ones).
TEST_F(ExportTest, NuscenesRoundTripsDetectionsAndProjections) {
  for (const std::string distortion : {"", "[-0.2, 0.05, 0.001, -0.001, 0]"}) {
    SCOPED_TRACE(distortion.empty() ? "pinhole" : "distorted");
    const std::string tag = distortion.empty() ? "pinhole" : "distorted";
    const fs::path src = Generate(
        tag, distortion.empty() ? "" : "--set 'station.camera.distortion=" + distortion + "'");
    const fs::path nusc = dir_ / (tag + "-nusc"), back = dir_ / (tag + "-back");
    std::string output;
    ASSERT_EQ(Shell(std::string(RADCAM_BINARY) + " export " + src.string() +
                        " --to nuscenes --out " + nusc.string(),
                    &output),
              0)
        << output;
    EXPECT_EQ(output.find("undistorted") != std::string::npos, !distortion.empty()) << output;
    for (const char* table :
         {"category", "attribute", "visibility", "instance", "sensor", "calibrated_sensor",
          "ego_pose", "log", "scene", "sample", "sample_data", "sample_annotation", "map"})
      EXPECT_TRUE(fs::exists(nusc / "v1.0-mini" / (std::string(table) + ".json"))) << table;
    ASSERT_EQ(Shell(std::string(RADCAM_BINARY) + " import --from nuscenes " + nusc.string() +
                        " --out " + back.string(),
                    &output),
              0)
        << output;
    const Dataset a = Dataset::Open(src.string()), b = Dataset::Open(back.string());
    ASSERT_EQ(a.frames().size(), b.frames().size());
    for (std::size_t i = 0; i < a.frames().size(); ++i) {
      EXPECT_NEAR(b.frames()[i].time_s, a.frames()[i].time_s, 1e-6);
      const auto ra = a.ReadRadar(a.frames()[i]), rb = b.ReadRadar(b.frames()[i]);
      // The devkit's default filters keep every detection.
      ASSERT_EQ(ra.size(), rb.size());
      for (std::size_t k = 0; k < ra.size(); ++k) EXPECT_NEAR(rb[k].rcs_dbsm, ra[k].rcs_dbsm, 1e-4);
    }
    ExpectImagesUndistorted(a, b, !distortion.empty(), 3.0);               // nuScenes stores JPEG
    const long compared = ExpectSameDetectionsAndProjections(a, b, 1e-4);  // float32 in the PCD
    EXPECT_GT(compared, 20);
  }
}

// nuscenes_reader.py knows nothing of radcam: it opens the tables as the devkit does and maps
// the radar points into the image as map_pointcloud_to_image does; its projections match radcam
// inspect's of the source's (to float32 rounding of the points), and every visible vehicle has a
// box.
TEST_F(ExportTest, AnIndependentNuscenesReaderProjectsLikeRadcamInspect) {
  const fs::path src = Generate("src"), nusc = dir_ / "nusc";
  ASSERT_EQ(Shell(std::string(RADCAM_BINARY) + " export " + src.string() + " --to nuscenes --out " +
                  nusc.string()),
            0);
  const Dataset d = Dataset::Open(src.string());
  std::string reader;
  ASSERT_EQ(Shell("python3 " NUSCENES_READER " " + nusc.string() + " v1.0-mini 1", &reader), 0)
      << reader;
  std::istringstream lines(reader);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "tables ok");
  std::getline(lines, line);
  int visible = 0;
  for (const TruthVehicle& v : d.ReadTruth(d.frames()[1]).vehicles) visible += v.box_u0 >= 0;
  EXPECT_GE(std::stoi(line.substr(line.find(' ') + 1)), visible) << line;
  ExpectProjectionsMatchInspect(src, 1, reader.substr(static_cast<std::size_t>(lines.tellg())));
}

// OpenLABEL as TUMTraf's dev-kit reads it: per frame frames.N.objects.UUID.object_data with
// type, cuboid.val (x y z qx qy qz qw l w h), cuboid.attributes.text / num (num_points), bbox
// (x_centre y_centre w h), the frame's file names; the camera's pose_wrt_parent is the true
// extrinsic (radar -> camera) and camera_matrix_3x4 its K. Checked geometrically: the radar points
// project through them (openlabel_reader.py, no radcam code) as radcam inspect projects the
// source's, each unoccluded vehicle's 2D box
// lies inside its projected cuboid, and a vehicle keeps its object key (track id) across frames.
TEST_F(ExportTest, OpenlabelCarriesTheExtrinsicCuboidsAndBoxesAsTumtrafReadsThem) {
  const fs::path src = Generate("src"), out = dir_ / "openlabel";
  std::string output;
  ASSERT_EQ(Shell(std::string(RADCAM_BINARY) + " export " + src.string() +
                      " --to openlabel-tumtraf --out " + out.string(),
                  &output),
            0)
      << output;
  const Dataset d = Dataset::Open(src.string());
  const CsvTable index = CsvTable::Read((out / "index.csv").string());
  ASSERT_EQ(index.rows(), d.frames().size());
  const std::set<std::string> types = {
      "CAR",        "TRUCK",   "TRAILER",           "VAN",  "MOTORCYCLE", "BUS",
      "PEDESTRIAN", "BICYCLE", "EMERGENCY_VEHICLE", "OTHER"};
  std::vector<std::set<std::string>> keys;
  int boxes_checked = 0;
  for (std::size_t i = 0; i < d.frames().size(); ++i) {
    const fs::path label = out / index.Text(i, 1);
    std::ifstream in(label);
    const nlohmann::json ol = nlohmann::json::parse(in)["openlabel"];
    EXPECT_EQ(ol["metadata"]["schema_version"], "1.0.0");
    const RigRecord& rig = d.rig(d.frames()[i].rig_id);
    // The extrinsic and K, as TUMTraf's nuScenes converter reads them.
    const auto& m = ol["coordinate_systems"]["station_camera"]["pose_wrt_parent"]["matrix4x4"];
    ASSERT_EQ(m.size(), 16u);
    Eigen::Matrix4d T;
    for (int k = 0; k < 16; ++k) T(k / 4, k % 4) = m[k].get<double>();
    EXPECT_TRUE(test::MatricesNear(T, rig.T_camera_radar, 1e-12));
    const auto& P = ol["streams"]["station_camera"]["stream_properties"]["intrinsics_pinhole"]
                      ["camera_matrix_3x4"];
    const CameraModel camera = rig.camera.Model();
    EXPECT_DOUBLE_EQ(P[0][0].get<double>(), camera.fx);
    EXPECT_DOUBLE_EQ(P[1][2].get<double>(), camera.cy);
    ASSERT_EQ(ol["frames"].size(), 1u);
    const nlohmann::json& frame = ol["frames"].begin().value();
    EXPECT_EQ(frame["frame_properties"]["radcam_frame_id"], d.frames()[i].id);
    const fs::path sequence = label.parent_path().parent_path().parent_path();
    EXPECT_TRUE(fs::exists(sequence / "images" / "station_camera" /
                           frame["frame_properties"]["image_file_names"][0].get<std::string>()));
    EXPECT_TRUE(
        fs::exists(sequence / "point_clouds" / "station_radar" /
                   frame["frame_properties"]["point_cloud_file_names"][0].get<std::string>()));
    keys.emplace_back();
    const Eigen::Isometry3d H(rig.T_camera_radar);
    for (const auto& [uuid, object] : frame["objects"].items()) {
      keys.back().insert(uuid);
      const nlohmann::json& o = object["object_data"];
      EXPECT_TRUE(types.count(o["type"].get<std::string>())) << o["type"];
      EXPECT_EQ(o["name"].get<std::string>(),
                o["type"].get<std::string>() + "_" + uuid.substr(0, 8));
      const auto& val = o["cuboid"]["val"];
      ASSERT_EQ(val.size(), 10u);
      bool has_points = false;
      for (const auto& a : o["cuboid"]["attributes"]["num"])
        has_points |= a["name"] == "num_points";
      EXPECT_TRUE(has_points);
      ASSERT_TRUE(o["cuboid"]["attributes"]["text"].is_array());
      std::string occlusion;
      for (const auto& a : o["cuboid"]["attributes"]["text"])
        if (a["name"] == "occlusion_level") occlusion = a["val"];
      if (o["bbox"].empty() || occlusion != "NOT_OCCLUDED") continue;
      const auto& b = o["bbox"][0]["val"];
      const double x0 = b[0].get<double>() - b[2].get<double>() / 2,
                   x1 = b[0].get<double>() + b[2].get<double>() / 2,
                   y0 = b[1].get<double>() - b[3].get<double>() / 2,
                   y1 = b[1].get<double>() + b[3].get<double>() / 2;
      if (x0 < 2 || y0 < 2 || x1 > camera.width - 2 || y1 > camera.height - 2 || b[2] < 6) continue;
      const Eigen::Vector3d centre(val[0], val[1], val[2]);
      const Eigen::Quaterniond q(val[6].get<double>(), val[3].get<double>(), val[4].get<double>(),
                                 val[5].get<double>());
      double u0 = 1e9, u1 = -1e9, v0 = 1e9, v1 = -1e9;
      for (int c = 0; c < 8; ++c) {
        const Eigen::Vector3d corner(((c & 1) ? 0.5 : -0.5) * val[7].get<double>(),
                                     ((c & 2) ? 0.5 : -0.5) * val[8].get<double>(),
                                     ((c & 4) ? 0.5 : -0.5) * val[9].get<double>());
        const Projection p = ProjectPoint(camera, H, centre + q * corner);
        ASSERT_TRUE(p.in_front);
        u0 = std::min(u0, p.uv.x()), u1 = std::max(u1, p.uv.x());
        v0 = std::min(v0, p.uv.y()), v1 = std::max(v1, p.uv.y());
      }
      EXPECT_GE(x0, u0 - 1.5) << uuid;
      EXPECT_LE(x1, u1 + 1.5) << uuid;
      EXPECT_GE(y0, v0 - 1.5) << uuid;
      EXPECT_LE(y1, v1 + 1.5) << uuid;
      EXPECT_GT((x1 - x0) * (y1 - y0), 0.25 * (u1 - u0) * (v1 - v0)) << uuid;
      ++boxes_checked;
    }
  }
  EXPECT_GT(boxes_checked, 10);
  std::vector<std::string> shared;
  std::set_intersection(keys[0].begin(), keys[0].end(), keys[1].begin(), keys[1].end(),
                        std::back_inserter(shared));
  EXPECT_GT(shared.size(), 10u);  // the same vehicles, the same keys

  // openlabel_reader.py knows nothing of radcam: the radar points, put through the label file's
  // extrinsic and K, land where radcam inspect puts the source's.
  std::string reader;
  ASSERT_EQ(Shell("python3 " OPENLABEL_READER " " + (out / index.Text(1, 1)).string(), &reader), 0)
      << reader;
  ExpectProjectionsMatchInspect(src, 1, reader);
}

// `--to openlabel` validates against the OpenLABEL 1.0 JSON schema (tests/data/, from
// Vicomtech's VCD, the reference implementation; MIT) and holds what the TUMTraf variant holds:
// the same cuboids (as one-element lists) and boxes, the types in openlabel.objects. The TUMTraf
// variant fails the schema on exactly its two departures.
TEST_F(ExportTest, OpenlabelValidatesAgainstTheSchemaAndHoldsTheTumtrafVariantsLabels) {
  const fs::path src = Generate("src"), strict = dir_ / "strict", tumtraf = dir_ / "tumtraf";
  std::string output;
  ASSERT_EQ(Shell(std::string(RADCAM_BINARY) + " export " + src.string() +
                      " --to openlabel --out " + strict.string(),
                  &output),
            0)
      << output;
  ASSERT_EQ(Shell(std::string(RADCAM_BINARY) + " export " + src.string() +
                  " --to openlabel-tumtraf --out " + tumtraf.string()),
            0);
  std::vector<std::string> strict_files, tumtraf_files;
  for (const auto& e : fs::recursive_directory_iterator(strict)) {
    if (e.path().extension() != ".json") continue;
    strict_files.push_back(e.path().string());
    tumtraf_files.push_back((tumtraf / fs::relative(e.path(), strict)).string());
  }
  ASSERT_EQ(strict_files.size(), 3u);
  std::string files;
  for (const auto& f : strict_files) files += " " + f;
  EXPECT_EQ(Shell("python3 " OPENLABEL_VALIDATOR " " OPENLABEL_SCHEMA + files, &output), 0)
      << output;
  EXPECT_NE(output.find("3 files, 0 errors"), std::string::npos) << output;
  files.clear();
  for (const auto& f : tumtraf_files) files += " " + f;
  EXPECT_EQ(Shell("python3 " OPENLABEL_VALIDATOR " " OPENLABEL_SCHEMA + files, &output), 1);
  std::istringstream lines(output);
  for (std::string line; std::getline(lines, line);) {
    if (line.find(".json: ") == std::string::npos) continue;
    const bool cuboid_not_a_list = line.find("/cuboid: type 'array': ") != std::string::npos;
    const bool name_and_type = line.find("('name', 'type' were unexpected)") != std::string::npos;
    EXPECT_TRUE(cuboid_not_a_list || name_and_type) << line;
  }
  for (std::size_t i = 0; i < strict_files.size(); ++i) {
    std::ifstream a(strict_files[i]), b(tumtraf_files[i]);
    const nlohmann::json sa = nlohmann::json::parse(a)["openlabel"],
                         tb = nlohmann::json::parse(b)["openlabel"];
    const nlohmann::json& fa = sa["frames"].begin().value()["objects"];
    const nlohmann::json& fb = tb["frames"].begin().value()["objects"];
    ASSERT_EQ(fa.size(), fb.size());
    for (const auto& [uuid, object] : fb.items()) {
      const nlohmann::json& oa = fa.at(uuid)["object_data"];
      EXPECT_EQ(oa["cuboid"].size(), 1u);
      EXPECT_EQ(oa["cuboid"][0], object["object_data"]["cuboid"]);
      EXPECT_EQ(oa["bbox"], object["object_data"]["bbox"]);
      EXPECT_EQ(sa["objects"][uuid]["type"], object["object_data"]["type"]);
      EXPECT_EQ(sa["objects"][uuid]["name"], object["object_data"]["name"]);
    }
  }
}

// Nothing half: an existing folder is refused untouched, and a failed export leaves neither the
// folder nor its .partial.
TEST_F(ExportTest, ExistingOrFailedExportsLeaveNothingHalfWritten) {
  const fs::path src = Generate("src"), out = dir_ / "kitti";
  fs::create_directories(out);
  std::ofstream(out / "mine.txt") << "keep";
  std::string output;
  EXPECT_EQ(Shell(std::string(RADCAM_BINARY) + " export " + src.string() +
                      " --to kitti-radar --out " + out.string(),
                  &output),
            1);
  EXPECT_NE(output.find(out.string() + ": already exists; export into a new folder"),
            std::string::npos)
      << output;
  EXPECT_TRUE(fs::exists(out / "mine.txt"));
  // A radar file garbled after the dataset was written: the export fails on the last frame.
  std::ofstream(src / "radar" / (Dataset::Open(src.string()).frames()[2].id + ".csv"))
      << "x_m,y_m,z_m\n1,2,three\n";
  for (const char* format : {"kitti-radar", "nuscenes", "openlabel"}) {
    SCOPED_TRACE(format);
    const fs::path failed = dir_ / (std::string("failed-") + format);
    EXPECT_EQ(Shell(std::string(RADCAM_BINARY) + " export " + src.string() + " --to " + format +
                        " --out " + failed.string(),
                    &output),
              1);
    EXPECT_NE(output.find("three"), std::string::npos) << output;  // the reader names the value
    EXPECT_FALSE(fs::exists(failed)) << output;
    EXPECT_FALSE(fs::exists(failed.string() + ".partial")) << output;
  }
}

}  // namespace
}  // namespace radcam
