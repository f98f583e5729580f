#include "pronk/common/plant.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace pronk;

TEST(GaitEventDetector, FirstSampleOnlyPrimes) {
  GaitEventDetector d;
  const GaitEvents e = d.update(0.0, true, -1.0);
  EXPECT_FALSE(e.touchdown);
  EXPECT_FALSE(e.apex);
}

TEST(GaitEventDetector, TouchdownIsTheFirstContactSample) {
  GaitEventDetector d;
  d.update(0.000, false, -0.5);
  EXPECT_FALSE(d.update(0.002, false, -0.6).touchdown);
  const GaitEvents e = d.update(0.004, true, -0.7);
  EXPECT_TRUE(e.touchdown);
  EXPECT_DOUBLE_EQ(e.t_s, 0.004);
  EXPECT_FALSE(d.update(0.006, true, -0.2).touchdown);  // still in contact: no new edge
}

TEST(GaitEventDetector, TakeoffIsTheFirstSampleWithoutContact) {
  GaitEventDetector d;
  EXPECT_FALSE(d.update(0.000, true, 0.5).takeoff);  // priming
  EXPECT_FALSE(d.update(0.002, true, 0.6).takeoff);
  const GaitEvents e = d.update(0.004, false, 0.7);
  EXPECT_TRUE(e.takeoff);
  EXPECT_FALSE(e.touchdown);
  EXPECT_FALSE(d.update(0.006, false, 0.6).takeoff);  // still in flight: no new edge
  EXPECT_TRUE(d.update(0.008, true, -0.1).touchdown);
}

TEST(GaitEventDetector, ApexIsTheDownwardZeroCrossingInFlight) {
  GaitEventDetector d;
  d.update(0.0, false, 0.3);
  EXPECT_FALSE(d.update(0.1, false, 0.1).apex);  // still rising
  EXPECT_TRUE(d.update(0.2, false, -0.1).apex);  // up -> down: apex
  EXPECT_FALSE(d.update(0.3, false, -0.3).apex);
  // An upward crossing (bottom of stance) is not an apex, in contact or not.
  GaitEventDetector u;
  u.update(0.0, false, -0.1);
  EXPECT_FALSE(u.update(0.1, false, 0.1).apex);
  // A downward crossing in contact is not an apex either.
  GaitEventDetector c;
  c.update(0.0, true, 0.1);
  EXPECT_FALSE(c.update(0.1, true, -0.1).apex);
}

namespace {
ProfileStart profile(std::uint64_t id, double window_end_s = 0.3) {
  ProfileStart p;
  p.id = id;
  p.window_end_s = window_end_s;
  return p;
}
}  // namespace

TEST(ProfileScheduler, SimWaitsForAFutureStampThenStartsAtIt) {
  ProfileScheduler s({1.0, false});
  ASSERT_EQ(s.offer(profile(1), TimeOrigin::kStamp, 10.5, 10.0), FeedforwardReject::kNone);
  ProfileStart out;
  EXPECT_EQ(s.poll(10.2, {}, true, &out), ProfileScheduler::Outcome::kNone);
  EXPECT_EQ(s.poll(10.5, {}, true, &out), ProfileScheduler::Outcome::kStart);
  EXPECT_EQ(out.id, 1u);
  EXPECT_DOUBLE_EQ(out.start_s, 10.5);
  EXPECT_FALSE(s.pending());
}

TEST(ProfileScheduler, PastStampStartsAtOnceWithItsOwnOrigin) {
  ProfileScheduler s({1.0, false});
  ASSERT_EQ(s.offer(profile(2), TimeOrigin::kEpisodeStart, 9.9, 10.0), FeedforwardReject::kNone);
  ProfileStart out;
  ASSERT_EQ(s.poll(10.0, {}, true, &out), ProfileScheduler::Outcome::kStart);
  EXPECT_DOUBLE_EQ(out.start_s, 9.9);  // t = now - stamp: 0.1 s into the profile
}

TEST(ProfileScheduler, BridgeGetsAFutureStampAtOnce) {
  ProfileScheduler s({1.0, true});
  ASSERT_EQ(s.offer(profile(3), TimeOrigin::kStamp, 10.5, 10.0), FeedforwardReject::kNone);
  ProfileStart out;
  ASSERT_EQ(s.poll(10.0, {}, true, &out), ProfileScheduler::Outcome::kStart);
  EXPECT_DOUBLE_EQ(out.start_s, 10.5);
}

TEST(ProfileScheduler, StampTooFarAheadOrWindowOverIsRejected) {
  ProfileScheduler s({1.0, false});
  std::string why;
  EXPECT_EQ(s.offer(profile(4), TimeOrigin::kStamp, 11.5, 10.0, &why),
            FeedforwardReject::kStartTime);
  EXPECT_NE(why.find("ahead"), std::string::npos);
  EXPECT_EQ(s.offer(profile(5, 0.3), TimeOrigin::kStamp, 9.0, 10.0, &why),
            FeedforwardReject::kStartTime);
  EXPECT_EQ(why, "window already over");
  EXPECT_EQ(s.offer(profile(6), TimeOrigin::kStamp, std::nan(""), 10.0),
            FeedforwardReject::kStartTime);
  EXPECT_FALSE(s.pending());
}

