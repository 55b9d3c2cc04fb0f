#include "radcam/formats/registry.h"

#include "radcam/core/error.h"
#include "radcam/formats/extrinsic_file.h"

namespace radcam {
namespace {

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

ImportSummary Import(const std::string& format, const std::string& src, const std::string& out,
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
