#pragma once

// Scoring any radar-camera calibrator on radcam's data (docs/score.md): a suite names test sets,
// how many cases each gives, how many frames a case holds and the decalibrations; every case is
// a folder with those frames and a decalibrated initial extrinsic in the forms other tools read;
// the calibrator (a command, or one of radcam's own) answers with a corrected extrinsic, which is
// scored against the truth radcam kept back.

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "radcam/core/rotation.h"
#include "radcam/eval/suite.h"

namespace radcam::eval {

struct ScoreOptions {
  // "builtin:identity" (the initial extrinsic: the floor), "builtin:radcam:MODEL" (the cascade
  // with a shipped model's name or a model folder, corrections averaged over the case's frames),
  // "builtin:radcam-refine:MODEL" (the same, then refined: fixed stations), or a shell command run
  // per case with {case} and {out} replaced by the case folder and the answer's path (appended as
  // two arguments when it names neither).
  std::string calibrator = "builtin:identity";
  std::string out;  // the run's folder: cases/, report.json, report.md, junit.xml
  int jobs = 1;     // external cases run at once
  int threads = 0;  // torch threads for the built-in cascade
};

// One case's outcome.
struct CaseResult {
  std::string set, id;  // id: "SET-007"
  int frames = 0;
  TiltPanRoll decalibration;  // what was applied, degrees
  bool ok = false;            // an answer was read and scored
  std::string failure;        // why not: "crashed (exit 3)", "timed out after 5 s", ...
  std::string stderr_tail;    // the calibrator's last lines on stderr
  RotationError initial, error;
  double translation_error_m = 0;
  double seconds = 0;
};

struct SetScore {
  std::string name;
  long cases = 0, failures = 0;
  // Over the scored cases, degrees: per axis and total.
  RotationError median, mean, p95, initial_median;
  double seconds_per_case = 0;
  std::vector<std::string> threshold_failures;  // "median total 2.31 > 2.00 deg"
};

struct ScoreReport {
  std::string suite, calibrator;
  std::vector<SetScore> sets;
  std::vector<CaseResult> cases;
  bool passed = true;  // every set within its thresholds
};

// Runs every case of the suite (cases with a result from an earlier run are read back, not run
// again). `dataset_for` gives the dataset folder of a set (generating a scenario set where
// needed). Throws radcam::Error for a bad suite or calibrator name; a calibrator's failures are
// results, not errors.
ScoreReport Score(const Suite& suite, const ScoreOptions& options,
                  const std::function<std::string(const SuiteSet&)>& dataset_for,
                  const std::function<void(const std::string&)>& log);

// report.json, report.md and junit.xml into `folder`.
void WriteScoreReport(const ScoreReport& report, const std::string& folder);

// Several calibrators' score runs side by side (radcam compare on score folders): a leaderboard
// in Markdown, one row per run and per set its median total, p95 total and failures, ranked by
// the mean over the sets of the median total; and, when picture_path is not empty, a bar chart
// of the median totals per set (PNG), linked from the table. `rows` are (label, run folder);
// all runs must be of the same suite. Throws radcam::Error naming a folder whose report.json is
// missing or not a score report.
std::string Leaderboard(const std::vector<std::pair<std::string, std::string>>& rows,
                        const std::string& title, const std::string& picture_path);

}  // namespace radcam::eval
