#include "radcam/core/rotation.h"

#include <cmath>

#include <gtest/gtest.h>

#include "../testing/eigen.h"
#include "radcam/core/decalibration.h"
#include "radcam/core/error.h"
#include "radcam/core/random.h"

namespace radcam {
namespace {

constexpr double kPi = 3.14159265358979323846;
double Rad(double deg) { return deg * kPi / 180.0; }

// Independent of rotation.cc's multiplied-out matrix: Eigen's axis-angle products.
Eigen::Matrix3d ReferenceRotation(double tilt_deg, double pan_deg, double roll_deg) {
  return (Eigen::AngleAxisd(Rad(roll_deg), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(Rad(tilt_deg), Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(Rad(pan_deg), Eigen::Vector3d::UnitY()))
      .toRotationMatrix();
}

GTEST_TEST(Rotation, CompositionMatchesAxisAngleProduct) {
  Rng rng(7);
  for (int i = 0; i < 1000; ++i) {
    const TiltPanRoll a{rng.Uniform(-80, 80), rng.Uniform(-180, 180), rng.Uniform(-180, 180)};
    const Eigen::Matrix3d expected = ReferenceRotation(a.tilt_deg, a.pan_deg, a.roll_deg);
    EXPECT_TRUE(test::MatricesNear(RotationFromTiltPanRoll(a), expected, 1e-14));
  }
}

GTEST_TEST(Rotation, HandComputedMatrix) {
  // R_z(-7) R_x(4) R_y(9) multiplied out by hand (in plain Python floats).
  Eigen::Matrix3d expected;
  expected << 0.98165613834426857, 0.12157247580974431, 0.14687191418548134,  //
      -0.1095379516575692, 0.99012835910111885, -0.087448668659904402,        //
      -0.15605339854576158, 0.069756473744125302, 0.98528238143849034;
  EXPECT_TRUE(test::MatricesNear(RotationFromTiltPanRoll({4, 9, -7}), expected, 1e-15));
  const TiltPanRoll back = TiltPanRollFromRotation(expected);
  EXPECT_NEAR(back.tilt_deg, 4, 1e-12);
  EXPECT_NEAR(back.pan_deg, 9, 1e-12);
  EXPECT_NEAR(back.roll_deg, -7, 1e-12);
}

// The sign slip seen in public code: pan = atan2(R20, R22) instead of atan2(-R20, R22).
GTEST_TEST(Rotation, PanSignPitfall) {
  // A pure +30 degree rotation about camera y turns the optical axis (0, 0, 1) towards +x.
  Eigen::Matrix3d pan30;
  pan30 << 0.8660254037844387, 0, 0.5,  //
      0, 1, 0,                          //
      -0.5, 0, 0.8660254037844387;
  EXPECT_LT((pan30 * Eigen::Vector3d::UnitZ() - Eigen::Vector3d(0.5, 0, 0.8660254037844387)).norm(),
            1e-15);
  const TiltPanRoll a = TiltPanRollFromRotation(pan30);
  EXPECT_NEAR(a.pan_deg, 30.0, 1e-12);
  EXPECT_NEAR(a.tilt_deg, 0.0, 1e-12);
  EXPECT_NEAR(a.roll_deg, 0.0, 1e-12);
  EXPECT_NEAR(TiltPanRollFromRotation(pan30.transpose()).pan_deg, -30.0, 1e-12);
}

GTEST_TEST(Rotation, RoundTripOfTenThousandSampledDecalibrations) {
  DecalibrationSampler sampler(DecalibrationOptions{}, 2019);
  double worst = 0;
  for (int i = 0; i < 10000; ++i) {
    const Decalibration d = sampler.Sample();
    const TiltPanRoll back = TiltPanRollFromRotation(d.Transform().linear());
    worst = std::max({worst, std::abs(back.tilt_deg - d.angles.tilt_deg),
                      std::abs(back.pan_deg - d.angles.pan_deg),
                      std::abs(back.roll_deg - d.angles.roll_deg)});
  }
  EXPECT_LT(worst, 1e-9);
}

// The other pitfall: 2 acos(w) without |w| makes q and -q differ (10 vs 350 degrees).
GTEST_TEST(Rotation, TotalAngleUsesAbsoluteW) {
  const double h = Rad(5.0);
  const Eigen::Quaterniond q(std::cos(h), std::sin(h), 0, 0);
  const Eigen::Quaterniond minus_q(-std::cos(h), -std::sin(h), 0, 0);
  EXPECT_NEAR(TotalAngleDeg(q), 10.0, 1e-12);
  EXPECT_NEAR(TotalAngleDeg(minus_q), 10.0, 1e-12);
  // 90 degrees about y: w = cos 45.
  EXPECT_NEAR(TotalAngleDeg(Eigen::Quaterniond(std::sqrt(0.5), 0, std::sqrt(0.5), 0)), 90.0, 1e-12);
  EXPECT_NEAR(TotalAngleDeg(Eigen::Quaterniond::Identity()), 0.0, 1e-12);
}

GTEST_TEST(Rotation, CanonicalQuaternionHasNonNegativeW) {
  const Eigen::Quaterniond c = CanonicalQuaternion(Eigen::Quaterniond(-0.5, 0.5, -0.5, 0.5));
  EXPECT_DOUBLE_EQ(c.w(), 0.5);
  EXPECT_DOUBLE_EQ(c.x(), -0.5);
  EXPECT_DOUBLE_EQ(c.y(), 0.5);
  EXPECT_DOUBLE_EQ(c.z(), -0.5);
  // w == 0: the first non-zero component decides.
  const Eigen::Quaterniond half_turn = CanonicalQuaternion(Eigen::Quaterniond(0, 0, -1, 0));
  EXPECT_DOUBLE_EQ(half_turn.y(), 1.0);
  // Not normalised on input.
  EXPECT_NEAR(CanonicalQuaternion(Eigen::Quaterniond(-2, 0, 0, 0)).w(), 1.0, 1e-15);
}

GTEST_TEST(Rotation, WxyzOrderAndZeroQuaternionError) {
  const Eigen::Vector4d wxyz = ToWxyz(Eigen::Quaterniond(0.1, 0.2, 0.3, 0.4));
  EXPECT_EQ(wxyz, Eigen::Vector4d(0.1, 0.2, 0.3, 0.4));
  const Eigen::Quaterniond q = FromWxyz({2, 0, 0, 0});
  EXPECT_DOUBLE_EQ(q.w(), 1.0);
  try {
    FromWxyz({0, 0, 0, 0});
    FAIL() << "a zero quaternion was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("norm is 0"), std::string::npos) << e.what();
  }
  EXPECT_THROW(FromWxyz({NAN, 0, 0, 1}), Error);
}

GTEST_TEST(Rotation, ErrorOfDecalibratedExtrinsicIsTheSampledAngles) {
  DecalibrationSampler sampler(DecalibrationOptions{}, 3);
  const Eigen::Matrix3d truth = ReferenceRotation(-95, 2, 1);  // camera looking along radar x
  for (int i = 0; i < 100; ++i) {
    const Decalibration d = sampler.Sample();
    const Eigen::Matrix3d init = d.Transform().linear() * truth;
    const RotationError e = RotationErrorDeg(init, truth);
    EXPECT_NEAR(e.tilt_deg, std::abs(d.angles.tilt_deg), 1e-9);
    EXPECT_NEAR(e.pan_deg, std::abs(d.angles.pan_deg), 1e-9);
    EXPECT_NEAR(e.roll_deg, std::abs(d.angles.roll_deg), 1e-9);
    const double total = Eigen::AngleAxisd(RotationFromTiltPanRoll(d.angles)).angle() * 180.0 / kPi;
    EXPECT_NEAR(e.total_deg, total, 1e-9);
  }
}

GTEST_TEST(Rotation, AverageOfSymmetricSpreadIsTheCentre) {
  const Eigen::Quaterniond centre(ReferenceRotation(3, -4, 1.5));
  Rng rng(11);
  std::vector<Eigen::Quaterniond> rotations;
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d axis =
        Eigen::Vector3d(rng.Normal(0, 1), rng.Normal(0, 1), rng.Normal(0, 1)).normalized();
    const double angle = Rad(rng.Uniform(0.5, 8.0));
    for (double sign : {1.0, -1.0}) {
      Eigen::Quaterniond q = centre * Eigen::Quaterniond(Eigen::AngleAxisd(sign * angle, axis));
      if (rng.Uniform01() < 0.5) q.coeffs() = -q.coeffs();  // the mean must not care about sign
      rotations.push_back(q);
    }
  }
  const Eigen::Quaterniond mean = AverageRotations(rotations);
  EXPECT_LT(TotalAngleDeg(mean * centre.inverse()), 1e-9);
  EXPECT_GE(mean.w(), 0.0);
}

GTEST_TEST(Rotation, AverageHonoursWeightsAndRejectsBadInput) {
  const Eigen::Quaterniond a(ReferenceRotation(5, 0, 0));
  const Eigen::Quaterniond b(ReferenceRotation(-5, 0, 0));
  EXPECT_LT(TotalAngleDeg(AverageRotations({a, b}, {1.0, 0.0}) * a.inverse()), 1e-9);
  EXPECT_LT(TotalAngleDeg(AverageRotations({a, b})), 1e-9);
  EXPECT_THROW(AverageRotations({}), Error);
  EXPECT_THROW(AverageRotations({a, b}, {1.0}), Error);
  EXPECT_THROW(AverageRotations({a, b}, {1.0, -1.0}), Error);
  EXPECT_THROW(AverageRotations({a}, {0.0}), Error);
}

}  // namespace
}  // namespace radcam
