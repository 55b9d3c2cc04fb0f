// radcam-learn: radcam's commands that need libtorch (learn_commands.h). radcam starts it with
// the user's arguments; run alone it behaves the same for these commands.

#include <CLI/CLI.hpp>

#include "commands.h"
#include "run_cli.h"

int main(int argc, char** argv) {
  CLI::App app;
  radcam::apps::SetUpRootApp(app);
  int exit_code = 0;
  radcam::apps::AddTrainCommand(app);
  radcam::apps::AddEvalCommand(app, &exit_code);
  radcam::apps::AddCalibrateCommand(app);
  radcam::apps::AddCompareCommand(app);
  radcam::apps::AddInspectCommand(app);
  radcam::apps::AddModelsCommand(app);
  radcam::apps::AddScoreCommand(app, &exit_code);
  return radcam::apps::RunCli(app, argc, argv, exit_code);
}
