// builtin_interfaces/Time helpers.
#pragma once

#include <cstdint>

#include "builtin_interfaces/msg/Time.h"

namespace pronk::services {

/// CLOCK_REALTIME now, in ns since the epoch.
int64_t nowNs();
/// Splits ns since the epoch into {sec, nanosec} with nanosec in [0, 1e9).
builtin_interfaces::msg::Time toTimeMsg(int64_t ns);
inline int64_t toNs(const builtin_interfaces::msg::Time& t) {
  return static_cast<int64_t>(t.sec()) * 1000000000LL + static_cast<int64_t>(t.nanosec());
}
inline builtin_interfaces::msg::Time now() { return toTimeMsg(nowNs()); }

}  // namespace pronk::services
