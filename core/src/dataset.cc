#include "radcam/core/dataset.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "radcam/core/csv.h"
#include "radcam/core/error.h"
#include "radcam/core/file.h"
#include "radcam/core/format.h"
#include "radcam/core/png.h"
#include "radcam/core/rigid.h"

namespace radcam {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kFrameColumns = {"frame", "time_s", "rig",
                                                "image", "radar",  "truth"};
// A moving rig's frames.csv has these after kFrameColumns: 16 numbers each, row-major, spaces.
const std::vector<std::string> kMovingRigColumns = {"T_camera_radar", "T_world_camera"};

std::string MatrixText(const Eigen::Matrix4d& m) {
  std::string out;
  char buffer[32];
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      std::snprintf(buffer, sizeof(buffer), "%.17g", m(r, c));
      out += (out.empty() ? "" : " ") + std::string(buffer);
    }
  }
  return out;
}

// 16 numbers of a rigid transform, or an error naming where and which column.
Eigen::Matrix4d ParseMatrixText(const std::string& text, const std::string& where,
                                const std::string& column) {
  std::istringstream in(text);
  Eigen::Matrix4d m;
  int n = 0;
  for (std::string token; in >> token; ++n) {
    if (n >= 16) break;
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (end != token.c_str() + token.size() || !std::isfinite(v)) {
      throw Error(where + ": " + column + " value " + std::to_string(n + 1) + " is '" + token +
                  "', not a finite number");
    }
    m(n / 4, n % 4) = v;
  }
  std::string extra;
  if (n != 16 || (in >> extra)) {
    throw Error(where + ": " + column + " must be 16 numbers (a 4x4 matrix, row-major)");
  }
  ToRigidTransform(m, where + ": " + column);  // refuses what is not rigid; the bits stay as read
  return m;
}
const std::vector<std::string> kRadarColumns = {"x_m",    "y_m",      "z_m",    "vx_mps",
                                                "vy_mps", "rcs_dbsm", "vr_mps", "dyn_prop"};
const std::vector<std::string> kTruthColumns = {
    "id",          "class",    "x_m",     "y_m",      "z_m",
    "heading_deg", "length_m", "width_m", "height_m", "speed_mps",
    "box_u0",      "box_v0",   "box_u1",  "box_v1",   "visible_fraction"};
const std::vector<std::string> kAssociationColumns = {"detection", "vehicle_id"};

std::string AssociationPath(const std::string& truth_path) {
  const std::string stem =
      truth_path.size() > 4 ? truth_path.substr(0, truth_path.size() - 4) : truth_path;
  return stem + ".detections.csv";
}

// An int column; Integer() alone would let static_cast<int> wrap 4294967299 to 3.
int IntColumn(const CsvTable& t, std::size_t row, int column) {
  const long long v = t.Integer(row, column);
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
    throw Error(t.name() + ":" + std::to_string(t.line(row)) + ": column '" + t.header()[column] +
                "': expected an integer within +-2^31, got '" + t.Text(row, column) + "'");
  }
  return static_cast<int>(v);
}

// A frame id names files: keep it to characters that are safe everywhere.
bool IsSafeId(const std::string& id) {
  if (id.empty() || id.size() > 128) return false;
  for (char c : id) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'))
      return false;
  }
  return id != "." && id != "..";
}

DatasetInfo ReadInfo(const std::string& folder) {
  const std::string path = (fs::path(folder) / "dataset.yaml").string();
  if (!fs::exists(path)) throw Error(folder + ": not a radcam dataset (no dataset.yaml)");
  const ConfigDocument doc = ConfigDocument::FromFile(path);
  DatasetInfo info;
  info.rigs.clear();
  doc.Read(&info);
  if (info.format_version != kDatasetFormatVersion) {
    throw Error(doc.OriginOf("format_version") + ": format_version " +
                std::to_string(info.format_version) + " is not supported (this radcam reads " +
                std::to_string(kDatasetFormatVersion) + ")");
  }
  std::set<int> ids;
  for (std::size_t i = 0; i < info.rigs.size(); ++i) {
    const RigRecord& rig = info.rigs[i];
    const std::string key = "rigs[" + std::to_string(i) + "]";
    if (!ids.insert(rig.id).second)
      throw Error(doc.OriginOf(key) + ": rig id " + std::to_string(rig.id) + " appears twice");
    try {
      rig.camera.Model();
    } catch (const Error& e) {
      throw Error(doc.OriginOf(key + ".camera") + ": " + key + "." + e.what());
    }
    std::string why;
    if (!IsValidRigidTransform(rig.T_camera_radar, &why)) {
      throw Error(doc.OriginOf(key + ".T_camera_radar") + ": " + key + ".T_camera_radar: " + why);
    }
  }
  return info;
}

}  // namespace

