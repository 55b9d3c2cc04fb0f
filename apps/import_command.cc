// radcam import --from FORMAT SRC --out DIR: recorded data into the dataset format. The importers
// live in formats/ (radcam/formats/registry.h dispatches), where the fuzzers (fuzz/) reach them
// too.

#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include "commands.h"
#include "radcam/core/error.h"
#include "radcam/core/folder_lock.h"
#include "radcam/formats/registry.h"
#include "radcam_version.h"

namespace radcam::apps {

void AddImportCommand(CLI::App& app) {
  struct Args {
    std::string format, src, out;
    NuscenesOptions nuscenes;
    AimotiveOptions aimotive;
    std::string camera, radar;  // the channels; empty: the format's default
    bool no_radar_filters = false;
    std::string frames;  // FIRST-LAST
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd =
      app.add_subcommand("import", "Convert recorded radar-camera data into a radcam dataset");
  cmd->add_option("--from", args->format, "the recording's format (radcam formats lists them)")
      ->required()
      ->check(CLI::IsMember(Names(Importers())));
  cmd->add_option("src", args->src, "the recording's folder")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--out", args->out, "the new dataset folder")->required();
  cmd->add_option("--camera", args->camera,
                  "nuscenes, aimotive: the camera (default CAM_FRONT, F_MIDLONGRANGECAM_CL)");
  cmd->add_option("--radar", args->radar,
                  "nuscenes, aimotive: the radar (default RADAR_FRONT, F_LRR_C)");
  cmd->add_option("--scene", args->nuscenes.scene, "nuscenes: one scene by name (default: all)");
  cmd->add_option("--version", args->nuscenes.version, "nuscenes: the table folder")
      ->capture_default_str();
  cmd->add_flag("--no-radar-filters", args->no_radar_filters,
                "nuscenes: keep every radar point (default: the devkit's filters, invalid_state "
                "0, dyn_prop 0-6, ambig_state 3)");
  cmd->add_option("--frames", args->frames,
                  "FIRST-LAST: only these frames, 1-based in the dataset's (time) order, e.g. "
                  "1-25 (default: all)");
  cmd->callback([args] {
    const std::string command = "radcam " RADCAM_VERSION " import --from " + args->format + " " +
                                args->src +
                                (args->frames.empty() ? "" : " --frames " + args->frames);
    ImportRequest request;  // --frames first: a bad range leaves no folder behind
    if (!args->frames.empty()) {
      const auto dash = args->frames.find('-');
      try {
        std::size_t used = 0;
        request.first_frame = std::stoi(args->frames.substr(0, dash), &used);
        if (dash == std::string::npos || used != dash) throw std::invalid_argument("");
        const std::string last = args->frames.substr(dash + 1);
        request.last_frame = std::stoi(last, &used);
        if (used != last.size()) throw std::invalid_argument("");
      } catch (const std::exception&) {
        throw Error("import --frames '" + args->frames + "': expected FIRST-LAST, e.g. 1-25");
      }
      CheckFrameRange(request);
    }
    const FolderLock lock(args->out, "radcam import");
    request.camera = args->camera;
    request.radar = args->radar;
    request.nuscenes = args->nuscenes;
    request.nuscenes.devkit_filters = !args->no_radar_filters;
    request.aimotive = args->aimotive;
    request.command = command;
    const ImportSummary summary = Import(args->format, args->src, args->out, request);
    for (const std::string& note : summary.notes) std::cerr << "radcam: note: " << note << "\n";
    if (args->format == "pjlab-ars408") {
      std::cout << "imported " << summary.frames << " scans (" << summary.detections
                << " detections) into " << args->out << "\n";
    } else {
      std::cout << "imported " << summary.frames << " frames (" << summary.detections
                << " detections) with " << summary.rigs << " calibration(s) into " << args->out
                << "\n";
    }
  });
}

}  // namespace radcam::apps
