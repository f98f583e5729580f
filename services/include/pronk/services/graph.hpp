// DDS graph seen by this participant (remote writers and readers), from the
// DomainParticipantListener discovery callbacks. Used by `pronk topic list` and the recorder.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "pronk/services/qos.hpp"

namespace pronk::services {

struct EndpointInfo {
  std::string dds_topic;  //!< "rt/pronk/joint_states"
  std::string ros_name;   //!< "/pronk/joint_states" ("" if not a ROS entity)
  std::string dds_type;   //!< "pronk_msgs::msg::dds_::JointState_"
  std::string ros_type;   //!< "pronk_msgs/msg/JointState"
  bool is_writer = true;
  Qos qos;  //!< as announced: reliability, durability, deadline, lifespan, liveliness (depth 0:
            //!< the history depth is not announced)
  std::string guid;  //!< endpoint GUID as text
};

struct TopicInfo {
  std::string dds_topic;
  std::string ros_name;
  std::string dds_type;
  std::string ros_type;
  int writers = 0;
  int readers = 0;
  std::vector<Qos> writer_qos;
};

class GraphCache {
 public:
  /// Called by the participant listener.
  void update(const EndpointInfo& e, bool alive);
  /// Called by the participant listener when a remote participant is removed or dropped
  /// (lease expired): forgets every endpoint whose GUID starts with `guid_prefix` + "|".
  void removeParticipant(const std::string& guid_prefix);
  std::vector<EndpointInfo> endpoints() const;
  /// One entry per (DDS topic, type), sorted by topic.
  std::vector<TopicInfo> topics() const;
  /// Waits until at least one remote writer of `dds_topic` is known; returns its info.
  bool waitForWriter(const std::string& dds_topic, std::chrono::milliseconds timeout,
                     EndpointInfo* out = nullptr) const;
  /// Incremented on every discovery change (endpoint added, changed or removed): poll it to
  /// react to new publishers without diffing endpoints() every time.
  uint64_t version() const;

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable cv_;
  std::map<std::string, EndpointInfo> by_guid_;
  uint64_t version_ = 0;
};

}  // namespace pronk::services
