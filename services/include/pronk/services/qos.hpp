// QoS presets mirroring rmw_qos_profile_* of ROS 2.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace pronk::services {

enum class Reliability { kBestEffort, kReliable };
enum class Durability { kVolatile, kTransientLocal };
enum class History { kKeepLast, kKeepAll };
enum class Liveliness { kAutomatic, kManualByTopic };

/// "No limit" for the deadline, lifespan and liveliness lease duration (rmw's infinite).
inline constexpr std::chrono::nanoseconds kInfiniteDuration = std::chrono::nanoseconds::max();

struct Qos {
  Reliability reliability = Reliability::kReliable;
  Durability durability = Durability::kVolatile;
  History history = History::kKeepLast;
  int32_t depth = 10;  //!< history depth for kKeepLast, >= 1
  // Optional policies (rmw's deadline, lifespan, liveliness); infinite/automatic = DDS default.
  // Writers offer them, readers request them. The graph reports them for remote endpoints
  // (the recorder stores them in the bag, the replayer offers them again).
  std::chrono::nanoseconds deadline = kInfiniteDuration;  //!< max period between samples
  std::chrono::nanoseconds lifespan = kInfiniteDuration;  //!< writer: samples expire after
  Liveliness liveliness = Liveliness::kAutomatic;
  std::chrono::nanoseconds liveliness_lease_duration = kInfiniteDuration;

  /// Best effort, volatile, keep last 5 (rmw_qos_profile_sensor_data): joint states, base state.
  static Qos SensorData();
  /// Reliable, volatile, keep last 10 (rmw_qos_profile_default): commands, results, diagnostics.
  static Qos Default();
  /// Reliable, transient local, keep last 1 (latched): reference plan, feedforward, estop.
  static Qos Latched();
  /// Reliable, volatile, keep last 10 (rmw_qos_profile_services_default).
  static Qos Services();

  Qos& keepLast(int32_t d) {
    history = History::kKeepLast;
    depth = d;
    return *this;
  }
  Qos& reliable() {
    reliability = Reliability::kReliable;
    return *this;
  }
  Qos& bestEffort() {
    reliability = Reliability::kBestEffort;
    return *this;
  }
  Qos& transientLocal() {
    durability = Durability::kTransientLocal;
    return *this;
  }

  /// Throws std::invalid_argument when depth < 1 with keep-last or a duration is <= 0.
  void validate() const;
  /// "reliable, transient_local, keep_last(1)" (+ ", deadline 0.1 s", ... when finite)
  std::string toString() const;
  bool operator==(const Qos& o) const {
    return reliability == o.reliability && durability == o.durability && history == o.history &&
           depth == o.depth && deadline == o.deadline && lifespan == o.lifespan &&
           liveliness == o.liveliness && liveliness_lease_duration == o.liveliness_lease_duration;
  }
};

/// True when a writer with `offered` QoS matches a reader with `requested` QoS (DDS RxO rules
/// for reliability and durability, as the interop note, section 4).
bool qosCompatible(const Qos& offered, const Qos& requested);

}  // namespace pronk::services
