// radcam dataset -> nuScenes table set (docs/export.md): the tables the devkit's NuScenes class
// opens, field by field as docs/schema_nuscenes.md gives them, the camera images as JPEG and the
// radar sweeps as PCD v0.7 in RadarPointCloud's 18-field layout. A static station is the "ego
// vehicle": its pose is the identity, so radcam's world frame is nuScenes' global frame and the
// sensors' calibrated_sensor poses are their poses in the world.

#include <cmath>
#include <cstdio>
#include <cstring>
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

// splitmix64's finaliser: FNV-1a alone leaves names that differ in their last characters with
// tokens that share their first digits.
std::uint64_t Mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

// A nuScenes token (32 hex digits), the same for the same name in every export.
std::string Token(const std::string& name) {
  char hex[40];
  std::snprintf(hex, sizeof(hex), "%016llx%016llx",
                static_cast<unsigned long long>(Mix(HashText("radcam/" + name))),
                static_cast<unsigned long long>(Mix(HashText(name + "/radcam"))));
  return hex;
}

json Translation(const Eigen::Isometry3d& T) {
  return {T.translation().x(), T.translation().y(), T.translation().z()};
}
json Rotation(const Eigen::Quaterniond& q) { return {q.w(), q.x(), q.y(), q.z()}; }
json Rotation(const Eigen::Isometry3d& T) { return Rotation(Eigen::Quaterniond(T.linear())); }

// Microseconds, as nuScenes' timestamps: radcam's frame time from the start of its simulation
// (a stand-in for Unix time; see docs/export.md).
std::int64_t Microseconds(double time_s) { return std::llround(time_s * 1e6); }

const char* CategoryName(VehicleClass c) {
  switch (c) {
    case VehicleClass::kCar:
    case VehicleClass::kVan:
      return "vehicle.car";
    case VehicleClass::kTruck:
    case VehicleClass::kTruckTrailer:
      return "vehicle.truck";
    case VehicleClass::kBus:
      break;
  }
  return "vehicle.bus.rigid";
}

// The devkit's category, attribute and visibility tables for what radcam's vehicles can be;
// indices and descriptions as nuScenes v1.0 (with lidarseg) has them.
void WriteVocabulary(json* category, json* attribute, json* visibility) {
  const struct {
    const char* name;
    int index;
    const char* description;
  } categories[] = {
      {"vehicle.bus.rigid", 16, "Rigid bus"},
      {"vehicle.car", 17,
       "Vehicle designed primarily for personal use, e.g. sedans, hatch-backs, wagons, vans, "
       "mini-vans, SUVs and jeeps."},
      {"vehicle.truck", 23,
       "Vehicles primarily designed to haul cargo including pick-ups, lorrys, trucks and "
       "semi-tractors. Trailers hauled after a semi-tractor should be labeled as vehicle.trailer"},
  };
  for (const auto& c : categories)
    category->push_back({{"token", Token(std::string("category/") + c.name)},
                         {"name", c.name},
                         {"description", c.description},
                         {"index", c.index}});
  for (const char* a : {"vehicle.moving", "vehicle.stopped"}) {
    attribute->push_back(
        {{"token", Token(std::string("attribute/") + a)},
         {"name", a},
         {"description", std::string(a) == "vehicle.moving"
                             ? "Vehicle is moving."
                             : "Vehicle, with a driver/rider in/on it, is "
                               "currently stationary but has an intent to move."}});
  }
  // nuScenes' own visibility tokens are "1" .. "4".
  const char* levels[][2] = {{"v0-40", "visibility of whole object is between 0 and 40%"},
                             {"v40-60", "visibility of whole object is between 40 and 60%"},
                             {"v60-80", "visibility of whole object is between 60 and 80%"},
                             {"v80-100", "visibility of whole object is between 80 and 100%"}};
  for (int i = 0; i < 4; ++i)
    visibility->push_back(
        {{"token", std::to_string(i + 1)}, {"level", levels[i][0]}, {"description", levels[i][1]}});
}

