// radcam train --data DIR[,DIR...] --val DIR --out MODEL [--config train.yaml]
//              [--set key=value ...] [--stage coarse|fine|cascade] [--epochs N]
//              [--init-from MODEL] [--resume] ...

#include <cstdint>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "commands.h"
#include "learn_commands.h"
#include "radcam/core/error.h"
#include "radcam/core/folder_lock.h"
#include "radcam/train/trainer.h"

namespace radcam::apps {
namespace {

std::vector<std::string> SplitCommas(const std::vector<std::string>& values) {
  std::vector<std::string> out;
  for (const auto& v : values) {
    std::stringstream in(v);
    std::string part;
    while (std::getline(in, part, ',')) {
      if (!part.empty()) out.push_back(part);
    }
  }
  return out;
}

}  // namespace

void AddTrainCommand(CLI::App& app) {
  struct Args {
    std::vector<std::string> data, val, set;
    std::string out, config, stage = "cascade", init_from, device;
    int epochs = 0, threads = -1, batch_size = 0;
    std::optional<std::uint64_t> seed;
    double budget_minutes = -1;
    bool resume = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("train", LearnCommandDescription("train"));
  cmd->add_option("--data", args->data, "training dataset folder(s), comma-separated or repeated")
      ->required();
  cmd->add_option("--val", args->val, "validation dataset folder(s)")->required();
  cmd->add_option("--out", args->out, "model folder (weights, config, normalisation, logs, curves)")
      ->required();
  cmd->add_option("--config", args->config, "training config YAML (defaults: the paper's regime)");
  cmd->add_option("--set", args->set,
                  "override a config key after --config, e.g. --set learning_rate=0.0004 "
                  "(repeatable)");
  cmd->add_option("--stage", args->stage,
                  "coarse, fine (the fine stages; needs MODEL/coarse.pt) or cascade")
      ->check(CLI::IsMember(EnumNameList<train::Stage>()));
  cmd->add_option("--epochs", args->epochs, "maximum epochs per stage")->check(CLI::PositiveNumber);
  cmd->add_option("--budget-minutes", args->budget_minutes,
                  "wall-clock budget per stage in minutes (0: none)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--batch-size", args->batch_size, "batch size")->check(CLI::PositiveNumber);
  cmd->add_option("--init-from", args->init_from, "start from this model's weights (fine-tuning)");
  cmd->add_flag("--resume", args->resume,
                "continue an interrupted run from MODEL's checkpoints (implied when MODEL holds "
                "a run of the same configuration; with --resume it may differ, e.g. more epochs)");
  cmd->add_option("--device", args->device, "cpu or cuda")
      ->check(CLI::IsMember(EnumNameList<train::Device>()));
  cmd->add_option("--threads", args->threads, "torch threads (0: the cores other work leaves idle)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--seed", args->seed, "seed")->check(kSeed);
  cmd->callback([args] {
    train::TrainRequest req;
    // Distributed when a launcher set RANK / WORLD_SIZE / MASTER_* (or srun its SLURM_*): rank 0
    // alone writes the model folder, so it alone holds its lock.
    req.world = train::WorldFromEnvironment();
    std::optional<FolderLock> lock;
    if (req.world.rank == 0) lock.emplace(args->out, "radcam train");
    req.train_data = SplitCommas(args->data);
    req.val_data = SplitCommas(args->val);
    req.out = args->out;
    req.init_from = args->init_from;
    req.resume = args->resume;
    req.stage = EnumFromName<train::Stage>(args->stage);
    if (!args->config.empty() || !args->set.empty())
      req.options = train::LoadTrainOptions(args->config, args->set);
    if (args->epochs > 0) req.options.epochs = args->epochs;
    if (args->budget_minutes >= 0) req.options.stage_budget_minutes = args->budget_minutes;
    if (args->batch_size > 0) req.options.batch_size = args->batch_size;
    if (!args->device.empty()) req.options.device = EnumFromName<train::Device>(args->device);
    if (args->threads >= 0) req.options.threads = args->threads;
    if (args->seed) req.options.seed = *args->seed;
    const auto summaries =
        train::Train(req, [](const std::string& line) { std::cerr << line << "\n"; });
    if (req.world.rank != 0) return;
    for (const auto& s : summaries) {
      std::printf(
          "%s: %d epochs (ended by %s), best epoch %d, val loss %.4f, val total error %.2f deg, "
          "%lld/%lld samples, %.0f samples/s, %.0f s\n",
          s.stage.c_str(), s.epochs_run, std::string(EnumName(s.stop_reason)).c_str(), s.best_epoch,
          s.best_val_loss, s.best_val_total_deg, static_cast<long long>(s.train_samples),
          static_cast<long long>(s.val_samples), s.samples_per_second, s.seconds);
    }
    std::printf("model written to %s\n", args->out.c_str());
  });
}

}  // namespace radcam::apps
