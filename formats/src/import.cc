#include "radcam/formats/import.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "radcam/core/csv.h"
#include "radcam/core/error.h"
#include "radcam/core/file.h"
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

std::string ReadText(const fs::path& path) { return ReadWholeFile(path.string()); }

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
  // Unsigned (non-negative) and signed integers, both held to [low, high] (an unsigned 0
  // passed a low of 1 before).
  const bool ok = (value.is_number_unsigned() &&
                   value.get<std::uint64_t>() <= static_cast<std::uint64_t>(high) &&
                   (low <= 0 || value.get<std::uint64_t>() >= static_cast<std::uint64_t>(low))) ||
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

// A pinhole camera (no distortion) of a w x h image with the extrinsic T, checked to be a valid
// camera; `where` names the calibration in the error.
RigRecord PinholeRig(const Eigen::Matrix3d& K, int width, int height, const Eigen::Matrix4d& T,
                     const std::string& where) {
  RigRecord rig;
  rig.camera.width_px = width;
  rig.camera.height_px = height;
  rig.camera.fx_px = K(0, 0);
  rig.camera.fy_px = K(1, 1);
  rig.camera.cx_px = K(0, 2);
  rig.camera.cy_px = K(1, 2);
  rig.T_camera_radar = T;
  try {
    rig.camera.Model();
  } catch (const Error& e) {
    throw Error(where + ": " + e.what());
  }
  return rig;
}

// The rigs of an import: frames with the same camera and extrinsic share one.
class RigTable {
 public:
  explicit RigTable(DatasetInfo* info) : info_(info) {}
  // The id of `rig`'s twin, added first when there is none.
  int Add(RigRecord rig) {
    std::ostringstream key;
    key.precision(17);
    const CameraRecord& c = rig.camera;
    key << rig.T_camera_radar << ' ' << rig.T_world_camera << ' ' << rig.T_world_radar << ' '
        << c.width_px << 'x' << c.height_px << ' ' << c.fx_px << ' ' << c.fy_px << ' ' << c.cx_px
        << ' ' << c.cy_px;
    for (double d : c.distortion) key << ' ' << d;
    const auto [it, added] = ids_.emplace(key.str(), static_cast<int>(info_->rigs.size()));
    if (added) {
      rig.id = it->second;
      info_->rigs.push_back(rig);
    }
    return it->second;
  }

 private:
  DatasetInfo* info_;
  std::map<std::string, int> ids_;
};

