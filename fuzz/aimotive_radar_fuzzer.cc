// The aiMotive radar target list of radcam import --from aimotive (formats/src/import.cc): any
// input is a radcam::Error naming the file, or detections with finite positions no farther than the
// target's range.

#include <cmath>

#include "fuzz_util.h"
#include "radcam/core/error.h"
#include "radcam/formats/import.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace radcam;
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<RadarRecord> radar;
  try {
    radar = ParseAimotiveRadar(text, "F_LRR_C_0000001.json");
  } catch (const Error&) {
    return 0;
  }
  for (const RadarRecord& r : radar) {
    if (!r.position_m.allFinite()) fuzz::Finding("an aiMotive target with a non-finite position");
  }
  return 0;
}
