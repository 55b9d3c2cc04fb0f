// The radcam command line. Each later room adds its subcommand (generate, train, eval,
// calibrate, inspect, demo) with a callback that may throw radcam::Error for bad input.

#include <exception>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "commands.h"
#include "radcam/core/error.h"
#include "radcam_version.h"

namespace {

// Exit codes: 0 success, 1 the job failed, 2 the command line was wrong.
constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "radcam: synthetic highway traffic data (SUMO, OSMesa, a statistical traffic radar) and "
      "the coarse + fine CNN cascade for targetless radar-camera rotation calibration.",
      "radcam"};
  app.set_version_flag("--version", std::string("radcam ") + RADCAM_VERSION);
  app.require_subcommand(0, 1);
  int exit_code = 0;
  radcam::apps::AddScenarioCommand(app);
  radcam::apps::AddGenerateCommand(app, &exit_code);
  radcam::apps::AddInspectCommand(app);
  radcam::apps::AddImportCommand(app);
  radcam::apps::AddTrainCommand(app);
  radcam::apps::AddEvalCommand(app, &exit_code);
  radcam::apps::AddCalibrateCommand(app);
  radcam::apps::AddCompareCommand(app);
  radcam::apps::AddDemoCommand(app);
  radcam::apps::AddExportCommand(app);
  radcam::apps::AddModelsCommand(app);
  radcam::apps::AddScoreCommand(app, &exit_code);
  radcam::apps::AddFormatsCommand(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "radcam: error: " << e.what() << "\nRun 'radcam --help' for usage.\n";
    return kExitUsage;
  } catch (const radcam::Error& e) {
    std::cerr << "radcam: error: " << e.what() << "\n";
    return kExitFailure;
  } catch (const std::exception& e) {
    std::cerr << "radcam: internal error: " << e.what() << "\n";
    return kExitFailure;
  }
  if (app.get_subcommands().empty()) std::cout << app.help();
  return exit_code;
}
