#include "pronk/common/config.hpp"

#include <algorithm>

namespace pronk {

std::string formatNumber(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

StrictMap::StrictMap(const YAML::Node& node, std::string path)
    : node_(node), path_(std::move(path)) {
  if (!node_.IsDefined() || node_.IsNull()) {
    node_ = YAML::Node(YAML::NodeType::Map);
  }
  if (!node_.IsMap()) {
    throw ConfigError((path_.empty() ? std::string("document") : path_) + ": expected a mapping");
  }
}

YAML::Node StrictMap::LoadFile(const std::string& filename) {
  try {
    return YAML::LoadFile(filename);
  } catch (const YAML::BadFile&) {
    throw ConfigError(filename + ": cannot open file");
  } catch (const YAML::Exception& e) {
    throw ConfigError(filename + ": invalid YAML: " + e.what());
  }
}

bool StrictMap::has(const std::string& key) const {
  const YAML::Node& self = node_;
  return self[key].IsDefined();
}

std::string StrictMap::keyPath(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

YAML::Node StrictMap::at(const std::string& key) {
  consumed_.insert(key);
  // Look up through a const node: yaml-cpp's non-const operator[] may insert, and
  // assigning Node to Node writes through the referenced node.
  const YAML::Node& self = node_;
  YAML::Node value = self[key];
  if (!value.IsDefined()) throw ConfigError(keyPath(key) + ": missing required key");
  return value;
}

double StrictMap::toDouble(const YAML::Node& n, const std::string& key, Range range) const {
  double v = 0.0;
  if (!n.IsScalar()) throw ConfigError(keyPath(key) + ": expected a number");
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    throw ConfigError(keyPath(key) + ": expected a number, got '" + n.Scalar() + "'");
  }
  if (!std::isfinite(v)) throw ConfigError(keyPath(key) + ": must be finite");
  if (v < range.lo || v > range.hi) {
    throw ConfigError(keyPath(key) + ": must be in [" + formatNumber(range.lo) + ", " +
                      formatNumber(range.hi) + "], got " + formatNumber(v));
  }
  return v;
}

double StrictMap::requiredDouble(const std::string& key, Range range) {
  return toDouble(at(key), key, range);
}

int StrictMap::requiredInt(const std::string& key, Range range) {
  const YAML::Node n = at(key);
  long long v = 0;
  try {
    v = n.as<long long>();
  } catch (const YAML::Exception&) {
    throw ConfigError(keyPath(key) + ": expected an integer");
  }
  if (static_cast<double>(v) < range.lo || static_cast<double>(v) > range.hi) {
    throw ConfigError(keyPath(key) + ": must be in [" + formatNumber(range.lo) + ", " +
                      formatNumber(range.hi) + "], got " + std::to_string(v));
  }
  return static_cast<int>(v);
}

bool StrictMap::requiredBool(const std::string& key) {
  const YAML::Node n = at(key);
  try {
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    throw ConfigError(keyPath(key) + ": expected true or false");
  }
}

std::string StrictMap::requiredString(const std::string& key) {
  const YAML::Node n = at(key);
  if (!n.IsScalar()) throw ConfigError(keyPath(key) + ": expected a string");
  return n.Scalar();
}

std::string StrictMap::requiredEnum(const std::string& key,
                                    const std::vector<std::string>& allowed) {
  std::string v = requiredString(key);
  if (std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    throw ConfigError(keyPath(key) + ": must be one of {" + list + "}, got '" + v + "'");
  }
  return v;
}

void StrictMap::optionalDouble(const std::string& key, double& value, Range range) {
  if (has(key)) value = requiredDouble(key, range);
}
void StrictMap::optionalInt(const std::string& key, int& value, Range range) {
  if (has(key)) value = requiredInt(key, range);
}
void StrictMap::optionalBool(const std::string& key, bool& value) {
  if (has(key)) value = requiredBool(key);
}
void StrictMap::optionalString(const std::string& key, std::string& value) {
  if (has(key)) value = requiredString(key);
}
void StrictMap::optionalEnum(const std::string& key, std::string& value,
                             const std::vector<std::string>& allowed) {
  if (has(key)) value = requiredEnum(key, allowed);
}

void StrictMap::optionalVector(const std::string& key, std::vector<double>& value, Range range) {
  if (!has(key)) return;
  const YAML::Node n = at(key);
  if (!n.IsSequence()) throw ConfigError(keyPath(key) + ": expected a list of numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    out.push_back(toDouble(n[i], key + "[" + std::to_string(i) + "]", range));
  }
  value = std::move(out);
}

StrictMap StrictMap::child(const std::string& key) {
  const YAML::Node n = at(key);
  if (!n.IsMap()) throw ConfigError(keyPath(key) + ": expected a mapping");
  return StrictMap(n, keyPath(key));
}

std::optional<StrictMap> StrictMap::optionalChild(const std::string& key) {
  if (!has(key)) return std::nullopt;
  return child(key);
}

void StrictMap::finish() const {
  std::string unknown;
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    if (!consumed_.count(key)) unknown += (unknown.empty() ? "" : ", ") + keyPath(key);
  }
  if (!unknown.empty()) throw ConfigError("unknown key(s): " + unknown);
}

}  // namespace pronk