DatasetInfo ReadDatasetInfo(const std::string& folder) { return ReadInfo(folder); }

const std::vector<std::pair<DatasetSource, std::string_view>>& EnumNames(DatasetSource) {
  static const std::vector<std::pair<DatasetSource, std::string_view>> names = {
      {DatasetSource::kSynthetic, "synthetic"}, {DatasetSource::kRecorded, "recorded"}};
  return names;
}

CameraRecord CameraRecord::From(const CameraModel& c) {
  CameraRecord r;
  r.width_px = c.width;
  r.height_px = c.height;
  r.fx_px = c.fx;
  r.fy_px = c.fy;
  r.cx_px = c.cx;
  r.cy_px = c.cy;
  if (!c.distortion.IsZero()) {
    r.distortion = {c.distortion.k1, c.distortion.k2, c.distortion.p1, c.distortion.p2,
                    c.distortion.k3};
  }
  return r;
}

CameraModel CameraRecord::Model() const {
  CameraModel c;
  c.width = width_px;
  c.height = height_px;
  c.fx = fx_px;
  c.fy = fy_px;
  c.cx = cx_px;
  c.cy = cy_px;
  const Validator v;
  Distortion::ValidateList(v, "camera.distortion", distortion);
  if (!v.ok()) throw Error(v.message());
  c.distortion = Distortion::FromList(distortion);
  std::string why;
  if (!c.IsValid(&why)) throw Error(why);
  return c;
}

Dataset Dataset::Open(const std::string& folder) { return Open(std::vector<std::string>{folder}); }

Dataset Dataset::Open(const std::vector<std::string>& folders) {
  if (folders.empty()) throw Error("no dataset folder given");
  Dataset d;
  std::set<std::string> ids;
  for (std::size_t f = 0; f < folders.size(); ++f) {
    const std::string& folder = folders[f];
    const DatasetInfo info = ReadInfo(folder);
    if (f == 0) {
      d.info_ = info;
      d.info_.rigs.clear();
    } else if (info.source != d.info_.source) {
      throw Error(folder + ": a " +
                  std::string(EnumNames(DatasetSource{})[static_cast<int>(info.source)].second) +
                  " dataset cannot be read together with " + folders[0]);
    }
    std::map<int, const RigRecord*> rigs_here;
    std::map<int, RigRecord> frame_rig_base;  // moving rigs: rig id -> its copy without the yaml
    for (const RigRecord& rig : info.rigs) {
      for (const RigRecord& other : d.info_.rigs) {
        if (other.id == rig.id && (other.T_camera_radar != rig.T_camera_radar ||
                                   other.camera.fx_px != rig.camera.fx_px)) {
          throw Error(folder + ": rig " + std::to_string(rig.id) +
                      " differs from the rig of that id in another folder");
        }
      }
      rigs_here[rig.id] = &rig;
      bool known = false;
      for (const RigRecord& other : d.info_.rigs) known = known || other.id == rig.id;
      if (!known) d.info_.rigs.push_back(rig);
    }

    const std::string manifest = (fs::path(folder) / "frames.csv").string();
    std::string text = ReadWholeFile(manifest);
    // An append that was interrupted leaves an unterminated last line: not a frame yet.
    if (!text.empty() && text.back() != '\n') text.erase(text.find_last_of('\n') + 1);
    const CsvTable table = CsvTable::Parse(text, manifest);
    std::vector<std::string> known = kFrameColumns;
    known.insert(known.end(), kMovingRigColumns.begin(), kMovingRigColumns.end());
    std::vector<std::string> required = {"frame", "time_s", "rig", "image", "radar"};
    if (info.moving_rig)
      required.insert(required.end(), kMovingRigColumns.begin(), kMovingRigColumns.end());
    table.CheckColumns(required, known);
    const int c_truth = table.Column("truth");
    const int c_extrinsic = info.moving_rig ? table.Column("T_camera_radar") : -1;
    const int c_camera = info.moving_rig ? table.Column("T_world_camera") : -1;
    for (std::size_t r = 0; r < table.rows(); ++r) {
      FrameEntry e;
      const std::string where = manifest + ":" + std::to_string(table.line(r));
      e.id = table.Text(r, table.Column("frame"));
      if (!IsSafeId(e.id))
        throw Error(where + ": frame id '" + e.id + "' must be 1-128 of A-Z a-z 0-9 _ - .");
      if (!ids.insert(e.id).second) throw Error(where + ": frame '" + e.id + "' appears twice");
      e.time_s = table.Number(r, table.Column("time_s"));
      e.rig_id = IntColumn(table, r, table.Column("rig"));
      if (!rigs_here.count(e.rig_id)) {
        throw Error(where + ": rig " + std::to_string(e.rig_id) + " is not in " + folder +
                    "/dataset.yaml");
      }
      e.image = table.Text(r, table.Column("image"));
      e.radar = table.Text(r, table.Column("radar"));
      e.truth = c_truth >= 0 ? table.Text(r, c_truth) : "";
      e.folder = folder;
      if (c_extrinsic >= 0) {
        e.T_camera_radar = ParseMatrixText(table.Text(r, c_extrinsic), where, "T_camera_radar");
        e.T_world_camera = ParseMatrixText(table.Text(r, c_camera), where, "T_world_camera");
        // The episode's rig without its resolved scenario (which it keeps): copied per frame.
        auto base = frame_rig_base.find(e.rig_id);
        if (base == frame_rig_base.end()) {
          RigRecord stripped = *rigs_here.at(e.rig_id);
          stripped.scenario_yaml.clear();
          base = frame_rig_base.emplace(e.rig_id, std::move(stripped)).first;
        }
        RigRecord own = base->second;
        own.id = kFrameRigIdBase + static_cast<int>(d.info_.rigs.size());
        own.T_camera_radar = *e.T_camera_radar;
        own.T_world_camera = *e.T_world_camera;
        own.T_world_radar = *e.T_world_camera * *e.T_camera_radar;
        e.rig_id = own.id;
        d.info_.rigs.push_back(std::move(own));
      }
      for (const auto& [what, rel] : {std::pair{"image", e.image}, std::pair{"radar", e.radar},
                                      std::pair{"truth", e.truth}}) {
        if (rel.empty()) {
          if (std::string(what) != "truth")
            throw Error(where + ": frame '" + e.id + "' has no " + what + " file");
          continue;
        }
        if (fs::path(rel).is_absolute() || rel.find("..") != std::string::npos) {
          throw Error(where + ": " + what + " path '" + rel +
                      "' must be relative to the dataset folder");
        }
        if (!fs::is_regular_file(fs::path(folder) / rel)) {
          throw Error(where + ": " + what + " file '" + rel + "' of frame '" + e.id +
                      "' does not exist");
        }
      }
      d.frames_.push_back(std::move(e));
    }
  }
  return d;
}