// The numbers of record[key]: exactly n, each finite; `name` says whose they are in the error.
std::vector<double> Numbers(const nlohmann::json& record, const char* key, std::size_t n,
                            const std::string& name) {
  const auto it = record.find(key);
  if (it == record.end() || !it->is_array() || it->size() != n)
    throw Error(name + ": \"" + key + "\" must hold " + std::to_string(n) + " numbers");
  std::vector<double> v;
  for (const auto& x : *it) {
    if (!x.is_number() || !std::isfinite(x.get<double>()))
      throw Error(name + ": \"" + key + "\" must hold " + std::to_string(n) + " finite numbers");
    v.push_back(x.get<double>());
  }
  return v;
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
  RigTable rigs(&info);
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
    const int rig_id = rigs.Add(
        PinholeRig(c.K, probe.cols, probe.rows, c.T_camera_radar, calib_file.string() + ": P2"));
    const fs::path bin = radar_dir / (id + ".bin");
    std::vector<RadarRecord> radar = ParseKittiRadar(ReadText(bin), bin.string());
    FrameEntry e;
    e.id = SafeId(id);
    e.time_s = static_cast<double>(i);  // the layout carries no timestamps: the frame index
    e.rig_id = rig_id;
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

namespace {

// A table of the set, by token, with every record's file and index for messages.
struct NuscenesTables {
  std::map<std::string, nlohmann::json> sample, sample_data, calibrated_sensor, ego_pose, sensor,
      scene;
};

std::map<std::string, nlohmann::json> ReadTable(const fs::path& dir, const std::string& table) {
  const fs::path file = dir / (table + ".json");
  const nlohmann::json doc = ParseJson(ReadText(file), file.string());
  if (!doc.is_array()) throw Error(file.string() + ": expected a JSON array of records");
  std::map<std::string, nlohmann::json> by_token;
  for (std::size_t i = 0; i < doc.size(); ++i) {
    const auto it = doc[i].find("token");
    if (!doc[i].is_object() || it == doc[i].end() || !it->is_string()) {
      throw Error(file.string() + ": record " + std::to_string(i) + " has no string \"token\"");
    }
    by_token[it->get<std::string>()] = doc[i];
  }
  return by_token;
}

// A field of a record, named by table, token and key when missing or of the wrong type.
const nlohmann::json& Get(const nlohmann::json& record, const std::string& table, const char* key) {
  const auto it = record.find(key);
  if (it == record.end()) {
    throw Error(table + ".json: record " + record.value("token", std::string("?")) + " has no \"" +
                key + "\"");
  }
  return *it;
}
std::string Text(const nlohmann::json& r, const std::string& table, const char* key) {
  const nlohmann::json& v = Get(r, table, key);
  if (!v.is_string())
    throw Error(table + ".json: record " + r.value("token", std::string("?")) + ": \"" + key +
                "\" must be a string");
  return v.get<std::string>();
}
const nlohmann::json& Record(const std::map<std::string, nlohmann::json>& t,
                             const std::string& table, const std::string& token,
                             const std::string& referrer) {
  const auto it = t.find(token);
  if (it == t.end()) throw Error(referrer + " refers to " + table + " token " + token + ", absent");
  return it->second;
}

// translation [x, y, z] and rotation [w, x, y, z] (nuScenes' order) as a rigid transform.
Eigen::Isometry3d Pose(const nlohmann::json& r, const std::string& table) {
  const std::string name = table + ".json: record " + r.value("token", std::string("?"));
  const auto tv = Numbers(r, "translation", 3, name), qv = Numbers(r, "rotation", 4, name);
  const Eigen::Quaterniond rotation(qv[0], qv[1], qv[2], qv[3]);
  if (std::abs(rotation.norm() - 1) > 1e-3)
    throw Error(name + ": \"rotation\" is not a unit quaternion (norm " +
                std::to_string(rotation.norm()) + ")");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotation.normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(tv[0], tv[1], tv[2]);
  return T;
}

}  // namespace

namespace {

// One field of a PCD header: where it sits in a point's row and how to read it.
struct PcdField {
  std::size_t offset = 0;
  int size = 0;   // bytes: 1, 2, 4 or 8
  char type = 0;  // 'F' float, 'I' signed, 'U' unsigned
};

// The header's lines up to DATA, every count and size checked before the data is touched: a
// crafted header must give an error, never an offset outside the file.
struct PcdHeader {
  std::vector<std::string> fields;
  std::map<std::string, PcdField> at;
  std::size_t row_bytes = 0;
  std::size_t points = 0;
  std::size_t data_at = 0;  // byte offset of the first point
};

long long PcdInteger(const std::string& token, const std::string& name, const std::string& key,
                     long long lo, long long hi) {
  long long v = 0;
  std::size_t used = 0;
  try {
    v = std::stoll(token, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != token.size() || v < lo || v > hi) {
    throw Error(name + ": header field " + key + " has the value '" + token +
                "' (expected a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                "])");
  }
  return v;
}

PcdHeader ParsePcdHeader(const std::string& bytes, const std::string& name) {
  // Far above any radar sweep; it keeps every product below within size_t.
  constexpr long long kMaxFields = 256, kMaxPoints = 100'000'000;
  std::vector<std::string> fields, types;
  std::vector<long long> sizes, counts;
  long long points = -1, width = -1, height = -1;
  std::size_t pos = 0;
  bool data = false;
  while (pos < bytes.size() && !data) {
    std::size_t end = bytes.find('\n', pos);
    const std::size_t next = end == std::string::npos ? bytes.size() : end + 1;
    if (end == std::string::npos) end = bytes.size();
    std::string line = bytes.substr(pos, end - pos);
    pos = next;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream in(line);
    std::string key;
    in >> key;
    std::vector<std::string> values;
    for (std::string v; in >> v;) values.push_back(v);
    if (key.empty() || key[0] == '#') continue;
    if (static_cast<long long>(values.size()) > kMaxFields)
      throw Error(name + ": header field " + key + " has " + std::to_string(values.size()) +
                  " values (at most " + std::to_string(kMaxFields) + ")");
    if (key == "FIELDS") {
      fields = values;
    } else if (key == "SIZE") {
      sizes.clear();
      for (const std::string& v : values) sizes.push_back(PcdInteger(v, name, key, 1, 8));
    } else if (key == "TYPE") {
      types = values;
    } else if (key == "COUNT") {
      counts.clear();
      for (const std::string& v : values) counts.push_back(PcdInteger(v, name, key, 1, 1));
    } else if (key == "POINTS" || key == "WIDTH" || key == "HEIGHT") {
      if (values.size() != 1)
        throw Error(name + ": header field " + key + " needs one value, has " +
                    std::to_string(values.size()));
      (key == "POINTS"  ? points
       : key == "WIDTH" ? width
                        : height) = PcdInteger(values[0], name, key, 0, kMaxPoints);
    } else if (key == "DATA") {
      if (values.size() != 1 || values[0] != "binary")
        throw Error(name + ": header field DATA is '" + (values.empty() ? "" : values[0]) +
                    "' (expected binary)");
      data = true;
    }
  }
  if (!data || points < 0 || fields.empty()) {
    throw Error(name + ": not a PCD v0.7 file with FIELDS, SIZE, TYPE, POINTS and DATA binary");
  }
  if (sizes.size() != fields.size() || types.size() != fields.size() ||
      (!counts.empty() && counts.size() != fields.size())) {
    throw Error(name + ": header fields FIELDS, SIZE, TYPE" + (counts.empty() ? "" : ", COUNT") +
                " have " + std::to_string(fields.size()) + ", " + std::to_string(sizes.size()) +
                ", " + std::to_string(types.size()) +
                (counts.empty() ? "" : ", " + std::to_string(counts.size())) +
                " values (they must agree)");
  }
  if (width >= 0 && height >= 0 && width * height != points) {
    throw Error(name + ": header fields WIDTH x HEIGHT = " + std::to_string(width) + " x " +
                std::to_string(height) + " disagree with POINTS " + std::to_string(points));
  }
  PcdHeader h;
  h.fields = fields;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const std::string& t = types[i];
    const long long s = sizes[i];
    const bool ok = (t == "F" && (s == 4 || s == 8)) ||
                    ((t == "I" || t == "U") && (s == 1 || s == 2 || s == 4 || s == 8));
    if (!ok) {
      throw Error(name + ": field " + fields[i] + " has TYPE '" + t + "' and SIZE " +
                  std::to_string(s) + " (expected F 4/8, I or U 1/2/4/8)");
    }
    if (!h.at.emplace(fields[i], PcdField{h.row_bytes, static_cast<int>(s), t[0]}).second)
      throw Error(name + ": header field FIELDS names " + fields[i] + " twice");
    h.row_bytes += static_cast<std::size_t>(s);
  }
  h.points = static_cast<std::size_t>(points);
  h.data_at = pos;
  const std::size_t have = bytes.size() - h.data_at;
  if (h.points > have / h.row_bytes) {
    throw Error(name + ": header field POINTS " + std::to_string(points) + " needs " +
                std::to_string(h.points) + " x " + std::to_string(h.row_bytes) +
                " bytes of data, the file has " + std::to_string(have));
  }
  return h;
}

double PcdValue(const std::string& bytes, const PcdHeader& h, std::size_t point,
                const PcdField& f) {
  const char* src = bytes.data() + h.data_at + point * h.row_bytes + f.offset;
  auto read = [src](auto v) {
    std::memcpy(&v, src, sizeof(v));
    return static_cast<double>(v);
  };
  if (f.type == 'F') return f.size == 4 ? read(float{}) : read(double{});
  if (f.type == 'I') {
    switch (f.size) {
      case 1:
        return read(std::int8_t{});
      case 2:
        return read(std::int16_t{});
      case 4:
        return read(std::int32_t{});
      default:
        return read(std::int64_t{});
    }
  }
  switch (f.size) {
    case 1:
      return read(std::uint8_t{});
    case 2:
      return read(std::uint16_t{});
    case 4:
      return read(std::uint32_t{});
    default:
      return read(std::uint64_t{});
  }
}

}  // namespace