// RadarPointCloud's PCD: 18 packed fields per point, native (little-endian) order. An empty
// sweep is one point of NaNs, the devkit's convention; zero padding follows the points, as in
// nuScenes' own files (the devkit's reader wants bytes beyond the last field).
std::string RadarPcd(const std::vector<RadarRecord>& radar, bool* unmeasured) {
  std::string data;
  auto put = [&](auto v) { data.append(reinterpret_cast<const char*>(&v), sizeof(v)); };
  auto finite = [&](double v) {
    if (std::isfinite(v)) return static_cast<float>(v);
    *unmeasured = true;
    return 0.0f;
  };
  const std::size_t points = std::max<std::size_t>(1, radar.size());
  for (std::size_t i = 0; i < points; ++i) {
    if (radar.empty()) {
      const float nan = std::nanf("");
      for (int k = 0; k < 3; ++k) put(nan);
      put(std::int8_t{0}), put(std::int16_t{0});
      for (int k = 0; k < 5; ++k) put(nan);
      for (int k = 0; k < 8; ++k) put(std::int8_t{0});
      break;
    }
    const RadarRecord& r = radar[i];
    // Velocity: the measured components, else the radial velocity along the line of sight
    // (ARS408 clusters report vx, vy in the sensor frame; radcam's model measures v_r).
    const Eigen::Vector3d los = r.position_m.normalized();
    const bool has_xy = std::isfinite(r.vx_mps) && std::isfinite(r.vy_mps);
    const float vx = has_xy ? static_cast<float>(r.vx_mps) : finite(r.vr_mps * los.x());
    const float vy = has_xy ? static_cast<float>(r.vy_mps) : finite(r.vr_mps * los.y());
    const bool moving = std::hypot(vx, vy) > 0.5;
    put(static_cast<float>(r.position_m.x()));
    put(static_cast<float>(r.position_m.y()));
    put(static_cast<float>(r.position_m.z()));
    // dyn_prop: the radar's own, else moving / stationary from the velocity
    put(static_cast<std::int8_t>(std::isfinite(r.dyn_prop) ? r.dyn_prop : moving ? 0 : 1));
    put(static_cast<std::int16_t>(i));         // id
    put(finite(r.rcs_dbsm));                   // rcs
    put(vx), put(vy), put(vx), put(vy);        // vx, vy, vx_comp, vy_comp: a static sensor
    put(std::int8_t{1});                       // is_quality_valid
    put(std::int8_t{3});                       // ambig_state: unambiguous
    put(std::int8_t{0}), put(std::int8_t{0});  // x_rms, y_rms: not carried
    put(std::int8_t{0});                       // invalid_state: valid
    put(std::int8_t{1});                       // pdh0: < 25 % false-alarm probability
    put(std::int8_t{0}), put(std::int8_t{0});  // vx_rms, vy_rms: not carried
  }
  const std::size_t row = data.size() / points;
  data.append(row, '\0');
  char header[512];
  std::snprintf(header, sizeof(header),
                "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n"
                "FIELDS x y z dyn_prop id rcs vx vy vx_comp vy_comp is_quality_valid ambig_state "
                "x_rms y_rms invalid_state pdh0 vx_rms vy_rms\n"
                "SIZE 4 4 4 1 2 4 4 4 4 4 1 1 1 1 1 1 1 1\n"
                "TYPE F F F I I F F F F F I I I I I I I I\n"
                "COUNT 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1\n"
                "WIDTH %zu\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS %zu\nDATA binary\n",
                points, points);
  return header + data;
}

// The tables, filled frame by frame.
struct Tables {
  json category = json::array(), attribute = json::array(), visibility = json::array(),
       instance = json::array(), sensor = json::array(), calibrated_sensor = json::array(),
       ego_pose = json::array(), log = json::array(), scene = json::array(), sample = json::array(),
       sample_data = json::array(), sample_annotation = json::array(), map = json::array();
};

// Links record i of `table` to its neighbours of the same chain (prev/next tokens).
void Chain(json& table, const std::vector<std::size_t>& records) {
  for (std::size_t k = 0; k < records.size(); ++k) {
    json& r = table[records[k]];
    r["prev"] = k > 0 ? table[records[k - 1]]["token"] : json("");
    r["next"] = k + 1 < records.size() ? table[records[k + 1]]["token"] : json("");
  }
}

