// radcam formats: every file format radcam reads or writes for other tools, from the one
// registry (formats/registry.h) that import --from, export --to and --format use.

#include <cstdio>

#include "commands.h"
#include "radcam/formats/registry.h"

namespace radcam::apps {

void AddFormatsCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "formats", "List the formats of import --from, export --to and the extrinsic's --format");
  cmd->callback([] {
    for (const auto& [title, formats] :
         {std::pair{"import --from (recorded data into a radcam dataset)", &Importers()},
          std::pair{"export --to (a radcam dataset for other tools)", &Exporters()},
          std::pair{"calibrate / scenario --format, and score's answers (the extrinsic)",
                    &ExtrinsicForms()}}) {
      std::printf("%s:\n", title);
      for (const FormatInfo& f : *formats) {
        std::printf("  %-18s %s\n", f.name.c_str(), f.description.c_str());
      }
    }
  });
}

}  // namespace radcam::apps
