#include "fuzz_util.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "radcam/core/error.h"

namespace radcam::fuzz {
namespace {

namespace fs = std::filesystem;

std::string MakeScratchDir() {
  const fs::path base = fs::is_directory("/dev/shm") && ::access("/dev/shm", W_OK) == 0
                            ? fs::path("/dev/shm")
                            : fs::temp_directory_path();
  std::string pattern = (base / "radcam_fuzz_XXXXXX").string();
  std::vector<char> buffer(pattern.begin(), pattern.end());
  buffer.push_back('\0');
  if (!::mkdtemp(buffer.data())) {
    std::perror("radcam fuzz: mkdtemp");
    std::abort();
  }
  return buffer.data();
}

void RemoveScratchDir() {
  std::error_code ec;
  fs::remove_all(ScratchDir(), ec);
}

}  // namespace

const std::string& ScratchDir() {
  static const std::string dir = MakeScratchDir();
  static const bool registered = [] { return std::atexit(RemoveScratchDir) == 0; }();
  (void)registered;
  return dir;
}

void WriteFile(const std::string& path, const std::string& bytes) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) Finding("cannot write " + path);
}

std::string Bytes(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

unsigned Selector(const std::uint8_t* data, std::size_t size) { return size > 0 ? data[0] : 0; }

std::string Rest(const std::uint8_t* data, std::size_t size) {
  return size > 0 ? Bytes(data + 1, size - 1) : std::string();
}

void WriteImageFixture(const std::string& path, int width, int height) {
  fs::create_directories(fs::path(path).parent_path());
  if (!cv::imwrite(path, cv::Mat(height, width, CV_8UC3, cv::Scalar(90, 90, 90)))) {
    Finding("cannot write " + path);
  }
}

void WriteDatasetFixture(const std::string& folder) {
  std::error_code ec;
  fs::remove_all(folder, ec);
  DatasetInfo info;
  info.source = DatasetSource::kSynthetic;
  info.name = "fuzz";
  info.generator = "radcam fuzz fixture";
  info.fingerprint = "fuzz";
  info.seed = 7;
  DatasetWriter writer(folder, info);
  RigRecord rig;
  rig.id = 3;
  rig.camera.width_px = 48;
  rig.camera.height_px = 30;
  rig.camera.fx_px = 40;
  rig.camera.fy_px = 40;
  rig.camera.cx_px = 24;
  rig.camera.cy_px = 15;
  rig.camera.distortion = {-0.1, 0.01, 0.001, -0.001};
  rig.T_camera_radar(0, 3) = 0.5;
  rig.episode = 0;
  rig.drawn = {{"station.gantry_height_m", "8.5"}};
  writer.PutRig(rig);
  RadarRecord r;
  r.position_m = {80.25, -3.5, 0.5};
  r.vx_mps = -30;
  r.vy_mps = 0.1;
  r.rcs_dbsm = 12.5;
  r.vr_mps = -29.5;
  FrameTruth truth;
  TruthVehicle v;
  v.id = 1000001;
  v.vehicle_class = VehicleClass::kTruckTrailer;
  v.centre_m = {530, -8, 0};
  v.length_m = 16.5;
  v.width_m = 2.5;
  v.height_m = 4;
  v.speed_mps = 30;
  v.box_u0 = 3;
  v.box_v0 = 4;
  v.box_u1 = 9;
  v.box_v1 = 12;
  v.visible_fraction = 0.75;
  truth.vehicles = {v};
  truth.detection_vehicle = {1000001, 0};
  const cv::Mat image(30, 48, CV_8UC3, cv::Scalar(10, 20, 30));
  writer.WriteFrame({"000000", 90.0, 3, "", "", "", "", {}, {}}, image, {r, r}, &truth);
  writer.WriteFrame({"000001", 91.0, 3, "", "", "", "", {}, {}}, image, {r, r}, &truth);
}

void FuzzDatasetFile(const std::string& relative, const std::string& bytes) {
  static const std::string folder = [] {
    const std::string f = ScratchDir() + "/dataset";
    WriteDatasetFixture(f);
    return f;
  }();
  WriteFile(folder + "/" + relative, bytes);
  ReadEveryFrame(folder);
}

int ReadEveryFrame(const std::string& folder) {
  Dataset dataset;
  try {
    dataset = Dataset::Open(folder);
  } catch (const Error&) {
    return -1;
  }
  int good = 0;
  for (const FrameEntry& frame : dataset.frames()) {
    try {
      dataset.ReadImage(frame);
      dataset.ReadRadar(frame);
      if (!frame.truth.empty()) dataset.ReadTruth(frame);
      ++good;
    } catch (const Error&) {
    }
  }
  return good;
}

void Finding(const std::string& message) {
  std::fprintf(stderr, "radcam fuzz finding: %s\n", message.c_str());
  std::fflush(stderr);
  std::abort();
}

}  // namespace radcam::fuzz