std::vector<RadarRecord> ParseNuscenesRadarPcd(const std::string& bytes, const std::string& name,
                                               bool devkit_filters) {
  const PcdHeader h = ParsePcdHeader(bytes, name);
  for (const char* f :
       {"x", "y", "z", "rcs", "vx_comp", "vy_comp", "dyn_prop", "ambig_state", "invalid_state"}) {
    if (!h.at.count(f)) throw Error(name + ": no field " + f + " (not a nuScenes radar PCD)");
  }
  auto value = [&](std::size_t p, const char* f) { return PcdValue(bytes, h, p, h.at.at(f)); };
  std::vector<RadarRecord> out;
  // The devkit's convention: a NaN in the first point marks an empty sweep.
  if (h.points > 0 && std::isnan(value(0, "x"))) return out;
  for (std::size_t p = 0; p < h.points; ++p) {
    if (devkit_filters) {
      const double invalid = value(p, "invalid_state"), dyn = value(p, "dyn_prop"),
                   ambig = value(p, "ambig_state");
      if (invalid != 0 || dyn < 0 || dyn > 6 || ambig != 3) continue;
    }
    RadarRecord r;
    r.position_m = {value(p, "x"), value(p, "y"), value(p, "z")};
    if (!r.position_m.allFinite())
      throw Error(name + ": point " + std::to_string(p) + " has a non-finite position");
    r.rcs_dbsm = value(p, "rcs");
    r.vx_mps = value(p, "vx_comp");  // ego motion compensated, as a static sensor sees it
    r.vy_mps = value(p, "vy_comp");
    // The range rate, the radar's own measurement, motion of the car included: the raw velocity
    // along the line of sight (refine/motion_pan.h reads the car's motion from it).
    if (h.at.count("vx") && h.at.count("vy")) {
      const Eigen::Vector2d los = r.position_m.head<2>().normalized();
      r.vr_mps = los.x() * value(p, "vx") + los.y() * value(p, "vy");
    }
    r.dyn_prop = value(p, "dyn_prop");
    if (!(r.dyn_prop >= 0 && r.dyn_prop <= 7 && r.dyn_prop == std::floor(r.dyn_prop)))
      throw Error(name + ": point " + std::to_string(p) + " has dyn_prop " +
                  std::to_string(r.dyn_prop) + ", not an ARS408 dynamic property in [0, 7]");
    out.push_back(r);
  }
  return out;
}

