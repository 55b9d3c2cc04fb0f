// radcam import --from kitti-radar (formats/src/import.cc). The first input byte picks the file the
// rest of the input replaces in a valid one-frame recording (64x40 image): even calib/000000.txt,
// odd velodyne/000000.bin. A successful import must be a dataset that opens and reads.

#include <filesystem>

#include "fuzz_util.h"
#include "radcam/core/error.h"
#include "radcam/formats/import.h"

namespace {

const std::string& ValidCalibration() {
  static const std::string text =
      "P0: 60 0 32 3 0 60 20 0.6 0 0 1 0.002\n"
      "P2: 60 0 32 3 0 60 20 0.6 0 0 1 0.002\n"
      "Tr_velo_to_cam: 0 -1 0 0.3 0 0 -1 0.5 1 0 0 -0.2\n";
  return text;
}

const std::string& ValidRadar() {
  static const std::string bytes = [] {
    const float rows[2][7] = {{30, 1, 0.5, 5, -2, -1.9, 0}, {55.5, -4, 1.0, 10, 3, 2.8, 0}};
    return std::string(reinterpret_cast<const char*>(rows), sizeof(rows));
  }();
  return bytes;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace radcam;
  namespace fs = std::filesystem;
  static const std::string src = [] {
    const std::string s = fuzz::ScratchDir() + "/kitti";
    fuzz::WriteImageFixture(s + "/image_2/000000.png", 64, 40);
    return s;
  }();
  const std::string out = fuzz::ScratchDir() + "/kitti-out";
  const bool radar = fuzz::Selector(data, size) % 2 == 1;
  fuzz::WriteFile(src + "/calib/000000.txt", radar ? ValidCalibration() : fuzz::Rest(data, size));
  fuzz::WriteFile(src + "/velodyne/000000.bin", radar ? fuzz::Rest(data, size) : ValidRadar());
  fs::remove_all(out);
  ImportSummary summary;
  try {
    summary = ImportKitti(src, out, "radcam fuzz import --from kitti-radar");
  } catch (const Error&) {
    return 0;
  }
  if (fuzz::ReadEveryFrame(out) != static_cast<int>(summary.frames)) {
    fuzz::Finding("an imported KITTI recording does not read back as a dataset");
  }
  return 0;
}
