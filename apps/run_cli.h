#pragma once

#include <CLI/CLI.hpp>

namespace radcam::apps {

// Parses and runs `app` (radcam's root) with radcam's exit codes: 0 success, 1 the job failed
// (radcam::Error: the message alone), 2 the command line was wrong; *exit_code is what a
// command's callback set (e.g. 130 when interrupted). No subcommand prints the help.
int RunCli(CLI::App& app, int argc, char** argv, const int& exit_code);

// The root app both executables build: radcam's name, description and --version.
void SetUpRootApp(CLI::App& app);

}  // namespace radcam::apps
