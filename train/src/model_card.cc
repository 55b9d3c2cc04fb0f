// Model cards: torch-free, so the fuzzers (fuzz/model_card_fuzzer.cc) link them.
#include "radcam/train/model_card.h"

#include <filesystem>

#include "radcam/core/config.h"
#include "radcam/core/error.h"
#include "radcam/core/file.h"

namespace radcam::train {

ModelCard ParseModelCard(const std::string& yaml, const std::string& name) {
  const ConfigDocument doc = ConfigDocument::FromString(yaml, name);
  ModelCard card;
  doc.Read(&card);
  if (card.name.empty()) throw Error(doc.OriginOf("name") + ": name must not be empty");
  for (std::size_t i = 0; i < card.checks.size(); ++i) {
    const CardCheck& c = card.checks[i];
    const std::string key = "checks[" + std::to_string(i) + "]";
    if (c.frames < 1 || c.episodes < 1)
      throw Error(doc.OriginOf(key) + ": " + key + ": frames and episodes must be >= 1");
    if (!(c.tolerance_deg > 0) || !(c.total_deg >= 0))
      throw Error(doc.OriginOf(key) + ": " + key +
                  ": total_deg must be >= 0 and tolerance_deg > 0 degrees");
    if (c.protocol != "random" && c.protocol != "static")
      throw Error(doc.OriginOf(key) + ": " + key + ".protocol must be random or static, got '" +
                  c.protocol + "'");
  }
  return card;
}

ModelCard ReadModelCard(const std::string& model_folder) {
  const std::filesystem::path dir(model_folder), file = dir / "card.yaml";
  if (!std::filesystem::exists(file))
    throw Error(model_folder + ": no card.yaml (a shipped model has one)");
  ModelCard card = ParseModelCard(ReadWholeFile(file.string()), file.string());
  if (card.name != dir.filename().string()) {
    throw Error(file.string() + ": name '" + card.name + "' is not the folder's, '" +
                dir.filename().string() + "'");
  }
  return card;
}

}  // namespace radcam::train
