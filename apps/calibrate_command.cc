// radcam calibrate --data DIR --model MODEL [--extrinsic initial.yaml] --out corrected.yaml:
// the cascade over a station's frames, corrections averaged over time.

#include <iostream>
#include <memory>

#include "commands.h"
#include "radcam/core/config.h"
#include "radcam/core/error.h"
#include "radcam/core/rigid.h"
#include "radcam/eval/evaluate.h"

namespace radcam::apps {
namespace {

struct ExtrinsicFile {
  Eigen::Matrix4d T_camera_radar = Eigen::Matrix4d::Zero();
  template <class A>
  void Serialize(A* a) {
    a->Required("T_camera_radar");
    a->Visit("T_camera_radar", &T_camera_radar);
  }
};

}  // namespace

void AddCalibrateCommand(CLI::App& app) {
  struct Args {
    std::vector<std::string> data;
    std::string model, extrinsic, out;
    int threads = 0;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate", "Correct a station's radar-to-camera extrinsic from its frames");
  cmd->add_option("--data", args->data, "the station's dataset folder(s)")->required();
  cmd->add_option("--model", args->model, "model folder from radcam train")->required();
  cmd->add_option("--extrinsic", args->extrinsic,
                  "YAML with the current T_camera_radar (default: the dataset's)");
  cmd->add_option("--out", args->out, "where to write the corrected extrinsic (YAML)")->required();
  cmd->add_option("--threads", args->threads, "torch threads (0: all cores)")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([args] {
    Eigen::Isometry3d current;
    const Eigen::Isometry3d* given = nullptr;
    if (!args->extrinsic.empty()) {
      const ConfigDocument doc = ConfigDocument::FromFile(args->extrinsic);
      ExtrinsicFile f;
      doc.Read(&f);
      try {
        current = ToRigidTransform(f.T_camera_radar, "T_camera_radar");
      } catch (const Error& e) {
        throw Error(doc.OriginOf("T_camera_radar") + ": " + e.what());
      }
      given = &current;
    }
    const eval::Calibration c =
        eval::Calibrate(args->data, args->model, given, args->threads,
                        [](const std::string& l) { std::cerr << l << "\n"; });
    eval::WriteCalibration(c, args->out);
    std::printf(
        "correction tilt %.3f pan %.3f roll %.3f deg from %ld frames (spread: mean %.2f, max %.2f "
        "deg)\n",
        c.correction.tilt_deg, c.correction.pan_deg, c.correction.roll_deg, c.frames_used,
        c.spread_mean_deg, c.spread_max_deg);
    if (c.has_truth) {
      std::printf(
          "error against the dataset's true extrinsic: initial tilt %.3f pan %.3f roll %.3f total "
          "%.3f deg, "
          "corrected tilt %.3f pan %.3f roll %.3f total %.3f deg\n",
          c.initial_error.tilt_deg, c.initial_error.pan_deg, c.initial_error.roll_deg,
          c.initial_error.total_deg, c.corrected_error.tilt_deg, c.corrected_error.pan_deg,
          c.corrected_error.roll_deg, c.corrected_error.total_deg);
    }
    std::printf("corrected extrinsic written to %s\n", args->out.c_str());
  });
}

}  // namespace radcam::apps
