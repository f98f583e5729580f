// QoS conversions between pronk::services and the rmw profiles of a bag (no DDS traffic).
#include <gtest/gtest.h>

#include <chrono>
#include <stdexcept>

#include "pronk/bag/runtime_bridge.hpp"

using namespace std::chrono_literals;
using pronk::bag::QosProfile;
namespace services = pronk::services;

TEST(BagRuntimeBridge, OfferedProfileCarriesEveryPolicy) {
  services::Qos q = services::Qos::SensorData();
  q.deadline = 1500ms;
  q.lifespan = 20ms;
  q.liveliness = services::Liveliness::kManualByTopic;
  q.liveliness_lease_duration = 3s;
  const QosProfile p = pronk::bag::offeredProfile(q);
  EXPECT_EQ(p.history, QosProfile::kHistoryUnknown);  // as rmw reports discovered writers
  EXPECT_EQ(p.depth, 0);
  EXPECT_EQ(p.reliability, QosProfile::kBestEffort);
  EXPECT_EQ(p.durability, QosProfile::kVolatile);
  EXPECT_EQ(p.deadline.sec, 1);
  EXPECT_EQ(p.deadline.nsec, 500000000);
  EXPECT_EQ(p.lifespan.sec, 0);
  EXPECT_EQ(p.lifespan.nsec, 20000000);
  EXPECT_EQ(p.liveliness, QosProfile::kManualByTopic);
  EXPECT_EQ(p.liveliness_lease_duration.sec, 3);
  // Infinite stays rmw's infinite.
  const QosProfile latched = pronk::bag::offeredProfile(services::Qos::Latched());
  EXPECT_EQ(latched.durability, QosProfile::kTransientLocal);
  EXPECT_EQ(latched.reliability, QosProfile::kReliable);
  EXPECT_TRUE(latched.deadline.isInfinite());
  EXPECT_TRUE(latched.liveliness_lease_duration.isInfinite());
}

TEST(BagRuntimeBridge, RoundTripAndUnspecifiedDurations) {
  services::Qos q = services::Qos::Latched();
  q.deadline = 250ms;
  const services::Qos back = pronk::bag::toRuntimeQos(pronk::bag::offeredProfile(q), 1);
  EXPECT_EQ(back, q);
  EXPECT_NO_THROW(back.validate());
  // rmw's {0, 0} (RMW_DURATION_UNSPECIFIED) and negative values mean "not set".
  QosProfile p;
  p.deadline = {0, 0};
  p.lifespan = {-1, 0};
  const services::Qos r = pronk::bag::toRuntimeQos(p, 1000);
  EXPECT_EQ(r.deadline, services::kInfiniteDuration);
  EXPECT_EQ(r.lifespan, services::kInfiniteDuration);
  EXPECT_EQ(r.depth, 1000);
  EXPECT_NO_THROW(r.validate());
}

TEST(BagRuntimeBridge, RuntimeQosRejectsNonPositiveDurations) {
  services::Qos q = services::Qos::Default();
  q.deadline = 0ns;
  EXPECT_THROW(q.validate(), std::invalid_argument);
  q.deadline = services::kInfiniteDuration;
  q.liveliness_lease_duration = -5ms;
  EXPECT_THROW(q.validate(), std::invalid_argument);
  q.liveliness_lease_duration = 2s;
  EXPECT_NO_THROW(q.validate());
  EXPECT_EQ(q.toString(), "reliable, volatile, keep_last(10), liveliness lease 2 s");
}

TEST(BagRuntimeBridge, Names) {
  EXPECT_EQ(pronk::bag::rosTopicToDds("/pronk/joint_states"), "rt/pronk/joint_states");
  EXPECT_EQ(pronk::bag::rosTopicToDds("plan"), "rt/plan");
  EXPECT_EQ(pronk::bag::ddsTopicToRos("rt/pronk/plan"), "/pronk/plan");
  EXPECT_EQ(pronk::bag::ddsTopicToRos("rq/pronk/planRequest"), "");
  EXPECT_EQ(pronk::bag::rosTypeToDds("pronk_msgs/msg/Plan"), "pronk_msgs::msg::dds_::Plan_");
  EXPECT_EQ(pronk::bag::rosTypeToDds("weird"), "weird");
  EXPECT_THROW(pronk::bag::rosTopicToDds(""), std::invalid_argument);
}
