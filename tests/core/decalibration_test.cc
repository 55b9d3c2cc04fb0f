#include "radcam/core/decalibration.h"

#include <cmath>

#include <gtest/gtest.h>

#include "../testing/eigen.h"
#include "radcam/core/error.h"

namespace radcam {
namespace {

// Over 100,000 draws from the paper's ranges (no image filter): E|U(-10, 10)| = 5 with a standard
// error of 0.009, E|U(-5, 5)| = 2.5 with 0.0046.
GTEST_TEST(DecalibrationSampler, AngleStatisticsOfTheDefaultRanges) {
  DecalibrationSampler sampler(DecalibrationOptions{}, 12345);
  const int n = 100000;
  double tilt = 0, pan = 0, roll = 0, max_tilt = 0, max_roll = 0;
  Eigen::Vector3d t_sum = Eigen::Vector3d::Zero(), t_sq = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    const Decalibration d = sampler.Sample();
    tilt += std::abs(d.angles.tilt_deg);
    pan += std::abs(d.angles.pan_deg);
    roll += std::abs(d.angles.roll_deg);
    max_tilt = std::max(max_tilt, std::abs(d.angles.tilt_deg));
    max_roll = std::max(max_roll, std::abs(d.angles.roll_deg));
    t_sum += d.translation_m;
    t_sq += d.translation_m.cwiseAbs2();
  }
  EXPECT_NEAR(tilt / n, 5.0, 0.05);
  EXPECT_NEAR(pan / n, 5.0, 0.05);
  EXPECT_NEAR(roll / n, 2.5, 0.03);
  EXPECT_LE(max_tilt, 10.0);
  EXPECT_GT(max_tilt, 9.99);
  EXPECT_LE(max_roll, 5.0);
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_NEAR(t_sum[axis] / n, 0.0, 0.002);             // sd of the mean 0.0003 m
    EXPECT_NEAR(std::sqrt(t_sq[axis] / n), 0.10, 0.001);  // N(0, 0.10 m)
  }
}

GTEST_TEST(DecalibrationSampler, UniformTranslationStaysInItsBox) {
  DecalibrationOptions options;
  options.translation_noise = TranslationNoise::kUniform;
  options.translation_m = 0.1;
  DecalibrationSampler sampler(options, 5);
  double max_abs = 0, sum_abs = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d t = sampler.Sample().translation_m;
    max_abs = std::max(max_abs, t.cwiseAbs().maxCoeff());
    sum_abs += std::abs(t.x());
  }
  EXPECT_LE(max_abs, 0.1);
  EXPECT_GT(max_abs, 0.099);
  EXPECT_NEAR(sum_abs / n, 0.05, 0.002);
}

GTEST_TEST(DecalibrationSampler, AsymmetricRangesAreHonoured) {
  DecalibrationOptions options;
  options.tilt_min_deg = 1;
  options.tilt_max_deg = 2;
  options.pan_min_deg = options.pan_max_deg = -3;  // a fixed pan
  DecalibrationSampler sampler(options, 9);
  for (int i = 0; i < 1000; ++i) {
    const Decalibration d = sampler.Sample();
    EXPECT_GE(d.angles.tilt_deg, 1);
    EXPECT_LT(d.angles.tilt_deg, 2);
    EXPECT_EQ(d.angles.pan_deg, -3);
  }
}

GTEST_TEST(DecalibrationSampler, SameSeedSameDecalibrations) {
  DecalibrationSampler a(DecalibrationOptions{}, 77), b(DecalibrationOptions{}, 77),
      c(DecalibrationOptions{}, 78);
  for (int i = 0; i < 100; ++i) {
    const Decalibration da = a.Sample(), db = b.Sample(), dc = c.Sample();
    EXPECT_EQ(da.angles.tilt_deg, db.angles.tilt_deg);
    EXPECT_EQ(da.angles.roll_deg, db.angles.roll_deg);
    EXPECT_EQ(da.translation_m, db.translation_m);
    EXPECT_NE(da.angles.pan_deg, dc.angles.pan_deg);
  }
}

