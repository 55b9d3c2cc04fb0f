#include "radcam/core/import.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "radcam/core/csv.h"
#include "radcam/core/error.h"
#include "radcam/core/rigid.h"

namespace radcam {
namespace {

namespace fs = std::filesystem;

Eigen::Matrix4d CheckedExtrinsic(const Eigen::Matrix4d& H, const std::string& name,
                                 std::vector<std::string>* notes) {
  const Eigen::Matrix3d R = H.topLeftCorner<3, 3>();
  const double deviation = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  const Eigen::Matrix4d fixed = ToRigidTransform(H, name, kImportRotationTolerance).matrix();
  if (deviation > kRotationTolerance && notes) {
    notes->push_back(name + " is not orthonormal (max |R^T R - I| = " + std::to_string(deviation) +
                     "); using the nearest rotation");
  }
  return fixed;
}

std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string() + ": cannot open");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

nlohmann::json ParseJson(const std::string& text, const std::string& name) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    // parse_error, and out_of_range for numbers beyond double ("1e5516").
    throw Error(name + ": not valid JSON: " + e.what());
  }
}

// The first (only) top-level object's "param", as the PJLab files nest it.
const nlohmann::json& Param(const nlohmann::json& doc, const std::string& name) {
  if (!doc.is_object() || doc.empty() || !doc.begin()->is_object() ||
      !doc.begin()->contains("param") || !(*doc.begin())["param"].is_object()) {
    throw Error(name + ": expected {\"<name>\": {\"param\": {...}}}");
  }
  return (*doc.begin())["param"];
}

// A key of "param"; every PJLab key the importer reads is required.
const nlohmann::json& Field(const nlohmann::json& param, const char* key, const std::string& name) {
  const auto it = param.find(key);
  if (it == param.end()) throw Error(name + ": param has no \"" + std::string(key) + "\"");
  return *it;
}

// An integer JSON number in [low, high] (nlohmann's get<int> would truncate 64.5 and overflow
// on 1e300).
long long IntegerField(const nlohmann::json& value, const std::string& name, const std::string& key,
                       long long low, long long high) {
  const bool ok = (value.is_number_unsigned() &&
                   value.get<std::uint64_t>() <= static_cast<std::uint64_t>(high)) ||
                  (value.is_number_integer() && !value.is_number_unsigned() &&
                   value.get<std::int64_t>() >= low && value.get<std::int64_t>() <= high);
  if (!ok) {
    throw Error(name + ": " + key + " must be an integer in [" + std::to_string(low) + ", " +
                std::to_string(high) + "], got " + value.dump());
  }
  return value.get<std::int64_t>();
}

std::vector<std::vector<double>> Matrix(const nlohmann::json& m, const std::string& name,
                                        const char* what, std::size_t rows, std::size_t cols) {
  try {
    const auto& data = m.at("data");
    std::vector<std::vector<double>> out;
    for (const auto& row : data) out.push_back(row.get<std::vector<double>>());
    bool ok = out.size() == rows;
    for (const auto& row : out) ok = ok && row.size() == cols;
    for (const auto& row : out) {
      for (double v : row) ok = ok && std::isfinite(v);
    }
    if (!ok) throw Error("");
    return out;
  } catch (const std::exception&) {
    throw Error(name + ": " + what + " must be a " + std::to_string(rows) + "x" +
                std::to_string(cols) + " matrix of finite numbers in \"data\"");
  }
}

std::string SafeId(std::string id) {
  for (char& c : id) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) c = '_';
  }
  return id;
}

void CopyImage(const fs::path& from, const fs::path& dataset, const std::string& rel) {
  std::error_code ec;
  fs::copy_file(from, dataset / rel, fs::copy_options::overwrite_existing, ec);
  if (ec)
    throw Error((dataset / rel).string() + ": cannot copy " + from.string() + ": " + ec.message());
}

DatasetInfo RecordedInfo(const std::string& name, const std::string& command) {
  DatasetInfo info;
  info.source = DatasetSource::kRecorded;
  info.name = name;
  info.generator = command;
  info.fingerprint = command;
  return info;
}

// The writer encodes images; an importer copies them as they are and lists them itself.
void WriteRecordedFrames(const fs::path& out, DatasetInfo info,
                         const std::vector<ImportedFrame>& frames) {
  DatasetWriter writer(out.string(), info);  // creates the folders and dataset.yaml
  std::string manifest = "frame,time_s,rig,image,radar,truth\n";
  for (const auto& [entry, radar] : frames) {
    const std::string radar_rel = "radar/" + entry.id + ".csv";
    WriteFileAtomically((out / radar_rel).string(), RadarCsv(radar));
    char time[32];
    std::snprintf(time, sizeof(time), "%.6f", entry.time_s);
    manifest += entry.id + "," + time + "," + std::to_string(entry.rig_id) + "," + entry.image +
                "," + radar_rel + ",\n";
  }
  WriteFileAtomically((out / "frames.csv").string(), manifest);
}

