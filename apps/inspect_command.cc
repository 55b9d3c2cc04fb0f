// radcam inspect DIR... [--frame ID [--overlay out.png] [--json] [--turn-deg T,P,R]]: a dataset
// summary, or one frame's detections projected into its image with the ground-truth extrinsic,
// optionally with the camera turned as train's camera_turn_deg turns it.

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <set>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "commands.h"
#include "learn_commands.h"
#include "radcam/core/dataset.h"
#include "radcam/core/error.h"
#include "radcam/core/projection.h"
#include "radcam/core/rigid.h"
#include "radcam/train/sample.h"

namespace radcam::apps {
namespace {

struct InspectArgs {
  std::vector<std::string> folders;
  std::string frame;
  std::string overlay;
  bool json = false;
  std::vector<double> turn_deg;  // tilt, pan, roll; empty: as recorded
};

void Summary(const Dataset& d) {
  const DatasetInfo& info = d.info();
  std::printf("dataset      %s (%s, format %d)\n", info.name.c_str(),
              std::string(EnumNames(DatasetSource{})[static_cast<int>(info.source)].second).c_str(),
              info.format_version);
  if (!info.generator.empty()) std::printf("made by      %s\n", info.generator.c_str());
  std::printf("frames       %zu\nrigs         %zu\n", d.frames().size(), info.rigs.size());
  for (const RigRecord& rig : info.rigs) {
    std::printf(
        "  rig %d: %dx%d px, fx %.1f px, radar at (%.2f, %.2f, %.2f) m in the camera frame\n",
        rig.id, rig.camera.width_px, rig.camera.height_px, rig.camera.fx_px,
        rig.T_camera_radar(0, 3), rig.T_camera_radar(1, 3), rig.T_camera_radar(2, 3));
  }
  std::map<int, CameraModel> cameras;
  std::map<int, Eigen::Isometry3d> extrinsics;
  for (const RigRecord& rig : info.rigs) {
    cameras[rig.id] = rig.camera.Model();
    extrinsics[rig.id] = ToRigidTransform(rig.T_camera_radar, "T_camera_radar");
  }
  long detections = 0, projected = 0, clutter = 0;
  std::size_t min_det = SIZE_MAX, max_det = 0;
  std::map<VehicleClass, std::set<std::uint32_t>> vehicles;
  for (const FrameEntry& f : d.frames()) {
    const auto radar = d.ReadRadar(f);
    detections += static_cast<long>(radar.size());
    min_det = std::min(min_det, radar.size());
    max_det = std::max(max_det, radar.size());
    for (const RadarRecord& r : radar) {
      projected += ProjectPoint(cameras[f.rig_id], extrinsics[f.rig_id], r.position_m).in_image;
    }
    if (!f.truth.empty()) {
      const FrameTruth truth = d.ReadTruth(f);
      for (const TruthVehicle& v : truth.vehicles) vehicles[v.vehicle_class].insert(v.id);
      clutter += std::count(truth.detection_vehicle.begin(), truth.detection_vehicle.end(), 0u);
    }
  }
  const double n = std::max<std::size_t>(1, d.frames().size());
  std::printf("detections   %.2f per frame (min %zu, max %zu), %.1f %% project into the image\n",
              detections / n, d.frames().empty() ? 0 : min_det, max_det,
              detections ? 100.0 * projected / detections : 0.0);
  if (!vehicles.empty()) {
    std::printf("clutter      %.1f %% of the detections\n",
                detections ? 100.0 * clutter / detections : 0.0);
    std::printf("vehicles     ");
    for (const auto& [c, ids] : vehicles) {
      std::printf("%s %zu  ", std::string(ToString(c)).c_str(), ids.size());
    }
    std::printf("(distinct, in the truth of all frames)\n");
  }
}

void Frame(const Dataset& d, const InspectArgs& args) {
  const auto it = std::find_if(d.frames().begin(), d.frames().end(),
                               [&](const FrameEntry& f) { return f.id == args.frame; });
  if (it == d.frames().end()) throw Error("no frame '" + args.frame + "' in " + args.folders[0]);
  const FrameEntry& f = *it;
  const RigRecord& rig = d.rig(f.rig_id);
  const CameraModel camera = rig.camera.Model();
  Eigen::Isometry3d H = ToRigidTransform(rig.T_camera_radar, "T_camera_radar");
  cv::Mat image;
  if (!args.overlay.empty() || !args.turn_deg.empty()) image = d.ReadImage(f);
  const bool turned = !args.turn_deg.empty();
  if (turned) {
    // What a training frame looks like under camera_turn_deg: the image warped, the extrinsic
    // turned with it (truth boxes are not turned, so they are left out).
    const CameraModel stored = camera.Rescaled(image.cols, image.rows);
    H = train::TurnCamera({args.turn_deg[0], args.turn_deg[1], args.turn_deg[2]}, stored, H,
                          &image);
  }
  const auto radar = d.ReadRadar(f);
  FrameTruth truth;
  if (!f.truth.empty()) truth = d.ReadTruth(f);

  nlohmann::json out;
  out["frame"] = f.id;
  out["detections"] = nlohmann::json::array();
  std::vector<Projection> projections;
  for (const RadarRecord& r : radar) {
    const Projection p = ProjectPoint(camera, H, r.position_m);
    projections.push_back(p);
    out["detections"].push_back({{"x", r.position_m.x()},
                                 {"y", r.position_m.y()},
                                 {"z", r.position_m.z()},
                                 {"u", p.uv.x()},
                                 {"v", p.uv.y()},
                                 {"depth", p.z_c},
                                 {"in_image", p.in_image}});
  }
  if (args.json) std::cout << out.dump(2) << "\n";

  if (!args.overlay.empty()) {
    // Scale drawing to the image: 240 px wide images get thin marks.
    const int r = std::max(2, image.cols / 160);
    for (const TruthVehicle& v : truth.vehicles) {
      if (v.box_u0 < 0 || turned) continue;
      cv::rectangle(image, cv::Point(v.box_u0, v.box_v0), cv::Point(v.box_u1 - 1, v.box_v1 - 1),
                    cv::Scalar(80, 200, 80), 1);
    }
    for (std::size_t i = 0; i < projections.size(); ++i) {
      const Projection& p = projections[i];
      if (!p.in_image) continue;
      const cv::Point c(static_cast<int>(std::lround(p.uv.x())),
                        static_cast<int>(std::lround(p.uv.y())));
      const bool is_clutter = i < truth.detection_vehicle.size() && truth.detection_vehicle[i] == 0;
      if (is_clutter) {
        cv::drawMarker(image, c, cv::Scalar(0, 0, 255), cv::MARKER_TILTED_CROSS, 2 * r + 2, 1);
      } else {
        cv::circle(image, c, r, cv::Scalar(255, 80, 0), cv::FILLED);  // blue: true calibration
      }
    }
    if (!cv::imwrite(args.overlay, image)) throw Error(args.overlay + ": cannot write the overlay");
    std::cerr << "overlay of frame " << f.id << " (" << radar.size()
              << " detections; blue: detections through the dataset's extrinsic"
              << (turned ? " turned with the camera" : "")
              << (f.truth.empty() ? ""
                  : turned        ? ", red x: clutter"
                                  : ", red x: clutter, green: truth boxes")
              << ") -> " << args.overlay << "\n";
  }
  if (!args.json && args.overlay.empty()) {
    int in_image = 0;
    for (const Projection& p : projections) in_image += p.in_image;
    std::printf("frame %s: time %.3f s, rig %d, %zu detections, %d in the image\n", f.id.c_str(),
                f.time_s, f.rig_id, radar.size(), in_image);
  }
}

}  // namespace

void AddInspectCommand(CLI::App& app) {
  auto args = std::make_shared<InspectArgs>();
  CLI::App* cmd = app.add_subcommand("inspect", LearnCommandDescription("inspect"));
  cmd->add_option("dataset", args->folders, "dataset folder(s); several are read as one")
      ->required();
  cmd->add_option("--frame", args->frame, "a frame id (frames.csv)");
  cmd->add_option("--overlay", args->overlay,
                  "write the frame's image with detections drawn (needs --frame)");
  cmd->add_flag("--json", args->json,
                "print the frame's detections projected into its image as JSON");
  cmd->add_option("--turn-deg", args->turn_deg,
                  "tilt,pan,roll: turn the camera about its centre first, as train's "
                  "camera_turn_deg does (the image warped, the extrinsic turned with it)")
      ->delimiter(',')
      ->expected(3);
  cmd->callback([args] {
    if ((args->json || !args->overlay.empty()) && args->frame.empty()) {
      throw CLI::ValidationError("--overlay and --json need --frame ID");
    }
    if (!args->turn_deg.empty() && args->overlay.empty() && !args->json) {
      throw CLI::ValidationError("--turn-deg needs --overlay or --json");
    }
    const Dataset d = Dataset::Open(args->folders);
    if (args->frame.empty()) {
      Summary(d);
    } else {
      Frame(d, *args);
    }
  });
}

}  // namespace radcam::apps
