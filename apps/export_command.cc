// radcam export DATASET... --to FORMAT --out DIR: a radcam dataset in a layout other tools read
// (docs/export.md).

#include <iostream>
#include <memory>

#include "commands.h"
#include "radcam/core/dataset.h"
#include "radcam/core/folder_lock.h"
#include "radcam/formats/registry.h"

namespace radcam::apps {

void AddExportCommand(CLI::App& app) {
  struct Args {
    std::vector<std::string> data;
    std::string format, out;
    NuscenesExportOptions nuscenes;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "export", "Write a dataset in a layout other tools read (kitti-radar, nuscenes, openlabel)");
  cmd->add_option("dataset", args->data, "dataset folder(s); several are read as one")->required();
  cmd->add_option("--to", args->format,
                  "kitti-radar (View-of-Delft's KITTI radar layout), nuscenes (a table set), "
                  "openlabel (ASAM OpenLABEL 1.0 per frame, laid out as the TUM Traffic dataset) "
                  "or openlabel-tumtraf (the variant TUMTraf's dev-kit loads)")
      ->required()
      ->check(CLI::IsMember(Names(Exporters())));
  cmd->add_option("--version", args->nuscenes.version, "nuscenes: the table folder")
      ->capture_default_str();
  cmd->add_option("--camera", args->nuscenes.camera, "nuscenes: the camera channel")
      ->capture_default_str();
  cmd->add_option("--radar", args->nuscenes.radar, "nuscenes: the radar channel")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "the new folder (refused when it exists)")->required();
  cmd->callback([args] {
    const FolderLock lock = FolderLock::ForFile(args->out, "radcam export");
    const Dataset d = Dataset::Open(args->data);
    ExportRequest request;
    request.nuscenes = args->nuscenes;
    const ExportSummary s = Export(args->format, d, args->out, request);
    for (const std::string& note : s.notes) std::cerr << "radcam: note: " << note << "\n";
    std::cout << "exported " << s.frames << " frames (" << s.detections << " detections, "
              << s.objects << " labelled objects) to " << args->out << "\n";
  });
}

}  // namespace radcam::apps
