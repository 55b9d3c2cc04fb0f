#pragma once

// The commands that need libtorch (training, evaluation, calibration and what builds on them) run
// in a second executable, radcam-learn, beside radcam: libtorch's static initialisation costs
// ~0.4 s of CPU per process, which every generate, import, export and scenario call would otherwise
// pay (a tenth of a 200-frame generation at 240x150). radcam hands these commands to radcam-learn
// with execv, so users and scripts only ever call radcam.

#include <string_view>

namespace radcam::apps {

struct LearnCommand {
  const char* name;
  const char* description;  // what radcam --help says, and the command's own --help
};

inline constexpr LearnCommand kLearnCommands[] = {
    {"train", "Train the coarse + fine calibration cascade"},
    {"eval", "Evaluate a model with the paper's protocols and write a report"},
    {"calibrate", "Correct a station's radar-to-camera extrinsic from its frames"},
    {"compare", "One markdown table over several eval report folders"},
    {"inspect", "Summarise a dataset, or draw one frame's detections"},
    {"models", "List the shipped models (a name is taken wherever --model takes a folder)"},
    {"score", "Score any radar-camera calibrator on a suite of test cases"},
};

// The description of a command of kLearnCommands; an unknown name is a programming error.
constexpr const char* LearnCommandDescription(std::string_view name) {
  for (const LearnCommand& c : kLearnCommands) {
    if (name == c.name) return c.description;
  }
  return nullptr;
}

}  // namespace radcam::apps
