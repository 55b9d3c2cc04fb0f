#pragma once

// A score suite (docs/score.md): the test sets a calibrator is scored on, the cases each gives,
// the decalibrations and the pass thresholds. Torch-free, so that the suite fuzzer
// (fuzz/suite_fuzzer.cc) reaches the same reader and checks as `radcam score`.

#include <cstdint>
#include <string>
#include <vector>

#include "radcam/core/validator.h"

namespace radcam::eval {

// One test set: a built-in scenario (or scenario file) generated with its seed, or a dataset on
// disk (generated or imported).
struct SuiteSet {
  std::string name;      // required; names its cases and its JUnit test suite
  std::string scenario;  // a built-in scenario's name or a scenario file
  std::string dataset;   // or a dataset folder (relative paths: from the suite file's folder)
  std::uint64_t seed = 1;
  int episodes = 1;
  int frames = 20;               // per episode
  std::vector<std::string> set;  // scenario overrides, as `generate --set` takes them

  template <class A>
  void Serialize(A* a) {
    a->Required("name");
    a->Visit("name", &name);
    a->Visit("scenario", &scenario);
    a->Visit("dataset", &dataset);
    a->Visit("seed", &seed);
    a->Visit("episodes", &episodes);
    a->Visit("frames", &frames);
    a->Visit("set", &set);
  }
};

// What a set must reach; a negative value is no threshold.
struct SuiteThresholds {
  double median_total_deg = -1;
  double p95_total_deg = -1;
  double max_failure_share = 0;  // of the cases, [0, 1]

  template <class A>
  void Serialize(A* a) {
    a->Visit("median_total_deg", &median_total_deg);
    a->Visit("p95_total_deg", &p95_total_deg);
    a->Visit("max_failure_share", &max_failure_share);
  }
};

struct Suite {
  std::string name;  // required
  std::string description;
  std::vector<SuiteSet> sets;
  int cases_per_set = 10;
  // 1: one frame per case (the paper's single-frame protocol); N: N consecutive frames of one
  // station; 0: all of a station's frames in the set.
  int frames_per_case = 1;
  // Each case's decalibration: tilt, pan and roll uniform within +-these (degrees, the paper's
  // ranges by default) on the camera side, and a translation N(0, translation_m) per axis.
  double tilt_deg = 10, pan_deg = 10, roll_deg = 5;
  double translation_m = 0.1;
  std::uint64_t seed = 1;     // the cases' frames and decalibrations
  double time_limit_s = 300;  // per case, for an external calibrator
  // Each case's frames also in these layouts of other tools (formats/registry.h: kitti-radar,
  // nuscenes, openlabel), under CASE/NAME/, their extrinsic the initial one.
  std::vector<std::string> exports = {"kitti-radar"};
  SuiteThresholds thresholds;
  std::string folder;  // not in the file: where it was read from (relative dataset paths)

  template <class A>
  void Serialize(A* a) {
    a->Required("name");
    a->Visit("name", &name);
    a->Visit("description", &description);
    a->Required("sets");
    a->Visit("sets", &sets);
    a->Visit("cases_per_set", &cases_per_set);
    a->Visit("frames_per_case", &frames_per_case);
    a->Visit("tilt_deg", &tilt_deg);
    a->Visit("pan_deg", &pan_deg);
    a->Visit("roll_deg", &roll_deg);
    a->Visit("translation_m", &translation_m);
    a->Visit("seed", &seed);
    a->Visit("time_limit_s", &time_limit_s);
    a->Visit("exports", &exports);
    a->Visit("thresholds", &thresholds);
  }
  void Validate(const Validator& v) const;
};

// A built-in suite's name (suites/NAME.yaml) or a suite file. Throws radcam::Error naming the
// file, line and key of an unknown key, a wrong type or an invalid value.
Suite LoadSuite(const std::string& name_or_path);
// The same for a suite's text; `name` is the file its messages name. `folder` is left empty.
Suite ParseSuite(const std::string& yaml, const std::string& name);
// The built-in suites' names.
std::vector<std::string> BuiltinSuites();

}  // namespace radcam::eval
