#include <gtest/gtest.h>

#include "pronk/common/robot_layout.hpp"

namespace pronk {
namespace {

TEST(RobotLayout, SagittalMappingRoundTrip) {
  const std::array<double, 4> s = {1.0, -2.0, 3.0, -4.0};
  const auto tau = sagittalToJointTorques(s);
  EXPECT_EQ(tau[jointIndex(kFR, kHip)], 0.0);
  EXPECT_DOUBLE_EQ(tau[jointIndex(kFR, kThigh)], 1.5);
  EXPECT_DOUBLE_EQ(tau[jointIndex(kFL, kCalf)], -2.0);
  EXPECT_DOUBLE_EQ(tau[jointIndex(kRL, kThigh)], 0.5);
  EXPECT_DOUBLE_EQ(tau[jointIndex(kRR, kCalf)], -1.0);
  const auto back = jointToSagittalTorques(tau);
  for (int i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(back[i], s[i]);
}

TEST(RobotLayout, RestPostureFootBelowHip) {
  const double l = 0.213;
  const double knee_x = -l * std::sin(kRestThighRad);
  const double knee_z = -l * std::cos(kRestThighRad);
  const double foot_x = knee_x - l * std::sin(kRestThighRad + kRestCalfRad);
  const double foot_z = knee_z - l * std::cos(kRestThighRad + kRestCalfRad);
  EXPECT_NEAR(foot_x, 0.0, 1e-12);
  EXPECT_NEAR(-foot_z, std::sqrt(2.0) * l, 1e-12);  // 0.301 m
  EXPECT_LT(knee_x, 0.0);                           // knee behind the hip
}

}  // namespace
}  // namespace pronk
