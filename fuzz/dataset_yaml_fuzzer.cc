// Dataset reader: dataset.yaml (the rigs: cameras, extrinsics, enums, every optional key) of a
// valid two-frame dataset replaced by the input, then the dataset opened and every frame read
// (image, radar, truth).

#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  radcam::fuzz::FuzzDatasetFile("dataset.yaml", radcam::fuzz::Bytes(data, size));
  return 0;
}
