#include "radcam/formats/registry.h"

#include <filesystem>
#include <set>
#include <sstream>

#include "radcam/core/csv.h"
#include "radcam/core/dataset.h"
#include "radcam/core/error.h"
#include "radcam/core/file.h"
#include "radcam/formats/extrinsic_file.h"

namespace radcam {
namespace {

namespace fs = std::filesystem;

// Keeps frames first..last (1-based, frames.csv's order) of the dataset an importer has just
// written to `out`, removes the others' files, and counts what is kept.
ImportSummary KeepFrames(const std::string& out, int first, int last, ImportSummary s) {
  const fs::path manifest = fs::path(out) / "frames.csv";
  const std::string text = ReadWholeFile(manifest.string());
  const CsvTable t = CsvTable::Parse(text, manifest.string());
  if (static_cast<std::size_t>(last) > t.rows()) {
    fs::remove_all(out);  // nothing half-made is left
    throw Error("import --frames " + std::to_string(first) + "-" + std::to_string(last) +
                ": the recording has " + std::to_string(t.rows()) + " frames");
  }
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  std::string kept = lines.front() + "\n";
  for (std::size_t r = 0; r < t.rows(); ++r) {
    if (static_cast<int>(r) + 1 >= first && static_cast<int>(r) + 1 <= last) {
      kept += lines[static_cast<std::size_t>(t.line(r) - 1)] + "\n";
      continue;
    }
    for (const char* column : {"image", "radar", "truth"}) {
      const int c = t.Column(column);
      if (c >= 0 && !t.Text(r, c).empty()) fs::remove(fs::path(out) / t.Text(r, c));
    }
  }
  WriteFileAtomically(manifest.string(), kept);
  const Dataset d = Dataset::Open(out);
  std::set<int> rigs;
  s.frames = d.frames().size();
  s.detections = 0;
  for (const FrameEntry& f : d.frames()) {
    s.detections += d.ReadRadar(f).size();
    rigs.insert(f.rig_id);
  }
  s.rigs = rigs.size();
  return s;
}

std::string Known(const std::vector<FormatInfo>& formats) {
  std::string list;
  for (const FormatInfo& f : formats) list += (list.empty() ? "" : ", ") + f.name;
  return list;
}

}  // namespace

const std::vector<FormatInfo>& Importers() {
  static const std::vector<FormatInfo> formats = {
      {"kitti-radar", "View-of-Delft's KITTI radar layout (image_2, velodyne, calib)"},
      {"pjlab-ars408", "PJLab SensorsCalibration's radar2camera sample (ARS408 object list)"},
      {"nuscenes", "a nuScenes table set: keyframe camera images and radar sweeps"},
      {"aimotive", "an aiMotive sequence: camera images and radar target lists"}};
  return formats;
}

const std::vector<FormatInfo>& Exporters() {
  static const std::vector<FormatInfo> formats = {
      {"kitti-radar", "View-of-Delft's KITTI radar layout"},
      {"nuscenes", "a nuScenes table set the devkit opens"},
      {"openlabel", "ASAM OpenLABEL 1.0 per frame, laid out as the TUM Traffic dataset"},
      {"openlabel-tumtraf", "the OpenLABEL variant TUMTraf's dev-kit loads"}};
  return formats;
}

const std::vector<FormatInfo>& ExtrinsicForms() {
  static const std::vector<FormatInfo> formats = [] {
    std::vector<FormatInfo> f;
    const char* what[] = {"radcam's YAML (T_camera_radar, 4 rows)", "OpenCV FileStorage R, T",
                          "a KITTI calib file (P2, R0_rect, Tr_velo_to_cam)",
                          "a ROS geometry_msgs/TransformStamped"};
    for (const auto& [format, name] : EnumNames(ExtrinsicFormat{})) {
      f.push_back({std::string(name), what[static_cast<int>(format)]});
    }
    return f;
  }();
  return formats;
}

std::vector<std::string> Names(const std::vector<FormatInfo>& formats) {
  std::vector<std::string> names;
  for (const FormatInfo& f : formats) names.push_back(f.name);
  return names;
}

namespace {

ImportSummary ImportAll(const std::string& format, const std::string& src, const std::string& out,
                        const ImportRequest& r) {
  if (format == "pjlab-ars408") return ImportPjlab(src, out, r.command);
  if (format == "kitti-radar") return ImportKitti(src, out, r.command);
  if (format == "aimotive") {
    AimotiveOptions o = r.aimotive;
    if (!r.camera.empty()) o.camera = r.camera;
    if (!r.radar.empty()) o.radar = r.radar;
    return ImportAimotive(src, out, o, r.command);
  }
  if (format == "nuscenes") {
    NuscenesOptions o = r.nuscenes;
    if (!r.camera.empty()) o.camera = r.camera;
    if (!r.radar.empty()) o.radar = r.radar;
    return ImportNuscenes(src, out, o, r.command);
  }
  throw Error("import: unknown format '" + format + "' (known: " + Known(Importers()) + ")");
}

}  // namespace

void CheckFrameRange(const ImportRequest& r) {
  const bool part = r.first_frame != 0 || r.last_frame != 0;
  if (part && (r.first_frame < 1 || r.last_frame < r.first_frame)) {
    throw Error("import --frames " + std::to_string(r.first_frame) + "-" +
                std::to_string(r.last_frame) +
                ": expected FIRST-LAST with 1 <= FIRST <= LAST (the dataset's order, from 1)");
  }
}

ImportSummary Import(const std::string& format, const std::string& src, const std::string& out,
                     const ImportRequest& r) {
  CheckFrameRange(r);
  const ImportSummary all = ImportAll(format, src, out, r);
  return r.first_frame != 0 ? KeepFrames(out, r.first_frame, r.last_frame, all) : all;
}

ExportSummary Export(const std::string& format, const Dataset& dataset, const std::string& out,
                     const ExportRequest& r) {
  if (format == "kitti-radar") return ExportKittiRadar(dataset, out);
  if (format == "nuscenes") return ExportNuscenes(dataset, out, r.nuscenes);
  if (format == "openlabel" || format == "openlabel-tumtraf") {
    return ExportOpenlabel(dataset, out,
                           {"station_camera", "station_radar", format == "openlabel-tumtraf"});
  }
  throw Error("export: unknown format '" + format + "' (known: " + Known(Exporters()) + ")");
}

}  // namespace radcam
