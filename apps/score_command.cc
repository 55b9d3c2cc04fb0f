// radcam score --suite NAME|FILE --calibrator CMD|builtin:NAME --out DIR [--jobs N]:
// any calibrator run on a suite's cases and scored against the truth (docs/score.md).

#include <filesystem>
#include <iostream>
#include <memory>

#include "commands.h"
#include "learn_commands.h"
#include "radcam/core/folder_lock.h"
#include "radcam/eval/score.h"
#include "radcam/scenarios/scenario.h"
#include "radcam/synth/generate.h"

namespace radcam::apps {
namespace {

// A set's dataset: the folder it names, or its scenario generated (seeded, resumable) under
// OUT/sets/NAME.
std::string DatasetFor(const eval::Suite& suite, const eval::SuiteSet& set,
                       const std::string& out) {
  namespace fs = std::filesystem;
  if (!set.dataset.empty()) {
    const fs::path p(set.dataset);
    return p.is_absolute() ? p.string() : (fs::path(suite.folder) / p).string();
  }
  ScenarioFile file = ScenarioFile::Open(set.scenario);
  file.Set("sampling.seed=" + std::to_string(set.seed));
  file.Set("sampling.episodes=" + std::to_string(set.episodes));
  file.Set("sampling.frames_per_episode=" + std::to_string(set.frames));
  for (const std::string& s : set.set) file.Set(s);
  const std::string folder = (fs::path(out) / "sets" / set.name).string();
  synth::GenerateOptions o;
  o.generator = "radcam score (suite " + suite.name + ", set " + set.name + ")";
  const synth::GenerateSummary s = synth::Generate(file, folder, o);
  std::cerr << "set " << set.name << ": " << s.in_all << " frames of " << set.scenario << " in "
            << folder << "\n";
  return folder;
}

}  // namespace

void AddScoreCommand(CLI::App& app, int* exit_code) {
  struct Args {
    std::string suite, calibrator = "builtin:identity", out;
    int jobs = 1, threads = 0;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("score", LearnCommandDescription("score"));
  cmd->add_option("--suite", args->suite, "a built-in suite's name or a suite file (YAML)")
      ->required();
  cmd->add_option("--calibrator", args->calibrator,
                  "builtin:identity, builtin:radcam:MODEL, builtin:radcam-refine:MODEL, "
                  "builtin:refine:MODEL, or a "
                  "command run per case with {case} and {out} (else appended as two arguments)")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "the run's folder (a second run resumes it)")->required();
  cmd->add_option("--jobs", args->jobs, "cases an external calibrator runs at once")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--threads", args->threads, "torch threads for builtin:radcam (0: all cores)")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([args, exit_code] {
    const FolderLock lock(args->out, "radcam score");
    const eval::Suite suite = eval::LoadSuite(args->suite);
    eval::ScoreOptions o;
    o.calibrator = args->calibrator;
    o.out = args->out;
    o.jobs = args->jobs;
    o.threads = args->threads;
    const eval::ScoreReport report = eval::Score(
        suite, o, [&](const eval::SuiteSet& set) { return DatasetFor(suite, set, args->out); },
        [](const std::string& line) { std::cerr << line << "\n"; });
    eval::WriteScoreReport(report, args->out);
    for (const eval::SetScore& s : report.sets) {
      std::printf("%s: %ld cases, %ld failed; median total %.2f deg (initial %.2f), p95 %.2f%s\n",
                  s.name.c_str(), s.cases, s.failures, s.median.total_deg,
                  s.initial_median.total_deg, s.p95.total_deg,
                  s.threshold_failures.empty() ? "" : " -- THRESHOLD FAILED");
    }
    std::printf("%s; report in %s/report.md, junit.xml\n", report.passed ? "passed" : "FAILED",
                args->out.c_str());
    if (!report.passed) *exit_code = 1;
  });
}

}  // namespace radcam::apps
