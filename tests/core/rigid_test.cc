#include "radcam/core/rigid.h"

#include <cmath>

#include <gtest/gtest.h>

#include "../testing/eigen.h"
#include "radcam/core/error.h"
#include "radcam/core/rotation.h"

namespace radcam {
namespace {

Eigen::Matrix4d ValidTransform() {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = RotationFromTiltPanRoll({12.7, -3, 0.5});
  T.topRightCorner<3, 1>() = Eigen::Vector3d(0.1, -8.0, 0.3);
  return T;
}

std::string Why(const Eigen::Matrix4d& T) {
  std::string why;
  EXPECT_FALSE(IsValidRigidTransform(T, &why));
  return why;
}

GTEST_TEST(RigidTransform, AcceptsARotationWithTranslation) {
  std::string why;
  EXPECT_TRUE(IsValidRigidTransform(ValidTransform(), &why)) << why;
  const Eigen::Isometry3d iso = ToRigidTransform(ValidTransform(), "T_camera_radar");
  EXPECT_TRUE(test::MatricesNear(iso.matrix(), ValidTransform(), 1e-12));
}

GTEST_TEST(RigidTransform, RoundedRotationIsAcceptedAndReorthonormalised) {
  Eigen::Matrix4d T = ValidTransform();
  T.topLeftCorner<3, 3>() = (T.topLeftCorner<3, 3>() * 1e7).array().round() / 1e7;
  const Eigen::Isometry3d iso = ToRigidTransform(T, "T");
  const Eigen::Matrix3d R = iso.linear();
  EXPECT_TRUE(test::MatricesNear(R.transpose() * R, Eigen::Matrix3d::Identity(), 1e-14));
}

GTEST_TEST(RigidTransform, RejectsNonOrthonormalRotation) {
  Eigen::Matrix4d T = ValidTransform();
  T(0, 0) *= 1.01;
  EXPECT_NE(Why(T).find("rotation is not orthonormal: max |R^T R - I| = 0.0"), std::string::npos)
      << Why(T);
}

GTEST_TEST(RigidTransform, RejectsReflection) {
  Eigen::Matrix4d T = ValidTransform();
  T.row(1) *= -1;  // R's second row and t_y: a mirror image, still orthonormal
  EXPECT_EQ(Why(T), "rotation has determinant -1 (a reflection, not a rotation, when -1)");
}

GTEST_TEST(RigidTransform, RejectsNonFiniteValues) {
  Eigen::Matrix4d T = ValidTransform();
  T(1, 3) = std::nan("");
  EXPECT_EQ(Why(T), "not finite: element (1, 3) is nan");
  T = ValidTransform();
  T(2, 0) = -INFINITY;
  EXPECT_EQ(Why(T), "not finite: element (2, 0) is -inf");
}

GTEST_TEST(RigidTransform, RejectsBadBottomRow) {
  Eigen::Matrix4d T = ValidTransform();
  T(3, 2) = 0.5;
  EXPECT_EQ(Why(T), "bottom row must be (0 0 0 1): element (3, 2) is 0.5");
}

GTEST_TEST(RigidTransform, ThrownMessageStartsWithTheName) {
  Eigen::Matrix4d T = ValidTransform();
  T(3, 3) = 2;
  try {
    ToRigidTransform(T, "rig0.T_camera_radar");
    FAIL() << "accepted a bad transform";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "rig0.T_camera_radar: bottom row must be (0 0 0 1): element (3, 3) is 2");
  }
}

}  // namespace
}  // namespace radcam