ImportSummary ImportNuscenes(const std::string& src_folder, const std::string& out_folder,
                             const NuscenesOptions& o, const std::string& command) {
  const fs::path src(src_folder), out(out_folder), tables = src / o.version;
  if (!fs::is_directory(tables))
    throw Error(tables.string() + ": missing folder (the table set --version " + o.version + ")");
  NuscenesTables t;
  t.sample = ReadTable(tables, "sample");
  t.sample_data = ReadTable(tables, "sample_data");
  t.calibrated_sensor = ReadTable(tables, "calibrated_sensor");
  t.ego_pose = ReadTable(tables, "ego_pose");
  t.sensor = ReadTable(tables, "sensor");
  t.scene = ReadTable(tables, "scene");
  RefuseExisting(out);

  // The keyframe sample_data of each sample, per channel.
  std::map<std::string, std::map<std::string, const nlohmann::json*>> keyframes;
  for (const auto& [token, sd] : t.sample_data) {
    if (!Get(sd, "sample_data", "is_key_frame").get<bool>()) continue;
    const nlohmann::json& cs =
        Record(t.calibrated_sensor, "calibrated_sensor",
               Text(sd, "sample_data", "calibrated_sensor_token"), "sample_data " + token);
    const nlohmann::json& sensor =
        Record(t.sensor, "sensor", Text(cs, "calibrated_sensor", "sensor_token"),
               "calibrated_sensor " + Text(cs, "calibrated_sensor", "token"));
    keyframes[Text(sd, "sample_data", "sample_token")][Text(sensor, "sensor", "channel")] = &sd;
  }
  ImportSummary summary;
  DatasetInfo info = RecordedInfo(src.filename().string(), command);
  info.description = "Imported from " + src.string() + " (nuScenes " + o.version + ", " + o.camera +
                     " and " + o.radar + ")";
  RigTable rigs(&info);
  std::vector<ImportedFrame> frames;
  fs::create_directories(out / "images");
  bool scene_found = o.scene.empty();
  for (const auto& [scene_token, scene] : t.scene) {
    if (!o.scene.empty() && Text(scene, "scene", "name") != o.scene) continue;
    scene_found = true;
    for (std::string s = Text(scene, "scene", "first_sample_token"); !s.empty();) {
      const nlohmann::json& sample = Record(t.sample, "sample", s, "scene " + scene_token);
      const auto k = keyframes.find(s);
      const nlohmann::json* cam = nullptr;
      const nlohmann::json* radar = nullptr;
      if (k != keyframes.end()) {
        if (k->second.count(o.camera)) cam = k->second.at(o.camera);
        if (k->second.count(o.radar)) radar = k->second.at(o.radar);
      }
      if (cam && radar) {
        auto pose_of = [&](const nlohmann::json& sd, const char* key, const char* table,
                           const std::map<std::string, nlohmann::json>& in) {
          return Pose(Record(in, table, Text(sd, "sample_data", key),
                             "sample_data " + Text(sd, "sample_data", "token")),
                      table);
        };
        const Eigen::Isometry3d T_ego_radar =
            pose_of(*radar, "calibrated_sensor_token", "calibrated_sensor", t.calibrated_sensor);
        const Eigen::Isometry3d T_global_ego_radar =
            pose_of(*radar, "ego_pose_token", "ego_pose", t.ego_pose);
        const Eigen::Isometry3d T_global_ego_cam =
            pose_of(*cam, "ego_pose_token", "ego_pose", t.ego_pose);
        const Eigen::Isometry3d T_ego_cam =
            pose_of(*cam, "calibrated_sensor_token", "calibrated_sensor", t.calibrated_sensor);
        const Eigen::Isometry3d T_cam_radar =
            T_ego_cam.inverse() * T_global_ego_cam.inverse() * T_global_ego_radar * T_ego_radar;
        const nlohmann::json& cs = Record(t.calibrated_sensor, "calibrated_sensor",
                                          Text(*cam, "sample_data", "calibrated_sensor_token"), "");
        const std::string cs_name =
            "calibrated_sensor.json: record " + Text(cs, "calibrated_sensor", "token");
        const nlohmann::json& k = Get(cs, "calibrated_sensor", "camera_intrinsic");
        Eigen::Matrix3d K;
        for (int r = 0; r < 3; ++r) {
          for (int c = 0; c < 3; ++c) {
            if (!k.is_array() || k.size() != 3 || !k[r].is_array() || k[r].size() != 3 ||
                !k[r][c].is_number())
              throw Error(cs_name + ": \"camera_intrinsic\" must be a 3x3 array of numbers");
            K(r, c) = k[r][c].get<double>();
          }
        }
        const fs::path image = src / Text(*cam, "sample_data", "filename");
        const fs::path pcd = src / Text(*radar, "sample_data", "filename");
        const cv::Mat probe = cv::imread(image.string());
        if (probe.empty()) throw Error(image.string() + ": cannot read the image");
        RigRecord rig = PinholeRig(K, probe.cols, probe.rows, T_cam_radar.matrix(),
                                   cs_name + ": camera_intrinsic");
        // Each sensor's pose in nuScenes' global frame (z up) at its own time: the attitude a
        // vertical seen in the image is compared with (eval --roll-from-verticals).
        rig.T_world_camera = (T_global_ego_cam * T_ego_cam).matrix();
        rig.T_world_radar = (T_global_ego_radar * T_ego_radar).matrix();
        const int rig_id = rigs.Add(rig);
        std::vector<RadarRecord> points =
            ParseNuscenesRadarPcd(ReadText(pcd), pcd.string(), o.devkit_filters);
        FrameEntry e;
        e.id = SafeId(Text(sample, "sample", "token"));
        e.time_s = Get(*cam, "sample_data", "timestamp").get<double>() * 1e-6;
        e.rig_id = rig_id;
        e.image = "images/" + e.id + image.extension().string();
        CopyImage(image, out, e.image);
        summary.detections += points.size();
        frames.push_back({e, std::move(points)});
      }
      s = Text(sample, "sample", "next");
    }
  }
  if (!scene_found) throw Error(tables.string() + "/scene.json: no scene named " + o.scene);
  if (frames.empty()) {
    throw Error(tables.string() + ": no keyframe sample has both " + o.camera + " and " + o.radar);
  }
  WriteRecordedFrames(out, info, frames);
  summary.frames = frames.size();
  summary.rigs = info.rigs.size();
  return summary;
}

