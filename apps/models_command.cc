// radcam models                      the shipped models, one line each (models/, docs/models.md)
// radcam models pack --from DIR --out DIR
//                                    a trained model folder as a shipped one (half precision)

#include <cstdio>
#include <memory>

#include "commands.h"
#include "learn_commands.h"
#include "radcam/core/error.h"
#include "radcam/train/model.h"
#include "radcam/train/model_card.h"

namespace radcam::apps {

void AddModelsCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("models", LearnCommandDescription("models"));
  cmd->callback([cmd] {
    if (!cmd->get_subcommands().empty()) return;
    const std::vector<std::string> names = train::ShippedModelNames();
    if (names.empty()) std::printf("no shipped models in %s\n", train::ShippedModelDir().c_str());
    for (const std::string& name : names) {
      const train::ModelCard card = train::ReadModelCard(train::ShippedModelDir() + "/" + name);
      std::printf("%-14s %s\n", name.c_str(), card.summary.c_str());
    }
  });
  struct Pack {
    std::string from, out;
  };
  auto pack = std::make_shared<Pack>();
  CLI::App* p = cmd->add_subcommand(
      "pack", "Write a trained model folder's cascade in half precision, as models/ ship them");
  p->add_option("--from", pack->from, "trained model folder")->required();
  p->add_option("--out", pack->out, "folder to write (then add its card.yaml)")->required();
  p->callback([pack] {
    const std::uintmax_t bytes = train::PackModel(pack->from, pack->out);
    std::printf("packed %s into %s: %.1f MB\n", pack->from.c_str(), pack->out.c_str(), bytes / 1e6);
  });
}

}  // namespace radcam::apps
