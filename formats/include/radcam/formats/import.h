#pragma once

// Recorded radar-camera data into the dataset format (`radcam import`, docs/dataset-format.md):
//   kitti-radar   View-of-Delft style: image_2/ID.jpg|png, velodyne/ID.bin (float32 rows x y z
//                 rcs v_r v_r_compensated time), calib/ID.txt (P2, Tr_velo_to_cam)
//   pjlab-ars408  PJLab SensorsCalibration radar2camera sample: front_radar.csv (object list),
//                 center_camera-intrinsic.json, radar-to-center_camera-extrinsic.json, one image
// Every parser takes the file's bytes and the name to report; every error is a radcam::Error
// naming the file (and line or field) and the value that is wrong.

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "radcam/core/dataset.h"

namespace radcam {

// Calibration files print rotations with few digits, and hand-tuned ones drift further; up to
// this deviation a matrix is accepted (with a note) and made exactly orthonormal.
inline constexpr double kImportRotationTolerance = 1e-2;

struct ImportSummary {
  std::size_t frames = 0;
  std::size_t detections = 0;
  std::size_t rigs = 0;
  std::vector<std::string> notes;  // accepted with a correction (a nearly orthonormal rotation)
};

// One frame's radar detections, not yet written.
using ImportedFrame = std::pair<FrameEntry, std::vector<RadarRecord>>;

// PJLab files. The camera of center_camera-intrinsic.json (checked to be a valid camera), the
// sensor_calib of radar-to-center_camera-extrinsic.json (made orthonormal, *notes says so), and
// the scans of front_radar.csv: detections within 20 ms form one scan, all showing `image_rel`.
CameraRecord ParsePjlabIntrinsic(const std::string& json, const std::string& name);
Eigen::Matrix4d ParsePjlabExtrinsic(const std::string& json, const std::string& name,
                                    std::vector<std::string>* notes);
std::vector<ImportedFrame> ParsePjlabRadar(const std::string& csv, const std::string& name,
                                           const std::string& image_rel);

// KITTI files: calib/ID.txt gives the camera matrix (P2 = K [I | t]) and the radar-to-camera
// extrinsic (Tr_velo_to_cam, moved by t); velodyne/ID.bin holds float32 rows.
struct KittiCalibration {
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  Eigen::Matrix4d T_camera_radar = Eigen::Matrix4d::Identity();
};
KittiCalibration ParseKittiCalibration(const std::string& text, const std::string& name,
                                       std::vector<std::string>* notes);
std::vector<RadarRecord> ParseKittiRadar(const std::string& bytes, const std::string& name);

// nuScenes radar PCD v0.7 (binary, the 18 fields of the devkit's RadarPointCloud). With
// `devkit_filters` the devkit's default filters: invalid_state 0, dyn_prop 0..6, ambig_state 3.
std::vector<RadarRecord> ParseNuscenesRadarPcd(const std::string& bytes, const std::string& name,
                                               bool devkit_filters);

struct NuscenesOptions {
  std::string camera = "CAM_FRONT";
  std::string radar = "RADAR_FRONT";
  std::string scene;                  // a scene name (e.g. "scene-0061"); empty: every scene
  std::string version = "v1.0-mini";  // the table folder: v1.0-mini, v1.0-trainval, ...
  bool devkit_filters = true;
};

// An aiMotive radar file ({"targets": [{azimuth, elevation, range, speed, rcs, ...}]}, radians
// and metres): x, y, z = r cos(el) cos(az), r cos(el) sin(az), r sin(el); rcs, speed carried.
std::vector<RadarRecord> ParseAimotiveRadar(const std::string& text, const std::string& name);

struct AimotiveOptions {
  std::string camera = "F_MIDLONGRANGECAM_CL";
  std::string radar = "F_LRR_C";
  double frame_rate_hz = 15;  // the sample's keyframe rate: frame n is at n / rate seconds
};

// Whole imports from the source folder into a new dataset folder `out` (refused when it already
// holds a dataset). `command` is recorded as the dataset's generator and fingerprint.
ImportSummary ImportPjlab(const std::string& src, const std::string& out,
                          const std::string& command);
ImportSummary ImportKitti(const std::string& src, const std::string& out,
                          const std::string& command);
// A nuScenes table set (DIR/v1.0-*/*.json, DIR/samples/...): each keyframe sample's camera image
// and radar sweep, with the exact radar-to-camera transform of their two timestamps: radar ->
// ego (radar's time) -> global -> ego (camera's time) -> camera. One rig per distinct transform.
// An aiMotive sequence folder (sensor/calibration/calibration.json, sensor/radar/RADAR/,
// sensor/camera/CAMERA/): every frame with both a radar target list and an image; targets ->
// x, y, z as aiMotive's loader does (r cos el cos az, r cos el sin az, r sin el), radar ->
// camera = RT_sensor_from_body(camera) RT_body_from_sensor(radar), the camera's OpenCV pinhole
// model with its distortion.
ImportSummary ImportAimotive(const std::string& src, const std::string& out,
                             const AimotiveOptions& options, const std::string& command);
ImportSummary ImportNuscenes(const std::string& src, const std::string& out,
                             const NuscenesOptions& options, const std::string& command);

}  // namespace radcam
