// ROS 2 name rules and their DDS mangling (design.ros2.org "Topic and Service name mapping").
//   topic   /pronk/joint_states -> DDS topic rt/pronk/joint_states
//   service /pronk/plan         -> rq/pronk/planRequest + rr/pronk/planReply
#pragma once

#include <string>

namespace pronk::services {

/// Expands a ROS name against a node: "x" -> "/x" ("/<namespace>/x" when the node has a
/// namespace), "~/x" -> "/<node>/x", "/abs" stays. Throws std::invalid_argument with the reason
/// (empty token, "//", bad character, token starting with a digit, trailing "/", too long).
std::string resolveName(const std::string& name, const std::string& node_name = "",
                        const std::string& node_namespace = "/");

/// Validates a fully-qualified name; returns an empty string when valid, else the reason.
std::string validateFullName(const std::string& fq_name);

/// Validates a node name (one token: [A-Za-z_][A-Za-z0-9_]*); empty string when valid.
std::string validateNodeName(const std::string& node_name);

/// "/a/b" -> "rt/a/b". Input must be fully qualified and valid.
std::string topicToDds(const std::string& fq_topic);
/// "/srv" -> "rq/srvRequest".
std::string serviceRequestToDds(const std::string& fq_service);
/// "/srv" -> "rr/srvReply".
std::string serviceReplyToDds(const std::string& fq_service);

/// Inverse mapping used by graph tools: "rt/a/b" -> "/a/b"; "rq/xRequest", "rr/xReply" -> "/x".
/// Returns an empty string for DDS topics that are not ROS entities (no known prefix).
std::string ddsToRosName(const std::string& dds_topic);
/// 't' for a topic, 'q' for a service request, 'r' for a service reply, 0 otherwise.
char ddsTopicKind(const std::string& dds_topic);

}  // namespace pronk::services
