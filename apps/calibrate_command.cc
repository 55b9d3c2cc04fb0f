// radcam calibrate --data DIR --model MODEL [--extrinsic initial.yaml] [--refine]
//                  --out corrected.yaml:
// the cascade over a station's frames, corrections averaged over time (and refined).

#include <cstdlib>
#include <iostream>
#include <memory>

#include "commands.h"
#include "learn_commands.h"
#include "radcam/core/config.h"
#include "radcam/core/error.h"
#include "radcam/core/file.h"
#include "radcam/core/folder_lock.h"
#include "radcam/core/rigid.h"
#include "radcam/eval/evaluate.h"
#include "radcam/formats/extrinsic_file.h"

namespace radcam::apps {

void AddCalibrateCommand(CLI::App& app) {
  struct Args {
    std::vector<std::string> data;
    std::string model, extrinsic, out;
    int threads = 0;
    double trust_margin_deg = 2.0;
    int restart_pairs = 0;
    bool force = false;
    bool refine = false;
    bool pan_from_motion = false;
    bool roll_from_verticals = false;
    std::string refine_from = "cascade";
    std::string refine_height = "0.5";
    int refine_roll_starts = radcam::refine::RefineOptions().roll_starts;
    std::vector<double> decalibrate;
    std::string format = "radcam";
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("calibrate", LearnCommandDescription("calibrate"));
  cmd->add_option("--data", args->data, "the station's dataset folder(s)")->required();
  cmd->add_option("--model", args->model, "model folder from radcam train")->required();
  cmd->add_option("--extrinsic", args->extrinsic,
                  "YAML with the current T_camera_radar (default: the dataset's)");
  cmd->add_option("--out", args->out, "where to write the corrected extrinsic (YAML)")->required();
  cmd->add_option("--threads", args->threads, "torch threads (0: the cores other work leaves idle)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--trust-margin-deg", args->trust_margin_deg,
                  "degrees beyond the model's trained decalibration range a correction may imply "
                  "and still be trusted")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--restart-pairs", args->restart_pairs,
                  "per frame, opposite pairs of cascade passes from around its first estimate, "
                  "averaged with it (0: the paper's single pass)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--refine", args->refine,
                "after the cascade, refine the extrinsic over the station's frames against the "
                "lower edges of its moving vehicles (a fixed camera)");
  cmd->add_flag("--pan-from-motion", args->pan_from_motion,
                "a drive: take the pan from the car's motion (the camera's direction of travel "
                "between frames against the radar's range rates), the tilt and roll from the "
                "cascade (docs/refine.md)");
  cmd->add_flag("--roll-from-verticals", args->roll_from_verticals,
                "take the roll from the world's verticals in the images (poles, building edges) "
                "against the radar's up in the world (the rig's world pose: a nuScenes import's "
                "ego poses), the median over the frames that show enough (docs/refine.md)");
  cmd->add_option("--decalibrate", args->decalibrate,
                  "calibrate from the dataset's own extrinsic (every frame's, for a drive: an ego "
                  "rig or an imported nuScenes scene) turned by TILT,PAN,ROLL degrees on the "
                  "camera side, a known decalibration (instead of --extrinsic)")
      ->expected(3)
      ->delimiter(',');
  cmd->add_option("--refine-from", args->refine_from,
                  "with --refine: start from the cascade's averaged correction (cascade) or from "
                  "the given extrinsic (given: the refinement alone)")
      ->capture_default_str()
      ->check(CLI::IsMember({"cascade", "given"}));
  cmd->add_option("--refine-height", args->refine_height,
                  "with --refine: how far above the road the radar reflects, metres (radcam's "
                  "radar model: 0.5), or auto: estimated with the rotation (docs/refine.md)")
      ->capture_default_str();
  cmd->add_option("--refine-roll-starts", args->refine_roll_starts,
                  "with --refine: start the search again from this many rolls 1.5 deg apart "
                  "around the start and keep the best fit (odd; 1: the start alone)")
      ->capture_default_str();
  cmd->add_flag("--force", args->force, "write the correction even when it is not trusted");
  cmd->add_option("--format", args->format,
                  "radcam (the corrected extrinsic with its confidence and provenance), opencv "
                  "(FileStorage R, T), kitti (P2, R0_rect, Tr_velo_to_cam) or ros (a "
                  "TransformStamped)")
      ->capture_default_str()
      ->check(CLI::IsMember(EnumNameList<ExtrinsicFormat>()));
  cmd->callback([args] {
    const FolderLock lock = FolderLock::ForFile(args->out, "radcam calibrate");
    Eigen::Isometry3d current;
    const Eigen::Isometry3d* given = nullptr;
    if (!args->extrinsic.empty()) {
      current = ParseExtrinsicFile(ReadWholeFile(args->extrinsic), args->extrinsic);
      given = &current;
    }
    eval::CalibrateOptions options;
    options.current = given;
    options.threads = args->threads;
    options.trust_margin_deg = args->trust_margin_deg;
    options.restart_pairs = args->restart_pairs;
    options.refine = args->refine;
    options.pan_from_motion = args->pan_from_motion;
    options.roll_from_verticals = args->roll_from_verticals;
    options.refine_from_given = args->refine_from == "given";
    TiltPanRoll decalibration;
    if (!args->decalibrate.empty()) {
      decalibration = {args->decalibrate[0], args->decalibrate[1], args->decalibrate[2]};
      options.drive_decalibration = &decalibration;
    }
    if (options.refine_from_given && !options.refine) throw Error("--refine-from needs --refine");
    SetRefineHeight(args->refine_height, &options.refine_options);
    options.refine_options.roll_starts = args->refine_roll_starts;
    const eval::Calibration c = eval::Calibrate(
        args->data, args->model, options, [](const std::string& l) { std::cerr << l << "\n"; });
    std::printf(
        "correction tilt %.3f pan %.3f roll %.3f deg (standard error %.2f / %.2f / %.2f) from %ld "
        "frames (spread: mean %.2f, max %.2f deg; %ld frames outside the trained range left "
        "out)\n",
        c.correction.tilt_deg, c.correction.pan_deg, c.correction.roll_deg,
        c.standard_error_deg.tilt_deg, c.standard_error_deg.pan_deg, c.standard_error_deg.roll_deg,
        c.frames_used, c.spread_mean_deg, c.spread_max_deg, c.frames_outside_trained_range);
    if (c.refined) {
      std::printf(
          "of which refined: tilt %.3f pan %.3f roll %.3f deg over %ld frames "
          "(detections to lower edges %.2f -> %.2f px RMS, lowered %.2f m%s)\n",
          c.refinement.tilt_deg, c.refinement.pan_deg, c.refinement.roll_deg, c.refine_frames,
          c.refine_initial_rms_px, c.refine_final_rms_px, c.refine_road_offset_m,
          options.refine_options.estimate_road_offset ? ", estimated" : "");
    }
    if (c.motion_panned) std::printf("of which %s\n", c.motion_pan.Report().c_str());
    if (c.has_truth) {
      std::printf(
          "error against the dataset's true extrinsic: initial tilt %.3f pan %.3f roll %.3f total "
          "%.3f deg, "
          "corrected tilt %.3f pan %.3f roll %.3f total %.3f deg\n",
          c.initial_error.tilt_deg, c.initial_error.pan_deg, c.initial_error.roll_deg,
          c.initial_error.total_deg, c.corrected_error.tilt_deg, c.corrected_error.pan_deg,
          c.corrected_error.roll_deg, c.corrected_error.total_deg);
    }
    if (!c.trusted) std::printf("NOT TRUSTED: %s\n", c.why_not_trusted.c_str());
    eval::WriteCalibration(c, args->out, args->force, EnumFromName<ExtrinsicFormat>(args->format));
    std::printf("corrected extrinsic written to %s%s\n", args->out.c_str(),
                c.trusted ? "" : " (forced, marked trusted: false)");
  });
}

}  // namespace radcam::apps