const RigRecord& Dataset::rig(int id) const {
  for (const RigRecord& r : info_.rigs) {
    if (r.id == id) return r;
  }
  throw Error("no rig " + std::to_string(id) + " in the dataset");
}

cv::Mat Dataset::ReadImage(const FrameEntry& frame) const {
  const std::string path = (fs::path(frame.folder) / frame.image).string();
  cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
  if (image.empty()) throw Error(path + ": cannot read the image (missing or not an image)");
  const CameraRecord& cam = rig(frame.rig_id).camera;
  if (image.cols != cam.width_px || image.rows != cam.height_px) {
    throw Error(path + ": image is " + std::to_string(image.cols) + "x" +
                std::to_string(image.rows) + ", but rig " + std::to_string(frame.rig_id) +
                "'s camera is " + std::to_string(cam.width_px) + "x" +
                std::to_string(cam.height_px));
  }
  return image;
}

std::vector<RadarRecord> Dataset::ReadRadar(const FrameEntry& frame) const {
  const CsvTable t = CsvTable::Read((fs::path(frame.folder) / frame.radar).string());
  t.CheckColumns({"x_m", "y_m", "z_m"}, kRadarColumns);
  const int x = t.Column("x_m"), y = t.Column("y_m"), z = t.Column("z_m");
  const int vx = t.Column("vx_mps"), vy = t.Column("vy_mps"), rcs = t.Column("rcs_dbsm");
  const int vr = t.Column("vr_mps"), dyn = t.Column("dyn_prop");
  std::vector<RadarRecord> out(t.rows());
  for (std::size_t r = 0; r < t.rows(); ++r) {
    out[r].position_m = {t.Number(r, x), t.Number(r, y), t.Number(r, z)};
    if (vx >= 0) out[r].vx_mps = t.Number(r, vx);
    if (vy >= 0) out[r].vy_mps = t.Number(r, vy);
    if (rcs >= 0) out[r].rcs_dbsm = t.Number(r, rcs);
    if (vr >= 0) out[r].vr_mps = t.Number(r, vr);
    if (dyn >= 0) {
      const long long code = t.Integer(r, dyn);
      if (code < 0 || code > 7) {
        throw Error(t.name() + ":" + std::to_string(t.line(r)) +
                    ": column 'dyn_prop': expected an ARS408 dynamic property in [0, 7], got " +
                    std::to_string(code));
      }
      out[r].dyn_prop = static_cast<double>(code);
    }
  }
  return out;
}