void RefuseExisting(const fs::path& out) {
  if (fs::exists(out / "frames.csv")) {
    throw Error(out.string() + " already holds a dataset; import into a new folder");
  }
}

// KITTI calibration text: "KEY: v1 v2 ...". Returns the values of KEY.
std::vector<double> CalibValues(const std::string& text, const std::string& name,
                                const std::string& key, std::size_t count) {
  std::istringstream in(text);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos || line.substr(0, colon) != key) continue;
    std::istringstream values(line.substr(colon + 1));
    std::vector<double> out;
    std::string token;
    while (values >> token) {
      char* end = nullptr;
      const double v = std::strtod(token.c_str(), &end);
      if (*end != '\0' || !std::isfinite(v)) {
        throw Error(name + ":" + std::to_string(number) + ": " + key + ": '" + token +
                    "' is not a finite number");
      }
      out.push_back(v);
    }
    if (out.size() != count) {
      throw Error(name + ":" + std::to_string(number) + ": " + key + " has " +
                  std::to_string(out.size()) + " values, expected " + std::to_string(count));
    }
    return out;
  }
  throw Error(name + ": no '" + key + ":' line");
}

}  // namespace

CameraRecord ParsePjlabIntrinsic(const std::string& json, const std::string& name) {
  const nlohmann::json doc = ParseJson(json, name);
  const nlohmann::json& intr = Param(doc, name);
  CameraRecord camera;
  constexpr long long kMaxPixels = 1 << 16;
  camera.width_px = static_cast<int>(
      IntegerField(Field(intr, "img_dist_w", name), name, "img_dist_w", 1, kMaxPixels));
  camera.height_px = static_cast<int>(
      IntegerField(Field(intr, "img_dist_h", name), name, "img_dist_h", 1, kMaxPixels));
  const auto K = Matrix(Field(intr, "cam_K", name), name, "cam_K", 3, 3);
  camera.fx_px = K[0][0];
  camera.fy_px = K[1][1];
  camera.cx_px = K[0][2];
  camera.cy_px = K[1][2];
  if (intr.contains("cam_dist")) {
    const auto& dist = intr.at("cam_dist");
    const std::size_t n =
        dist.is_object() && dist.contains("cols")
            ? static_cast<std::size_t>(IntegerField(dist.at("cols"), name, "cam_dist.cols", 4, 5))
            : 4;
    camera.distortion = Matrix(dist, name, "cam_dist", 1, n)[0];
  }
  try {
    camera.Model();
  } catch (const Error& e) {
    throw Error(name + ": " + e.what());
  }
  return camera;
}

Eigen::Matrix4d ParsePjlabExtrinsic(const std::string& json, const std::string& name,
                                    std::vector<std::string>* notes) {
  const nlohmann::json doc = ParseJson(json, name);
  const nlohmann::json& extr = Param(doc, name);
  const auto T = Matrix(Field(extr, "sensor_calib", name), name, "sensor_calib", 4, 4);
  Eigen::Matrix4d H;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) H(r, c) = T[r][c];
  }
  return CheckedExtrinsic(H, name + ": sensor_calib", notes);
}

std::vector<ImportedFrame> ParsePjlabRadar(const std::string& csv, const std::string& name,
                                           const std::string& image_rel) {
  // Rows of one scan are written within a few milliseconds; scans are ~70 ms apart.
  // The published header runs two names together ("prob_of_existobject_type"); its rows have
  // both fields.
  std::string radar_text = csv;
  const std::size_t eol = radar_text.find('\n');
  const std::size_t merged = radar_text.find("prob_of_existobject_type");
  if (merged != std::string::npos && merged < eol) {
    radar_text.replace(merged, 24, "prob_of_exist,object_type");
  }
  const CsvTable table = CsvTable::Parse(radar_text, name);
  for (const char* c : {"time_ns", "position_x", "position_y", "velocity_x", "velocity_y", "rcs"}) {
    if (table.Column(c) < 0) throw Error(name + ":1: missing column '" + c + "'");
  }
  std::vector<ImportedFrame> frames;
  long long previous_ns = 0;
  long long first_ns = 0;
  for (std::size_t r = 0; r < table.rows(); ++r) {
    const long long t_ns = table.Integer(r, table.Column("time_ns"));
    if (r == 0) first_ns = t_ns;
    if (r > 0 && t_ns < previous_ns) {
      throw Error(name + ":" + std::to_string(table.line(r)) + ": time_ns goes backwards");
    }
    if (r == 0 || t_ns - previous_ns > 20'000'000) {
      FrameEntry e;
      char id[32];
      std::snprintf(id, sizeof(id), "scan%04zu", frames.size());
      e.id = id;
      e.time_s = (t_ns - first_ns) * 1e-9;
      e.image = image_rel;
      frames.push_back({e, {}});
    }
    previous_ns = t_ns;
    RadarRecord d;
    // ARS408: position_x forward, position_y left, metres; a 2D sensor, so z = 0 (radar plane).
    d.position_m = {table.Number(r, table.Column("position_x")),
                    table.Number(r, table.Column("position_y")), 0.0};
    d.vx_mps = table.Number(r, table.Column("velocity_x"));
    d.vy_mps = table.Number(r, table.Column("velocity_y"));
    d.rcs_dbsm = table.Number(r, table.Column("rcs"));
    frames.back().second.push_back(d);
  }
  return frames;
}