struct SceneState {
  std::string token, name;
  std::vector<std::size_t> samples, camera_data, radar_data;
  std::map<std::uint32_t, std::vector<std::size_t>> annotations;  // vehicle id -> records
};

class NuscenesWriter {
 public:
  NuscenesWriter(const Dataset& d, const fs::path& tmp, const NuscenesExportOptions& o)
      : d_(d), tmp_(tmp), o_(o) {}

  ExportSummary Write() {
    for (const std::string& channel : {o_.camera, o_.radar})
      fs::create_directories(tmp_ / "samples" / channel);
    fs::create_directories(tmp_ / "maps");
    fs::create_directories(tmp_ / o_.version);
    WriteVocabulary(&t_.category, &t_.attribute, &t_.visibility);
    t_.sensor.push_back(
        {{"token", Token("sensor/" + o_.camera)}, {"channel", o_.camera}, {"modality", "camera"}});
    t_.sensor.push_back(
        {{"token", Token("sensor/" + o_.radar)}, {"channel", o_.radar}, {"modality", "radar"}});
    for (const FrameEntry& f : d_.frames()) AddFrame(f);
    FinishScenes();
    WriteTables();
    return summary_;
  }

 private:
  // One scene (and log) per episode of a synthetic dataset; a recorded one is one scene.
  SceneState& SceneOf(const RigRecord& rig) {
    char name[32];
    if (rig.episode >= 0)
      std::snprintf(name, sizeof(name), "radcam-e%04d", rig.episode);
    else
      std::snprintf(name, sizeof(name), "radcam-recorded");
    auto [it, added] = scenes_.try_emplace(name);
    if (added) {
      it->second.token = Token(std::string("scene/") + name);
      it->second.name = name;
      order_.push_back(name);
    }
    return it->second;
  }

  // calibrated_sensor records of a rig: the camera at T_world_camera, the radar at
  // T_world_camera T_camera_radar (so that the devkit's chain gives T_camera_radar back exactly).
  void AddRig(const RigRecord& rig) {
    if (!rigs_.insert(rig.id).second) return;
    const Eigen::Isometry3d T_world_camera = ToRigidTransform(rig.T_world_camera, "T_world_camera");
    const Eigen::Isometry3d T_world_radar =
        T_world_camera * ToRigidTransform(rig.T_camera_radar, "T_camera_radar");
    const CameraRecord& c = rig.camera;
    t_.calibrated_sensor.push_back(
        {{"token", Token("calibrated_sensor/camera/" + std::to_string(rig.id))},
         {"sensor_token", Token("sensor/" + o_.camera)},
         {"translation", Translation(T_world_camera)},
         {"rotation", Rotation(T_world_camera)},
         {"camera_intrinsic",
          {{c.fx_px, 0.0, c.cx_px}, {0.0, c.fy_px, c.cy_px}, {0.0, 0.0, 1.0}}}});
    t_.calibrated_sensor.push_back(
        {{"token", Token("calibrated_sensor/radar/" + std::to_string(rig.id))},
         {"sensor_token", Token("sensor/" + o_.radar)},
         {"translation", Translation(T_world_radar)},
         {"rotation", Rotation(T_world_radar)},
         {"camera_intrinsic", json::array()}});
  }

  // sample_data + its ego_pose (the identity: the station does not move).
  std::size_t AddSampleData(const std::string& kind, const FrameEntry& f, const std::string& file,
                            int width, int height, const RigRecord& rig) {
    const std::string token = Token("sample_data/" + kind + "/" + f.id);
    const std::int64_t t = Microseconds(f.time_s);
    t_.ego_pose.push_back({{"token", Token("ego_pose/" + kind + "/" + f.id)},
                           {"timestamp", t},
                           {"rotation", {1.0, 0.0, 0.0, 0.0}},
                           {"translation", {0.0, 0.0, 0.0}}});
    t_.sample_data.push_back({{"token", token},
                              {"sample_token", Token("sample/" + f.id)},
                              {"ego_pose_token", Token("ego_pose/" + kind + "/" + f.id)},
                              {"calibrated_sensor_token",
                               Token("calibrated_sensor/" + kind + "/" + std::to_string(rig.id))},
                              {"timestamp", t},
                              {"fileformat", fs::path(file).extension().string().substr(1)},
                              {"is_key_frame", true},
                              {"height", height},
                              {"width", width},
                              {"filename", file},
                              {"prev", ""},
                              {"next", ""}});
    return t_.sample_data.size() - 1;
  }

