// radcam study list                      the shipped plans (experiments/), one line each
// radcam study run NAME|FILE [--out DIR] [--profile NAME] [--set NAME=VALUE ...]
//                                        runs or resumes a plan (study/, docs/studies.md)

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "commands.h"
#include "radcam/core/error.h"
#include "radcam/study/runner.h"

namespace radcam::apps {

study::RunSummary RunStudyCommand(const std::string& plan_name, const std::string& out,
                                  const std::string& profile,
                                  const std::vector<std::string>& sets) {
  const auto start = std::chrono::steady_clock::now();
  const study::Plan plan = study::LoadPlan(plan_name);
  study::RunOptions o;
  std::error_code ec;
  o.radcam = std::filesystem::read_symlink("/proc/self/exe", ec).string();
  if (ec) throw Error("cannot find the radcam executable (/proc/self/exe): " + ec.message());
  o.out = std::filesystem::absolute(out).string();
  const study::RunSummary s = study::RunPlan(study::Expand(plan, o.out, profile, sets), o);
  std::printf("%s%s finished in %.0f s\n", s.Report().c_str(), plan.name.c_str(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  if (!s.said.empty()) std::printf("\n%s", s.said.c_str());
  return s;
}

void AddStudyCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "study", "Run a study plan (experiments/*.yaml or a file); rerun to resume");
  cmd->require_subcommand(1);
  CLI::App* list = cmd->add_subcommand("list", "The shipped plans, one line each");
  list->callback([] {
    for (const std::string& name : study::BuiltinPlans()) {
      std::printf("%-22s %s\n", name.c_str(), study::LoadPlan(name).description.c_str());
    }
  });
  struct Args {
    std::string plan, out, profile;
    std::vector<std::string> sets;
  };
  auto args = std::make_shared<Args>();
  CLI::App* run = cmd->add_subcommand("run", "Run or resume a plan's steps, then write index.md");
  run->add_option("plan", args->plan, "a shipped plan's name (radcam study list) or a file")
      ->required();
  run->add_option("--out", args->out, "the run's folder (default: out/NAME[-PROFILE])");
  run->add_option("--profile", args->profile, "one of the plan's profiles (its variables)");
  run->add_option("--set", args->sets, "NAME=VALUE (repeatable): one of the plan's variables");
  run->callback([args] {
    std::string out = args->out;
    if (out.empty()) {
      const study::Plan plan = study::LoadPlan(args->plan);
      out = "out/" + plan.name + (args->profile.empty() ? "" : "-" + args->profile);
    }
    RunStudyCommand(args->plan, out, args->profile, args->sets);
  });
}

}  // namespace radcam::apps
