#include "pronk/bag/qos.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace pronk::bag {
namespace {

void appendDuration(std::ostringstream& os, const char* key, const RmwDuration& d) {
  os << "  " << key << ":\n    sec: " << d.sec << "\n    nsec: " << d.nsec << "\n";
}

// Jazzy (metadata v9) writes string enums; accept both forms.
int enumValue(const YAML::Node& n, const std::string& key) {
  const std::string s = n.as<std::string>();
  try {
    size_t pos = 0;
    const int v = std::stoi(s, &pos);
    if (pos == s.size()) return v;
  } catch (const std::exception&) {
  }
  if (s == "system_default") return 0;
  if (key == "history") {
    if (s == "keep_last") return QosProfile::kKeepLast;
    if (s == "keep_all") return QosProfile::kKeepAll;
    if (s == "unknown") return QosProfile::kHistoryUnknown;
  } else if (key == "reliability") {
    if (s == "reliable") return QosProfile::kReliable;
    if (s == "best_effort") return QosProfile::kBestEffort;
    if (s == "unknown" || s == "best_available") return 3;
  } else if (key == "durability") {
    if (s == "transient_local") return QosProfile::kTransientLocal;
    if (s == "volatile") return QosProfile::kVolatile;
    if (s == "unknown" || s == "best_available") return 3;
  } else if (key == "liveliness") {
    if (s == "automatic") return QosProfile::kAutomatic;
    if (s == "manual_by_topic") return QosProfile::kManualByTopic;
    if (s == "unknown" || s == "best_available") return 4;
  }
  throw std::runtime_error("offered_qos_profiles: bad value '" + s + "' for key '" + key + "'");
}

RmwDuration durationValue(const YAML::Node& n, const std::string& key) {
  if (!n.IsMap() || !n["sec"] || !n["nsec"]) {
    throw std::runtime_error("offered_qos_profiles: key '" + key + "' needs sec and nsec");
  }
  return {n["sec"].as<int64_t>(), n["nsec"].as<int64_t>()};
}

}  // namespace

RmwDuration RmwDuration::fromSeconds(double s) {
  if (!std::isfinite(s) || s >= 9223372036.0) return infinite();
  if (s < 0) throw std::invalid_argument("RmwDuration: negative duration");
  const auto sec = static_cast<int64_t>(std::floor(s));
  return {sec, static_cast<int64_t>(std::llround((s - static_cast<double>(sec)) * 1e9))};
}

bool QosProfile::operator==(const QosProfile& o) const {
  auto eq = [](const RmwDuration& a, const RmwDuration& b) {
    return a.sec == b.sec && a.nsec == b.nsec;
  };
  return history == o.history && depth == o.depth && reliability == o.reliability &&
         durability == o.durability && eq(deadline, o.deadline) && eq(lifespan, o.lifespan) &&
         liveliness == o.liveliness && eq(liveliness_lease_duration, o.liveliness_lease_duration) &&
         avoid_ros_namespace_conventions == o.avoid_ros_namespace_conventions;
}

std::string qosProfilesToYaml(const std::vector<QosProfile>& profiles) {
  std::ostringstream os;
  for (const auto& p : profiles) {
    os << "- history: " << p.history << "\n  depth: " << p.depth
       << "\n  reliability: " << p.reliability << "\n  durability: " << p.durability << "\n";
    appendDuration(os, "deadline", p.deadline);
    appendDuration(os, "lifespan", p.lifespan);
    os << "  liveliness: " << p.liveliness << "\n";
    appendDuration(os, "liveliness_lease_duration", p.liveliness_lease_duration);
    os << "  avoid_ros_namespace_conventions: "
       << (p.avoid_ros_namespace_conventions ? "true" : "false") << "\n";
  }
  std::string s = os.str();
  if (!s.empty()) s.pop_back();  // rosbag2 joins the entries with "\n", no trailing newline
  return s;
}

std::vector<QosProfile> qosProfilesFromYaml(const std::string& text) {
  std::vector<QosProfile> out;
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) return out;
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(std::string("offered_qos_profiles: not YAML: ") + e.what());
  }
  if (root.IsNull()) return out;
  if (!root.IsSequence()) throw std::runtime_error("offered_qos_profiles: not a list");
  for (const auto& n : root) {
    if (!n.IsMap()) throw std::runtime_error("offered_qos_profiles: entry is not a map");
    QosProfile p;
    for (const auto& kv : n) {
      const std::string key = kv.first.as<std::string>();
      const YAML::Node& v = kv.second;
      try {
        if (key == "history")
          p.history = enumValue(v, key);
        else if (key == "depth")
          p.depth = v.as<int>();
        else if (key == "reliability")
          p.reliability = enumValue(v, key);
        else if (key == "durability")
          p.durability = enumValue(v, key);
        else if (key == "deadline")
          p.deadline = durationValue(v, key);
        else if (key == "lifespan")
          p.lifespan = durationValue(v, key);
        else if (key == "liveliness")
          p.liveliness = enumValue(v, key);
        else if (key == "liveliness_lease_duration")
          p.liveliness_lease_duration = durationValue(v, key);
        else if (key == "avoid_ros_namespace_conventions")
          p.avoid_ros_namespace_conventions = v.as<bool>();
        // Unknown keys from newer distros are ignored, as rosbag2 does.
      } catch (const YAML::Exception& e) {
        throw std::runtime_error("offered_qos_profiles: bad value for key '" + key +
                                 "': " + e.what());
      }
    }
    out.push_back(p);
  }
  return out;
}

}  // namespace pronk::bag