namespace {

Eigen::Matrix4d Matrix4(const nlohmann::json& sensor, const char* key, const std::string& name) {
  const auto it = sensor.find(key);
  Eigen::Matrix4d M;
  if (it == sensor.end() || !it->is_array() || it->size() != 4)
    throw Error(name + ": \"" + key + "\" must be a 4x4 array of numbers");
  for (int r = 0; r < 4; ++r) {
    const nlohmann::json& row = (*it)[r];
    if (!row.is_array() || row.size() != 4)
      throw Error(name + ": \"" + key + "\" must be a 4x4 array of numbers");
    for (int c = 0; c < 4; ++c) {
      if (!row[c].is_number())
        throw Error(name + ": \"" + key + "\" must be a 4x4 array of numbers");
      M(r, c) = row[c].get<double>();
    }
  }
  return M;
}

}  // namespace

std::vector<RadarRecord> ParseAimotiveRadar(const std::string& text, const std::string& name) {
  const nlohmann::json doc = ParseJson(text, name);
  const auto targets = doc.is_object() ? doc.find("targets") : doc.end();
  if (!doc.is_object() || targets == doc.end() || !targets->is_array())
    throw Error(name + ": no \"targets\" array");
  std::vector<RadarRecord> radar;
  for (std::size_t i = 0; i < targets->size(); ++i) {
    const nlohmann::json& t = (*targets)[i];
    auto number = [&](const char* key) {
      const auto it = t.is_object() ? t.find(key) : t.end();
      if (!t.is_object() || it == t.end() || !it->is_number() || !std::isfinite(it->get<double>()))
        throw Error(name + ": target " + std::to_string(i) + ": \"" + key +
                    "\" must be a finite number");
      return it->get<double>();
    };
    const double az = number("azimuth"), el = number("elevation"), r = number("range");
    RadarRecord rec;
    rec.position_m = {r * std::cos(el) * std::cos(az), r * std::cos(el) * std::sin(az),
                      r * std::sin(el)};
    rec.rcs_dbsm = number("rcs");
    rec.vr_mps = number("speed");
    radar.push_back(rec);
  }
  return radar;
}

