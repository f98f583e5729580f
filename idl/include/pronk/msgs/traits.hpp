// Compile-time traits of the generated message types. The specializations are in the
// generated header "pronk/msgs/all.hpp" (which also includes every message type):
//   pronk::msgs::MsgTraits<pronk_msgs::msg::JointState>::PubSubType   // fastddsgen TopicDataType
//   pronk::msgs::MsgTraits<pronk_msgs::msg::JointState>::kRosName     //
//   "pronk_msgs/msg/JointState" pronk::msgs::MsgTraits<pronk_msgs::msg::JointState>::kDdsName //
//   "pronk_msgs::msg::dds_::JointState_"
// and one tag per service, e.g. pronk::srv::Episode { using Request; using Response; kRosName; }.
#pragma once

namespace pronk::msgs {

template <typename T>
struct MsgTraits;  // undefined for non-message types

}  // namespace pronk::msgs
