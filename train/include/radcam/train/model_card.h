#pragma once

// The card beside a shipped model's weights (models/NAME/card.yaml, docs/models.md): what it
// was trained on, how, what it measured and the figure a test reproduces. No torch here.

#include <cstdint>
#include <string>
#include <vector>

namespace radcam::train {

// A figure the card promises, regenerated and re-measured by the reproduction test: the mean
// total error of `stage` under `protocol` on `frames` frames of `scenario` generated with
// `seed`, within `tolerance_deg`.
struct CardCheck {
  std::string scenario;
  std::uint64_t seed = 0;
  int episodes = 1;
  int frames = 40;
  std::string protocol = "random";
  std::uint64_t eval_seed = 2;
  std::string stage = "fine";
  double total_deg = 0.0;      // degrees
  double tolerance_deg = 0.5;  // degrees

  template <class A>
  void Serialize(A* a) {
    a->Required("scenario");
    a->Visit("scenario", &scenario);
    a->Visit("seed", &seed);
    a->Visit("episodes", &episodes);
    a->Visit("frames", &frames);
    a->Visit("protocol", &protocol);
    a->Visit("eval_seed", &eval_seed);
    a->Visit("stage", &stage);
    a->Required("total_deg");
    a->Visit("total_deg", &total_deg);
    a->Visit("tolerance_deg", &tolerance_deg);
  }
};

struct ModelCard {
  std::string name;
  std::string summary;               // one line, what `radcam models` prints
  std::string trained_on;            // scenario, seeds, frames, image size
  std::string command;               // the exact command that trained it
  std::vector<std::string> figures;  // "set, protocol: tilt / pan / roll / total deg", measured
  std::string limits;
  std::vector<CardCheck> checks;

  template <class A>
  void Serialize(A* a) {
    a->Required("name");
    a->Visit("name", &name);
    a->Required("summary");
    a->Visit("summary", &summary);
    a->Visit("trained_on", &trained_on);
    a->Visit("command", &command);
    a->Visit("figures", &figures);
    a->Visit("limits", &limits);
    a->Visit("checks", &checks);
  }
};

// Reads FOLDER/card.yaml strictly (unknown keys named by file:line); the card's name must be its
// folder's. ParseModelCard reads the text of one (`name`: the file it came from).
ModelCard ReadModelCard(const std::string& model_folder);
ModelCard ParseModelCard(const std::string& yaml, const std::string& name);

}  // namespace radcam::train
