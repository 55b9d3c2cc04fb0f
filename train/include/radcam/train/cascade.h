#pragma once

// The cascade's algebra (docs/method.md, "Cascade"), on rotations only: a correction is the
// rotation part of Phi^-1 and acts on the camera side with zero translation.

#include <Eigen/Geometry>

namespace radcam::train {

// H_hat = Phi_hat^-1 H: the extrinsic after applying a predicted correction q_hat.
Eigen::Isometry3d ApplyCorrection(const Eigen::Quaterniond& q_hat, const Eigen::Isometry3d& H);

// The fine stage's label: Phi'^-1 = Phi^-1 Phi_hat, the rotation still missing after the coarse
// correction q_hat of a sample whose label is q (canonical, w >= 0).
Eigen::Quaterniond ResidualLabel(const Eigen::Quaterniond& q, const Eigen::Quaterniond& q_hat);

// Inference: H_gt_hat = Phi'_hat^-1 Phi_hat^-1 H_init.
Eigen::Isometry3d CascadeEstimate(const Eigen::Quaterniond& q_coarse,
                                  const Eigen::Quaterniond& q_fine,
                                  const Eigen::Isometry3d& H_init);

}  // namespace radcam::train
