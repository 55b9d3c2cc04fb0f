// radcam dataset -> ASAM OpenLABEL 1.0 JSON per frame, as the TUM Traffic (TUMTraf / A9) dataset
// writes its labels and its dev-kit reads them (docs/export.md): coordinate systems with the true
// extrinsic, a camera and a radar stream, and per frame the objects as 3D cuboids in the radar
// frame with their 2D boxes in the image.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "export_internal.h"
#include "radcam/core/csv.h"
#include "radcam/core/error.h"
#include "radcam/core/format.h"
#include "radcam/core/rigid.h"
#include "radcam/formats/export.h"

namespace radcam {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Row-major, flat: OpenLABEL's matrix4x4.
json Matrix4x4(const Eigen::Isometry3d& T) {
  json m = json::array();
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) m.push_back(T.matrix()(r, c));
  }
  return m;
}

// A UUID (version-4 layout) derived from a name, so that the same vehicle of the same episode has
// the same object key in every frame: TUMTraf's object keys are its track ids.
std::string Uuid(const std::string& name) {
  std::uint64_t a = HashText("radcam/" + name), b = HashText(name + "/radcam");
  a = (a & 0xffffffffffff0fffull) | 0x0000000000004000ull;  // version 4
  b = (b & 0x3fffffffffffffffull) | 0x8000000000000000ull;  // RFC 4122 variant
  char text[40];
  std::snprintf(
      text, sizeof(text), "%08llx-%04llx-%04llx-%04llx-%012llx",
      static_cast<unsigned long long>(a >> 32), static_cast<unsigned long long>((a >> 16) & 0xffff),
      static_cast<unsigned long long>(a & 0xffff), static_cast<unsigned long long>(b >> 48),
      static_cast<unsigned long long>(b & 0xffffffffffffull));
  return text;
}

const char* TumtrafType(VehicleClass c) {
  switch (c) {
    case VehicleClass::kCar:
      return "CAR";
    case VehicleClass::kVan:
      return "VAN";
    case VehicleClass::kTruck:
    case VehicleClass::kTruckTrailer:
      return "TRUCK";
    case VehicleClass::kBus:
      break;
  }
  return "BUS";
}

const char* OcclusionLevel(double visible_fraction) {
  return visible_fraction >= 0.8   ? "NOT_OCCLUDED"
         : visible_fraction >= 0.4 ? "PARTIALLY_OCCLUDED"
                                   : "MOSTLY_OCCLUDED";
}

// The detections as an ASCII PCD v0.7 (x, y, z in the radar frame, metres; RCS, dBsm; radial
// velocity, m/s; unmeasured values are nan), which PCL and Open3D read.
std::string RadarPcd(const std::vector<RadarRecord>& radar) {
  char header[400];
  std::snprintf(header, sizeof(header),
                "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n"
                "FIELDS x y z rcs v_r\nSIZE 4 4 4 4 4\nTYPE F F F F F\nCOUNT 1 1 1 1 1\n"
                "WIDTH %zu\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS %zu\nDATA ascii\n",
                radar.size(), radar.size());
  std::string text = header;
  for (const RadarRecord& r : radar) {
    char line[160];
    std::snprintf(line, sizeof(line), "%.4f %.4f %.4f %.2f %.3f\n", r.position_m.x(),
                  r.position_m.y(), r.position_m.z(), r.rcs_dbsm, r.vr_mps);
    text += line;
  }
  return text;
}

class OpenlabelWriter {
 public:
  OpenlabelWriter(const Dataset& d, const fs::path& tmp, const OpenlabelExportOptions& o)
      : d_(d), tmp_(tmp), o_(o) {}

  ExportSummary Write() {
    std::string index = "frame_id,label_file\n";
    for (std::size_t i = 0; i < d_.frames().size(); ++i) {
      const FrameEntry& f = d_.frames()[i];
      index += f.id + "," + WriteFrame(f, i) + "\n";
    }
    WriteFileAtomically((tmp_ / "index.csv").string(), index);
    summary_.notes.assign(notes_.begin(), notes_.end());
    return summary_;
  }

 private:
  // One folder per episode, as TUMTraf has one per sequence (the frames of two episodes may
  // share their simulation times, and so TUMTraf's file names).
  std::string Sequence(const RigRecord& rig) {
    char name[32];
    if (rig.episode >= 0)
      std::snprintf(name, sizeof(name), "radcam_e%04d", rig.episode);
    else
      std::snprintf(name, sizeof(name), "radcam_recorded");
    if (sequences_.insert(name).second) {
      fs::create_directories(tmp_ / name / "images" / o_.camera);
      fs::create_directories(tmp_ / name / "point_clouds" / o_.radar);
      fs::create_directories(tmp_ / name / "labels" / o_.radar);
    }
    return name;
  }

