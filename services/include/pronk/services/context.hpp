// One DDS DomainParticipant per process, shared by every Node of the process.
#pragma once

#include <chrono>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>

namespace eprosima::fastdds::dds {
class DomainParticipant;
class DomainParticipantQos;
}  // namespace eprosima::fastdds::dds

namespace pronk::services {

class GraphCache;
namespace detail {
class DiscoveryInfoWriter;
}

struct ContextOptions {
  /// DDS domain; unset = ROS_DOMAIN_ID (default 0). Must be in [0, 232].
  std::optional<int> domain_id;
  /// Loopback-only transport; unset = PRONK_LOCALHOST_ONLY=1 (or ROS_LOCALHOST_ONLY=1).
  std::optional<bool> localhost_only;
  /// In loopback-only mode: also use shared memory (default) or UDP on 127.0.0.1 only.
  bool shared_memory = true;
  /// Participant USER_DATA "enclave=<enclave>;" as rmw does, and the SROS2 enclave whose
  /// artifacts are loaded when ROS_SECURITY_ENABLE=true (security.hpp;
  /// ROS_SECURITY_ENCLAVE_OVERRIDE wins).
  std::string enclave = "/";
  /// Participant lease duration announced to the peers: they drop this participant (and its
  /// endpoints leave their graph) this long after its last announcement, e.g. after kill -9.
  /// Unset = the XML profile's / Fast DDS default (20 s). Announcements every lease / 4.
  std::optional<std::chrono::nanoseconds> lease_duration;
  /// Bytes per rmw_dds_common/Gid in ros_discovery_info: 16 (Iron and later, default) or 24
  /// (Humble). Unset = PRONK_ROS_DISTRO (humble -> 24; default jazzy -> 16).
  std::optional<std::size_t> gid_size;
};

/// Parses a ROS_DOMAIN_ID value: decimal integer in [0, 232]; throws std::invalid_argument
/// naming ROS_DOMAIN_ID and the offending value otherwise.
int parseDomainId(const std::string& text);
/// ROS_DOMAIN_ID from the environment (0 when unset or empty); throws like parseDomainId.
int domainIdFromEnvironment();
/// PRONK_LOCALHOST_ONLY / ROS_LOCALHOST_ONLY == "1".
bool localhostOnlyFromEnvironment();

/// Fills the participant QoS for loopback-only operation: builtin transports off, UDPv4
/// whitelisted to 127.0.0.1 (maxInitialPeersRange 32), optional SHM, metatraffic unicast
/// 127.0.0.1 (no multicast), initial peer 127.0.0.1. Exposed for tests and tools.
void applyLocalhostOnly(eprosima::fastdds::dds::DomainParticipantQos& qos, bool shared_memory);

class Context {
 public:
  /// The process-wide context, created on first use with `options` (later calls ignore
  /// `options` unless the context was shut down). Throws std::invalid_argument on bad
  /// ROS_DOMAIN_ID, std::runtime_error when the participant cannot be created.
  static std::shared_ptr<Context> global(const ContextOptions& options = {});
  /// Deletes the participant once no Node uses it any more (called automatically at exit).
  static void shutdownGlobal();

  explicit Context(const ContextOptions& options);
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  int domainId() const { return domain_id_; }
  bool localhostOnly() const { return localhost_only_; }
  eprosima::fastdds::dds::DomainParticipant* participant() const { return participant_; }
  GraphCache& graph() { return *graph_; }
  /// This participant's ros_discovery_info writer (discovery_info.hpp), used by Node.
  detail::DiscoveryInfoWriter* discoveryInfo() const { return discovery_.get(); }

 private:
  struct Listener;
  int domain_id_ = 0;
  bool localhost_only_ = false;
  std::unique_ptr<GraphCache> graph_;
  std::unique_ptr<Listener> listener_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  std::unique_ptr<detail::DiscoveryInfoWriter> discovery_;
};

}  // namespace pronk::services
