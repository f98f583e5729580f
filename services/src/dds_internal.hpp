// Internals of the Fast DDS backend (dds_*.cpp) shared with discovery_info.cpp (not installed).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace eprosima::fastdds::dds {
class DomainParticipant;
class Publisher;
class DataWriter;
class Topic;
class TopicDataType;
}  // namespace eprosima::fastdds::dds

namespace pronk::services::detail {

struct TopicRegistry;
/// Drops the registry of a participant that is being deleted.
void forgetRegistry(eprosima::fastdds::dds::DomainParticipant* p);
/// The per-participant type/topic registry (created on first use).
std::shared_ptr<TopicRegistry> registryFor(eprosima::fastdds::dds::DomainParticipant* p);
eprosima::fastdds::dds::Topic* acquireTopicIn(TopicRegistry& reg,
                                              eprosima::fastdds::dds::DomainParticipant* p,
                                              const std::string& dds_topic,
                                              eprosima::fastdds::dds::TopicDataType* type,
                                              bool generic);
void releaseTopicIn(TopicRegistry& reg, eprosima::fastdds::dds::DomainParticipant* p,
                    eprosima::fastdds::dds::Topic* topic);

/// Publishes ros_discovery_info for one participant (rmw_fastrtps: reliable, transient local,
/// keep last 1, republished whenever a node or one of its endpoints comes or goes).
class DiscoveryInfoWriter {
 public:
  DiscoveryInfoWriter(eprosima::fastdds::dds::DomainParticipant* participant, std::size_t gid_size);
  ~DiscoveryInfoWriter();
  DiscoveryInfoWriter(const DiscoveryInfoWriter&) = delete;
  DiscoveryInfoWriter& operator=(const DiscoveryInfoWriter&) = delete;

  std::size_t gidSize() const { return gid_size_; }
  /// Returns the node's id for the calls below.
  uint64_t addNode(const std::string& node_namespace, const std::string& node_name);
  void removeNode(uint64_t node);
  void addEndpoint(uint64_t node, const std::array<uint8_t, 16>& guid, bool is_writer);
  void removeEndpoint(uint64_t node, const std::array<uint8_t, 16>& guid, bool is_writer);

 private:
  struct NodeEntry {
    std::string ns, name;
    std::vector<std::array<uint8_t, 16>> readers, writers;
  };
  void publishLocked();

  eprosima::fastdds::dds::DomainParticipant* participant_;
  std::size_t gid_size_;
  std::shared_ptr<TopicRegistry> registry_;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Topic* topic_ = nullptr;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  std::array<uint8_t, 16> participant_guid_{};
  std::mutex mutex_;
  std::map<uint64_t, NodeEntry> nodes_;  // creation order
  uint64_t next_id_ = 1;
};

}  // namespace pronk::services::detail
