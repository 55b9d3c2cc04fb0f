#pragma once

// Each subcommand registers itself on the root app; its callback throws radcam::Error for bad
// input (main turns that into a message and exit status 1).

#include <CLI/CLI.hpp>

namespace radcam::apps {

void AddScenarioCommand(CLI::App& app);

}  // namespace radcam::apps