KittiCalibration ParseKittiCalibration(const std::string& text, const std::string& name,
                                       std::vector<std::string>* notes) {
  const auto P2 = CalibValues(text, name, "P2", 12);
  const auto Tr = CalibValues(text, name, "Tr_velo_to_cam", 12);
  // P2 = K [I | t]: the rectified camera may sit off the reference camera by t = K^-1 p4.
  KittiCalibration calib;
  Eigen::Matrix3d& K = calib.K;
  K << P2[0], P2[1], P2[2], P2[4], P2[5], P2[6], P2[8], P2[9], P2[10];
  if (std::abs(K(0, 1)) > 1e-9 || std::abs(K(1, 0)) > 1e-9 || std::abs(K(2, 0)) > 1e-9 ||
      std::abs(K(2, 1)) > 1e-9 || std::abs(K(2, 2) - 1) > 1e-9) {
    throw Error(name + ": P2 is not K [I | t] with K = [fx 0 cx; 0 fy cy; 0 0 1]");
  }
  const Eigen::Vector3d offset = K.inverse() * Eigen::Vector3d(P2[3], P2[7], P2[11]);
  Eigen::Matrix4d H = Eigen::Matrix4d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) H(r, c) = Tr[r * 4 + c];
  }
  H.topRightCorner<3, 1>() += offset;
  calib.T_camera_radar = CheckedExtrinsic(H, name + ": Tr_velo_to_cam", notes);
  return calib;
}

std::vector<RadarRecord> ParseKittiRadar(const std::string& bytes, const std::string& name) {
  // float32 rows of x y z rcs v_r v_r_compensated time.
  constexpr std::size_t kRow = 7 * sizeof(float);
  if (bytes.size() % kRow != 0) {
    throw Error(name + ": " + std::to_string(bytes.size()) +
                " bytes is not a whole number of 7-float rows (28 bytes)");
  }
  std::vector<RadarRecord> radar;
  for (std::size_t off = 0; off < bytes.size(); off += kRow) {
    float v[7];
    std::memcpy(v, bytes.data() + off, kRow);
    for (float x : v) {
      if (!std::isfinite(x)) {
        throw Error(name + ": row " + std::to_string(off / kRow) + " has a non-finite value");
      }
    }
    RadarRecord d;
    d.position_m = {v[0], v[1], v[2]};
    d.rcs_dbsm = v[3];
    d.vr_mps = v[4];
    radar.push_back(d);
  }
  return radar;
}

