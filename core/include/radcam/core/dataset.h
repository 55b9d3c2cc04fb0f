#pragma once

// The dataset format shared by synthetic and recorded data (docs/dataset-format.md):
//   DIR/dataset.yaml, DIR/frames.csv, DIR/images/, DIR/radar/ID.csv, DIR/truth/ID.csv

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "radcam/core/camera.h"
#include "radcam/core/config.h"
#include "radcam/core/world_state.h"

namespace radcam {

inline constexpr int kDatasetFormatVersion = 1;
// What `radcam generate` makes of a scenario and seed: bumped whenever the same scenario and seed
// give other data. 2 (December 2026): the named random streams of random.h (1: offsets). 3
// (2026-12-22): with an odd supersampling factor the instance ids come from the colour pass's
// middle samples, not a pass of their own (images and radar unchanged; about 1 % of the ground
// truth's rows move by a pixel at a vehicle's edge: its box or visible fraction). 4 (2026-12-22):
// supersampled images shade the road, the terrain and the sky once per pixel
// (`sampling.ground_per_pixel`, within about a grey level of version 3's; false gives those);
// radar and ground truth unchanged. 5 (2026-12-25): a 2D radar's (zero_z) clutter drawn over its
// field of view is stored flat as its other detections (it kept the reflection plane's z: 6 m
// below a gantry's radar, centimetres on a car's); every other radar and all images unchanged.
inline constexpr int kGeneratorVersion = 5;

enum class DatasetSource { kSynthetic, kRecorded };
const std::vector<std::pair<DatasetSource, std::string_view>>& EnumNames(DatasetSource);

// The camera as its images are stored (a 480x300 dataset carries the rescaled K).
struct CameraRecord {
  int width_px = 0;
  int height_px = 0;
  double fx_px = 0, fy_px = 0, cx_px = 0, cy_px = 0;
  std::vector<double> distortion;  // OpenCV k1 k2 p1 p2 [k3]; empty: none

  static CameraRecord From(const CameraModel& camera);
  // Throws radcam::Error when the record is not a valid camera.
  CameraModel Model() const;

  template <class A>
  void Serialize(A* a) {
    a->Visit("width_px", &width_px);
    a->Visit("height_px", &height_px);
    a->Visit("fx_px", &fx_px);
    a->Visit("fy_px", &fy_px);
    a->Visit("cx_px", &cx_px);
    a->Visit("cy_px", &cy_px);
    a->Visit("distortion", &distortion);
  }
};

// One camera + radar arrangement; every frame names its rig.
struct RigRecord {
  int id = 0;
  CameraRecord camera;
  Eigen::Matrix4d T_camera_radar = Eigen::Matrix4d::Identity();  // ground truth H, metres
  // Synthetic data only: the episode, the sensor poses in the world frame, what the scenario's
  // distributions drew, and the fully resolved scenario.
  int episode = -1;
  Eigen::Matrix4d T_world_camera = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d T_world_radar = Eigen::Matrix4d::Identity();
  std::vector<DrawnValue> drawn;
  std::string scenario_yaml;

  template <class A>
  void Serialize(A* a) {
    a->Required("id");
    a->Visit("id", &id);
    a->Required("camera");
    a->Visit("camera", &camera);
    a->Required("T_camera_radar");
    a->Visit("T_camera_radar", &T_camera_radar);
    a->Visit("episode", &episode);
    a->Visit("T_world_camera", &T_world_camera);
    a->Visit("T_world_radar", &T_world_radar);
    a->Visit("drawn", &drawn);
    a->Visit("scenario_yaml", &scenario_yaml);
  }
};

struct DatasetInfo {
  int format_version = kDatasetFormatVersion;
  DatasetSource source = DatasetSource::kRecorded;
  std::string name;
  std::string description;
  std::string generator;      // what made it: "radcam 0.1.0 generate ...", "radcam import ..."
  std::string fingerprint;    // identity of the generating job; a resumed run must match it
  int generator_version = 0;  // synthetic data: kGeneratorVersion of the generator; 0: unknown
  std::uint64_t seed = 0;
  int shard_index = 0;
  int shard_count = 1;
  // A rig that moves (sensors on a vehicle): every frame carries its own extrinsic and camera
  // pose in frames.csv, and reading gives each frame a rig of its own (kFrameRigIdBase + k).
  bool moving_rig = false;
  std::vector<RigRecord> rigs;

