// Dataset reader: radar/ID.csv (detections, optional velocity, RCS and range-rate columns) of a
// valid two-frame dataset replaced by the input, then the dataset opened and every frame read
// (image, radar, truth).

#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace radcam;
  static const std::string folder = [] {
    const std::string f = fuzz::ScratchDir() + "/dataset";
    fuzz::WriteDatasetFixture(f);
    return f;
  }();
  fuzz::WriteFile(folder + "/radar/000000.csv", fuzz::Bytes(data, size));
  fuzz::ReadEveryFrame(folder);
  return 0;
}
