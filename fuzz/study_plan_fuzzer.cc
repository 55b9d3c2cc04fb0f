// A study plan (study/src/plan.cc, docs/studies.md): a named error, or a plan whose every step
// is a radcam command line and whose every ${NAME} a variable defines, so that expanding it with
// any of its own profiles never fails and leaves no reference unreplaced.

#include "fuzz_util.h"
#include "radcam/core/error.h"
#include "radcam/study/plan.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace radcam;
  study::Plan plan;
  try {
    plan = study::ParsePlan(fuzz::Bytes(data, size), "plan.yaml");
  } catch (const Error&) {
    return 0;
  }
  if (plan.name.empty() || plan.steps.empty()) fuzz::Finding("a plan without a name or steps");
  for (const study::PlanStep& s : plan.steps) {
    if (s.run.empty() || s.run[0].empty() || s.run[0][0] == '-')
      fuzz::Finding("a step that is not a radcam command");
  }
  std::vector<std::string> profiles = {""};
  for (const study::PlanProfile& p : plan.profiles) profiles.push_back(p.name);
  for (const std::string& profile : profiles) {
    study::Plan x;
    try {
      x = study::Expand(plan, "/out", profile, {});
    } catch (const Error& e) {
      fuzz::Finding(std::string("a valid plan that does not expand: ") + e.what());
    }
    if (x.steps.size() != plan.steps.size()) fuzz::Finding("expansion changed the steps");
    for (std::size_t i = 0; i < x.steps.size(); ++i) {
      if (x.steps[i].run.size() != plan.steps[i].run.size())
        fuzz::Finding("expansion changed a command line's words");
    }
  }
  return 0;
}
