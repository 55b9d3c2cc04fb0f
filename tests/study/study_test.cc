// Plans (strict loading, variables, profiles) and the runner, whose steps are real radcam
// processes (generate and scenario on tiny inputs).

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "../testing/temp_dir.h"
#include "radcam/core/error.h"
#include "radcam/study/plan.h"
#include "radcam/study/runner.h"

namespace radcam::study {
namespace {

namespace fs = std::filesystem;

std::string ErrorOf(const std::string& yaml) {
  try {
    ParsePlan(yaml, "plan.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

std::string Read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Two steps: a tiny dataset (its size and frames variables) and the scenario printed; the
// index quotes the dataset's name line and the timings.
constexpr const char* kTwoSteps = R"(name: tiny
variables: [frames=2, width=48, which=a9-gantry]
profiles:
  - {name: more, set: [frames=3]}
steps:
  - title: generate ${frames} frames
    run: [generate, --scenario, a9-gantry, --out, "${out}/d", --frames, "${frames}",
          --set, "sampling.image_width_px=${width}", --set, sampling.image_height_px=30]
    creates: ${out}/d/dataset.yaml
  - title: print the scenario
    run: [scenario, "${which}"]
index:
  - markdown: "# tiny"
  - say: "made $[${out}/d/dataset.yaml:name] with seed $[${out}/d/dataset.yaml:seed]"
  - excerpt: ${out}/d/dataset.yaml
    prefixes: ["name:"]
  - timings: true
)";

GTEST_TEST(Plan, UnknownKeyIsNamedWithItsLine) {
  const std::string e =
      ErrorOf("name: p\nsteps:\n  - title: a\n    run: [scenario]\n    runs: [x]\n");
  EXPECT_NE(e.find("plan.yaml:5"), std::string::npos) << e;
  EXPECT_NE(e.find("runs"), std::string::npos) << e;
}

GTEST_TEST(Plan, UndeclaredVariableAndBadReferencesAreNamed) {
  std::string e =
      ErrorOf("name: p\nsteps:\n  - title: a\n    run:\n      - scenario\n      - \"${nope}\"\n");
  EXPECT_EQ(e.rfind("plan.yaml:6: ", 0), 0u) << e;
  EXPECT_NE(e.find("steps[0].run[1]: ${nope} is not a variable of the plan"), std::string::npos)
      << e;
  e = ErrorOf("name: p\nsteps:\n  - title: \"${a b}\"\n    run: [scenario]\n");
  EXPECT_NE(e.find("steps[0].title: '${a b}' is not a ${NAME} reference"), std::string::npos) << e;
  e = ErrorOf("name: p\nvariables: [out=x]\nsteps:\n  - {title: a, run: [scenario]}\n");
  EXPECT_NE(e.find("variables[0]: 'out' is the run's folder"), std::string::npos) << e;
  e = ErrorOf("name: p\nsteps:\n  - {title: a, run: [--help]}\n");
  EXPECT_NE(e.find("steps[0].run must start with a radcam command"), std::string::npos) << e;
  e = ErrorOf(
      "name: p\nsteps:\n  - {title: a, run: [scenario]}\nindex:\n  - {markdown: x, "
      "timings: true}\n");
  EXPECT_NE(e.find("index[0]: give exactly one of"), std::string::npos) << e;
  e = ErrorOf("name: p\nsteps: []\n");
  EXPECT_NE(e.find("steps must list at least one step"), std::string::npos) << e;
}

GTEST_TEST(Plan, ProfileThenSetsOverrideTheDefaults) {
  const Plan p = ParsePlan(kTwoSteps, "tiny.yaml");
  Plan x = Expand(p, "/o", "", {});
  EXPECT_EQ(x.steps[0].title, "generate 2 frames");
  EXPECT_EQ(x.steps[0].run[4], "/o/d");
  EXPECT_EQ(x.steps[0].run[8], "sampling.image_width_px=48");
  EXPECT_EQ(x.steps[0].creates, "/o/d/dataset.yaml");
  x = Expand(p, "/o", "more", {"width=64"});
  EXPECT_EQ(x.steps[0].run[6], "3");
  EXPECT_EQ(x.steps[0].run[8], "sampling.image_width_px=64");
  x = Expand(p, "/o", "more", {"frames=5"});  // a --set wins over the profile
  EXPECT_EQ(x.steps[0].run[6], "5");
  try {
    Expand(p, "/o", "", {"height=3"});
    ADD_FAILURE() << "an undeclared variable was set";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("has no variable 'height' (frames, which, width)"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(Expand(p, "/o", "less", {}), Error);
}

GTEST_TEST(Plan, EveryShippedPlanLoadsWithEachProfile) {
  const std::vector<std::string> names = BuiltinPlans();
  ASSERT_FALSE(names.empty());
  EXPECT_NE(std::find(names.begin(), names.end(), "demo"), names.end());
  for (const std::string& name : names) {
    const Plan p = LoadPlan(name);
    EXPECT_EQ(p.name, name) << "a shipped plan's name is its file's";
    EXPECT_FALSE(Expand(p, "/o", "", {}).steps.empty());
    for (const PlanProfile& profile : p.profiles) Expand(p, "/o", profile.name, {});
  }
  try {
    LoadPlan("no-such-plan");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("neither a file nor a shipped plan (accuracy, demo, ego"),
              std::string::npos)
        << e.what();
  }
}

// What `radcam ARGS --help` prints.
std::string HelpOf(const std::string& args) {
  const std::string command = std::string(RADCAM_BINARY) + " " + args + " --help 2>&1";
  std::FILE* pipe = ::popen(command.c_str(), "r");
  std::string text;
  char buffer[4096];
  for (std::size_t n; pipe && (n = std::fread(buffer, 1, sizeof(buffer), pipe)) > 0;)
    text.append(buffer, n);
  if (pipe) ::pclose(pipe);
  return text;
}

// A shipped plan's step that names an option its command does not have fails hours into a
// study: every option of every step (with each profile) is one that the command's help lists.
GTEST_TEST(Plan, EveryShippedStepNamesOnlyOptionsItsCommandHas) {
  std::map<std::string, std::string> help;  // by command
  for (const std::string& name : BuiltinPlans()) {
    const Plan p = LoadPlan(name);
    std::vector<std::string> profiles{""};
    for (const PlanProfile& profile : p.profiles) profiles.push_back(profile.name);
    for (const std::string& profile : profiles) {
      for (const PlanStep& step : Expand(p, "/o", profile, {}).steps) {
        ASSERT_FALSE(step.run.empty());
        std::string command = step.run[0];
        if (!help.count(command)) help[command] = HelpOf(command);
        // A command with subcommands (study run, models pack): the subcommand's options.
        if (step.run.size() > 1 && help[command].find("Subcommands:") != std::string::npos) {
          command += " " + step.run[1];
          if (!help.count(command)) help[command] = HelpOf(command);
        }
        ASSERT_NE(help[command].find("Usage:"), std::string::npos)
            << name << ": '" << step.title << "': radcam " << command << " --help printed "
            << help[command];
        for (const std::string& word : step.run) {
          if (word.rfind("--", 0) != 0) continue;
          const std::regex listed("(^|[ ,])" + word + "([ ,=]|$)", std::regex::multiline);
          EXPECT_TRUE(std::regex_search(help[command], listed))
              << name << (profile.empty() ? "" : " --profile " + profile) << ": step '"
              << step.title << "': radcam " << command << " has no option " << word;
        }
      }
    }
  }
  EXPECT_GT(help.size(), 3u);
}

class RunnerTest : public test::TempDirTest {};

TEST_F(RunnerTest, RunsTheStepsWritesTheIndexAndResumes) {
  const Plan p = ParsePlan(kTwoSteps, "tiny.yaml");
  const RunOptions o{RADCAM_BINARY, (dir_ / "run").string()};
  RunSummary s = RunPlan(Expand(p, o.out, "", {}), o);
  ASSERT_EQ(s.steps.size(), 2u);
  EXPECT_FALSE(s.steps[0].skipped);
  ASSERT_TRUE(fs::exists(dir_ / "run/d/dataset.yaml"));
  const std::string index = Read(s.index);
  EXPECT_EQ(index.rfind("# tiny\n", 0), 0u) << index;
  EXPECT_NE(index.find("```\nname: \"a9-gantry\"\n```"), std::string::npos) << index;
  EXPECT_NE(index.find("| generate 2 frames | "), std::string::npos) << index;
  // A say part: in the index, and in what the run says at its end, with the files' values.
  EXPECT_NE(index.find("made a9-gantry with seed 1\n"), std::string::npos) << index;
  EXPECT_EQ(s.said, "made a9-gantry with seed 1\n");

  // Again: both done before. A changed command line runs its step again; so does a step whose
  // output has gone.
  s = RunPlan(Expand(p, o.out, "", {}), o);
  EXPECT_TRUE(s.steps[0].skipped && s.steps[1].skipped);
  EXPECT_NE(Read(s.index).find("| generate 2 frames | done before |"), std::string::npos);
  s = RunPlan(Expand(p, o.out, "", {"which=a9-gantry-b"}), o);
  EXPECT_TRUE(s.steps[0].skipped);
  EXPECT_FALSE(s.steps[1].skipped);
  fs::remove_all(dir_ / "run/d");
  s = RunPlan(Expand(p, o.out, "", {"which=a9-gantry-b"}), o);
  EXPECT_FALSE(s.steps[0].skipped);
  EXPECT_TRUE(s.steps[1].skipped);
  EXPECT_TRUE(fs::exists(dir_ / "run/d/dataset.yaml"));
}

TEST_F(RunnerTest, AFailingStepIsNamedWithItsCommandAndRunsAgainNextTime) {
  const Plan p = ParsePlan(kTwoSteps, "tiny.yaml");
  const RunOptions o{RADCAM_BINARY, (dir_ / "run").string()};
  try {
    RunPlan(Expand(p, o.out, "", {"which=no-such-scenario"}), o);
    ADD_FAILURE() << "the failing step was not reported";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("step 2 (print the scenario) failed with exit code 1 (the step was: radcam "
                     "scenario no-such-scenario); run radcam study run tiny again"),
              std::string::npos)
        << m;
  }
  EXPECT_TRUE(fs::exists(dir_ / "run/.study/01.done"));
  EXPECT_FALSE(fs::exists(dir_ / "run/.study/02.done"));
  EXPECT_FALSE(fs::exists(dir_ / "run/index.md"));
}

}  // namespace
}  // namespace radcam::study