ImportSummary ImportAimotive(const std::string& src_folder, const std::string& out_folder,
                             const AimotiveOptions& o, const std::string& command) {
  const fs::path src(src_folder), out(out_folder);
  const fs::path calib_file = src / "sensor/calibration/calibration.json";
  const fs::path radar_dir = src / "sensor/radar" / o.radar,
                 camera_dir = src / "sensor/camera" / o.camera;
  for (const fs::path& p : {radar_dir, camera_dir}) {
    if (!fs::is_directory(p)) throw Error(p.string() + ": missing folder");
  }
  const nlohmann::json calib = ParseJson(ReadText(calib_file), calib_file.string());
  auto sensor = [&](const std::string& label) -> const nlohmann::json& {
    const auto it = calib.find(label);
    if (!calib.is_object() || it == calib.end() || !it->is_object())
      throw Error(calib_file.string() + ": no sensor \"" + label + "\"");
    return *it;
  };
  const std::string cam_name = calib_file.string() + ": " + o.camera;
  const nlohmann::json& cam = sensor(o.camera);
  const std::string model = cam.value("model", std::string());
  if (model != "opencv_pinhole") {
    throw Error(cam_name + ": camera model \"" + model +
                "\" (radcam reads opencv_pinhole cameras)");
  }
  const std::vector<double> f = Numbers(cam, "focal_length_px", 2, cam_name),
                            c = Numbers(cam, "principal_point_px", 2, cam_name),
                            dist = Numbers(cam, "distortion_coeffs", 5, cam_name);
  // Whole pixels: a double cast to int was undefined beyond int's range (1e300).
  const auto resolution = cam.find("image_resolution_px");
  if (resolution == cam.end() || !resolution->is_array() || resolution->size() != 2)
    throw Error(cam_name + ": \"image_resolution_px\" must hold 2 numbers");
  constexpr long long kMaxPixels = 1 << 16;
  RigRecord rig;
  rig.camera.width_px = static_cast<int>(
      IntegerField((*resolution)[0], cam_name, "image_resolution_px[0]", 1, kMaxPixels));
  rig.camera.height_px = static_cast<int>(
      IntegerField((*resolution)[1], cam_name, "image_resolution_px[1]", 1, kMaxPixels));
  rig.camera.fx_px = f[0];
  rig.camera.fy_px = f[1];
  rig.camera.cx_px = c[0];
  rig.camera.cy_px = c[1];
  rig.camera.distortion = dist;
  try {
    rig.camera.Model();
  } catch (const Error& e) {
    throw Error(cam_name + ": " + e.what());
  }
  ImportSummary summary;
  const Eigen::Matrix4d H =
      Matrix4(cam, "RT_sensor_from_body", cam_name) *
      Matrix4(sensor(o.radar), "RT_body_from_sensor", calib_file.string() + ": " + o.radar);
  rig.T_camera_radar =
      CheckedExtrinsic(H, calib_file.string() + ": radar to camera", &summary.notes);
  RefuseExisting(out);

  // Frames: the radar files RADAR_<frame>.json that have an image CAMERA_<frame>.jpg.
  std::vector<std::string> ids;
  const std::string prefix = o.radar + "_";
  for (const auto& e : fs::directory_iterator(radar_dir)) {
    const std::string stem = e.path().stem().string();
    if (e.path().extension() == ".json" && stem.rfind(prefix, 0) == 0)
      ids.push_back(stem.substr(prefix.size()));
  }
  std::sort(ids.begin(), ids.end());
  DatasetInfo info = RecordedInfo(src.filename().string(), command);
  info.description =
      "Imported from " + src.string() + " (aiMotive, " + o.camera + " and " + o.radar + ")";
  rig.id = 0;
  info.rigs.push_back(rig);
  std::vector<ImportedFrame> frames;
  fs::create_directories(out / "images");
  for (const std::string& id : ids) {
    const fs::path image = camera_dir / (o.camera + "_" + id + ".jpg");
    if (!fs::exists(image)) continue;
    const fs::path radar_file = radar_dir / (prefix + id + ".json");
    std::vector<RadarRecord> radar = ParseAimotiveRadar(ReadText(radar_file), radar_file.string());
    const cv::Mat probe = cv::imread(image.string());
    if (probe.empty()) throw Error(image.string() + ": cannot read the image");
    if (probe.cols != rig.camera.width_px || probe.rows != rig.camera.height_px)
      throw Error(image.string() + ": " + std::to_string(probe.cols) + "x" +
                  std::to_string(probe.rows) + " pixels, the calibration says " +
                  std::to_string(rig.camera.width_px) + "x" + std::to_string(rig.camera.height_px));
    FrameEntry e;
    e.id = SafeId(id);
    char* end = nullptr;
    const double n = std::strtod(id.c_str(), &end);
    e.time_s = *end == '\0' ? n / o.frame_rate_hz : static_cast<double>(frames.size());
    e.rig_id = 0;
    e.image = "images/" + e.id + ".jpg";
    CopyImage(image, out, e.image);
    summary.detections += radar.size();
    frames.push_back({e, std::move(radar)});
  }
  if (frames.empty())
    throw Error(radar_dir.string() + ": no frame has both a radar file and a " + o.camera +
                " image");
  WriteRecordedFrames(out, info, frames);
  summary.frames = frames.size();
  summary.rigs = 1;
  return summary;
}

}  // namespace radcam