TEST(ProfileScheduler, TouchdownOriginStartsAtTheEventSample) {
  ProfileScheduler s({1.0, true});
  ASSERT_EQ(s.offer(profile(7), TimeOrigin::kNextTouchdown, 0.0, 5.0), FeedforwardReject::kNone);
  ProfileStart out;
  GaitEvents apex;
  apex.t_s = 5.1;
  apex.apex = true;
  EXPECT_EQ(s.poll(5.1, apex, true, &out), ProfileScheduler::Outcome::kNone);  // wrong event
  GaitEvents td;
  td.t_s = 5.195;  // the sample's stamp, a little before now
  td.touchdown = true;
  ASSERT_EQ(s.poll(5.2, td, true, &out), ProfileScheduler::Outcome::kStart);
  EXPECT_DOUBLE_EQ(out.start_s, 5.195);
}

TEST(ProfileScheduler, NotRunningKeepsItPendingUntilItExpires) {
  ProfileScheduler s({0.5, false});
  ASSERT_EQ(s.offer(profile(8), TimeOrigin::kNextApex, 0.0, 1.0), FeedforwardReject::kNone);
  GaitEvents e;
  e.t_s = 1.2;
  e.apex = true;
  ProfileStart out;
  EXPECT_EQ(s.poll(1.2, e, false, &out), ProfileScheduler::Outcome::kNone);
  EXPECT_TRUE(s.pending());
  EXPECT_EQ(s.poll(1.6, {}, true, &out), ProfileScheduler::Outcome::kExpired);
  EXPECT_EQ(out.id, 8u);
  EXPECT_FALSE(s.pending());
}

TEST(ProfileScheduler, NewerOfferReplacesThePendingOne) {
  ProfileScheduler s({1.0, false});
  s.offer(profile(9), TimeOrigin::kNextApex, 0.0, 1.0);
  s.offer(profile(10), TimeOrigin::kStamp, 1.0, 1.0);
  ProfileStart out;
  ASSERT_EQ(s.poll(1.0, {}, true, &out), ProfileScheduler::Outcome::kStart);
  EXPECT_EQ(out.id, 10u);
}

TEST(PlantJointCommand, FoldModeZeroesWhatTheModeSwitchesOff) {
  JointCommand c;
  c.kp_Nm_per_rad.fill(20.0);
  c.kd_Nms_per_rad.fill(0.5);
  c.tau_Nm.fill(1.0);
  c.mode = CommandMode::kDamping;
  JointCommand d = foldMode(c);
  EXPECT_EQ(d.kp_Nm_per_rad[3], 0.0);
  EXPECT_EQ(d.tau_Nm[3], 0.0);
  EXPECT_EQ(d.kd_Nms_per_rad[3], 0.5);
  c.mode = CommandMode::kPassive;
  d = foldMode(c);
  EXPECT_EQ(d.kd_Nms_per_rad[3], 0.0);
  c.mode = CommandMode::kPd;
  EXPECT_EQ(foldMode(c).kp_Nm_per_rad[3], 20.0);
  EXPECT_FALSE(isCommandMode(3));
  EXPECT_TRUE(isTimeOrigin(3));
  EXPECT_FALSE(isTimeOrigin(4));
}

TEST(PlantJointCommand, NonFiniteFieldIsNamed) {
  JointCommand c;
  EXPECT_EQ(nonFiniteField(c), "");
  c.kd_Nms_per_rad[7] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(nonFiniteField(c), "kd[7]");
}

TEST(PlantBaseState, AngularVelocityIsInTheTrunkFrame) {
  // Trunk yawed +90 deg about world z: world x is the trunk's -y axis.
  const double h = std::sqrt(0.5);
  const PlantBaseState b =
      baseStateFromPose({1.0, 2.0, 0.3, h, 0.0, 0.0, h}, {0.1, 0.2, 0.3, 1.0, 0.0, 0.0});
  EXPECT_NEAR(b.angular_velocity_trunk_rad_s[0], 0.0, 1e-12);
  EXPECT_NEAR(b.angular_velocity_trunk_rad_s[1], -1.0, 1e-12);
  EXPECT_NEAR(b.angular_velocity_trunk_rad_s[2], 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(b.orientation_xyzw[2], h);  // x y z w order
  EXPECT_DOUBLE_EQ(b.orientation_xyzw[3], h);
  EXPECT_DOUBLE_EQ(b.position_m[1], 2.0);
  EXPECT_DOUBLE_EQ(b.linear_velocity_m_s[2], 0.3);
}
