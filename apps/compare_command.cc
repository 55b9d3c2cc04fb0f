// radcam compare --report LABEL=DIR ... --out index.md [--title TEXT]: one table over several
// eval reports (the demo's index, a generalisation study, two models side by side); with
// --score LABEL=DIR ... a leaderboard of radcam score runs and its picture (OUT.png).

#include <filesystem>
#include <iostream>
#include <memory>

#include "commands.h"
#include "learn_commands.h"
#include "radcam/core/csv.h"
#include "radcam/core/error.h"
#include "radcam/eval/compare.h"
#include "radcam/eval/score.h"

namespace radcam::apps {

void AddCompareCommand(CLI::App& app) {
  struct Args {
    std::vector<std::string> reports, scores;
    std::string out, title = "radcam evaluation reports";
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("compare", LearnCommandDescription("compare"));
  cmd->add_option("--report", args->reports,
                  "LABEL=DIR (repeatable): a row and its report folder (split at the last '=')");
  cmd->add_option("--score", args->scores,
                  "LABEL=DIR (repeatable): a calibrator's radcam score run, for a leaderboard");
  cmd->add_option("--out", args->out, "the markdown file to write")->required();
  cmd->add_option("--title", args->title, "the page's title");
  cmd->callback([args] {
    if (args->reports.empty() == args->scores.empty()) {
      throw Error("compare: give --report (eval reports) or --score (score runs), not both");
    }
    std::vector<eval::ReportRow> rows;
    for (const std::string& r : args->reports.empty() ? args->scores : args->reports) {
      // The last '=': a label may hold one ("z = 0"), a report folder hardly ever.
      const auto eq = r.rfind('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == r.size())
        throw Error((args->reports.empty() ? "--score '" : "--report '") + r +
                    "': expected LABEL=DIR");
      rows.push_back({r.substr(0, eq), r.substr(eq + 1)});
    }
    if (!args->scores.empty()) {
      std::vector<std::pair<std::string, std::string>> runs;
      for (const eval::ReportRow& r : rows) runs.emplace_back(r.label, r.folder);
      const std::string picture =
          std::filesystem::path(args->out).replace_extension(".png").string();
      WriteFileAtomically(args->out, eval::Leaderboard(runs, args->title, picture));
      std::printf("%zu score runs ranked in %s (picture %s)\n", runs.size(), args->out.c_str(),
                  picture.c_str());
      return;
    }
    eval::CompareOptions o;
    o.title = args->title;
    const std::filesystem::path out(args->out);
    o.relative_to = out.has_parent_path() ? out.parent_path().string() : ".";
    WriteFileAtomically(args->out, eval::CompareReports(rows, o));
    std::printf("%zu reports compared in %s\n", rows.size(), args->out.c_str());
  });
}

}  // namespace radcam::apps
