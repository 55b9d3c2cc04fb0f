#pragma once

// A hand-made dataset for training and evaluation tests: noise images of a 25 mm camera scaled to
// 96x60 and `points` radar detections 60-200 m ahead of it (frame f: points + f * points_step),
// frames named f0, f1, ...

#include <filesystem>
#include <string>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "radcam/core/dataset.h"
#include "radcam/core/random.h"

namespace radcam::test {

// fixed_view: every frame the same noise image, a camera that does not move over a scene where
// nothing moves (what the refinement's fixed-camera check accepts). moving_rig: the rig's
// extrinsic stored per frame, as an ego rig's (the radar turning by 0.3 deg a frame).
inline std::string MakeTinyDataset(const std::filesystem::path& out, int frames, int points,
                                   std::uint64_t seed, int points_step = 0, bool fixed_view = false,
                                   bool moving_rig = false) {
  std::filesystem::remove_all(out);
  DatasetInfo info;
  info.fingerprint = out.filename().string();
  info.moving_rig = moving_rig;
  DatasetWriter w(out.string(), info);
  RigRecord rig;
  rig.camera =
      CameraRecord::From(CameraModel::FromFocalLength(25, 5.86, 1920, 1200).Rescaled(96, 60));
  rig.T_camera_radar.topLeftCorner<3, 3>() << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  w.PutRig(rig);
  Rng rng(seed);
  // Its own generator: cv::randu draws from OpenCV's process-wide one, which made the images,
  // and every result trained on them, depend on the tests that ran before.
  cv::RNG noise(seed);
  for (int f = 0; f < frames; ++f) {
    cv::Mat image(60, 96, CV_8UC3);
    if (fixed_view) noise = cv::RNG(seed);
    noise.fill(image, cv::RNG::UNIFORM, 0, 255);
    std::vector<RadarRecord> radar(points + f * points_step);
    for (auto& r : radar)
      r.position_m = {rng.Uniform(60, 200), rng.Uniform(-6, 6), rng.Uniform(-2, 1)};
    FrameEntry e{"f" + std::to_string(f), 1.0 * f, 0, "", "", "", "", {}, {}};
    if (moving_rig) {
      // Each frame its own extrinsic, as a rig on a turning car's: the radar yawed f x 0.3 deg.
      Eigen::Matrix4d H = rig.T_camera_radar;
      H.topLeftCorner<3, 3>() *=
          Eigen::AngleAxisd(0.3 * f * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      e.T_camera_radar = H;
      e.T_world_camera = rig.T_world_camera;
    }
    w.WriteFrame(e, image, radar, nullptr);
  }
  return out.string();
}

}  // namespace radcam::test
