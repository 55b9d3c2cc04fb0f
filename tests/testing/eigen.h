#pragma once

// Comparisons of Eigen matrices and rotations for GoogleTest: on failure they print the largest
// difference, where it is, and both operands, which a bare EXPECT_LT on a number does not.
//   EXPECT_TRUE(test::MatricesNear(a, b, 1e-12));
//   EXPECT_TRUE(test::RotationsNear(q_a, q_b, 1e-5));  // radians

#include <sstream>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace radcam::test {

template <class A, class B>
::testing::AssertionResult MatricesNear(const Eigen::MatrixBase<A>& a,
                                        const Eigen::MatrixBase<B>& b, double tolerance) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) {
    return ::testing::AssertionFailure() << "sizes differ: " << a.rows() << "x" << a.cols()
                                         << " against " << b.rows() << "x" << b.cols();
  }
  const auto difference = (a - b).eval();
  std::ostringstream s;
  if (!difference.allFinite()) {
    s << "a non-finite difference";
  } else {
    Eigen::Index row = 0, col = 0;
    const double worst = difference.cwiseAbs().maxCoeff(&row, &col);
    if (worst <= tolerance) return ::testing::AssertionSuccess();
    s << "largest difference " << worst << " at (" << row << ", " << col << ") exceeds "
      << tolerance;
  }
  s.precision(17);
  s << "\n" << a << "\nagainst\n" << b;
  return ::testing::AssertionFailure() << s.str();
}

// The angle of a^-1 b, radians: insensitive to the quaternions' signs.
inline ::testing::AssertionResult RotationsNear(const Eigen::Quaterniond& a,
                                                const Eigen::Quaterniond& b, double tolerance_rad) {
  const double angle = a.angularDistance(b);
  if (angle <= tolerance_rad) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "rotations " << angle << " rad apart (more than " << tolerance_rad << "): (w, x, y, z) "
         << a.w() << " " << a.x() << " " << a.y() << " " << a.z() << " against " << b.w() << " "
         << b.x() << " " << b.y() << " " << b.z();
}

}  // namespace radcam::test
