// The radcam command line. Each room adds its subcommand with a callback that may throw
// radcam::Error for bad input. The commands that need libtorch live in radcam-learn
// (learn_commands.h): radcam hands them over before parsing anything.

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <string_view>

#include <CLI/CLI.hpp>

#include "commands.h"
#include "learn_commands.h"
#include "run_cli.h"

namespace {

// The subcommand a command line names: the root takes only flags (--help, --version), so it is
// the first word that is not one.
const char* SubcommandOf(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (argv[i][0] != '-') return argv[i];
  }
  return nullptr;
}

// Replaces this process with radcam-learn beside this executable, with the same arguments.
int RunLearnCommand(const char* command, char** argv) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path learn =
      (ec ? std::filesystem::path(argv[0]) : self).parent_path() / "radcam-learn";
  execv(learn.c_str(), argv);
  std::cerr << "radcam: error: '" << command << "' runs in radcam-learn, which could not be "
            << "started from " << learn.string() << " (" << std::strerror(errno)
            << "): keep radcam-learn beside radcam\n";
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  const char* command = SubcommandOf(argc, argv);
  if (command && radcam::apps::LearnCommandDescription(command)) {
    return RunLearnCommand(command, argv);
  }
  CLI::App app;
  radcam::apps::SetUpRootApp(app);
  int exit_code = 0;
  radcam::apps::AddScenarioCommand(app);
  radcam::apps::AddGenerateCommand(app, &exit_code);
  radcam::apps::AddImportCommand(app);
  radcam::apps::AddExportCommand(app);
  radcam::apps::AddFormatsCommand(app);
  radcam::apps::AddStudyCommand(app);
  radcam::apps::AddDemoCommand(app);
  // radcam-learn's commands, so that --help lists them; never parsed here.
  for (const radcam::apps::LearnCommand& c : radcam::apps::kLearnCommands) {
    app.add_subcommand(c.name, c.description)->allow_extras();
  }
  return radcam::apps::RunCli(app, argc, argv, exit_code);
}
