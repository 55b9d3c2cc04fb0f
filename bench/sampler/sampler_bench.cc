// The initial errors the sample filter leaves (the paper: 4.45 / 4.95 / 2.52 / 7.90 degrees mean
// absolute tilt / pan / roll / total on its T1): generates a default-scenario dataset with the
// real pipeline, draws decalibrations with the >= 10 projected detections filter, and prints
// the statistics of the samples that pass.
//   radcam_bench_sampler [FRAMES] [SAMPLES_PER_FRAME] [EXISTING_DATASET]

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "radcam/core/dataset.h"
#include "radcam/core/rigid.h"
#include "radcam/train/sample.h"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  const char* usage =
      "usage: radcam_bench_sampler [FRAMES (300)] [SAMPLES_PER_FRAME (5)] "
      "[EXISTING_DATASET (none: a fresh a9-gantry dataset of FRAMES frames)]\n";
  if (argc > 4 || (argc > 1 && argv[1][0] == '-')) {
    std::fputs(usage, argc > 4 ? stderr : stdout);
    return argc > 4 ? 2 : 0;
  }
  const int frames = argc > 1 ? std::atoi(argv[1]) : 300;
  const int per_frame = argc > 2 ? std::atoi(argv[2]) : 5;
  if (frames < 1 || per_frame < 1) {
    std::fprintf(stderr, "FRAMES and SAMPLES_PER_FRAME must be positive integers, got %s %s\n%s",
                 argc > 1 ? argv[1] : "300", argc > 2 ? argv[2] : "5", usage);
    return 2;
  }
  fs::path data;
  const fs::path tmp =
      fs::temp_directory_path() / ("radcam_bench_sampler_" + std::to_string(::getpid()));
  if (argc > 3) {
    data = argv[3];
  } else {
    data = tmp / "a9";
    const std::string command =
        std::string(RADCAM_BINARY) + " generate --scenario a9-gantry --out " + data.string() +
        " --frames " + std::to_string(frames) +
        " --set sampling.image_width_px=240 --set sampling.image_height_px=150" +
        " > /dev/null 2>&1";
    if (std::system(command.c_str()) != 0) {
      std::fprintf(stderr, "generating the dataset failed: %s\n", command.c_str());
      return 1;
    }
  }
  const radcam::Dataset d = radcam::Dataset::Open(data.string());
  const radcam::train::SampleBuilder builder{radcam::train::SampleOptions{}};
  double tilt = 0, pan = 0, roll = 0, total = 0, signed_tilt = 0, projected = 0, draws = 0;
  long accepted = 0, dropped = 0, detections = 0, in_image = 0;
  for (std::size_t i = 0; i < d.frames().size(); ++i) {
    const radcam::FrameEntry& f = d.frames()[i];
    const radcam::RigRecord& rig = d.rig(f.rig_id);
    const radcam::CameraModel camera = rig.camera.Model();
    const Eigen::Isometry3d H = radcam::ToRigidTransform(rig.T_camera_radar, "T_camera_radar");
    std::vector<Eigen::Vector3d> points;
    for (const auto& r : d.ReadRadar(f)) points.push_back(r.position_m);
    detections += static_cast<long>(points.size());
    int n = 0;
    radcam::train::RadarImage(camera.Rescaled(240, 150), H, points, &n);
    in_image += n;
    for (int k = 0; k < per_frame; ++k) {
      radcam::Rng rng(radcam::Rng::DeriveSeed(i, k));
      const auto s = builder.Build(cv::Mat(), camera, H, points, rng);
      if (!s) {
        ++dropped;
        continue;
      }
      ++accepted;
      const radcam::TiltPanRoll& a = s->decalibration.angles;
      tilt += std::abs(a.tilt_deg);
      signed_tilt += a.tilt_deg;
      pan += std::abs(a.pan_deg);
      roll += std::abs(a.roll_deg);
      total += radcam::TotalAngleDeg(Eigen::Quaterniond(radcam::RotationFromTiltPanRoll(a)));
      projected += s->projected;
      draws += s->draws;
    }
  }
  const double n = std::max(1L, accepted);
  std::printf(
      "dataset            %s, %zu frames, %.1f detections per frame (%.1f in the image with the "
      "true extrinsic)\n",
      data.string().c_str(), d.frames().size(), static_cast<double>(detections) / d.frames().size(),
      static_cast<double>(in_image) / d.frames().size());
  std::printf(
      "samples            %ld accepted, %ld frames dropped after 5 draws (%.1f %%), %.2f draws per "
      "accepted sample\n",
      accepted, dropped, 100.0 * dropped / (accepted + dropped), draws / n);
  std::printf("projected          %.1f detections per accepted sample\n\n", projected / n);
  std::printf("mean |error| deg   tilt   pan    roll   total\n");
  std::printf("radcam             %.2f   %.2f   %.2f   %.2f   (mean signed tilt %+.2f)\n", tilt / n,
              pan / n, roll / n, total / n, signed_tilt / n);
  std::printf("paper (T1)         4.45   4.95   2.52   7.90\n");
  std::printf("no filter          5.00   5.00   2.50   ~7.9 (uniform draws)\n");
  fs::remove_all(tmp);
  return 0;
}
