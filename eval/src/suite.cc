#include "radcam/eval/suite.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <set>

#include "radcam/core/config.h"
#include "radcam/core/error.h"
#include "radcam/core/file.h"
#include "radcam/formats/registry.h"

namespace radcam::eval {
namespace {

namespace fs = std::filesystem;

Suite ReadSuite(const ConfigDocument& doc) {
  Suite suite;
  doc.Read(&suite);
  const Validator v;
  suite.Validate(v);
  if (!v.ok()) doc.ThrowInvalid(v);
  return suite;
}

}  // namespace

void Suite::Validate(const Validator& v) const {
  if (name.empty()) v.Fail("name", " must not be empty");
  if (sets.empty()) v.Fail("sets", " must name at least one test set");
  std::set<std::string> names;
  for (std::size_t i = 0; i < sets.size(); ++i) {
    const SuiteSet& s = sets[i];
    const Validator sv = v.Scope("sets[" + std::to_string(i) + "]");  // the origins' form
    if (!IsPlainName(s.name)) {
      sv.Fail("name", " must be letters, digits, '-', '_' or '.', got '" + s.name + "'");
    }
    if (!names.insert(s.name).second) sv.Fail("name", " '" + s.name + "' is used twice");
    if (s.scenario.empty() == s.dataset.empty()) {
      sv.Fail(s.scenario.empty() ? "scenario" : "dataset",
              ": give exactly one of scenario and dataset");
    }
    sv.InRange("episodes", s.episodes, 1, 10000, "");
    sv.InRange("frames", s.frames, 1, 1000000, "frames per episode");
  }
  v.InRange("cases_per_set", cases_per_set, 1, 100000, "");
  v.InRange("frames_per_case", frames_per_case, 0, 100000, "frames (0: a whole station)");
  v.InRange("tilt_deg", tilt_deg, 0, 45, "degrees");
  v.InRange("pan_deg", pan_deg, 0, 45, "degrees");
  v.InRange("roll_deg", roll_deg, 0, 45, "degrees");
  v.InRange("translation_m", translation_m, 0, 10, "metres");
  v.InRange("time_limit_s", time_limit_s, 0.1, 86400, "seconds");
  v.InRange("thresholds.max_failure_share", thresholds.max_failure_share, 0, 1, "");
  const std::vector<std::string> known = Names(Exporters());
  for (const std::string& e : exports) {
    if (std::find(known.begin(), known.end(), e) == known.end()) {
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
      v.Fail("exports", ": '" + e + "' is not a layout radcam exports (" + list + ")");
    }
  }
}

std::vector<std::string> BuiltinSuites() { return YamlNamesIn(RADCAM_SUITE_DIR); }

Suite LoadSuite(const std::string& name_or_path) {
  const std::string path = FileOrShipped(name_or_path, RADCAM_SUITE_DIR, "suite", "built-in");
  Suite suite = ReadSuite(ConfigDocument::FromFile(path));
  suite.folder = fs::absolute(path).parent_path().string();
  return suite;
}

Suite ParseSuite(const std::string& yaml, const std::string& name) {
  return ReadSuite(ConfigDocument::FromString(yaml, name));
}

}  // namespace radcam::eval
