// Type-agnostic Fast DDS 2.9 endpoints for the recorder and the replayer.
//
// A RawType is a TopicDataType registered under a discovered type name whose
// serialize/deserialize copy the serialized payload (CDR including its 4-byte
// encapsulation header) unchanged, so any ROS 2 / pronk topic can be recorded
// and republished byte for byte without knowing its message definition.
// Graph discovery reports every remote DataWriter (topic, type, offered QoS).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "pronk/bag/qos.hpp"

namespace pronk::bag {

/// "/a/b" -> "rt/a/b"; "rt/a/b" -> "/a/b" ("" when the DDS topic is not a ROS topic).
std::string rosTopicToDds(const std::string& ros_topic);
std::string ddsTopicToRos(const std::string& dds_topic);
/// "pkg/msg/Name" <-> "pkg::msg::dds_::Name_" (other names are returned unchanged).
std::string rosTypeToDds(const std::string& ros_type);
std::string ddsTypeToRos(const std::string& dds_type);

struct DiscoveredWriter {
  std::string dds_topic;
  std::string dds_type;
  QosProfile qos;     ///< history UNKNOWN/depth 0, as rmw reports remote endpoints
  std::string guid;   ///< of the remote writer
  bool alive = true;  ///< false when the writer went away
};

class RawReader {
 public:
  virtual ~RawReader() = default;
  virtual int matchedPublishers() const = 0;
};

class RawWriter {
 public:
  virtual ~RawWriter() = default;
  /// Publishes a CDR payload including its 4-byte encapsulation header.
  virtual bool write(const uint8_t* cdr, size_t size) = 0;
  virtual int matchedSubscribers() const = 0;
  /// Waits until every reliable reader acknowledged everything written.
  virtual bool waitForAcknowledgments(double timeout_s) = 0;
};

class RawParticipant {
 public:
  using DiscoveryCallback = std::function<void(const DiscoveredWriter&)>;
  using DataCallback = std::function<void(const uint8_t* cdr, size_t size)>;

  /// Domain = $ROS_DOMAIN_ID (default 0). PRONK_LOCALHOST_ONLY=1 (or ROS_LOCALHOST_ONLY=1)
  /// selects the loopback-only transports of pronk::runtime. Otherwise the QoS comes from the
  /// Fast DDS default XML profile when FASTRTPS_DEFAULT_PROFILES_FILE is set.
  /// `on_writer` (may be empty) is called from a DDS thread for every remote
  /// writer discovered/removed; do not create entities inside it.
  explicit RawParticipant(const std::string& name, DiscoveryCallback on_writer = {});
  ~RawParticipant();
  RawParticipant(const RawParticipant&) = delete;
  RawParticipant& operator=(const RawParticipant&) = delete;

  /// `on_data` is called from a DDS thread for each received sample.
  std::unique_ptr<RawReader> createReader(const std::string& dds_topic, const std::string& dds_type,
                                          const QosProfile& qos, DataCallback on_data);
  /// History: KEEP_LAST max(depth, 1) for transient local (latched), else KEEP_LAST max(depth,
  /// 1000).
  std::unique_ptr<RawWriter> createWriter(const std::string& dds_topic, const std::string& dds_type,
                                          const QosProfile& qos);

  static int domainIdFromEnv();  ///< throws std::invalid_argument on a bad ROS_DOMAIN_ID

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pronk::bag
