#include "pronk/runtime/qos.hpp"

#include <stdexcept>

namespace pronk::rt {

Qos Qos::SensorData() {
  return {Reliability::kBestEffort, Durability::kVolatile, History::kKeepLast, 5};
}
Qos Qos::Default() {
  return {Reliability::kReliable, Durability::kVolatile, History::kKeepLast, 10};
}
Qos Qos::Latched() {
  return {Reliability::kReliable, Durability::kTransientLocal, History::kKeepLast, 1};
}
Qos Qos::Services() {
  return {Reliability::kReliable, Durability::kVolatile, History::kKeepLast, 10};
}

void Qos::validate() const {
  if (history == History::kKeepLast && depth < 1) {
    throw std::invalid_argument("qos: keep_last depth must be >= 1, got " + std::to_string(depth));
  }
}

std::string Qos::toString() const {
  std::string s = reliability == Reliability::kReliable ? "reliable" : "best_effort";
  s += durability == Durability::kTransientLocal ? ", transient_local" : ", volatile";
  s += history == History::kKeepAll ? ", keep_all" : ", keep_last(" + std::to_string(depth) + ")";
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

}  // namespace pronk::rt