FrameTruth Dataset::ReadTruth(const FrameEntry& frame) const {
  FrameTruth truth;
  if (frame.truth.empty())
    throw Error("frame '" + frame.id + "' has no ground truth (recorded data)");
  const std::string path = (fs::path(frame.folder) / frame.truth).string();
  const CsvTable t = CsvTable::Read(path);
  t.CheckColumns(kTruthColumns, kTruthColumns);
  for (std::size_t r = 0; r < t.rows(); ++r) {
    TruthVehicle v;
    const long long id = t.Integer(r, t.Column("id"));
    if (id <= 0 || id > UINT32_MAX)
      throw Error(path + ":" + std::to_string(t.line(r)) +
                  ": vehicle id must be in [1, 2^32), got " + std::to_string(id));
    v.id = static_cast<std::uint32_t>(id);
    const auto cls = VehicleClassFromString(t.Text(r, t.Column("class")));
    if (!cls)
      throw Error(path + ":" + std::to_string(t.line(r)) + ": unknown vehicle class '" +
                  t.Text(r, t.Column("class")) + "'");
    v.vehicle_class = *cls;
    v.centre_m = {t.Number(r, t.Column("x_m")), t.Number(r, t.Column("y_m")),
                  t.Number(r, t.Column("z_m"))};
    v.heading_deg = t.Number(r, t.Column("heading_deg"));
    v.length_m = t.Number(r, t.Column("length_m"));
    v.width_m = t.Number(r, t.Column("width_m"));
    v.height_m = t.Number(r, t.Column("height_m"));
    v.speed_mps = t.Number(r, t.Column("speed_mps"));
    v.box_u0 = IntColumn(t, r, t.Column("box_u0"));
    v.box_v0 = IntColumn(t, r, t.Column("box_v0"));
    v.box_u1 = IntColumn(t, r, t.Column("box_u1"));
    v.box_v1 = IntColumn(t, r, t.Column("box_v1"));
    v.visible_fraction = t.Number(r, t.Column("visible_fraction"));
    truth.vehicles.push_back(v);
  }
  const std::string assoc_path = AssociationPath(path);
  const CsvTable a = CsvTable::Read(assoc_path);
  a.CheckColumns(kAssociationColumns, kAssociationColumns);
  for (std::size_t r = 0; r < a.rows(); ++r) {
    if (a.Integer(r, a.Column("detection")) != static_cast<long long>(r)) {
      throw Error(assoc_path + ":" + std::to_string(a.line(r)) +
                  ": detections must be listed in order, expected " + std::to_string(r));
    }
    const long long vid = a.Integer(r, a.Column("vehicle_id"));
    if (vid < 0 || vid > UINT32_MAX)
      throw Error(assoc_path + ":" + std::to_string(a.line(r)) + ": vehicle_id out of range");
    truth.detection_vehicle.push_back(static_cast<std::uint32_t>(vid));
  }
  return truth;
}

std::string RadarCsv(const std::vector<RadarRecord>& radar) {
  // Optional columns appear only when measured: a missing value is never written as 0.
  auto any = [&](double RadarRecord::*field) {
    for (const RadarRecord& r : radar) {
      if (std::isfinite(r.*field)) return true;
    }
    return false;
  };
  const struct {
    const char* name;
    double RadarRecord::*field;
    int decimals;
  } optional[] = {{"vx_mps", &RadarRecord::vx_mps, 3},
                  {"vy_mps", &RadarRecord::vy_mps, 3},
                  {"rcs_dbsm", &RadarRecord::rcs_dbsm, 2},
                  {"vr_mps", &RadarRecord::vr_mps, 3},
                  {"dyn_prop", &RadarRecord::dyn_prop, 0}};
  std::string out = "x_m,y_m,z_m";
  std::vector<int> present;
  for (int i = 0; i < 5; ++i) {
    // An empty scan names the columns every scan has; dyn_prop only where a radar reports it.
    if ((radar.empty() && i < 4) || any(optional[i].field)) {
      present.push_back(i);
      out += std::string(",") + optional[i].name;
    }
  }
  out += "\n";
  for (const RadarRecord& r : radar) {
    out += FormatFixed(r.position_m.x(), 4) + "," + FormatFixed(r.position_m.y(), 4) + "," +
           FormatFixed(r.position_m.z(), 4);
    for (int i : present) {
      const double v = r.*(optional[i].field);
      if (!std::isfinite(v)) {
        throw Error("radar detection with " + std::string(optional[i].name) +
                    " missing while other detections of the scan have it");
      }
      out += "," + FormatFixed(v, optional[i].decimals);
    }
    out += "\n";
  }
  return out;
}

