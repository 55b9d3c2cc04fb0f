#include "radcam/core/dataset.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "../testing/temp_dir.h"
#include "radcam/core/csv.h"
#include "radcam/core/error.h"

namespace radcam {
namespace {

namespace fs = std::filesystem;

class DatasetTest : public test::TempDirTest {
 protected:
  static DatasetInfo Info() {
    DatasetInfo info;
    info.source = DatasetSource::kSynthetic;
    info.name = "unit";
    info.generator = "dataset_test";
    info.fingerprint = "job-1";
    info.seed = 5;
    return info;
  }
  static RigRecord Rig() {
    RigRecord rig;
    rig.id = 3;
    CameraModel c = CameraModel::FromFocalLength(25, 5.86, 1920, 1200).Rescaled(48, 30);
    rig.camera = CameraRecord::From(c);
    rig.T_camera_radar(0, 3) = 0.5;
    rig.episode = 0;
    rig.drawn = {{"station.gantry_height_m", "8.5"}};
    return rig;
  }
  static cv::Mat Image() {
    cv::Mat image(30, 48, CV_8UC3, cv::Scalar(10, 20, 30));
    image.at<cv::Vec3b>(4, 7) = cv::Vec3b(200, 100, 50);
    return image;
  }
  void WriteTwoFrames() {
    DatasetWriter w(dir_.string(), Info());
    w.PutRig(Rig());
    RadarRecord r;
    r.position_m = {80.25, -3.5, 0.5};
    r.vx_mps = -30;
    r.vy_mps = 0.1;
    r.rcs_dbsm = 12.5;
    FrameTruth truth;
    TruthVehicle v;
    v.id = 1000001;
    v.vehicle_class = VehicleClass::kTruckTrailer;
    v.centre_m = {530, -8, 0};
    v.length_m = 16.5;
    v.box_u0 = 3;
    v.box_u1 = 9;
    v.visible_fraction = 0.75;
    truth.vehicles = {v};
    truth.detection_vehicle = {1000001, 0};
    w.WriteFrame({"000000", 90.0, 3, "", "", "", "", {}, {}}, Image(), {r, r}, &truth);
    w.WriteFrame({"000001", 91.0, 3, "", "", "", "", {}, {}}, Image(), {}, &truth);
  }
  std::string ErrorOpening() {
    try {
      Dataset::Open(dir_.string());
    } catch (const Error& e) {
      return e.what();
    }
    return "no error";
  }
  void Overwrite(const std::string& rel, const std::string& text) {
    std::ofstream(dir_ / rel, std::ios::trunc) << text;
  }
};

TEST_F(DatasetTest, WritesAndReadsBack) {
  WriteTwoFrames();
  const Dataset d = Dataset::Open(dir_.string());
  EXPECT_EQ(d.info().name, "unit");
  EXPECT_EQ(d.info().source, DatasetSource::kSynthetic);
  ASSERT_EQ(d.frames().size(), 2u);
  const FrameEntry& f = d.frames()[0];
  EXPECT_EQ(f.id, "000000");
  EXPECT_EQ(f.time_s, 90.0);
  EXPECT_EQ(f.image, "images/000000.png");
  const RigRecord& rig = d.rig(3);
  EXPECT_EQ(rig.T_camera_radar, Rig().T_camera_radar);
  EXPECT_DOUBLE_EQ(rig.camera.fx_px, Rig().camera.fx_px);
  ASSERT_EQ(rig.drawn.size(), 1u);
  EXPECT_EQ(rig.drawn[0].value, "8.5");
  const cv::Mat image = d.ReadImage(f);
  EXPECT_EQ(cv::norm(image, Image(), cv::NORM_INF), 0);  // PNG is lossless
  const auto radar = d.ReadRadar(f);
  ASSERT_EQ(radar.size(), 2u);
  EXPECT_EQ(radar[0].position_m, Eigen::Vector3d(80.25, -3.5, 0.5));
  EXPECT_EQ(radar[0].rcs_dbsm, 12.5);
  const FrameTruth truth = d.ReadTruth(f);
  ASSERT_EQ(truth.vehicles.size(), 1u);
  EXPECT_EQ(truth.vehicles[0].vehicle_class, VehicleClass::kTruckTrailer);
  EXPECT_EQ(truth.vehicles[0].box_u1, 9);
  EXPECT_EQ(truth.detection_vehicle, (std::vector<std::uint32_t>{1000001, 0}));
  EXPECT_TRUE(d.ReadRadar(d.frames()[1]).empty());
}

TEST_F(DatasetTest, InterruptedAppendIsNotAFrameAndResumeContinues) {
  WriteTwoFrames();
  std::ofstream(dir_ / "frames.csv", std::ios::app) << "000002,92.000,3,images/000002.png,rad";
  EXPECT_EQ(Dataset::Open(dir_.string()).frames().size(), 2u);
  DatasetWriter resumed(dir_.string(), Info());
  EXPECT_EQ(resumed.frame_count(), 2u);
  EXPECT_TRUE(resumed.HasFrame("000001"));
  resumed.WriteFrame({"000002", 92.0, 3, "", "", "", "", {}, {}}, Image(), {}, nullptr);
  EXPECT_EQ(Dataset::Open(dir_.string()).frames().size(), 3u);
}

TEST_F(DatasetTest, AnotherJobsFolderIsRefused) {
  WriteTwoFrames();
  DatasetInfo other = Info();
  other.fingerprint = "job-2";
  try {
    DatasetWriter w(dir_.string(), other);
    FAIL() << "wrote into another job's dataset";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("holds a dataset made by another job (dataset_test)"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(DatasetTest, MissingImageNamesManifestLine) {
  WriteTwoFrames();
  fs::remove(dir_ / "images/000001.png");
  EXPECT_EQ(ErrorOpening(),
            (dir_ / "frames.csv").string() +
                ":3: image file 'images/000001.png' of frame '000001' does not exist");
}

TEST_F(DatasetTest, MalformedRadarRowsNameFileAndLine) {
  WriteTwoFrames();
  const Dataset d = Dataset::Open(dir_.string());
  Overwrite("radar/000000.csv", "x_m,y_m,z_m\n10,1,0\n12,nan,0\n");
  try {
    d.ReadRadar(d.frames()[0]);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), (dir_ / "radar/000000.csv").string() +
                                         ":3: column 'y_m': expected a finite number, got 'nan'");
  }
  Overwrite("radar/000000.csv", "x_m,y_m,z_m\n10,1\n");
  EXPECT_THROW(d.ReadRadar(d.frames()[0]), Error);
  Overwrite("radar/000000.csv", "x_m,y_m,z_m,doppler\n10,1,0,3\n");
  try {
    d.ReadRadar(d.frames()[0]);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(":1: unknown column 'doppler'"), std::string::npos);
  }
}

// A radar that classifies its clusters (nuScenes' ARS408 dyn_prop) stores the code per row; a
// scan without it has no such column, and a code outside [0, 7] is refused by file and line.
TEST_F(DatasetTest, RadarDynamicPropertyRoundTripsAndIsChecked) {
  DatasetInfo info;
  info.name = "unit";
  info.fingerprint = "f";
  {
    DatasetWriter w(dir_.string(), info);
    w.PutRig(Rig());
    RadarRecord a, b;
    a.position_m = {10, 1, 0};
    a.dyn_prop = 3;
    b.position_m = {20, -1, 0};
    b.dyn_prop = 0;
    w.WriteFrame({"000000", 1.0, 3, "", "", "", "", {}, {}}, Image(), {a, b}, nullptr);
    w.WriteFrame({"000001", 2.0, 3, "", "", "", "", {}, {}}, Image(), {RadarRecord{}}, nullptr);
  }
  const Dataset d = Dataset::Open(dir_.string());
  const std::vector<RadarRecord> radar = d.ReadRadar(d.frames()[0]);
  ASSERT_EQ(radar.size(), 2u);
  EXPECT_EQ(radar[0].dyn_prop, 3);
  EXPECT_EQ(radar[1].dyn_prop, 0);
  EXPECT_TRUE(std::isnan(d.ReadRadar(d.frames()[1])[0].dyn_prop));
  std::ifstream second(dir_ / "radar/000001.csv");
  std::string header;
  std::getline(second, header);
  EXPECT_EQ(header, "x_m,y_m,z_m");
  Overwrite("radar/000000.csv", "x_m,y_m,z_m,dyn_prop\n10,1,0,1\n12,1,0,9\n");
  try {
    d.ReadRadar(d.frames()[0]);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              (dir_ / "radar/000000.csv").string() +
                  ":3: column 'dyn_prop': expected an ARS408 dynamic property in [0, 7], got 9");
  }
}

TEST_F(DatasetTest, WrongVersionAndBadExtrinsicAreNamed) {
  WriteTwoFrames();
  std::ifstream in(dir_ / "dataset.yaml");
  std::string yaml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string v2 = yaml;
  v2.replace(v2.find("format_version: 1"), 17, "format_version: 2");
  Overwrite("dataset.yaml", v2);
  EXPECT_EQ(ErrorOpening(), (dir_ / "dataset.yaml").string() +
                                ":2: format_version 2 is not supported (this radcam reads 1)");
  std::string bad = yaml;
  bad.replace(bad.find("[1, 0, 0, 0.5]"), 14, "[2, 0, 0, 0.5]");
  Overwrite("dataset.yaml", bad);
  const std::string why = ErrorOpening();
  EXPECT_NE(why.find("rigs[0].T_camera_radar: rotation is not orthonormal"), std::string::npos)
      << why;
}

// Found by review: the rig column and the truth boxes went through static_cast<int>, so rig
// 4294967299 silently named rig 3.
TEST_F(DatasetTest, IntegerColumnsBeyondIntAreRefused) {
  WriteTwoFrames();
  std::ifstream in(dir_ / "frames.csv");
  std::string frames((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string original = frames;
  frames.replace(frames.find(",3,"), 3, ",4294967299,");
  Overwrite("frames.csv", frames);
  EXPECT_EQ(ErrorOpening(), (dir_ / "frames.csv").string() +
                                ":2: column 'rig': expected an integer within +-2^31, got "
                                "'4294967299'");
  Overwrite("frames.csv", original);
  const Dataset d = Dataset::Open(dir_.string());
  std::ifstream tin(dir_ / "truth/000000.csv");
  std::string truth((std::istreambuf_iterator<char>(tin)), std::istreambuf_iterator<char>());
  truth.replace(truth.rfind(",3,"), 3, ",-2147483649,");
  Overwrite("truth/000000.csv", truth);
  try {
    d.ReadTruth(d.frames()[0]);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("truth/000000.csv:2: column 'box_u0': expected an "
                                         "integer within +-2^31, got '-2147483649'"),
              std::string::npos)
        << e.what();
  }
}

GTEST_TEST(Csv, StrictParsing) {
  const CsvTable t = CsvTable::Parse("a,b\r\n1, 2\n\n3,4\n", "t.csv");
  EXPECT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.Number(0, 1), 2);
  EXPECT_EQ(t.line(1), 4);
  EXPECT_THROW(CsvTable::Parse("", "t.csv"), Error);
  EXPECT_THROW(CsvTable::Parse("a,a\n", "t.csv"), Error);
  EXPECT_THROW(CsvTable::Parse("a,b\n1,2,3\n", "t.csv"), Error);
  EXPECT_THROW(CsvTable::Parse("a\n1e999\n", "t.csv").Number(0, 0), Error);
}

// A moving rig: each frame's own extrinsic and camera pose go into frames.csv and come back as
// that frame's own rig (the episode's camera, its transforms), bit for bit; a frame without them,
// or with a transform that is not rigid, is named by file, line and column.
TEST_F(DatasetTest, MovingRigFramesCarryTheirOwnExtrinsic) {
  DatasetInfo info = Info();
  info.moving_rig = true;
  Eigen::Matrix4d H[2], C[2];
  {
    DatasetWriter w(dir_.string(), info);
    w.PutRig(Rig());
    for (int f = 0; f < 2; ++f) {
      Eigen::Isometry3d h = Eigen::Isometry3d::Identity(), c = Eigen::Isometry3d::Identity();
      h.linear() = Eigen::AngleAxisd(0.1 + f, Eigen::Vector3d(1, 2, 3).normalized()).matrix();
      h.translation() = Eigen::Vector3d(0.1, 1.0 / 3, 1.7 + 0.05 * f);
      c.translation() = Eigen::Vector3d(400 + 7 * f, 1181.25, 1.5);
      H[f] = h.matrix(), C[f] = c.matrix();
      FrameEntry e{"f" + std::to_string(f), 90.0 + f, 3, "", "", "", "", H[f], C[f]};
      w.WriteFrame(e, Image(), {}, nullptr);
    }
    EXPECT_THROW(w.WriteFrame({"f2", 92.0, 3, "", "", "", "", {}, {}}, Image(), {}, nullptr),
                 Error);
  }
  const Dataset d = Dataset::Open(dir_.string());
  ASSERT_EQ(d.frames().size(), 2u);
  EXPECT_TRUE(d.info().moving_rig);
  for (int f = 0; f < 2; ++f) {
    const FrameEntry& e = d.frames()[f];
    EXPECT_GE(e.rig_id, kFrameRigIdBase);
    const RigRecord& rig = d.rig(e.rig_id);
    EXPECT_EQ(rig.T_camera_radar, H[f]) << f;
    EXPECT_EQ(rig.T_world_camera, C[f]) << f;
    EXPECT_TRUE(rig.T_world_radar.isApprox(C[f] * H[f], 1e-12));
    EXPECT_EQ(rig.camera.width_px, Rig().camera.width_px);
    EXPECT_EQ(rig.episode, 0);
    ASSERT_TRUE(e.T_camera_radar.has_value());
    EXPECT_EQ(*e.T_camera_radar, H[f]);
  }
  EXPECT_NE(d.frames()[0].rig_id, d.frames()[1].rig_id);

  std::string text;
  {
    std::ifstream in(dir_ / "frames.csv");
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::size_t at = text.find("0.10000000000000001");
  ASSERT_NE(at, std::string::npos) << text;
  Overwrite("frames.csv", text.substr(0, at) + "0.1x" + text.substr(at + 19));
  EXPECT_EQ(ErrorOpening(), (dir_ / "frames.csv").string() +
                                ":2: T_camera_radar value 4 is '0.1x', not a finite number");
  // A rotation scaled by two is no rotation.
  const std::size_t row = text.find('\n') + 1, column = text.find(",,", row) + 2;
  const std::size_t first_end = text.find(' ', column);
  const double r00 = std::stod(text.substr(column, first_end - column));
  Overwrite("frames.csv",
            text.substr(0, column) + std::to_string(2 * r00) + text.substr(first_end));
  EXPECT_NE(ErrorOpening().find(":2: T_camera_radar"), std::string::npos) << ErrorOpening();
}

}  // namespace
}  // namespace radcam
