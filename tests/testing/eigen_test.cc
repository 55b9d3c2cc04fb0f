#include "eigen.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

namespace radcam {
namespace {

GTEST_TEST(TestSupport, MatricesNearNamesTheLargestDifferenceAndItsPlace) {
  Eigen::Matrix3d a = Eigen::Matrix3d::Identity(), b = a;
  EXPECT_TRUE(test::MatricesNear(a, b, 0.0));
  b(2, 1) = 1e-9;
  b(0, 2) = -3e-9;
  EXPECT_TRUE(test::MatricesNear(a, b, 3e-9));
  const ::testing::AssertionResult r = test::MatricesNear(a, b, 1e-9);
  ASSERT_FALSE(r);
  EXPECT_EQ(std::string(r.message()).rfind("largest difference 3e-09 at (0, 2) exceeds 1e-09\n", 0),
            0u)
      << r.message();
  // A NaN is never near anything (Eigen's maxCoeff would skip it).
  b(1, 1) = std::nan("");
  EXPECT_FALSE(test::MatricesNear(a, b, 1.0));
  EXPECT_FALSE(test::MatricesNear(b, b, 1.0));
  EXPECT_FALSE(test::MatricesNear(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(4), 1.0));
}

GTEST_TEST(TestSupport, RotationsNearIgnoresTheQuaternionsSign) {
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(test::RotationsNear(q, Eigen::Quaterniond(-q.coeffs()), 1e-12));
  const Eigen::Quaterniond p =
      q * Eigen::Quaterniond(Eigen::AngleAxisd(1e-3, Eigen::Vector3d::UnitX()));
  EXPECT_TRUE(test::RotationsNear(q, p, 1.001e-3));
  EXPECT_FALSE(test::RotationsNear(q, p, 0.999e-3));
}

}  // namespace
}  // namespace radcam
