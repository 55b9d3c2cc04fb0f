// Dataset reader: the truth tables of a valid two-frame dataset. The input replaces frame
// 000000's truth/000000.csv (vehicles) and frame 000001's truth/000001.detections.csv (the
// detection-to-vehicle association), then the dataset is opened and every frame read.

#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace radcam;
  static const std::string folder = [] {
    const std::string f = fuzz::ScratchDir() + "/dataset";
    fuzz::WriteDatasetFixture(f);
    return f;
  }();
  const std::string bytes = fuzz::Bytes(data, size);
  fuzz::WriteFile(folder + "/truth/000000.csv", bytes);
  fuzz::WriteFile(folder + "/truth/000001.detections.csv", bytes);
  fuzz::ReadEveryFrame(folder);
  return 0;
}