  void AddFrame(const FrameEntry& f) {
    const RigRecord& rig = d_.rig(f.rig_id);
    AddRig(rig);
    SceneState& scene = SceneOf(rig);
    const std::string stem = scene.name + "__%s__" + std::to_string(Microseconds(f.time_s));
    char cam_name[160], radar_name[160];
    std::snprintf(cam_name, sizeof(cam_name), stem.c_str(), o_.camera.c_str());
    std::snprintf(radar_name, sizeof(radar_name), stem.c_str(), o_.radar.c_str());
    const std::string cam_file = "samples/" + o_.camera + "/" + cam_name + ".jpg";
    const std::string radar_file = "samples/" + o_.radar + "/" + radar_name + ".pcd";

    cv::Mat image = d_.ReadImage(f);
    const CameraModel camera = rig.camera.Model();
    if (!camera.distortion.IsZero()) {
      image = UndistortToSameK(image, camera);
      notes_.insert(
          "cameras with distortion: images undistorted to the same K (nuScenes images are "
          "undistorted; camera_intrinsic has no distortion terms)");
    }
    std::vector<uchar> jpg;
    cv::imencode(".jpg", image, jpg, {cv::IMWRITE_JPEG_QUALITY, o_.jpeg_quality});
    WriteFileAtomically((tmp_ / cam_file).string(), std::string(jpg.begin(), jpg.end()));

    const std::vector<RadarRecord> radar = d_.ReadRadar(f);
    bool unmeasured = false;
    WriteFileAtomically((tmp_ / radar_file).string(), RadarPcd(radar, &unmeasured));
    if (unmeasured) notes_.insert("unmeasured RCS or radial velocity written as 0");
    if (radar.empty()) notes_.insert("sweeps without detections written as one NaN point");
    summary_.detections += radar.size();

    const std::string sample = Token("sample/" + f.id);
    t_.sample.push_back({{"token", sample},
                         {"timestamp", Microseconds(f.time_s)},
                         {"prev", ""},
                         {"next", ""},
                         {"scene_token", scene.token}});
    scene.samples.push_back(t_.sample.size() - 1);
    scene.camera_data.push_back(AddSampleData("camera", f, cam_file, image.cols, image.rows, rig));
    scene.radar_data.push_back(AddSampleData("radar", f, radar_file, 0, 0, rig));
    if (!f.truth.empty() && d_.info().source == DatasetSource::kSynthetic)
      AddAnnotations(f, sample, &scene);
    ++summary_.frames;
  }

