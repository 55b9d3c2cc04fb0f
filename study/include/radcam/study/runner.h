#pragma once

// Runs an expanded plan (plan.h): each step a child radcam process, so its progress and errors
// are what a user running the step alone sees. Resumable: a step that finished is stamped
// (OUT/.study/NN.done, holding its command line) and skipped when the plan is run again with
// the same command line, unless the path it `creates` has gone; an interrupted or failed step
// runs again (radcam's commands resume their own work: datasets, training).

#include <string>
#include <vector>

#include "radcam/study/plan.h"

namespace radcam::study {

struct RunOptions {
  std::string radcam;  // the radcam executable the steps run
  std::string out;     // the run's folder (the plan's ${out}); locked while it runs
};

struct StepRun {
  std::string title;
  double seconds = 0;
  bool skipped = false;  // done before
};

struct RunSummary {
  std::vector<StepRun> steps;
  std::string index;           // the index.md written
  std::string said;            // the index's say parts, for the end of the run's output
  std::string Report() const;  // one line per step, then the index's path
};

// Throws radcam::Error naming the step that failed, how, and its command line.
RunSummary RunPlan(const Plan& expanded, const RunOptions& options);

}  // namespace radcam::study
