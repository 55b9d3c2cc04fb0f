#include "radcam/core/world_state.h"

#include <gtest/gtest.h>

namespace radcam {
namespace {

GTEST_TEST(WorldState, ClassNamesRoundTrip) {
  for (int i = 0; i < kNumVehicleClasses; ++i) {
    const auto c = static_cast<VehicleClass>(i);
    EXPECT_EQ(VehicleClassFromString(ToString(c)), c);
  }
  EXPECT_EQ(ToString(VehicleClass::kTruckTrailer), "truck_trailer");
  EXPECT_FALSE(VehicleClassFromString("lorry").has_value());
}

GTEST_TEST(WorldState, ForwardAndLeftFollowTheHeading) {
  Vehicle v;
  v.heading_deg = 90;  // north
  EXPECT_NEAR((v.Forward() - Eigen::Vector2d(0, 1)).norm(), 0, 1e-15);
  EXPECT_NEAR((v.Left() - Eigen::Vector2d(-1, 0)).norm(), 0, 1e-15);
}

}  // namespace
}  // namespace radcam