  template <class A>
  void Serialize(A* a) {
    a->Required("format_version");
    a->Visit("format_version", &format_version);
    a->Required("source");
    a->Visit("source", &source);
    a->Visit("name", &name);
    a->Visit("description", &description);
    a->Visit("generator", &generator);
    a->Visit("fingerprint", &fingerprint);
    a->Visit("generator_version", &generator_version);
    a->Visit("seed", &seed);
    a->Visit("shard_index", &shard_index);
    a->Visit("shard_count", &shard_count);
    a->Visit("moving_rig", &moving_rig);
    a->Required("rigs");
    a->Visit("rigs", &rigs);
  }
};

struct FrameEntry {
  std::string id;     // unique in the dataset; names the files
  double time_s = 0;  // capture (or simulation) time
  int rig_id = 0;
  std::string image;  // relative to the dataset folder
  std::string radar;
  std::string truth;   // empty for recorded data
  std::string folder;  // the dataset folder this frame belongs to (filled in on reading)
  // Moving rigs: this frame's radar-to-camera transform (chaining the rig's poses at the radar's
  // and at the camera's time, as nuScenes' sample_data do) and the camera's world pose. Written
  // to frames.csv; on reading they become the frame's own rig and these stay set.
  std::optional<Eigen::Matrix4d> T_camera_radar;
  std::optional<Eigen::Matrix4d> T_world_camera;
};

// The first id of the rigs that reading gives the frames of a moving rig, one each.
inline constexpr int kFrameRigIdBase = 1 << 30;

inline constexpr double kNotMeasured = std::numeric_limits<double>::quiet_NaN();

// One radar detection in the radar frame (x forward, y left, z up).
struct RadarRecord {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  double vx_mps = kNotMeasured;  // NaN: the file has no such column
  double vy_mps = kNotMeasured;
  double rcs_dbsm = kNotMeasured;
  double vr_mps = kNotMeasured;  // radial velocity (range rate), m/s
  // A Continental ARS408's dynamic property of the cluster, as nuScenes stores it (0 moving,
  // 1 stationary, 2 oncoming, 3 stationary candidate, 4 unknown, 5 crossing stationary,
  // 6 crossing moving, 7 stopped); NaN: not reported.
  double dyn_prop = kNotMeasured;
};

struct TruthVehicle {
  std::uint32_t id = 0;
  VehicleClass vehicle_class = VehicleClass::kCar;
  Eigen::Vector3d centre_m = Eigen::Vector3d::Zero();  // world frame, footprint centre
  double heading_deg = 0;
  double length_m = 0, width_m = 0, height_m = 0;
  double speed_mps = 0;
  // Box of the visible pixels in the stored image (u0, v0 inclusive, u1, v1 exclusive), all -1
  // when the vehicle is not visible; visible fraction of its unoccluded silhouette.
  int box_u0 = -1, box_v0 = -1, box_u1 = -1, box_v1 = -1;
  double visible_fraction = 0;
};

struct FrameTruth {
  std::vector<TruthVehicle> vehicles;
  // Per radar detection (same order as the radar file): the vehicle that caused it, 0 clutter.
  std::vector<std::uint32_t> detection_vehicle;
};

// Reads a dataset, or several shard folders as one. Checks on opening that dataset.yaml is valid
// and of this format version, that frames.csv is well formed and that every listed file exists;
// every error names the file and line.
class Dataset {
 public:
  static Dataset Open(const std::string& folder);
  static Dataset Open(const std::vector<std::string>& folders);

  const DatasetInfo& info() const { return info_; }  // rigs of all folders
  const std::vector<FrameEntry>& frames() const { return frames_; }
  const RigRecord& rig(int id) const;

  cv::Mat ReadImage(const FrameEntry& frame) const;  // 8-bit BGR, of the rig's camera size
  std::vector<RadarRecord> ReadRadar(const FrameEntry& frame) const;
  FrameTruth ReadTruth(const FrameEntry& frame) const;

 private:
  DatasetInfo info_;
  std::vector<FrameEntry> frames_;
};

// Writes a dataset so that an interruption at any point leaves it consistent: every file is
// written under a temporary name and renamed, and a frame enters frames.csv only after its
// files exist. Opening an existing folder resumes it, if it was made by the same job.
// dataset.yaml of a folder alone (no frames read). Throws radcam::Error naming the file.
DatasetInfo ReadDatasetInfo(const std::string& folder);

class DatasetWriter {
 public:
  // Throws radcam::Error when the folder holds another job's dataset (fingerprint differs) or
  // cannot be created.
  DatasetWriter(const std::string& folder, const DatasetInfo& info);

  bool HasFrame(const std::string& id) const { return done_.count(id) > 0; }
  std::size_t frame_count() const { return done_.size(); }
  const std::string& folder() const { return folder_; }

  // Adds a rig (or checks that a rig of that id is the same) and rewrites dataset.yaml.
  void PutRig(const RigRecord& rig);

  // Writes images/ID.EXT (EXT png or jpg), radar/ID.csv and, when truth is given, truth/ID.csv,
  // then appends the frame to frames.csv.
  void WriteFrame(const FrameEntry& frame, const cv::Mat& image,
                  const std::vector<RadarRecord>& radar, const FrameTruth* truth,
                  const std::string& image_extension = "png");
  // WriteFrame with the image's file bytes already made by EncodeImage, which touches no
  // writer's state: the encoding of several frames can run on several threads, their writing in
  // order on one.
  void WriteEncodedFrame(const FrameEntry& frame, const std::string& image_bytes,
                         const std::vector<RadarRecord>& radar, const FrameTruth* truth,
                         const std::string& image_extension = "png");
  // Throws radcam::Error naming `where` when the image cannot be encoded as the extension says.
  static std::string EncodeImage(const cv::Mat& image, const std::string& image_extension,
                                 const std::string& where);

 private:
  void WriteInfo();
  std::string folder_;
  DatasetInfo info_;
  std::set<std::string> done_;
};

// The bytes of the radar and truth files, for writers that encode off the main thread.
std::string RadarCsv(const std::vector<RadarRecord>& radar);
std::string TruthCsv(const FrameTruth& truth);

}  // namespace radcam
