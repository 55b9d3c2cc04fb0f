#include "run_cli.h"

#include <exception>
#include <iostream>
#include <string>

#include "radcam/core/error.h"
#include "radcam_version.h"

namespace radcam::apps {
namespace {

constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;

}  // namespace

void SetUpRootApp(CLI::App& app) {
  app.description(
      "radcam: synthetic highway traffic data (SUMO, OSMesa, a statistical traffic radar) and "
      "the coarse + fine CNN cascade for targetless radar-camera rotation calibration.");
  app.name("radcam");
  app.set_version_flag("--version", std::string("radcam ") + RADCAM_VERSION);
  app.require_subcommand(0, 1);
}

int RunCli(CLI::App& app, int argc, char** argv, const int& exit_code) {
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

}  // namespace radcam::apps
