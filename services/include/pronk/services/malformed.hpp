// Count of received samples whose CDR payload did not deserialize, per DDS type, in this process.
// Fast DDS drops such samples before take() returns; the runtime registers every typed message
// type through a counting wrapper so plants can report them (/pronk/diagnostics) instead of
// losing them silently.
#pragma once

#include <cstdint>
#include <string>

#include "pronk/msgs/traits.hpp"

namespace pronk::services {

/// Samples of `dds_type_name` (e.g. "pronk_msgs::msg::dds_::JointCommand_") that failed to
/// deserialize in any reader of this process since start.
uint64_t malformedSamples(const std::string& dds_type_name);

template <typename T>
uint64_t malformedSamples() {
  return malformedSamples(msgs::MsgTraits<T>::kDdsName);
}

}  // namespace pronk::services
