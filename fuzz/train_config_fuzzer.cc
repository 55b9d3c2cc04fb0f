// Training config (radcam train --config): LoadTrainOptions (train/src/options.cc) is
// ConfigDocument::FromFile + Read(&TrainOptions) + TrainOptions::Validate, all torch-free, so
// this target runs the same reader and checks as `radcam train`. What it reads must write back
// (ToYaml) and read again; what the checks accept must be usable.

#include "fuzz_util.h"
#include "radcam/core/config.h"
#include "radcam/core/error.h"
#include "radcam/train/trainer.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace radcam;
  train::TrainOptions options;
  try {
    ConfigDocument::FromString(fuzz::Bytes(data, size), "<fuzz>").Read(&options);
  } catch (const Error&) {
    return 0;
  }
  const std::string yaml = ToYaml(options);
  try {
    train::TrainOptions again;
    ConfigDocument::FromString(yaml, "<written>").Read(&again);
    if (ToYaml(again) != yaml) fuzz::Finding("train options change on a write/read round trip");
  } catch (const Error& e) {
    fuzz::Finding(std::string("written train options do not read again: ") + e.what() +
                  "\n--- YAML:\n" + yaml);
  }
  std::string why;
  if (!options.IsValid(&why)) {
    if (why.rfind("train.", 0) != 0) fuzz::Finding("a refusal that names no field: " + why);
    return 0;
  }
  if (options.epochs < 1 || options.batch_size < 1 || !(options.learning_rate > 0) ||
      options.fine_stages < 1 || options.sample.width_px < 1 || options.sample.height_px < 1)
    fuzz::Finding("valid train options that cannot train");
  return 0;
}
