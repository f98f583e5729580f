// Argument helpers shared by the `pronk` operator subcommands (lifecycle, service, estop, node,
// topic): one parser, one message per kind of bad value.
#pragma once

#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace pronk::cli {

/// A finite number > 0 (seconds, rates); throws std::invalid_argument naming the option.
inline double parsePositive(const std::string& opt, const char* v) {
  char* end = nullptr;
  const double d = std::strtod(v, &end);
  if (end == v || *end != '\0' || !(d > 0.0) || !std::isfinite(d)) {
    throw std::invalid_argument(opt + ": expected a positive number, got '" + v + "'");
  }
  return d;
}

}  // namespace pronk::cli
