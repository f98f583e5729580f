// Strict YAML configuration loading shared by every component.
//
// Config structs are plain structs with defaults. A loader walks a YAML
// mapping with a StrictMap, which records every key it reads; finish() then
// rejects any key nobody asked for. Every error names the full key path, e.g.
//   config error: planner.bounds.h_max_s: must be in [0.001, 1], got 5
#pragma once

#include <yaml-cpp/yaml.h>

#include "pronk/common/archive.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace pronk {

/// Thrown on invalid setup: bad files, unknown or missing keys, out-of-range values.
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(const std::string& what) : std::runtime_error("config error: " + what) {}
};

/// A YAML mapping whose keys must all be consumed.
class StrictMap {
 public:
  /// `path` is the dotted prefix used in messages ("" for the document root).
  StrictMap(const YAML::Node& node, std::string path);

  /// Loads a YAML file; throws ConfigError naming the file on parse errors.
  static YAML::Node LoadFile(const std::string& filename);

  bool has(const std::string& key) const;
  std::string keyPath(const std::string& key) const;
  const std::string& path() const { return path_; }

  /// Reads a required scalar; throws if missing, mistyped, non-finite or out of range.
  double requiredDouble(const std::string& key, Range range = Range::Any());
  int requiredInt(const std::string& key, Range range = Range::Any());
  bool requiredBool(const std::string& key);
  std::string requiredString(const std::string& key);
  std::string requiredEnum(const std::string& key, const std::vector<std::string>& allowed);

  /// Reads an optional scalar into `value`, leaving the default when absent.
  void optionalDouble(const std::string& key, double& value, Range range = Range::Any());
  void optionalInt(const std::string& key, int& value, Range range = Range::Any());
  void optionalBool(const std::string& key, bool& value);
  void optionalString(const std::string& key, std::string& value);
  void optionalEnum(const std::string& key, std::string& value,
                    const std::vector<std::string>& allowed);
  /// Fixed-length numeric list, e.g. per-joint stiffness.
  template <std::size_t N>
  void optionalArray(const std::string& key, std::array<double, N>& value,
                     Range range = Range::Any());
  void optionalVector(const std::string& key, std::vector<double>& value,
                      Range range = Range::Any());

  /// A nested mapping; the caller must call finish() on it as well.
  StrictMap child(const std::string& key);
  std::optional<StrictMap> optionalChild(const std::string& key);

  /// Throws ConfigError listing every key that was never read.
  void finish() const;

 private:
  YAML::Node at(const std::string& key);
  double toDouble(const YAML::Node& n, const std::string& key, Range range) const;

  YAML::Node node_;
  std::string path_;
  std::set<std::string> consumed_;
};

/// Formats a double for error messages without trailing noise.
std::string formatNumber(double v);

template <std::size_t N>
void StrictMap::optionalArray(const std::string& key, std::array<double, N>& value, Range range) {
  if (!has(key)) return;
  const YAML::Node n = at(key);
  if (!n.IsSequence() || n.size() != N) {
    throw ConfigError(keyPath(key) + ": expected a list of " + std::to_string(N) + " numbers");
  }
  for (std::size_t i = 0; i < N; ++i) {
    value[i] = toDouble(n[i], key + "[" + std::to_string(i) + "]", range);
  }
}

}  // namespace pronk
