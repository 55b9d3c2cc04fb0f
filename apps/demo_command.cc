// radcam demo [--out out/demo] [--quick] [--threads N]: the plan experiments/demo.yaml (its quick
// profile with --quick) through the study runner; option parsing only.

#include <memory>

#include "commands.h"
#include "radcam/study/runner.h"

namespace radcam::apps {

void AddDemoCommand(CLI::App& app) {
  struct Args {
    std::string out;
    bool quick = false;
    int threads = 0;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "demo",
      "The whole study on the built-in scenarios (generate, train, eval on T1 and T2, "
      "calibrate), written to one folder with an index.md; rerun to resume");
  cmd->add_option("--out", args->out, "output folder (default: out/demo, or out/demo-quick)");
  cmd->add_flag("--quick", args->quick, "a tiny plan (about a minute): checks the set-up only");
  cmd->add_option("--threads", args->threads, "torch threads (0: the cores other work leaves idle)")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([args] {
    const std::string out = !args->out.empty() ? args->out
                            : args->quick      ? "out/demo-quick"
                                               : "out/demo";
    RunStudyCommand("demo", out, args->quick ? "quick" : "",
                    {"threads=" + std::to_string(args->threads)});
  });
}

}  // namespace radcam::apps
