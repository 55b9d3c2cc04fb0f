// A shipped model's card (models/NAME/card.yaml, train/src/model_card.cc): a named error, or a
// card whose checks have frames, a protocol and a tolerance that the reproduction test can use.

#include "fuzz_util.h"
#include "radcam/core/error.h"
#include "radcam/train/model_card.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace radcam;
  train::ModelCard card;
  try {
    card = train::ParseModelCard(fuzz::Bytes(data, size), "card.yaml");
  } catch (const Error&) {
    return 0;
  }
  if (card.name.empty()) fuzz::Finding("a card without a name");
  for (const train::CardCheck& c : card.checks) {
    if (c.frames < 1 || c.episodes < 1 || !(c.tolerance_deg > 0) ||
        (c.protocol != "random" && c.protocol != "static"))
      fuzz::Finding("a card check the reproduction test cannot run");
  }
  return 0;
}
