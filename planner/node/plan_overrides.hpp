// Override keys of a plan request: every numeric leaf of the planner field list (config.hpp), as
// "section.key" or "section.key[i]"; the section may be omitted when the key is unique, and
// matching is case-insensitive (PlanRequest.srv writes "k_nm_per_rad[0]").
#pragma once

#include <string>
#include <vector>

#include "pronk/planner/config.hpp"

namespace pronk::planner::node {

/// Shortest text that reads back to the same double (%.17g).
std::string fmt(double v);

struct LeafKey {
  std::string section;
  std::string key;
  int size;  // 0 = scalar, n = list of n numbers
  bool integer;
};

/// Every override key.
const std::vector<LeafKey>& schema();

struct ResolvedKey {
  const LeafKey* leaf = nullptr;
  int index = -1;  // -1 for scalars
  std::string canonical() const {
    return leaf->section + "." + leaf->key + (index >= 0 ? "[" + std::to_string(index) + "]" : "");
  }
};

/// Throws std::invalid_argument naming the key when it is not an override key.
ResolvedKey resolveKey(const std::string& name);

}  // namespace pronk::planner::node
