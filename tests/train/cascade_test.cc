#include "radcam/train/cascade.h"

#include <gtest/gtest.h>

#include "../testing/eigen.h"
#include "radcam/core/decalibration.h"
#include "radcam/core/rotation.h"

namespace radcam::train {
namespace {

Eigen::Isometry3d TrueExtrinsic() {
  Eigen::Isometry3d H = Eigen::Isometry3d::Identity();
  H.linear() = RotationFromTiltPanRoll({-84, 1, 0.5});
  H.translation() = Eigen::Vector3d(-0.7, 0.4, 0.25);
  return H;
}

// Applying an (imperfect) coarse correction and then the residual label restores H_gt's
// rotation exactly.
GTEST_TEST(Cascade, ResidualLabelCompletesTheCorrection) {
  DecalibrationSampler sampler(DecalibrationOptions{}, 17);
  Rng rng(2);
  for (int i = 0; i < 200; ++i) {
    const Decalibration d = sampler.Sample();
    const Eigen::Isometry3d H_init = Decalibrate(d, TrueExtrinsic());
    const Eigen::Quaterniond q = d.CorrectionQuaternion();
    // A coarse estimate off by up to a few degrees.
    const Eigen::Quaterniond q_hat =
        q * Eigen::Quaterniond(RotationFromTiltPanRoll(
                {rng.Uniform(-2, 2), rng.Uniform(-2, 2), rng.Uniform(-3, 3)}));
    const Eigen::Isometry3d H_hat = ApplyCorrection(q_hat, H_init);
    const Eigen::Quaterniond residual = ResidualLabel(q, q_hat);
    EXPECT_GE(residual.w(), 0);
    const Eigen::Isometry3d restored = ApplyCorrection(residual, H_hat);
    EXPECT_TRUE(test::MatricesNear(restored.linear(), TrueExtrinsic().linear(), 1e-12));
    // residual * q_hat = q as rotations: the label times the coarse correction.
    EXPECT_LT(TotalAngleDeg((residual * q_hat) * q.conjugate()), 1e-9);
  }
}

// Inference composes as docs/method.md writes it: H_gt_hat = Phi'_hat^-1 Phi_hat^-1 H_init.
GTEST_TEST(Cascade, InferenceCompositionIsTheFormula) {
  const Eigen::Isometry3d H_init = TrueExtrinsic();
  const Eigen::Quaterniond qc(RotationFromTiltPanRoll({3, -2, 1}));
  const Eigen::Quaterniond qf(RotationFromTiltPanRoll({-0.4, 0.3, 0.8}));
  Eigen::Isometry3d phi_c_inv = Eigen::Isometry3d::Identity(),
                    phi_f_inv = Eigen::Isometry3d::Identity();
  phi_c_inv.linear() = qc.toRotationMatrix();
  phi_f_inv.linear() = qf.toRotationMatrix();
  const Eigen::Isometry3d expected = phi_f_inv * phi_c_inv * H_init;
  EXPECT_TRUE(
      test::MatricesNear(CascadeEstimate(qc, qf, H_init).matrix(), expected.matrix(), 1e-15));
  // The correction keeps the camera-side translation rotated with it (Phi has no translation).
  EXPECT_LT((ApplyCorrection(qc, H_init).translation() - qc * H_init.translation()).norm(), 1e-12);
  // A non-unit prediction is normalised first.
  EXPECT_LT((ApplyCorrection(Eigen::Quaterniond(qc.coeffs() * 3), H_init).matrix() -
             ApplyCorrection(qc, H_init).matrix())
                .cwiseAbs()
                .maxCoeff(),
            1e-12);
}

}  // namespace
}  // namespace radcam::train
