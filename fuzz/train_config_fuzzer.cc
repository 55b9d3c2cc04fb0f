// Training config (radcam train --config): LoadTrainOptions (train/src/trainer.cc) is
// ConfigDocument::FromFile + Read(&TrainOptions) + TrainOptions::IsValid. trainer.cc includes
// torch and is not built here; the strict config layer is, reading the real TrainOptions struct
// (train/include/radcam/train/trainer.h is torch-free). What it reads must write back (ToYaml)
// and read again.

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
  return 0;
}
