// radcam eval --data DIR[,DIR...] --model MODEL --protocol random|static|temporal --out REPORT
//             [--decalibrations 100] [--window N]... [--seed S] [--restart-pairs N] [--refine
//             [--refine-from initial] [--refine-height M|auto] [--refine-accept RATIO]
//             [--refine-roll-starts N]] [--pan-from-motion]
//             [--check thresholds.yaml]

#include <cstdint>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "commands.h"
#include "learn_commands.h"
#include "radcam/core/error.h"
#include "radcam/core/folder_lock.h"
#include "radcam/eval/evaluate.h"

namespace radcam::apps {

void AddEvalCommand(CLI::App& app, int* exit_code) {
  struct Args {
    std::vector<std::string> data;
    std::string model, out, check;
    eval::EvalOptions options;
    std::vector<int> windows;
    std::optional<std::uint64_t> seed;
    std::string protocol = "random";
    std::string refine_from = "fine";
    std::string refine_height = "0.5";
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("eval", LearnCommandDescription("eval"));
  cmd->add_option("--data", args->data, "test dataset folder(s), comma-separated or repeated")
      ->required();
  cmd->add_option("--model", args->model, "model folder from radcam train")->required();
  cmd->add_option("--protocol", args->protocol, "random, static or temporal")
      ->check(CLI::IsMember(EnumNameList<eval::Protocol>()));
  cmd->add_option("--out", args->out, "report folder (report.json, report.md, pictures)")
      ->required();
  cmd->add_option("--decalibrations", args->options.decalibrations,
                  "static/temporal: decalibrations")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--window", args->windows, "temporal: window lengths in frames (repeatable)");
  cmd->add_option("--seed", args->seed, "seed of the decalibrations")->check(kSeed);
  cmd->add_option("--threads", args->options.threads,
                  "torch threads (0: the cores other work leaves idle)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--trust-margin-deg", args->options.trust_margin_deg,
                  "degrees beyond the trained decalibration range a correction may imply and "
                  "still count as trusted (report: untrusted_samples)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--restart-pairs", args->options.restart_pairs,
                  "per sample, opposite pairs of cascade passes from around its first estimate, "
                  "averaged with it (0: the paper's single pass)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--refine", args->options.refine,
                "also refine each fine estimate against the lower edges of the moving vehicles "
                "in its frame (a fixed camera; reported as the stage \"refined\")");
  cmd->add_option("--refine-from", args->refine_from,
                  "with --refine: start from the cascade's fine estimate (fine) or from each "
                  "sample's decalibrated extrinsic (initial: the refinement alone)")
      ->capture_default_str()
      ->check(CLI::IsMember({"fine", "initial"}));
  cmd->add_option("--refine-height", args->refine_height,
                  "with --refine: how far above the road the radar reflects, metres (radcam's "
                  "radar model: 0.5), or auto: the height under which the station's frames, each "
                  "refined alone, fit best (docs/refine.md)")
      ->capture_default_str();
  cmd->add_option("--refine-accept", args->options.refine_accept_ratio,
                  "with --refine: keep a frame's refinement only where it brings the RMS "
                  "distance to the edges below this fraction of its start (0: keep all)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--refine-roll-starts", args->options.refine_options.roll_starts,
                  "with --refine: start the search again from this many rolls 1.5 deg apart "
                  "around the start and keep the best fit (odd; 1: the start alone)")
      ->capture_default_str();
  cmd->add_flag("--pan-from-motion", args->options.pan_from_motion,
                "on a drive (a car's rig), turn each fine estimate by the pan its frame's motion "
                "asks for (the camera's direction of travel to the next frame against the "
                "radar's velocity from its range rates; reported as the stage \"refined\"; "
                "docs/refine.md)");
  cmd->add_flag("--roll-from-verticals", args->options.roll_from_verticals,
                "on a drive, turn each fine estimate in roll until the radar's up in the world "
                "(the rig's world pose: a nuScenes import's ego poses) lands on the world's up its "
                "image's verticals show (poles, building edges; before --pan-from-motion's pan; "
                "reported as the stage \"refined\"; docs/refine.md)");
  cmd->add_option("--check", args->check,
                  "thresholds YAML: exit 1 listing every metric that is worse");
  cmd->callback([args, exit_code] {
    std::vector<std::string> data;
    for (const auto& v : args->data) {
      std::stringstream in(v);
      std::string part;
      while (std::getline(in, part, ',')) {
        if (!part.empty()) data.push_back(part);
      }
    }
    SetRefineHeight(args->refine_height, &args->options.refine_options);
    const FolderLock lock(args->out, "radcam eval");
    eval::EvalOptions o = args->options;
    o.refine_from_initial = args->refine_from == "initial";
    if (o.refine_from_initial && !o.refine) throw Error("--refine-from needs --refine");
    o.protocol = EnumFromName<eval::Protocol>(args->protocol);
    if (!args->windows.empty()) o.windows = args->windows;
    if (args->seed) o.seed = *args->seed;
    const eval::Report report =
        eval::Evaluate(data, args->model, o, [](const std::string& l) { std::cerr << l << "\n"; });
    eval::WriteReport(report, args->out);
    for (eval::EvalStage stage : eval::kEvalStages) {
      const eval::Summary& s = report.stages[stage];
      if (s.count == 0) continue;
      std::printf("%-8s tilt %.2f  pan %.2f  roll %.2f  total %.2f deg (mean of %ld)\n",
                  std::string(EnumName(stage)).c_str(), s.mean.tilt_deg, s.mean.pan_deg,
                  s.mean.roll_deg, s.mean.total_deg, s.count);
    }
    std::printf("report written to %s\n", args->out.c_str());
    if (!args->check.empty()) {
      const auto worse = eval::CheckThresholds(report, args->check);
      for (const auto& w : worse)
        std::printf("worse than %s: %s\n", args->check.c_str(), w.c_str());
      if (!worse.empty()) *exit_code = 1;
    }
  });
}

}  // namespace radcam::apps
