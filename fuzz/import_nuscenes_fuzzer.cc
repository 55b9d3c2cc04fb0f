// radcam import --from nuscenes (formats/src/import.cc): the table set's JSON files. A valid
// table set is written once (the dataset fixture exported as nuScenes, as the devkit reads it);
// the first input byte picks one of its tables (v1.0-mini/*.json, in name order), the rest of
// the input replaces it. A successful import must be a dataset that opens and reads.

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "fuzz_util.h"
#include "radcam/core/dataset.h"
#include "radcam/core/error.h"
#include "radcam/core/file.h"
#include "radcam/formats/export.h"
#include "radcam/formats/import.h"

namespace {

namespace fs = std::filesystem;

struct Fixture {
  std::string folder;
  std::vector<std::string> tables;  // relative paths
  std::vector<std::string> valid;   // their bytes
};

const Fixture& Tables() {
  static const Fixture f = [] {
    using namespace radcam;
    Fixture x;
    const std::string data = fuzz::ScratchDir() + "/nuscenes-source";
    fuzz::WriteDatasetFixture(data);
    x.folder = fuzz::ScratchDir() + "/nuscenes";
    ExportNuscenes(Dataset::Open(data), x.folder);
    for (const auto& e : fs::directory_iterator(x.folder + "/v1.0-mini")) {
      if (e.path().extension() == ".json") {
        x.tables.push_back(fs::relative(e.path(), x.folder).string());
      }
    }
    std::sort(x.tables.begin(), x.tables.end());
    for (const std::string& t : x.tables) x.valid.push_back(ReadWholeFile(x.folder + "/" + t));
    if (x.tables.empty()) fuzz::Finding("the nuScenes fixture has no tables");
    // The committed seeds (fuzz/corpus/import_nuscenes/) are these tables, each behind its index:
    // RADCAM_FUZZ_WRITE_SEEDS=DIR writes them there.
    if (const char* dir = std::getenv("RADCAM_FUZZ_WRITE_SEEDS")) {
      for (std::size_t i = 0; i < x.tables.size(); ++i) {
        fuzz::WriteFile(std::string(dir) + "/seed-" + fs::path(x.tables[i]).stem().string(),
                        std::string(1, static_cast<char>(i)) + x.valid[i]);
      }
    }
    return x;
  }();
  return f;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace radcam;
  const Fixture& f = Tables();
  const std::size_t pick = fuzz::Selector(data, size) % f.tables.size();
  for (std::size_t i = 0; i < f.tables.size(); ++i) {
    fuzz::WriteFile(f.folder + "/" + f.tables[i], i == pick ? fuzz::Rest(data, size) : f.valid[i]);
  }
  const std::string out = fuzz::ScratchDir() + "/nuscenes-out";
  fs::remove_all(out);
  ImportSummary summary;
  try {
    summary =
        ImportNuscenes(f.folder, out, NuscenesOptions{}, "radcam fuzz import --from nuscenes");
  } catch (const Error&) {
    return 0;
  }
  if (fuzz::ReadEveryFrame(out) != static_cast<int>(summary.frames)) {
    fuzz::Finding("an imported nuScenes table set does not read back as a dataset");
  }
  return 0;
}
