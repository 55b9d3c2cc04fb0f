// Scenario YAML (scenarios/): strict loading, distributions drawn for episode 0, validation. A
// scenario that loads must load again from its own resolved YAML (scenario.h: ToYaml).

#include <exception>

#include "fuzz_util.h"
#include "radcam/core/error.h"
#include "radcam/scenarios/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace radcam;
  Scenario scenario;
  try {
    scenario = ScenarioFile::FromString(fuzz::Bytes(data, size), "<fuzz>").Episode(0);
  } catch (const Error&) {
    return 0;
  }
  const std::string yaml = ToYaml(scenario);
  try {
    ScenarioFile::FromString(yaml, "<resolved>").Episode(0);
  } catch (const Error& e) {
    fuzz::Finding(std::string("the resolved scenario does not load again: ") + e.what() +
                  "\n--- resolved YAML:\n" + yaml);
  }
  return 0;
}
