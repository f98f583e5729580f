#include "pronk/services/qos.hpp"

#include <cstdio>
#include <stdexcept>

namespace pronk::services {

namespace {
Qos preset(Reliability r, Durability d, int32_t depth) {
  Qos q;
  q.reliability = r;
  q.durability = d;
  q.history = History::kKeepLast;
  q.depth = depth;
  return q;
}

std::string seconds(std::chrono::nanoseconds d) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g s", 1e-9 * static_cast<double>(d.count()));
  return buf;
}
}  // namespace

Qos Qos::SensorData() { return preset(Reliability::kBestEffort, Durability::kVolatile, 5); }
Qos Qos::Default() { return preset(Reliability::kReliable, Durability::kVolatile, 10); }
Qos Qos::Latched() { return preset(Reliability::kReliable, Durability::kTransientLocal, 1); }
Qos Qos::Services() { return preset(Reliability::kReliable, Durability::kVolatile, 10); }

void Qos::validate() const {
  if (history == History::kKeepLast && depth < 1) {
    throw std::invalid_argument("qos: keep_last depth must be >= 1, got " + std::to_string(depth));
  }
  const std::pair<const char*, std::chrono::nanoseconds> durations[] = {
      {"deadline", deadline},
      {"lifespan", lifespan},
      {"liveliness_lease_duration", liveliness_lease_duration}};
  for (const auto& [name, d] : durations) {
    if (d.count() <= 0) {
      throw std::invalid_argument(std::string("qos: ") + name + " must be > 0 (or infinite), got " +
                                  std::to_string(d.count()) + " ns");
    }
  }
}

std::string Qos::toString() const {
  std::string s = reliability == Reliability::kReliable ? "reliable" : "best_effort";
  s += durability == Durability::kTransientLocal ? ", transient_local" : ", volatile";
  s += history == History::kKeepAll ? ", keep_all" : ", keep_last(" + std::to_string(depth) + ")";
  if (deadline != kInfiniteDuration) s += ", deadline " + seconds(deadline);
  if (lifespan != kInfiniteDuration) s += ", lifespan " + seconds(lifespan);
  if (liveliness == Liveliness::kManualByTopic) s += ", liveliness manual_by_topic";
  if (liveliness_lease_duration != kInfiniteDuration)
    s += ", liveliness lease " + seconds(liveliness_lease_duration);
  return s;
}

bool qosCompatible(const Qos& offered, const Qos& requested) {
  if (requested.reliability == Reliability::kReliable &&
      offered.reliability == Reliability::kBestEffort) {
    return false;
  }
  if (requested.durability == Durability::kTransientLocal &&
      offered.durability == Durability::kVolatile) {
    return false;
  }
  return true;
}

}  // namespace pronk::services
