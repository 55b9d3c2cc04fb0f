// radcam scenario NAME|FILE [--episode E] [--set key=value]...: the fully resolved scenario as
// YAML (loadable again), what its distributions drew, and the true extrinsic it implies.

#include <iostream>
#include <memory>

#include "commands.h"
#include "radcam/formats/extrinsic_file.h"
#include "radcam/scenarios/scenario.h"

namespace radcam::apps {

void AddScenarioCommand(CLI::App& app) {
  struct Args {
    std::string scenario;
    int episode = 0;
    std::vector<std::string> sets;
    std::string format;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "scenario", "Print a scenario fully resolved (one episode), with its true extrinsic");
  cmd->add_option("scenario", args->scenario, "built-in name (a9-gantry, ...) or YAML file")
      ->required();
  cmd->add_option("--episode", args->episode, "episode whose distribution draws to show")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--set", args->sets, "override key.path=value (repeatable)");
  cmd->add_option("--format", args->format,
                  "print only the true extrinsic, as radcam, opencv, kitti (with P2 at the stored "
                  "image size) or ros")
      ->check(CLI::IsMember(EnumNameList<ExtrinsicFormat>()));
  cmd->callback([args] {
    ScenarioFile file = ScenarioFile::Open(args->scenario);
    for (const auto& s : args->sets) file.Set(s);
    const Scenario s = file.Episode(args->episode);
    if (!args->format.empty()) {
      const ExtrinsicFormat format = EnumFromName<ExtrinsicFormat>(args->format);
      const CameraModel camera =
          s.station.camera.Model().Rescaled(s.sampling.image_width_px, s.sampling.image_height_px);
      std::cout << FormatExtrinsic(s.T_camera_radar(), format, &camera);
      return;
    }
    std::cout << "# " << file.name() << ", episode " << s.episode << "\n";
    for (const auto& d : s.drawn) std::cout << "# drawn: " << d.path << " = " << d.value << "\n";
    const Eigen::IOFormat row(Eigen::FullPrecision, 0, ", ", "\n", "#   [", "]");
    std::cout << "# T_camera_radar (radar points into the camera frame, metres):\n"
              << s.T_camera_radar().matrix().format(row) << "\n"
              << ToYaml(s);
  });
}

}  // namespace radcam::apps
