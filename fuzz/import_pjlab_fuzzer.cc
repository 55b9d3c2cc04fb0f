// radcam import --from pjlab-ars408 (formats/src/import.cc). The first input byte picks the file
// the rest of the input replaces in a valid sample (64x40 image): 0 center_camera-intrinsic.json,
// 1 radar-to-center_camera-extrinsic.json, 2 front_radar.csv. A successful import must be a
// dataset that opens and reads.

#include <filesystem>

#include "fuzz_util.h"
#include "radcam/core/error.h"
#include "radcam/formats/import.h"

namespace {

const char* const kFiles[] = {"center_camera-intrinsic.json",
                              "radar-to-center_camera-extrinsic.json", "front_radar.csv"};

const char* const kValid[] = {
    R"({"center_camera-intrinsic": {"param": {"img_dist_w": 64, "img_dist_h": 40,
  "cam_K": {"rows": 3, "cols": 3, "data": [[60, 0, 31.2], [0, 61, 19.7], [0, 0, 1]]},
  "cam_dist": {"rows": 1, "cols": 4, "data": [[-0.12, 0.11, -0.001, 0.0008]]}}}})",
    R"({"radar-extrinsic": {"param": {"sensor_calib": {"rows": 4, "cols": 4, "data":
  [[0, -1, 0, 0.3], [0, 0, -1, 0.5], [1, 0, 0, -0.2], [0, 0, 0, 1]]}}}})",
    "time_ns,track_id,velocity_x,velocity_y,position_x,position_y,rcs\n"
    "1000000000,0,0.5,0,40.2,1.5,12\n"
    "1000000500,1,-3,0.2,25.0,-2.0,8.5\n"
    "1070000000,0,0.5,0,40.1,1.5,12\n"};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace radcam;
  namespace fs = std::filesystem;
  static const std::string src = [] {
    const std::string s = fuzz::ScratchDir() + "/pjlab";
    fuzz::WriteImageFixture(s + "/0.png", 64, 40);
    return s;
  }();
  const std::string out = fuzz::ScratchDir() + "/pjlab-out";
  const unsigned pick = fuzz::Selector(data, size) % 3;
  for (unsigned i = 0; i < 3; ++i) {
    fuzz::WriteFile(src + "/" + kFiles[i], i == pick ? fuzz::Rest(data, size) : kValid[i]);
  }
  fs::remove_all(out);
  ImportSummary summary;
  try {
    summary = ImportPjlab(src, out, "radcam fuzz import --from pjlab-ars408");
  } catch (const Error&) {
    return 0;
  }
  if (fuzz::ReadEveryFrame(out) != static_cast<int>(summary.frames)) {
    fuzz::Finding("an imported PJLab sample does not read back as a dataset");
  }
  return 0;
}
