// An answer file of an outside calibrator, as `radcam score` reads it (ParseExtrinsicAnyForm,
// core/src/extrinsic_file.cc: radcam, opencv, kitti or ros form): a named error, or a rigid
// transform that every form radcam writes reads back to the same transform.

#include <Eigen/Geometry>

#include "fuzz_util.h"
#include "radcam/core/camera.h"
#include "radcam/core/error.h"
#include "radcam/formats/extrinsic_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace radcam;
  Eigen::Isometry3d T;
  try {
    T = ParseExtrinsicAnyForm(fuzz::Bytes(data, size), "answer.yaml");
  } catch (const Error&) {
    return 0;
  }
  if (!T.matrix().allFinite()) fuzz::Finding("an answer with a non-finite entry");
  const Eigen::Matrix3d R = T.linear();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6)
    fuzz::Finding("an answer whose rotation is not orthonormal");
  if (T.translation().cwiseAbs().maxCoeff() > 1e12) return 0;  // beyond what the forms' digits keep
  const CameraModel camera = CameraModel::FromFocalLength(25.0, 5.86, 1920, 1200);
  for (const ExtrinsicFormat form : {ExtrinsicFormat::kRadcam, ExtrinsicFormat::kOpenCv,
                                     ExtrinsicFormat::kKitti, ExtrinsicFormat::kRos}) {
    try {
      const Eigen::Isometry3d again =
          ParseExtrinsicAnyForm(FormatExtrinsic(T, form, &camera), "written");
      const double scale = 1.0 + T.translation().cwiseAbs().maxCoeff();
      if ((again.matrix() - T.matrix()).cwiseAbs().maxCoeff() > 1e-9 * scale)
        fuzz::Finding("a written answer reads back to another transform");
    } catch (const Error& e) {
      fuzz::Finding(std::string("a written answer does not read again: ") + e.what());
    }
  }
  return 0;
}
