#pragma once

// The whole study of `radcam demo` on the built-in scenarios, as a newcomer
// should first see it. Training, validation and test set T1 from the default gantry (T1 from
// another time window and seed), test set T2 from the unseen gantry; the cascade trained on a
// small budget (fixed epochs, capped in minutes); random and static protocols on T1 and T2; a
// calibration of T1's station from a known decalibration; and an index.md linking every table and
// picture.
//
// Each step runs this same binary's subcommand in a child process, so its progress and errors are
// exactly what a user running the step alone sees. Every step resumes: an interrupted demo run
// again continues where it stopped (datasets resume, training resumes from its checkpoints).

#include <string>

namespace radcam::apps {

struct DemoOptions {
  std::string out;     // the demo's folder; empty: out/demo, or out/demo-quick with `quick`
  bool quick = false;  // a tiny plan (about a minute) that checks the set-up only
  int threads = 0;     // torch threads per step; 0: the cores other work leaves idle
};

// Runs (or resumes) every step and writes index.md; returns its path. Throws radcam::Error
// naming the step that failed and the command to rerun it.
std::string RunDemo(const DemoOptions& options);

}  // namespace radcam::apps
