#pragma once

// One stage of the cascade trained epoch by epoch (stage_trainer.cc): start (fresh, from other
// weights, or resumed), then per epoch train, validate, apply the schedule and the divergence
// guard, and write the checkpoints and the log; finally the stage's best weights become
// MODEL/NAME.pt.

#include <filesystem>
#include <functional>
#include <string>

#include "radcam/train/trainer.h"
#include "stage.h"

namespace radcam::train {

// Which stage, and how it starts.
struct StageRun {
  std::string name;  // coarse, fine, fine2, ...: its folder MODEL/NAME and its weights NAME.pt
  int index = 0;     // its place in the cascade (0: coarse), which seeds its initialisation
  std::string init_weights;  // the weights it starts from; empty: fresh
  bool resume = false;       // from its last completed epoch, where its folder has one
};

StageSummary TrainStage(const StageRun& run, const std::filesystem::path& model,
                        const StageContext& context, const StageData& data,
                        const std::function<void(const std::string&)>& log);

}  // namespace radcam::train