  // TUMTraf's file stem: SECONDS_NANOSECONDS_SENSOR (radcam's simulation time).
  std::string Stem(const FrameEntry& f, const std::string& sensor) const {
    const long long ns = std::llround(f.time_s * 1e9);
    char text[64];
    std::snprintf(text, sizeof(text), "%lld_%09lld_", ns / 1000000000, ns % 1000000000);
    return text + sensor;
  }

  // The tree world -> radar -> camera. The radar's pose_wrt_parent maps radar coordinates into
  // the world (OpenLABEL's X_parent = M X_child); the camera's, as TUMTraf writes its cameras
  // under the lidar, is the sensor-to-camera extrinsic T_camera_radar (X_camera = M X_radar).
  json CoordinateSystems(const RigRecord& rig) const {
    const Eigen::Isometry3d T_world_camera = ToRigidTransform(rig.T_world_camera, "T_world_camera");
    const Eigen::Isometry3d T_camera_radar = ToRigidTransform(rig.T_camera_radar, "T_camera_radar");
    return {{"world", {{"type", "scene_cs"}, {"parent", ""}, {"children", {o_.radar}}}},
            {o_.radar,
             {{"type", "sensor_cs"},
              {"parent", "world"},
              {"children", {o_.camera}},
              {"pose_wrt_parent", {{"matrix4x4", Matrix4x4(T_world_camera * T_camera_radar)}}}}},
            {o_.camera,
             {{"type", "sensor_cs"},
              {"parent", o_.radar},
              {"children", json::array()},
              {"pose_wrt_parent", {{"matrix4x4", Matrix4x4(T_camera_radar)}}}}}};
  }

  json Streams(const RigRecord& rig) const {
    const CameraRecord& c = rig.camera;
    json pinhole = {
        {"width_px", c.width_px},
        {"height_px", c.height_px},
        {"camera_matrix_3x4",
         {{c.fx_px, 0.0, c.cx_px, 0.0}, {0.0, c.fy_px, c.cy_px, 0.0}, {0.0, 0.0, 1.0, 0.0}}}};
    if (!c.distortion.empty()) pinhole["distortion_coeffs"] = c.distortion;  // OpenCV's order
    return {
        {o_.camera,
         {{"description", "radcam camera (OSMesa renderer)"},
          {"uri", ""},
          {"type", "camera"},
          {"stream_properties", {{"intrinsics_pinhole", pinhole}}}}},
        {o_.radar,
         {{"description", "radcam statistical traffic radar"}, {"uri", ""}, {"type", "radar"}}}};
  }

