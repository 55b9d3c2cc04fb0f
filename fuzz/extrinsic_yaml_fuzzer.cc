// The extrinsic file that `radcam calibrate --extrinsic` reads (ParseExtrinsicFile,
// core/src/extrinsic_file.cc): a named error, or a rigid transform that radcam's own writer puts
// back into a file that reads again to the same transform.

#include <Eigen/Geometry>

#include "fuzz_util.h"
#include "radcam/core/error.h"
#include "radcam/formats/extrinsic_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace radcam;
  Eigen::Isometry3d T;
  try {
    T = ParseExtrinsicFile(fuzz::Bytes(data, size), "fuzz.yaml");
  } catch (const Error&) {
    return 0;
  }
  if (!T.matrix().allFinite()) fuzz::Finding("an extrinsic with a non-finite entry");
  const Eigen::Matrix3d R = T.linear();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6)
    fuzz::Finding("an extrinsic whose rotation is not orthonormal");
  try {
    const Eigen::Isometry3d again =
        ParseExtrinsicFile(FormatExtrinsic(T, ExtrinsicFormat::kRadcam), "written.yaml");
    if ((again.matrix() - T.matrix()).cwiseAbs().maxCoeff() > 1e-9)
      fuzz::Finding("a written extrinsic reads back to another transform");
  } catch (const Error& e) {
    fuzz::Finding(std::string("a written extrinsic does not read again: ") + e.what());
  }
  return 0;
}
