// A score suite file (eval/src/suite.cc, docs/score.md): a named error, or a suite whose every
// value `radcam score` relies on holds: at least one set, unique set names, exactly one of
// scenario and dataset per set, counts and ranges within their bounds.

#include <set>

#include "fuzz_util.h"
#include "radcam/core/error.h"
#include "radcam/eval/suite.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace radcam;
  eval::Suite suite;
  try {
    suite = eval::ParseSuite(fuzz::Bytes(data, size), "suite.yaml");
  } catch (const Error&) {
    return 0;
  }
  if (suite.name.empty() || suite.sets.empty()) fuzz::Finding("a suite without a name or sets");
  std::set<std::string> names;
  for (const eval::SuiteSet& s : suite.sets) {
    if (s.name.empty() || !names.insert(s.name).second) fuzz::Finding("a set name empty or twice");
    if (s.scenario.empty() == s.dataset.empty()) fuzz::Finding("a set with both or neither source");
    if (s.episodes < 1 || s.frames < 1) fuzz::Finding("a set without frames");
    if (s.name.find('/') != std::string::npos) fuzz::Finding("a set name that is a path");
  }
  if (suite.cases_per_set < 1 || suite.frames_per_case < 0) fuzz::Finding("no cases");
  if (!(suite.tilt_deg >= 0 && suite.tilt_deg <= 45) || !(suite.pan_deg >= 0) ||
      !(suite.roll_deg >= 0) || !(suite.translation_m >= 0) || !(suite.time_limit_s > 0))
    fuzz::Finding("a decalibration range or time limit out of its bounds");
  if (!(suite.thresholds.max_failure_share >= 0 && suite.thresholds.max_failure_share <= 1))
    fuzz::Finding("a failure share outside [0, 1]");
  return 0;
}
