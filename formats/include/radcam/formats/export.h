#pragma once

// Exporters: a radcam dataset (synthetic or imported) in the layouts other tools read
// (docs/export.md). Each writes a new folder whole or not at all: everything goes to OUT.partial
// first, renamed to OUT at the end; an existing OUT is refused.

#include <string>
#include <vector>

#include "radcam/core/dataset.h"

namespace radcam {

struct ExportSummary {
  std::size_t frames = 0, detections = 0, objects = 0;
  std::vector<std::string> notes;  // what could not be carried, said once each
};

// The KITTI radar layout of View-of-Delft (what `radcam import --from kitti-radar` reads):
//   image_2/NNNNNN.png   the image; undistorted to the same K when the camera has distortion
//   velodyne/NNNNNN.bin  float32 x 7 per detection: x, y, z (radar frame, metres), RCS (dBsm),
//                        v_r, v_r compensated (m/s; the same on a static station), time (0)
//   calib/NNNNNN.txt     P2 (K at the stored size), R0_rect (identity), Tr_velo_to_cam (radar ->
//                        camera)
//   label_2/NNNNNN.txt   KITTI object lines from the ground truth (synthetic data only)
//   index.csv            kitti_index,frame_id
ExportSummary ExportKittiRadar(const Dataset& dataset, const std::string& out);

struct NuscenesExportOptions {
  std::string version = "v1.0-mini";  // the table folder, as the devkit's `version` names it
  std::string camera = "CAM_FRONT";   // channels
  std::string radar = "RADAR_FRONT";
  int jpeg_quality = 95;
};

// A nuScenes table set as the devkit's NuScenes class and RadarPointCloud read it (what
// `radcam import --from nuscenes` reads back):
//   VERSION/*.json        the 13 tables; the station is the ego vehicle at the identity pose, so
//                         global = radcam's world frame; one scene and log per episode; boxes
//                         (sample_annotation) from the ground truth of synthetic data
//   samples/CAMERA/*.jpg  the images (undistorted to the same K when the camera has distortion)
//   samples/RADAR/*.pcd   PCD v0.7, binary, the 18 fields of nuScenes' radar
//   maps/blank-8x8.png    the one (empty) map mask every log refers to
ExportSummary ExportNuscenes(const Dataset& dataset, const std::string& out,
                             const NuscenesExportOptions& options = {});

struct OpenlabelExportOptions {
  std::string camera = "station_camera";  // stream and coordinate-system names
  std::string radar = "station_radar";
  // false: files that validate against the OpenLABEL 1.0 schema (object data hold a list of
  // cuboids). true: the variant TUMTraf writes and its dev-kit loads (one cuboid object, the
  // object's name and type beside it), which the schema rejects.
  bool tumtraf_devkit_variant = false;
};

// ASAM OpenLABEL 1.0 JSON per frame laid out as the TUM Traffic (A9) dataset lays out its labels,
// one folder per episode (TUMTraf's sequences):
//   SEQ/labels/RADAR/S_NS_RADAR.json       coordinate systems world -> radar -> camera (the true
//                                          extrinsic), the camera and radar streams, the frame's
//                                          objects: 3D cuboids in the radar frame, 2D boxes
//   SEQ/images/CAMERA/S_NS_CAMERA.EXT      the image as stored
//   SEQ/point_clouds/RADAR/S_NS_RADAR.pcd  the detections (ASCII PCD: x y z rcs v_r)
//   index.csv                              frame_id,label_file
ExportSummary ExportOpenlabel(const Dataset& dataset, const std::string& out,
                              const OpenlabelExportOptions& options = {});

}  // namespace radcam
