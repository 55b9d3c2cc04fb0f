#include "radcam/train/cascade.h"

#include "radcam/core/rotation.h"

namespace radcam::train {

Eigen::Isometry3d ApplyCorrection(const Eigen::Quaterniond& q_hat, const Eigen::Isometry3d& H) {
  Eigen::Isometry3d correction = Eigen::Isometry3d::Identity();
  correction.linear() = q_hat.normalized().toRotationMatrix();
  return correction * H;
}

Eigen::Quaterniond ResidualLabel(const Eigen::Quaterniond& q, const Eigen::Quaterniond& q_hat) {
  return CanonicalQuaternion(q.normalized() * q_hat.normalized().conjugate());
}

Eigen::Isometry3d CascadeEstimate(const Eigen::Quaterniond& q_coarse,
                                  const Eigen::Quaterniond& q_fine,
                                  const Eigen::Isometry3d& H_init) {
  return ApplyCorrection(q_fine, ApplyCorrection(q_coarse, H_init));
}

}  // namespace radcam::train
