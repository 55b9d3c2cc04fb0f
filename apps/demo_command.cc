// radcam demo [--out out/demo] [--quick] [--threads N]: option parsing only; the study is in
// demo.h.

#include <chrono>
#include <cstdio>
#include <memory>

#include "commands.h"
#include "demo.h"
#include "learn_commands.h"

namespace radcam::apps {

void AddDemoCommand(CLI::App& app) {
  auto args = std::make_shared<DemoOptions>();
  CLI::App* cmd = app.add_subcommand("demo", LearnCommandDescription("demo"));
  cmd->add_option("--out", args->out, "output folder (default: out/demo, or out/demo-quick)");
  cmd->add_flag("--quick", args->quick, "a tiny plan (about a minute): checks the set-up only");
  cmd->add_option("--threads", args->threads, "torch threads (0: the cores other work leaves idle)")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([args] {
    const auto start = std::chrono::steady_clock::now();
    const std::string index = RunDemo(*args);
    std::printf("demo finished in %.0f s: %s\n",
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                index.c_str());
  });
}

}  // namespace radcam::apps
