// ros_discovery_info: which ROS nodes live in a DDS participant and which readers / writers
// belong to each (rmw_dds_common/msg/ParticipantEntitiesInfo). ROS 2 tools (`ros2 node list`,
// rqt_graph, `ros2 lifecycle`) build their node graph from it, so every pronk process publishes
// it the way rmw_fastrtps does (docs/runtime.md "Node graph").
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace pronk::services {

/// DDS topic (no "rt/" prefix: rmw creates it with avoid_ros_namespace_conventions) and type.
inline constexpr const char* kDiscoveryInfoTopic = "ros_discovery_info";
inline constexpr const char* kDiscoveryInfoType =
    "rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_";

/// Bytes of rmw_dds_common/msg/Gid: 24 up to Humble, 16 from Iron on (Jazzy's is the default).
inline constexpr std::size_t kGidSizeJazzy = 16;
inline constexpr std::size_t kGidSizeHumble = 24;

/// Gid size for a ROS 2 distribution name: "humble" -> 24; "iron", "jazzy", "kilted",
/// "rolling" -> 16. Throws std::invalid_argument naming the value otherwise.
std::size_t gidSizeForDistro(const std::string& distro);
/// PRONK_ROS_DISTRO (unset or empty = jazzy) -> gidSizeForDistro.
std::size_t gidSizeFromEnvironment();

struct NodeEntities {
  std::string node_namespace;  //!< "/pronk"
  std::string node_name;       //!< "sim"
  std::vector<std::vector<uint8_t>> reader_gids;
  std::vector<std::vector<uint8_t>> writer_gids;
};

struct ParticipantEntities {
  std::vector<uint8_t> gid;  //!< the participant's GUID (prefix + entity id 0.0.1.c1), padded
  std::vector<NodeEntities> nodes;
};

/// rmw_fastrtps' gid of a DDS GUID: the 12-byte prefix, the 4-byte entity id, zero padding up to
/// `gid_size` (>= 16).
std::vector<uint8_t> gidFromGuid(const uint8_t (&guid)[16], std::size_t gid_size);
/// The same GUID in Fast DDS's text form ("1.f.2.3...|0.0.1.3", as EndpointInfo::guid in
/// graph.hpp), for joining ros_discovery_info with the DDS endpoint graph. Uses the first 16 bytes.
std::string gidToGuidString(const std::vector<uint8_t>& gid);

/// Serialized ParticipantEntitiesInfo, CDR little endian including the 4-byte encapsulation
/// header (what a GenericPublisher sends). Every gid must have `gid_size` bytes.
std::vector<uint8_t> encodeParticipantEntities(const ParticipantEntities& info,
                                               std::size_t gid_size);
/// Parses a serialized ParticipantEntitiesInfo with the given gid size; nullopt when the bytes
/// are not exactly one such message (bad lengths, bounds, trailing data beyond CDR padding).
std::optional<ParticipantEntities> decodeParticipantEntities(const std::vector<uint8_t>& cdr,
                                                             std::size_t gid_size);
/// Tries the Jazzy (16) then the Humble (24) layout; `gid_size` (optional) gets the one that fit.
std::optional<ParticipantEntities> decodeParticipantEntitiesAnyGid(const std::vector<uint8_t>& cdr,
                                                                   std::size_t* gid_size = nullptr);

}  // namespace pronk::services
