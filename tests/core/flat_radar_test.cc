#include "radcam/core/flat_radar.h"

#include <cmath>

#include <gtest/gtest.h>

#include "radcam/core/random.h"

namespace radcam {
namespace {

// A gantry radar 9 m up, pitched 6 deg down and turned 4 deg about the world's up.
Eigen::Isometry3d GantryRadar() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(4 * M_PI / 180, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(6 * M_PI / 180, Eigen::Vector3d::UnitY()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(0, 2, 9);
  return T;
}

// A point on the road's 0.5 m plane, stored flat as nuScenes stores its radar (x, y from the slant
// range and azimuth), is where it was once put back on that plane: the hand chain is the world
// point itself, not radcam's own elevation formula.
GTEST_TEST(FlatRadar, PutsAFlatDetectionBackWhereItLayOnItsPlane) {
  const Eigen::Isometry3d T_world_radar = GantryRadar();
  Rng rng(7);
  double off_m = 0;
  const int n = 200;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d world(rng.Uniform(30, 250), rng.Uniform(-20, 20), 0.5);
    const Eigen::Vector3d p = T_world_radar.inverse() * world;
    const double range = p.norm(), azimuth = std::atan2(p.y(), p.x());
    const Eigen::Vector3d flat(range * std::cos(azimuth), range * std::sin(azimuth), 0);
    const Eigen::Vector3d back = OnPlane(flat, T_world_radar, 0.5);
    EXPECT_NEAR((T_world_radar * back - world).norm(), 0, 1e-6) << world.transpose();
    off_m += (T_world_radar * flat - world).norm() / n;
  }
  // Taken as it is stored, from the radar's own height, it lies metres off (where the
  // boresight meets the road, 86 m out, it does not).
  EXPECT_GT(off_m, 3.0) << "mean " << off_m;
}

GTEST_TEST(FlatRadar, ARayThatMissesThePlaneComesClosestToIt) {
  bool reachable = true;
  // 5 m from a radar 9 m up, level: the 0.5 m plane is 8.5 m below, out of reach.
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation().z() = 9;
  const double el = PlaneElevation(T, 0.5, 5, 0, &reachable);
  EXPECT_FALSE(reachable);
  EXPECT_NEAR(el, -M_PI / 2, 1e-9);                                         // straight down
  EXPECT_NEAR(PlaneElevation(T, 0.5, 17, 0, &reachable), -M_PI / 6, 1e-9);  // sin = -8.5 / 17
  EXPECT_TRUE(reachable);
}

GTEST_TEST(FlatRadar, AFrameIsFlatOnlyWhenEveryDetectionIs) {
  EXPECT_FALSE(AllFlat({}));
  EXPECT_TRUE(AllFlat({{10, 1, 0}, {40, -3, 0}}));
  EXPECT_FALSE(AllFlat({{10, 1, 0}, {40, -3, -8.4}}));
}

}  // namespace
}  // namespace radcam
