#include "pronk/bag/runtime_bridge.hpp"

#include <chrono>
#include <stdexcept>

#include "pronk/msgs/type_registry.hpp"

namespace pronk::bag {

namespace {

RmwDuration toRmw(std::chrono::nanoseconds d) {
  if (d == services::kInfiniteDuration) return RmwDuration::infinite();
  const auto s = std::chrono::duration_cast<std::chrono::seconds>(d);
  return {static_cast<int64_t>(s.count()), static_cast<int64_t>((d - s).count())};
}

std::chrono::nanoseconds fromRmw(const RmwDuration& d) {
  // rmw's infinite, and anything too long for int64 nanoseconds, is no limit.
  if (d.isInfinite() || d.sec >= 9223372036 || d.sec < 0 || d.nsec < 0)
    return services::kInfiniteDuration;
  return std::chrono::seconds(d.sec) + std::chrono::nanoseconds(d.nsec);
}

}  // namespace

QosProfile offeredProfile(const services::Qos& q) {
  QosProfile p;
  p.history = QosProfile::kHistoryUnknown;
  p.depth = 0;
  p.reliability = q.reliability == services::Reliability::kBestEffort ? QosProfile::kBestEffort
                                                                      : QosProfile::kReliable;
  p.durability = q.durability == services::Durability::kTransientLocal ? QosProfile::kTransientLocal
                                                                       : QosProfile::kVolatile;
  p.deadline = toRmw(q.deadline);
  p.lifespan = toRmw(q.lifespan);
  p.liveliness = q.liveliness == services::Liveliness::kManualByTopic ? QosProfile::kManualByTopic
                                                                      : QosProfile::kAutomatic;
  p.liveliness_lease_duration = toRmw(q.liveliness_lease_duration);
  return p;
}

services::Qos toRuntimeQos(const QosProfile& p, int32_t depth) {
  services::Qos q;
  q.history = services::History::kKeepLast;
  q.depth = depth;
  q.reliability = p.reliability == QosProfile::kBestEffort ? services::Reliability::kBestEffort
                                                           : services::Reliability::kReliable;
  q.durability = p.durability == QosProfile::kTransientLocal ? services::Durability::kTransientLocal
                                                             : services::Durability::kVolatile;
  q.deadline = fromRmw(p.deadline);
  q.lifespan = fromRmw(p.lifespan);
  q.liveliness = p.liveliness == QosProfile::kManualByTopic ? services::Liveliness::kManualByTopic
                                                            : services::Liveliness::kAutomatic;
  q.liveliness_lease_duration = fromRmw(p.liveliness_lease_duration);
  // A zero duration in a bag means "not set" to rmw (RMW_DURATION_UNSPECIFIED).
  for (auto* d : {&q.deadline, &q.lifespan, &q.liveliness_lease_duration}) {
    if (d->count() <= 0) *d = services::kInfiniteDuration;
  }
  return q;
}

std::string rosTopicToDds(const std::string& ros_topic) {
  if (ros_topic.empty()) throw std::invalid_argument("empty topic name");
  return "rt" + (ros_topic[0] == '/' ? ros_topic : "/" + ros_topic);
}

std::string ddsTopicToRos(const std::string& dds_topic) {
  return dds_topic.rfind("rt/", 0) == 0 ? dds_topic.substr(2) : std::string();
}

std::string rosTypeToDds(const std::string& ros_type) {
  try {
    return msgs::rosToDdsTypeName(ros_type);
  } catch (const std::invalid_argument&) {
    return ros_type;
  }
}

}  // namespace pronk::bag
