// The nuScenes radar PCD v0.7 reader of radcam import --from nuscenes (formats/src/import.cc): any
// input is a radcam::Error or detections with finite positions, with and without the devkit's
// filters (which may only ever drop points).

#include <cmath>

#include "fuzz_util.h"
#include "radcam/core/error.h"
#include "radcam/formats/import.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace radcam;
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  std::vector<RadarRecord> all, kept;
  try {
    all = ParseNuscenesRadarPcd(bytes, "fuzz.pcd", false);
    kept = ParseNuscenesRadarPcd(bytes, "fuzz.pcd", true);
  } catch (const Error&) {
    return 0;
  }
  for (const RadarRecord& r : all) {
    if (!r.position_m.allFinite()) fuzz::Finding("a PCD point with a non-finite position");
  }
  if (kept.size() > all.size()) fuzz::Finding("the devkit's filters added points");
  return 0;
}
