// The error of every bad setup (files, keys, values) and its number format. Config structs are
// read by one strict reader, cfg::YamlReader over each struct's field list
// (pronk/common/archive.hpp, archive_yaml.hpp); every error names the full key path, e.g.
//   config error: solver.max_iter: expected an integer in [1, 100000], got 0
#pragma once

#include <yaml-cpp/yaml.h>

// The standard headers this file always brought (its users may rely on them).
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "pronk/common/archive.hpp"

namespace pronk {

/// Thrown on invalid setup: bad files, unknown or missing keys, out-of-range values.
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(const std::string& what) : std::runtime_error("config error: " + what) {}
};

/// Formats a double for error messages without trailing noise.
std::string formatNumber(double v);

}  // namespace pronk