std::string TruthCsv(const FrameTruth& truth) {
  std::string out;
  for (std::size_t i = 0; i < kTruthColumns.size(); ++i) out += (i ? "," : "") + kTruthColumns[i];
  out += "\n";
  for (const TruthVehicle& v : truth.vehicles) {
    out += std::to_string(v.id) + "," + std::string(ToString(v.vehicle_class)) + "," +
           FormatFixed(v.centre_m.x(), 4) + "," + FormatFixed(v.centre_m.y(), 4) + "," +
           FormatFixed(v.centre_m.z(), 4) + "," + FormatFixed(v.heading_deg, 4) + "," +
           FormatFixed(v.length_m, 3) + "," + FormatFixed(v.width_m, 3) + "," +
           FormatFixed(v.height_m, 3) + "," + FormatFixed(v.speed_mps, 3) + "," +
           std::to_string(v.box_u0) + "," + std::to_string(v.box_v0) + "," +
           std::to_string(v.box_u1) + "," + std::to_string(v.box_v1) + "," +
           FormatFixed(v.visible_fraction, 4) + "\n";
  }
  return out;
}

DatasetWriter::DatasetWriter(const std::string& folder, const DatasetInfo& info)
    : folder_(folder), info_(info) {
  std::error_code ec;
  for (const char* sub : {"", "images", "radar", "truth"}) {
    fs::create_directories(fs::path(folder_) / sub, ec);
    if (ec) throw Error(folder_ + "/" + sub + ": cannot create: " + ec.message());
  }
  const fs::path yaml = fs::path(folder_) / "dataset.yaml";
  const fs::path manifest = fs::path(folder_) / "frames.csv";
  if (fs::exists(yaml)) {
    const DatasetInfo existing = ReadInfo(folder_);
    if (existing.fingerprint != info_.fingerprint) {
      throw Error(folder_ + " holds a dataset made by another job (" + existing.generator +
                  "); refusing to mix them: choose another --out folder or remove it");
    }
    info_.rigs = existing.rigs;
    // Temporary files of an interrupted run are never part of the dataset.
    std::vector<fs::path> stale;
    for (const char* sub : {"", "images", "radar", "truth"}) {
      for (const auto& entry : fs::directory_iterator(fs::path(folder_) / sub, ec)) {
        if (entry.path().filename().string().find(".tmp-") != std::string::npos) {
          stale.push_back(entry.path());
        }
      }
    }
    for (const fs::path& p : stale) fs::remove(p, ec);
    if (fs::exists(manifest)) {
      std::string text = ReadWholeFile(manifest.string());
      if (!text.empty() && text.back() != '\n') {
        // Drop the unterminated line of an interrupted append before appending again.
        text.erase(text.find_last_of('\n') + 1);
        WriteFileAtomically(manifest.string(), text);
      }
      const CsvTable t = CsvTable::Parse(text, manifest.string());
      for (std::size_t r = 0; r < t.rows(); ++r) done_.insert(t.Text(r, 0));
    }
  }
  WriteInfo();
  if (!fs::exists(manifest)) {
    std::string header;
    for (std::size_t i = 0; i < kFrameColumns.size(); ++i)
      header += (i ? "," : "") + kFrameColumns[i];
    if (info_.moving_rig) {
      for (const std::string& c : kMovingRigColumns) header += "," + c;
    }
    WriteFileAtomically(manifest.string(), header + "\n");
  }
}

void DatasetWriter::WriteInfo() {
  WriteFileAtomically((fs::path(folder_) / "dataset.yaml").string(),
                      "# radcam dataset, see docs/dataset-format.md\n" + ToYaml(info_));
}

