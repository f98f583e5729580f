// Conversions between the pronk_msgs messages and the common/ structs they mirror, with
// boundary validation: sizes and finiteness are checked and errors name the message field
// (std::invalid_argument), so a NaN or a truncated array never reaches a plant or a solver.
#pragma once

#include "pronk/common/feedforward.hpp"
#include "pronk/common/plan.hpp"
#include "pronk/msgs/all.hpp"

namespace pronk::services {

/// pronk::FeedforwardProfile -> message (stamp, profile_id and time_origin are left to the caller).
pronk_msgs::msg::FeedforwardProfile toMsg(const FeedforwardProfile& p);
/// Message -> struct; throws std::invalid_argument("FeedforwardProfile.<field>: ...") on
/// non-finite values, means_s/weights length mismatch, nominal_torque not a multiple of 4,
/// or whatever FeedforwardProfile::validate() rejects.
FeedforwardProfile fromMsg(const pronk_msgs::msg::FeedforwardProfile& m);
/// The same field copy without any check, for callers that check themselves (fromMsg above;
/// decodeFeedforward in plant_msgs.hpp names every rejection instead of throwing). Requires a
/// nominal_torque length that is a multiple of 4.
FeedforwardProfile copyFeedforwardFields(const pronk_msgs::msg::FeedforwardProfile& m);

/// pronk::Plan -> message (stamp left to the caller). Joint angles of non-stance nodes are 0
/// with joint_angles_valid false.
pronk_msgs::msg::Plan toMsg(const Plan& p);
/// Message -> struct; throws std::invalid_argument("Plan.<field>: ...") on size mismatches with
/// n_nodes, non-finite values, or whatever Plan::validate() rejects.
Plan fromMsg(const pronk_msgs::msg::Plan& m);

}  // namespace pronk::services