  // One cuboid (radar frame, centre, l along the heading) and 2D box per vehicle the camera sees
  // or the radar hits; `objects` also gets the object's name and type (OpenLABEL's object list).
  json Objects(const FrameEntry& f, const RigRecord& rig, json* all_objects) {
    json objects = json::object();
    if (f.truth.empty() || d_.info().source != DatasetSource::kSynthetic) return objects;
    const FrameTruth truth = d_.ReadTruth(f);
    std::map<std::uint32_t, int> hits;
    for (std::uint32_t v : truth.detection_vehicle) {
      if (v) ++hits[v];
    }
    const Eigen::Isometry3d T_radar_world =
        (ToRigidTransform(rig.T_world_camera, "T_world_camera") *
         ToRigidTransform(rig.T_camera_radar, "T_camera_radar"))
            .inverse();
    for (const TruthVehicle& v : truth.vehicles) {
      const int points = hits.count(v.id) ? hits[v.id] : 0;
      if (v.box_u0 < 0 && points == 0) continue;
      const std::string uuid = Uuid("e" + std::to_string(rig.episode) + "/" + std::to_string(v.id));
      const std::string type = TumtrafType(v.vehicle_class);
      const std::string name = type + "_" + uuid.substr(0, 8);
      const Eigen::Vector3d centre =
          T_radar_world * (v.centre_m + Eigen::Vector3d(0, 0, v.height_m / 2));
      const Eigen::Quaterniond q(
          T_radar_world.linear() *
          Eigen::AngleAxisd(v.heading_deg * M_PI / 180, Eigen::Vector3d::UnitZ()));
      json num = {{{"name", "num_points"}, {"val", points}},
                  {{"name", "speed"}, {"val", v.speed_mps}}};
      if (v.vehicle_class == VehicleClass::kTruckTrailer)
        num.push_back({{"name", "number_of_trailers"}, {"val", 1}});
      json bbox = json::array();
      if (v.box_u0 >= 0) {
        const int w = v.box_u1 - v.box_u0, h = v.box_v1 - v.box_v0;
        bbox.push_back({{"name", "full_bbox"},
                        {"val", {v.box_u0 + w / 2.0, v.box_v0 + h / 2.0, w, h}},
                        {"attributes", {{"text", {{{"name", "sensor_id"}, {"val", o_.camera}}}}}}});
      }
      const json cuboid = {
          {"name", "shape3D"},
          {"val",
           {centre.x(), centre.y(), centre.z(), q.x(), q.y(), q.z(), q.w(), v.length_m, v.width_m,
            v.height_m}},
          {"coordinate_system", o_.radar},
          {"attributes",
           {{"text",
             {{{"name", "occlusion_level"}, {"val", OcclusionLevel(v.visible_fraction)}},
              {{"name", "sensor_id"}, {"val", o_.radar}}}},
            {"num", num},
            {"boolean", json::array()},
            {"vec", json::array()}}}};
      // The schema's object data hold lists of cuboids and no name or type (those are the
      // object's, in openlabel.objects); TUMTraf's dev-kit reads one cuboid object and the name
      // and type beside it.
      if (o_.tumtraf_devkit_variant) {
        objects[uuid] = {
            {"object_data", {{"name", name}, {"type", type}, {"cuboid", cuboid}, {"bbox", bbox}}}};
      } else {
        objects[uuid] = {{"object_data", {{"cuboid", json::array({cuboid})}, {"bbox", bbox}}}};
      }
      (*all_objects)[uuid] = {{"name", name}, {"type", type}};
      ++summary_.objects;
    }
    return objects;
  }

  // Writes the frame's image, radar PCD and label file; returns the label file (relative).
  std::string WriteFrame(const FrameEntry& f, std::size_t index) {
    const RigRecord& rig = d_.rig(f.rig_id);
    const std::string sequence = Sequence(rig);
    const std::string image_file = sequence + "/images/" + o_.camera + "/" + Stem(f, o_.camera) +
                                   fs::path(f.image).extension().string();
    fs::copy_file(fs::path(f.folder) / f.image, tmp_ / image_file);
    const std::vector<RadarRecord> radar = d_.ReadRadar(f);
    const std::string pcd_file =
        sequence + "/point_clouds/" + o_.radar + "/" + Stem(f, o_.radar) + ".pcd";
    WriteFileAtomically((tmp_ / pcd_file).string(), RadarPcd(radar));
    summary_.detections += radar.size();

    json all_objects = json::object();
    json frame = {{"frame_properties",
                   {{"timestamp", f.time_s},
                    {"image_file_names", {fs::path(image_file).filename().string()}},
                    {"point_cloud_file_names", {fs::path(pcd_file).filename().string()}},
                    {"radcam_frame_id", f.id},
                    {"transforms",
                     {{o_.radar + "_to_" + o_.camera,
                       {{"src", o_.radar},
                        {"dst", o_.camera},
                        {"transform_src_to_dst",
                         {{"matrix4x4", Matrix4x4(ToRigidTransform(rig.T_camera_radar,
                                                                   "T_camera_radar"))}}}}}}}}},
                  {"objects", Objects(f, rig, &all_objects)}};
    const json doc = {{"openlabel",
                       {{"metadata",
                         {{"schema_version", "1.0.0"},
                          {"annotator", "radcam (ground truth of the simulation)"},
                          {"comment", d_.info().generator}}},
                        {"coordinate_systems", CoordinateSystems(rig)},
                        {"streams", Streams(rig)},
                        {"objects", all_objects},
                        {"frames", {{std::to_string(index), frame}}}}}};
    const std::string label_file =
        sequence + "/labels/" + o_.radar + "/" + Stem(f, o_.radar) + ".json";
    WriteFileAtomically((tmp_ / label_file).string(), doc.dump(1) + "\n");
    ++summary_.frames;
    return label_file;
  }

  const Dataset& d_;
  fs::path tmp_;
  OpenlabelExportOptions o_;
  std::set<std::string> notes_, sequences_;
  ExportSummary summary_;
};

}  // namespace

ExportSummary ExportOpenlabel(const Dataset& d, const std::string& out,
                              const OpenlabelExportOptions& options) {
  return ExportWhole(out,
                     [&](const fs::path& tmp) { return OpenlabelWriter(d, tmp, options).Write(); });
}

}  // namespace radcam