void DatasetWriter::PutRig(const RigRecord& rig) {
  for (const RigRecord& r : info_.rigs) {
    if (r.id == rig.id) {
      if (r.T_camera_radar != rig.T_camera_radar || r.camera.fx_px != rig.camera.fx_px ||
          r.camera.width_px != rig.camera.width_px) {
        throw Error(folder_ + ": rig " + std::to_string(rig.id) +
                    " is already there with another camera or extrinsic");
      }
      return;
    }
  }
  info_.rigs.push_back(rig);
  WriteInfo();
}

std::string DatasetWriter::EncodeImage(const cv::Mat& image, const std::string& image_extension,
                                       const std::string& where) {
  // PNG of an 8-bit image: radcam's own encoder (png.h), the same pixels as OpenCV's in ~1/3 of
  // its time and 7 % fewer bytes on generated frames (docs/experiments/speed.md).
  if (image_extension == "png" && CanEncodePng(image)) return EncodePng(image, where);
  std::vector<uchar> encoded;
  if (!cv::imencode("." + image_extension, image, encoded)) {
    throw Error(where + ": cannot encode the image as " + image_extension);
  }
  return std::string(encoded.begin(), encoded.end());
}

void DatasetWriter::WriteFrame(const FrameEntry& frame, const cv::Mat& image,
                               const std::vector<RadarRecord>& radar, const FrameTruth* truth,
                               const std::string& image_extension) {
  const std::string where = folder_ + "/images/" + frame.id + "." + image_extension;
  WriteEncodedFrame(frame, EncodeImage(image, image_extension, where), radar, truth,
                    image_extension);
}

void DatasetWriter::WriteEncodedFrame(const FrameEntry& frame, const std::string& image_bytes,
                                      const std::vector<RadarRecord>& radar,
                                      const FrameTruth* truth, const std::string& image_extension) {
  if (!IsSafeId(frame.id))
    throw Error("frame id '" + frame.id + "' must be 1-128 of A-Z a-z 0-9 _ - .");
  if (done_.count(frame.id)) throw Error(folder_ + ": frame '" + frame.id + "' is already written");
  if (info_.moving_rig != (frame.T_camera_radar.has_value() && frame.T_world_camera.has_value())) {
    throw Error(folder_ + ": frame '" + frame.id + "' " +
                (info_.moving_rig ? "has no extrinsic of its own, and the rig moves"
                                  : "has an extrinsic of its own, and the rig is fixed"));
  }
  bool rig_known = false;
  for (const RigRecord& r : info_.rigs) rig_known = rig_known || r.id == frame.rig_id;
  if (!rig_known)
    throw Error(folder_ + ": frame '" + frame.id + "' names rig " + std::to_string(frame.rig_id) +
                ", which was not added");
  const fs::path base(folder_);
  const std::string image_rel = "images/" + frame.id + "." + image_extension;
  WriteFileAtomically((base / image_rel).string(), image_bytes);
  const std::string radar_rel = "radar/" + frame.id + ".csv";
  WriteFileAtomically((base / radar_rel).string(), RadarCsv(radar));
  std::string truth_rel;
  if (truth) {
    truth_rel = "truth/" + frame.id + ".csv";
    std::string assoc = "detection,vehicle_id\n";
    for (std::size_t i = 0; i < truth->detection_vehicle.size(); ++i) {
      assoc += std::to_string(i) + "," + std::to_string(truth->detection_vehicle[i]) + "\n";
    }
    WriteFileAtomically(AssociationPath((base / truth_rel).string()), assoc);
    WriteFileAtomically((base / truth_rel).string(), TruthCsv(*truth));
  }
  // One write() of one line: the manifest grows by whole frames.
  std::string line = frame.id + "," + FormatFixed(frame.time_s, 3) + "," +
                     std::to_string(frame.rig_id) + "," + image_rel + "," + radar_rel + "," +
                     truth_rel;
  if (info_.moving_rig) {
    line += "," + MatrixText(*frame.T_camera_radar) + "," + MatrixText(*frame.T_world_camera);
  }
  line += "\n";
  const std::string manifest = (base / "frames.csv").string();
  const int fd = ::open(manifest.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd < 0) throw Error(manifest + ": cannot open for appending: " + std::strerror(errno));
  const ssize_t n = ::write(fd, line.data(), line.size());
  const int err = errno;
  ::close(fd);
  if (n != static_cast<ssize_t>(line.size())) {
    throw Error(manifest + ": cannot append frame '" + frame.id +
                "': " + std::strerror(n < 0 ? err : ENOSPC));
  }
  done_.insert(frame.id);
}

}  // namespace radcam
