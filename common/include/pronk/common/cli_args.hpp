// Command-line value parsing shared by the executables: a bad value throws
// UsageError naming the flag and the accepted range (the caller exits 2).
#pragma once

#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace pronk {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Integer in [lo, hi]; anything else (empty, trailing characters, out of range) throws.
inline long parseIntArg(const std::string& flag, const std::string& v, long lo, long hi) {
  char* end = nullptr;
  const long x = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || x < lo || x > hi) {
    throw UsageError(flag + ": expected an integer in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "], got '" + v + "'");
  }
  return x;
}

/// Finite number in [lo, hi]; anything else throws.
inline double parseDoubleArg(const std::string& flag, const std::string& v, double lo, double hi) {
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !std::isfinite(x) || x < lo || x > hi) {
    throw UsageError(flag + ": expected a number in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "], got '" + v + "'");
  }
  return x;
}

}  // namespace pronk
