#include "plan_overrides.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <stdexcept>

#include "pronk/common/archive.hpp"

namespace pronk::planner::node {

std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

namespace {
std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}
}  // namespace

// Every numeric leaf "section.key" of PlannerConfig's field list (fixed-size lists included,
// lists of any length not: an override names one entry).
const std::vector<LeafKey>& schema() {
  static const std::vector<LeafKey> keys = [] {
    std::vector<LeafKey> out;
    for (const cfg::Leaf& l : cfg::keyList(PlannerConfig{})) {
      const bool numeric =
          l.kind == cfg::Leaf::Kind::kNumber || l.kind == cfg::Leaf::Kind::kInteger;
      const auto dot = l.path.find('.');
      if (!numeric || l.size < 0 || dot == std::string::npos) continue;
      out.push_back({l.path.substr(0, dot), l.path.substr(dot + 1), l.size,
                     l.kind == cfg::Leaf::Kind::kInteger});
    }
    return out;
  }();
  return keys;
}

/// Throws std::invalid_argument naming the key when it is not an override key.
ResolvedKey resolveKey(const std::string& name) {
  std::string s = name;
  int index = -1;
  const auto lb = s.find('[');
  if (lb != std::string::npos) {
    if (s.back() != ']' || lb + 2 > s.size() - 1) {
      throw std::invalid_argument("override '" + name + "': malformed index");
    }
    const std::string idx = s.substr(lb + 1, s.size() - lb - 2);
    if (idx.empty() || !std::all_of(idx.begin(), idx.end(), ::isdigit) || idx.size() > 3) {
      throw std::invalid_argument("override '" + name + "': malformed index");
    }
    index = std::stoi(idx);
    s = s.substr(0, lb);
  }
  std::string section;
  const auto dot = s.find('.');
  if (dot != std::string::npos) {
    section = lower(s.substr(0, dot));
    s = s.substr(dot + 1);
  }
  const LeafKey* found = nullptr;
  for (const LeafKey& k : schema()) {
    if (lower(k.key) == lower(s) && (section.empty() || section == k.section)) {
      if (found)
        throw std::invalid_argument("override '" + name + "': ambiguous, give the section");
      found = &k;
    }
  }
  if (!found) throw std::invalid_argument("override '" + name + "': unknown override key");
  if (found->size == 0 && index >= 0) {
    throw std::invalid_argument("override '" + name + "': " + found->key + " is not a list");
  }
  if (found->size > 0 && (index < 0 || index >= found->size)) {
    throw std::invalid_argument("override '" + name + "': index must be in [0, " +
                                std::to_string(found->size - 1) + "]");
  }
  return {found, index};
}

}  // namespace pronk::planner::node