  // A box per vehicle that the camera sees or the radar hits, in the global (world) frame.
  void AddAnnotations(const FrameEntry& f, const std::string& sample, SceneState* scene) {
    const FrameTruth truth = d_.ReadTruth(f);
    std::map<std::uint32_t, int> hits;
    for (std::uint32_t v : truth.detection_vehicle) {
      if (v) ++hits[v];
    }
    for (const TruthVehicle& v : truth.vehicles) {
      const int radar_points = hits.count(v.id) ? hits[v.id] : 0;
      if (v.box_u0 < 0 && radar_points == 0) continue;
      const std::string instance = Token(scene->name + "/instance/" + std::to_string(v.id));
      instances_[instance] = CategoryName(v.vehicle_class);
      const double yaw = v.heading_deg * M_PI / 180;
      const int level = v.visible_fraction >= 0.8   ? 4
                        : v.visible_fraction >= 0.6 ? 3
                        : v.visible_fraction >= 0.4 ? 2
                                                    : 1;
      t_.sample_annotation.push_back(
          {{"token", Token("sample_annotation/" + f.id + "/" + std::to_string(v.id))},
           {"sample_token", sample},
           {"instance_token", instance},
           {"visibility_token", std::to_string(level)},
           {"attribute_tokens",
            {Token(v.speed_mps > 0.5 ? "attribute/vehicle.moving" : "attribute/vehicle.stopped")}},
           {"translation", {v.centre_m.x(), v.centre_m.y(), v.centre_m.z() + v.height_m / 2}},
           {"size", {v.width_m, v.length_m, v.height_m}},
           {"rotation",
            Rotation(Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())))},
           {"prev", ""},
           {"next", ""},
           {"num_lidar_pts", 0},
           {"num_radar_pts", radar_points}});
      scene->annotations[v.id].push_back(t_.sample_annotation.size() - 1);
      ++summary_.objects;
    }
  }

  void FinishScenes() {
    for (const std::string& name : order_) {
      SceneState& s = scenes_.at(name);
      Chain(t_.sample, s.samples);
      Chain(t_.sample_data, s.camera_data);
      Chain(t_.sample_data, s.radar_data);
      const std::string log = Token("log/" + name);
      t_.log.push_back({{"token", log},
                        {"logfile", name},
                        {"vehicle", "radcam-station"},
                        {"date_captured", "2026-01-01"},
                        {"location", d_.info().name.empty() ? "radcam" : d_.info().name}});
      t_.scene.push_back({{"token", s.token},
                          {"log_token", log},
                          {"nbr_samples", s.samples.size()},
                          {"first_sample_token", t_.sample[s.samples.front()]["token"]},
                          {"last_sample_token", t_.sample[s.samples.back()]["token"]},
                          {"name", name},
                          {"description", "radcam " + d_.info().description}});
      for (auto& [id, records] : s.annotations) {
        Chain(t_.sample_annotation, records);
        const std::string instance = t_.sample_annotation[records.front()]["instance_token"];
        t_.instance.push_back(
            {{"token", instance},
             {"category_token", Token(std::string("category/") + instances_.at(instance))},
             {"nbr_annotations", records.size()},
             {"first_annotation_token", t_.sample_annotation[records.front()]["token"]},
             {"last_annotation_token", t_.sample_annotation[records.back()]["token"]}});
      }
    }
    // The devkit opens every map's mask file and links every log to a map.
    json logs = json::array();
    for (const auto& l : t_.log) logs.push_back(l["token"]);
    t_.map.push_back({{"token", Token("map/blank")},
                      {"log_tokens", logs},
                      {"category", "semantic_prior"},
                      {"filename", "maps/blank-8x8.png"}});
    std::vector<uchar> png;
    cv::imencode(".png", cv::Mat::zeros(8, 8, CV_8UC1), png);
    WriteFileAtomically((tmp_ / "maps" / "blank-8x8.png").string(),
                        std::string(png.begin(), png.end()));
  }

  void WriteTables() {
    const std::pair<const char*, const json*> tables[] = {
        {"category", &t_.category},
        {"attribute", &t_.attribute},
        {"visibility", &t_.visibility},
        {"instance", &t_.instance},
        {"sensor", &t_.sensor},
        {"calibrated_sensor", &t_.calibrated_sensor},
        {"ego_pose", &t_.ego_pose},
        {"log", &t_.log},
        {"scene", &t_.scene},
        {"sample", &t_.sample},
        {"sample_data", &t_.sample_data},
        {"sample_annotation", &t_.sample_annotation},
        {"map", &t_.map}};
    for (const auto& [name, table] : tables) {
      WriteFileAtomically((tmp_ / o_.version / (std::string(name) + ".json")).string(),
                          table->dump(1) + "\n");
    }
    summary_.notes.assign(notes_.begin(), notes_.end());
  }

  const Dataset& d_;
  fs::path tmp_;
  NuscenesExportOptions o_;
  Tables t_;
  std::map<std::string, SceneState> scenes_;
  std::vector<std::string> order_;
  std::set<int> rigs_;
  std::map<std::string, std::string> instances_;  // instance token -> category name
  std::set<std::string> notes_;
  ExportSummary summary_;
};

}  // namespace

ExportSummary ExportNuscenes(const Dataset& d, const std::string& out,
                             const NuscenesExportOptions& options) {
  return ExportWhole(out,
                     [&](const fs::path& tmp) { return NuscenesWriter(d, tmp, options).Write(); });
}

}  // namespace radcam
