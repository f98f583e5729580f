// Type-agnostic publish / subscribe on serialized CDR (for the recorder, replayer, topic echo).
// The payload is exactly what rmw hands to rosbag2: the CDR bytes INCLUDING the 4-byte
// encapsulation header (00 01 00 00 for CDR little endian).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "pronk/services/node.hpp"

namespace pronk::services {

struct SerializedMessage {
  std::vector<uint8_t> data;  //!< CDR incl. encapsulation header
  MessageInfo info;
};

/// A TopicDataType that copies the serialized payload in and out unchanged, registered under
/// an arbitrary DDS type name (e.g. "pronk_msgs::msg::dds_::JointState_"). Data type:
/// std::vector<uint8_t>. Exposed for tests.
eprosima::fastdds::dds::TopicDataType* makeSerializedType(const std::string& dds_type_name);

class GenericSubscription {
 public:
  using Callback = std::function<void(const SerializedMessage&)>;
  /// `topic` is a ROS name (mapped to rt/...), unless `raw_dds_topic` is true.
  GenericSubscription(const Node& node, const std::string& topic, const std::string& dds_type_name,
                      const Qos& qos, Callback cb, bool raw_dds_topic = false);
  ~GenericSubscription();
  bool take(SerializedMessage& out);
  int matchedPublishers() const;
  bool waitForPublishers(int n, std::chrono::nanoseconds timeout) const;
  const std::string& ddsTopic() const;

 private:
  void dispatch();
  std::unique_ptr<eprosima::fastdds::dds::TopicDataType> type_;
  Callback cb_;
  std::shared_ptr<detail::NodeImpl> node_;
  std::unique_ptr<detail::ReaderBase> reader_;
};

class GenericPublisher {
 public:
  GenericPublisher(const Node& node, const std::string& topic, const std::string& dds_type_name,
                   const Qos& qos, bool raw_dds_topic = false);
  ~GenericPublisher();
  /// Publishes serialized CDR (with encapsulation header). Returns false when rejected.
  bool publish(const std::vector<uint8_t>& cdr);
  int matchedSubscriptions() const;
  bool waitForSubscriptions(int n, std::chrono::nanoseconds timeout) const;
  /// Blocks until every matched reliable subscription acknowledged everything published.
  bool waitForAcknowledgments(std::chrono::nanoseconds timeout) const;

 private:
  std::unique_ptr<eprosima::fastdds::dds::TopicDataType> type_;
  std::unique_ptr<detail::WriterBase> writer_;
};

}  // namespace pronk::services