ImportSummary ImportPjlab(const std::string& src_folder, const std::string& out_folder,
                          const std::string& command) {
  const fs::path src(src_folder), out(out_folder);
  const fs::path intrinsic_path = src / "center_camera-intrinsic.json";
  const fs::path extrinsic_path = src / "radar-to-center_camera-extrinsic.json";
  const fs::path radar_path = src / "front_radar.csv";
  ImportSummary summary;
  RigRecord rig;
  rig.camera = ParsePjlabIntrinsic(ReadText(intrinsic_path), intrinsic_path.string());
  rig.T_camera_radar =
      ParsePjlabExtrinsic(ReadText(extrinsic_path), extrinsic_path.string(), &summary.notes);

  // The one image of the sample.
  fs::path image;
  for (const auto& e : fs::directory_iterator(src)) {
    const std::string ext = e.path().extension().string();
    if (ext == ".jpg" || ext == ".jpeg" || ext == ".png") image = e.path();
  }
  if (image.empty()) throw Error(src.string() + ": no image (.jpg or .png) found");
  const cv::Mat probe = cv::imread(image.string());
  if (probe.empty()) throw Error(image.string() + ": cannot read the image");
  if (probe.cols != rig.camera.width_px || probe.rows != rig.camera.height_px) {
    throw Error(image.string() + ": image is " + std::to_string(probe.cols) + "x" +
                std::to_string(probe.rows) + ", the intrinsics say " +
                std::to_string(rig.camera.width_px) + "x" + std::to_string(rig.camera.height_px));
  }

  const std::string image_rel = "images/" + SafeId(image.filename().string());
  const std::vector<ImportedFrame> frames =
      ParsePjlabRadar(ReadText(radar_path), radar_path.string(), image_rel);
  DatasetInfo info = RecordedInfo(src.filename().string(), command);
  info.description =
      "Imported from " + src.string() +
      " (PJLab SensorsCalibration radar2camera sample; one image for all scans: which "
      "scan matches it is not recorded; the extrinsic is a tool's starting value)";
  info.rigs = {rig};
  RefuseExisting(out);
  fs::create_directories(out / "images");
  CopyImage(image, out, image_rel);
  WriteRecordedFrames(out, info, frames);
  summary.frames = frames.size();
  for (const auto& frame : frames) summary.detections += frame.second.size();
  summary.rigs = 1;
  return summary;
}

ImportSummary ImportKitti(const std::string& src_folder, const std::string& out_folder,
                          const std::string& command) {
  const fs::path src(src_folder), out(out_folder);
  const fs::path images = src / "image_2", radar_dir = src / "velodyne", calib = src / "calib";
  for (const fs::path& p : {images, radar_dir, calib}) {
    if (!fs::is_directory(p))
      throw Error(p.string() + ": missing folder (expected image_2/, velodyne/, calib/)");
  }
  std::vector<std::string> ids;
  for (const auto& e : fs::directory_iterator(radar_dir)) {
    if (e.path().extension() == ".bin") ids.push_back(e.path().stem().string());
  }
  std::sort(ids.begin(), ids.end());
  if (ids.empty()) throw Error(radar_dir.string() + ": no .bin radar files");
  RefuseExisting(out);

  ImportSummary summary;
  DatasetInfo info = RecordedInfo(src.filename().string(), command);
  info.description = "Imported from " + src.string() + " (KITTI-style radar layout)";
  std::map<std::string, int> rig_of_calib;  // identical calibrations share a rig
  std::vector<ImportedFrame> frames;
  fs::create_directories(out / "images");
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const std::string& id = ids[i];
    fs::path image = images / (id + ".jpg");
    if (!fs::exists(image)) image = images / (id + ".png");
    if (!fs::exists(image))
      throw Error(images.string() + ": no image " + id + ".jpg or .png for radar frame " + id);
    const cv::Mat probe = cv::imread(image.string());
    if (probe.empty()) throw Error(image.string() + ": cannot read the image");
    const fs::path calib_file = calib / (id + ".txt");
    const KittiCalibration c =
        ParseKittiCalibration(ReadText(calib_file), calib_file.string(), &summary.notes);
    std::ostringstream key;
    key.precision(17);
    key << c.K << c.T_camera_radar << probe.cols << "x" << probe.rows;
    auto [it, added] = rig_of_calib.emplace(key.str(), static_cast<int>(info.rigs.size()));
    if (added) {
      RigRecord rig;
      rig.id = it->second;
      rig.camera.width_px = probe.cols;
      rig.camera.height_px = probe.rows;
      rig.camera.fx_px = c.K(0, 0);
      rig.camera.fy_px = c.K(1, 1);
      rig.camera.cx_px = c.K(0, 2);
      rig.camera.cy_px = c.K(1, 2);
      rig.T_camera_radar = c.T_camera_radar;
      try {
        rig.camera.Model();
      } catch (const Error& e) {
        throw Error(calib_file.string() + ": P2: " + e.what());
      }
      info.rigs.push_back(rig);
    }
    const fs::path bin = radar_dir / (id + ".bin");
    std::vector<RadarRecord> radar = ParseKittiRadar(ReadText(bin), bin.string());
    FrameEntry e;
    e.id = SafeId(id);
    e.time_s = static_cast<double>(i);  // the layout carries no timestamps: the frame index
    e.rig_id = it->second;
    e.image = "images/" + e.id + image.extension().string();
    CopyImage(image, out, e.image);
    summary.detections += radar.size();
    frames.push_back({e, std::move(radar)});
  }
  WriteRecordedFrames(out, info, frames);
  summary.frames = frames.size();
  summary.rigs = info.rigs.size();
  return summary;
}

}  // namespace radcam
