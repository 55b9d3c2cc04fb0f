#pragma once

// Every file format radcam reads or writes for other tools, in one place: what `import --from`,
// `export --to` and `calibrate --format` / `scenario --format` offer, and the one call each
// dispatches to. A new importer or exporter is one entry here and its function.

#include <string>
#include <vector>

#include "radcam/core/dataset.h"
#include "radcam/formats/export.h"
#include "radcam/formats/import.h"

namespace radcam {

struct FormatInfo {
  std::string name;         // as the command line takes it
  std::string description;  // one line, for --help and `radcam formats`
};

const std::vector<FormatInfo>& Importers();       // import --from
const std::vector<FormatInfo>& Exporters();       // export --to
const std::vector<FormatInfo>& ExtrinsicForms();  // calibrate --format, scenario --format, score
std::vector<std::string> Names(const std::vector<FormatInfo>& formats);

// The options every importer may take; each reads those it has.
struct ImportRequest {
  std::string camera, radar;  // nuscenes, aimotive: the channel (empty: the importer's default)
  NuscenesOptions nuscenes;
  AimotiveOptions aimotive;
  std::string command;  // recorded as the dataset's generator
  // Part of the recording: frames first_frame..last_frame (1-based, inclusive, in the dataset's
  // order: its time order); 0 and 0: all of it. The other frames' files are not kept.
  int first_frame = 0, last_frame = 0;
};
// Throws radcam::Error unless the request's frame range is all (0 and 0) or 1 <= first <= last.
void CheckFrameRange(const ImportRequest& request);
// Throws radcam::Error naming the format and the known ones when `format` is not an importer.
ImportSummary Import(const std::string& format, const std::string& src, const std::string& out,
                     const ImportRequest& request);

struct ExportRequest {
  NuscenesExportOptions nuscenes;
};
ExportSummary Export(const std::string& format, const Dataset& dataset, const std::string& out,
                     const ExportRequest& request = {});

}  // namespace radcam
