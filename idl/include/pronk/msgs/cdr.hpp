// Typed <-> serialized CDR conversion (payload INCLUDING the 4-byte encapsulation header,
// the rosbag2 / GenericPublisher format), using the fastddsgen TopicDataType of T.
#pragma once

#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "pronk/msgs/traits.hpp"

namespace pronk::msgs {

template <typename T>
std::vector<uint8_t> toCdr(const T& msg) {
  typename MsgTraits<T>::PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(
      type.getSerializedSizeProvider(const_cast<T*>(&msg))());
  if (!type.serialize(const_cast<T*>(&msg), &payload)) {
    throw std::runtime_error(std::string("cannot serialize ") + MsgTraits<T>::kDdsName);
  }
  return std::vector<uint8_t>(payload.data, payload.data + payload.length);
}

/// Throws std::runtime_error on truncated / malformed data.
template <typename T>
T fromCdr(const std::vector<uint8_t>& data) {
  typename MsgTraits<T>::PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(data.size()));
  std::memcpy(payload.data, data.data(), data.size());
  payload.length = static_cast<uint32_t>(data.size());
  T msg;
  bool ok = false;
  try {
    ok = type.deserialize(&payload, &msg);
  } catch (const std::exception&) {
    ok = false;
  }
  if (!ok) throw std::runtime_error(std::string("cannot deserialize ") + MsgTraits<T>::kDdsName);
  return msg;
}

}  // namespace pronk::msgs
