#pragma once

// A study as data: a plan file (YAML, strict like the scenarios) lists radcam command lines to
// run in order and how to assemble their results into one index.md. `radcam demo` is the plan
// experiments/demo.yaml; the long studies of bench/ are plans under experiments/ too, and
// `radcam study run NAME|FILE` runs any of them (runner.h; docs/studies.md).
//
//   name: demo
//   description: the whole study on the built-in scenarios
//   variables: [threads=0, train_frames=6000]   # ${threads} in the steps; --set NAME=VALUE
//   profiles:                                   # named sets of variables (--profile quick)
//     - {name: quick, set: [train_frames=60]}
//   steps:
//     - title: generate the training set
//       run: [generate, --scenario, a9-gantry, --out, "${out}/data/train", ...]
//       creates: ${out}/data/train/dataset.yaml  # optional: rerun if it has gone
//   index:                                      # index.md, part by part
//     - include: ${out}/table.md                # a markdown file a step wrote
//     - markdown: "## Calibration"              # text
//     - excerpt: ${out}/calibrate/T1.yaml       # the file's lines that start with a prefix
//       prefixes: [error_, trusted]
//     - timings: true                           # the steps' wall times
//     - say: "T1 from $[${out}/r/report.json:stages.initial.total] deg"  # markdown, printed too

#include <string>
#include <vector>

#include "radcam/core/config.h"
#include "radcam/core/validator.h"

namespace radcam::study {

struct PlanStep {
  std::string title;             // the progress line and the timings' row
  std::vector<std::string> run;  // a radcam command line without "radcam"
  std::string creates;           // a path the step makes; empty: none said

  template <class A>
  void Serialize(A* a) {
    a->Required("title");
    a->Visit("title", &title);
    a->Required("run");
    a->Visit("run", &run);
    a->Visit("creates", &creates);
  }
};

struct PlanProfile {
  std::string name;
  std::vector<std::string> set;  // NAME=VALUE, over the plan's variables

  template <class A>
  void Serialize(A* a) {
    a->Required("name");
    a->Visit("name", &name);
    a->Visit("set", &set);
  }
};

// One part of index.md: exactly one of include, markdown, excerpt, timings, say. In markdown and
// say, $[FILE:key.path] is the value at that key of a JSON or YAML file a step wrote (whole
// numbers as they are, others with two decimals), read when the index is written; say's text is
// also printed at the end.
struct IndexPart {
  std::string include;
  std::string markdown;
  std::string say;
  std::string excerpt;
  std::vector<std::string> prefixes;  // excerpt's line prefixes; empty: every line
  bool timings = false;

  template <class A>
  void Serialize(A* a) {
    a->Visit("include", &include);
    a->Visit("markdown", &markdown);
    a->Visit("say", &say);
    a->Visit("excerpt", &excerpt);
    a->Visit("prefixes", &prefixes);
    a->Visit("timings", &timings);
  }
};

struct Plan {
  std::string name;  // required; the progress lines' prefix ("[demo 3/12]")
  std::string description;
  std::vector<std::string> variables;  // NAME=VALUE defaults; "out" is the run's folder
  std::vector<PlanProfile> profiles;
  std::vector<PlanStep> steps;  // at least one
  std::vector<IndexPart> index;

  template <class A>
  void Serialize(A* a) {
    a->Required("name");
    a->Visit("name", &name);
    a->Visit("description", &description);
    a->Visit("variables", &variables);
    a->Visit("profiles", &profiles);
    a->Required("steps");
    a->Visit("steps", &steps);
    a->Visit("index", &index);
  }
  // Names every field that is wrong (keys as in the file) and every ${NAME} no variable defines.
  void Validate(const Validator& v) const;
};

// The plans that ship in experiments/ (names without .yaml), sorted.
std::vector<std::string> BuiltinPlans();
// A shipped plan's name or a plan file's path. Throws radcam::Error naming the file, line and
// field for a bad plan, or the shipped names for an unknown one.
Plan LoadPlan(const std::string& name_or_path);
Plan ParsePlan(const std::string& yaml, const std::string& origin);  // origin names the text

// The plan with its variables set: the defaults, then the profile's, then `sets` (NAME=VALUE;
// a name the plan does not declare is refused), and ${out} = out; every ${NAME} replaced.
// Throws radcam::Error naming what is wrong.
Plan Expand(const Plan& plan, const std::string& out, const std::string& profile,
            const std::vector<std::string>& sets);

}  // namespace radcam::study
