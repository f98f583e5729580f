// Minimal strict argument parsing shared by the hw_bridge executables.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

namespace pronk::hw::cli {

/// Parses "--key value" pairs; exits 2 with a message on unknown keys.
inline std::map<std::string, std::string> parse(int argc, char** argv,
                                                const std::map<std::string, std::string>& defaults,
                                                const char* usage) {
  std::map<std::string, std::string> out = defaults;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") {
      std::printf("%s\n", usage);
      std::exit(0);
    }
    if (a.rfind("--", 0) != 0 || !defaults.count(a.substr(2)) || i + 1 >= argc) {
      std::fprintf(stderr, "error: bad argument '%s'\n%s\n", a.c_str(), usage);
      std::exit(2);
    }
    out[a.substr(2)] = argv[++i];
  }
  return out;
}

inline double number(const std::map<std::string, std::string>& args, const std::string& key,
                     double lo, double hi) {
  char* end = nullptr;
  const std::string& s = args.at(key);
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || !std::isfinite(v) || v < lo || v > hi) {
    std::fprintf(stderr, "error: --%s must be a number in [%g, %g], got '%s'\n", key.c_str(), lo,
                 hi, s.c_str());
    std::exit(2);
  }
  return v;
}

}  // namespace pronk::hw::cli
