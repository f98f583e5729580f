// The one conversion layer between the plant contract (pronk/common/plant.hpp) and the
// messages both plant nodes exchange: /pronk/joint_command, /pronk/feedforward in;
// /pronk/joint_states, /pronk/base_state out. Decoding never throws: a bad profile comes back
// with the FeedforwardReject reason each plant counts under feedforward_rejected.<name>.
#pragma once

#include <cstdint>
#include <string>

#include "pronk/common/feedforward.hpp"
#include "pronk/common/plant.hpp"
#include "pronk/msgs/all.hpp"

namespace pronk::services {

/// Field copy; the mode byte is kept as sent (a plant rejects values outside CommandMode with
/// isCommandMode, non-finite values with nonFiniteField or its own range check).
JointCommand fromMsg(const pronk_msgs::msg::JointCommand& m);
/// Field copy (stamp and seq left to the caller).
pronk_msgs::msg::JointCommand toMsg(const JointCommand& c);

/// A decoded /pronk/feedforward sample.
struct FeedforwardDecode {
  FeedforwardReject reason = FeedforwardReject::kNone;
  std::string detail;    ///< "profile <id>: <why>" when rejected
  ProfileStart profile;  ///< id and window_end_s set; start_s left 0
  TimeOrigin origin = TimeOrigin::kStamp;
  std::int64_t stamp_ns = 0;  ///< the message stamp (ROS time)
  bool ok() const { return reason == FeedforwardReject::kNone; }
};
/// Sizes first (shape, columns, samples: nothing is copied for an oversized profile), then the
/// time origin, then checkFeedforward(limits). O(size); call it on the executor, not the loop.
FeedforwardDecode decodeFeedforward(const pronk_msgs::msg::FeedforwardProfile& m,
                                    const FeedforwardLimits& limits);

/// Into a preallocated message (no allocation: fixed-size arrays).
void toMsg(const PlantJointState& s, std::int64_t stamp_ns, std::uint64_t seq,
           pronk_msgs::msg::JointState* out);
void toMsg(const PlantBaseState& s, std::int64_t stamp_ns, pronk_msgs::msg::BaseState* out);
/// The bridge's estimator input: stamp returned through *stamp_ns when given.
PlantBaseState fromMsg(const pronk_msgs::msg::BaseState& m, std::int64_t* stamp_ns = nullptr);

/// One entry of a plant's /pronk/diagnostics values.
pronk_msgs::msg::KeyValue keyValue(const std::string& key, const std::string& value);

}  // namespace pronk::services
