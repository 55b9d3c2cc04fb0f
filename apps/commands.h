#pragma once

// Each subcommand registers itself on the root app; its callback throws radcam::Error for bad
// input (main turns that into a message and exit status 1).

#include <cstdlib>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "radcam/core/archive.h"
#include "radcam/core/error.h"
#include "radcam/study/runner.h"

namespace radcam::apps {

// An option over a closed set takes the names of the enum's EnumNames table (the one the config
// archive reads and writes): EnumNameList for CLI::IsMember, EnumFromName once it has passed.
template <class E>
std::vector<std::string> EnumNameList() {
  std::vector<std::string> names;
  for (const auto& [value, name] : EnumNames(E{})) names.emplace_back(name);
  return names;
}
template <class E>
E EnumFromName(const std::string& name) {
  for (const auto& [value, n] : EnumNames(E{})) {
    if (n == name) return value;
  }
  return E{};
}

// A seed option: decimal digits without leading zeros (CLI11 reads "010" as octal), at most
// 2^64 - 1 (CLI11 alone wraps "-3" into 2^64 - 3).
inline const CLI::Validator kSeed(
    [](const std::string& text) -> std::string {
      const std::string max = "18446744073709551615";
      const bool digits =
          !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
      if (!digits || (text.size() > 1 && text[0] == '0') || text.size() > max.size() ||
          (text.size() == max.size() && text > max)) {
        return "expected a decimal integer in [0, 2^64 - 1], got '" + text + "'";
      }
      return "";
    },
    "UINT64");

// --refine-height of calibrate and eval: metres above the road, or auto (estimated); sets
// RefineOptions' road_offset_m or estimate_road_offset. Throws radcam::Error naming the option.
template <class RefineOptions>
void SetRefineHeight(const std::string& text, RefineOptions* options) {
  if (text == "auto") {
    options->estimate_road_offset = true;
    return;
  }
  char* end = nullptr;
  options->road_offset_m = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0')
    throw Error("--refine-height: expected metres or auto, got '" + text + "'");
}

void AddScenarioCommand(CLI::App& app);
void AddInspectCommand(CLI::App& app);
void AddImportCommand(CLI::App& app);
void AddTrainCommand(CLI::App& app);
void AddEvalCommand(CLI::App& app, int* exit_code);
void AddCalibrateCommand(CLI::App& app);
void AddCompareCommand(CLI::App& app);
void AddDemoCommand(CLI::App& app);
void AddExportCommand(CLI::App& app);
void AddModelsCommand(CLI::App& app);
void AddScoreCommand(CLI::App& app, int* exit_code);
void AddFormatsCommand(CLI::App& app);
void AddStudyCommand(CLI::App& app);
// Loads a plan, sets its variables and runs it into `out` (the study and demo commands).
study::RunSummary RunStudyCommand(const std::string& plan, const std::string& out,
                                  const std::string& profile, const std::vector<std::string>& sets);
// Sets *exit_code (e.g. 130 when interrupted) after running.
void AddGenerateCommand(CLI::App& app, int* exit_code);

}  // namespace radcam::apps
