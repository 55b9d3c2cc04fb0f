// radcam import --from aimotive (formats/src/import.cc): the first input byte picks the file the
// rest of the input replaces in a valid sequence folder (one 48x30 frame): 0
// sensor/calibration/calibration.json (both sensors' intrinsics and poses), 1 the frame's radar
// target file. A successful import must be a dataset that opens and reads.

#include <filesystem>
#include <string>

#include "fuzz_util.h"
#include "radcam/core/error.h"
#include "radcam/formats/import.h"

namespace {

const char* const kFiles[] = {"sensor/calibration/calibration.json",
                              "sensor/radar/F_LRR_C/F_LRR_C_0000001.json"};

const char* const kValid[] = {
    R"({"F_MIDLONGRANGECAM_CL": {"model": "opencv_pinhole", "focal_length_px": [40.5, 40.2],
  "principal_point_px": [24.1, 15.3], "image_resolution_px": [48, 30],
  "distortion_coeffs": [-0.3, 0.1, 0.001, -0.0005, -0.02],
  "RT_sensor_from_body": [[0, -1, 0, 0.1], [0, 0, -1, 1.4], [1, 0, 0, -1.8], [0, 0, 0, 1]]},
 "F_LRR_C": {"RT_body_from_sensor": [[1, 0, 0, 3.6], [0, 1, 0, 0], [0, 0, 1, 0.6], [0, 0, 0, 1]]}})",
    R"({"targets": [{"azimuth": 0.05, "elevation": 0.01, "range": 42.5, "speed": -3.2,
  "rcs": 7.5, "power": 60, "noise": 12}, {"azimuth": -0.2, "elevation": 0, "range": 18,
  "speed": 0.1, "rcs": 2, "power": 50, "noise": 11}]})"};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace radcam;
  namespace fs = std::filesystem;
  static const std::string src = [] {
    const std::string s = fuzz::ScratchDir() + "/aimotive";
    fuzz::WriteImageFixture(
        s + "/sensor/camera/F_MIDLONGRANGECAM_CL/F_MIDLONGRANGECAM_CL_0000001.jpg", 48, 30);
    return s;
  }();
  const std::string out = fuzz::ScratchDir() + "/aimotive-out";
  const unsigned pick = fuzz::Selector(data, size) % 2;
  for (unsigned i = 0; i < 2; ++i) {
    fuzz::WriteFile(src + "/" + kFiles[i], i == pick ? fuzz::Rest(data, size) : kValid[i]);
  }
  fs::remove_all(out);
  ImportSummary summary;
  try {
    summary = ImportAimotive(src, out, AimotiveOptions{}, "radcam fuzz import --from aimotive");
  } catch (const Error&) {
    return 0;
  }
  if (fuzz::ReadEveryFrame(out) != static_cast<int>(summary.frames)) {
    fuzz::Finding("an imported aiMotive sequence does not read back as a dataset");
  }
  return 0;
}
