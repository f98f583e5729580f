// rosbag2 QoS profile strings (the `offered_qos_profiles` field).
//
// rosbag2 Humble stores, per topic, the QoS profiles offered by the recorded
// publishers as a YAML *string* holding a list of maps with rmw integer enums
// (rosbag2_transport@humble:src/rosbag2_transport/qos.cpp). Jazzy reads that
// form too; it writes a YAML sequence with string enums (metadata v9), which
// Humble cannot read. pronk writes the integer form and reads both.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace pronk::bag {

/// rmw durations are {sec, nsec}; "infinite" is RMW_DURATION_INFINITE.
struct RmwDuration {
  int64_t sec = 9223372036;
  int64_t nsec = 854775807;
  bool isInfinite() const { return sec == 9223372036 && nsec == 854775807; }
  static RmwDuration infinite() { return {}; }
  static RmwDuration fromSeconds(double s);
  double toSeconds() const { return static_cast<double>(sec) + 1e-9 * static_cast<double>(nsec); }
};

/// rmw_qos_profile_t with rmw integer enums.
struct QosProfile {
  // rmw_qos_history_policy_e: 0 SYSTEM_DEFAULT, 1 KEEP_LAST, 2 KEEP_ALL, 3 UNKNOWN
  enum History : int {
    kHistorySystemDefault = 0,
    kKeepLast = 1,
    kKeepAll = 2,
    kHistoryUnknown = 3
  };
  // rmw_qos_reliability_policy_e: 1 RELIABLE, 2 BEST_EFFORT
  enum Reliability : int { kReliabilitySystemDefault = 0, kReliable = 1, kBestEffort = 2 };
  // rmw_qos_durability_policy_e: 1 TRANSIENT_LOCAL, 2 VOLATILE
  enum Durability : int { kDurabilitySystemDefault = 0, kTransientLocal = 1, kVolatile = 2 };
  // rmw_qos_liveliness_policy_e: 1 AUTOMATIC, 3 MANUAL_BY_TOPIC
  enum Liveliness : int { kLivelinessSystemDefault = 0, kAutomatic = 1, kManualByTopic = 3 };

  int history = kHistoryUnknown;  // what rmw reports for a discovered publisher
  int depth = 0;
  int reliability = kReliable;
  int durability = kVolatile;
  RmwDuration deadline;
  RmwDuration lifespan;
  int liveliness = kAutomatic;
  RmwDuration liveliness_lease_duration;
  bool avoid_ros_namespace_conventions = false;

  bool operator==(const QosProfile& o) const;
};

/// The Humble string: "- history: 3\n  depth: 0\n  reliability: 1\n ..." (no trailing newline).
std::string qosProfilesToYaml(const std::vector<QosProfile>& profiles);

/// Parses the Humble string form, a Jazzy sequence given as text, or an empty string
/// (-> empty list). Throws std::runtime_error naming the bad key.
std::vector<QosProfile> qosProfilesFromYaml(const std::string& text);

}  // namespace pronk::bag