GTEST_TEST(Decalibration, ActsOnTheCameraSideAndTheLabelUndoesIt) {
  Eigen::Isometry3d H_gt = Eigen::Isometry3d::Identity();
  H_gt.linear() = RotationFromTiltPanRoll({-80, 3, 1});
  H_gt.translation() = Eigen::Vector3d(0.2, 7.5, 1.0);
  Decalibration d;
  d.angles = {4.0, -6.0, 2.0};
  d.translation_m = {0.05, -0.1, 0.02};
  const Eigen::Isometry3d H_init = Decalibrate(d, H_gt);
  // H_init = Phi H_gt: R_init = R_dec R_gt, t_init = R_dec t_gt + t_dec.
  const Eigen::Matrix3d R_dec = RotationFromTiltPanRoll(d.angles);
  EXPECT_TRUE(test::MatricesNear(H_init.linear(), R_dec * H_gt.linear(), 1e-14));
  EXPECT_LT((H_init.translation() - (R_dec * H_gt.translation() + d.translation_m)).norm(), 1e-14);
  // Applying the label's rotation restores the true rotation.
  const Eigen::Quaterniond label = d.CorrectionQuaternion();
  EXPECT_GE(label.w(), 0);
  EXPECT_TRUE(test::MatricesNear(label.toRotationMatrix() * H_init.linear(), H_gt.linear(), 1e-14));
}

// A correction's implied decalibration is the one it undoes, and the trust range is the
// trained one widened by the margin on each side, per axis (asymmetric ranges included).
GTEST_TEST(Decalibration, ImpliedDecalibrationAndTheTrainedRange) {
  Decalibration d;
  d.angles = {9.5, -7.0, 4.5};
  const TiltPanRoll back = ImpliedDecalibration(d.CorrectionQuaternion().toRotationMatrix());
  EXPECT_NEAR(back.tilt_deg, 9.5, 1e-12);
  EXPECT_NEAR(back.pan_deg, -7.0, 1e-12);
  EXPECT_NEAR(back.roll_deg, 4.5, 1e-12);

  const DecalibrationOptions o;  // the paper's +-10 / +-10 / +-5 degrees
  EXPECT_TRUE(WithinRange(o, {10, -10, 5}, 0));
  EXPECT_FALSE(WithinRange(o, {10.1, 0, 0}, 0));
  EXPECT_TRUE(WithinRange(o, {11.9, -11.9, -6.9}, 2));
  EXPECT_FALSE(WithinRange(o, {0, 0, 7.1}, 2));
  EXPECT_FALSE(WithinRange(o, {0, -12.5, 0}, 2));
  // A 150 degree pan, as a net trained on +-10 degrees once returned on a vehicle rig.
  EXPECT_FALSE(
      WithinRange(o, ImpliedDecalibration(RotationFromTiltPanRoll({1, 150, 100}).transpose()), 2));
  DecalibrationOptions roll_only;
  roll_only.tilt_min_deg = roll_only.tilt_max_deg = 0;
  roll_only.pan_min_deg = 0, roll_only.pan_max_deg = 3;
  EXPECT_TRUE(WithinRange(roll_only, {0.5, 3.5, -4}, 1));
  EXPECT_FALSE(WithinRange(roll_only, {0, -1.5, 0}, 1));
  EXPECT_FALSE(WithinRange(roll_only, {1.5, 0, 0}, 1));
}

GTEST_TEST(DecalibrationOptions, ValidationNamesFieldAndValue) {
  std::string why;
  EXPECT_TRUE(DecalibrationOptions{}.IsValid(&why)) << why;
  DecalibrationOptions o;
  o.roll_min_deg = 6;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "decalibration.roll_min_deg (6) is greater than decalibration.roll_max_deg (5)");
  o = DecalibrationOptions{};
  o.translation_m = -0.1;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "decalibration.translation_m must be finite and >= 0 metres, got -0.1");
  o = DecalibrationOptions{};
  o.tilt_max_deg = 95;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "decalibration.tilt range [-10, 95] degrees must lie inside (-90, 90)");
  o = DecalibrationOptions{};
  o.pan_min_deg = std::nan("");
  EXPECT_THROW(DecalibrationSampler(o, 1), Error);
}

}  // namespace
}  // namespace radcam
