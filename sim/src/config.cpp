// Strict YAML loading of SimConfig (keys documented in sim/config/default.yaml).
#include <fstream>
#include <optional>
#include <sstream>

#include "pronk/common/archive_yaml.hpp"
#include "pronk/common/data_dir.hpp"
#include "pronk/sim/episode.hpp"

namespace pronk::sim {

std::string defaultModelFile() { return pronk::dataPath("sim/models/ego.urdf"); }

namespace {

void fail(const std::string& key, const std::string& why) { throw ConfigError(key + ": " + why); }

}  // namespace

void validateSimConfig(const SimConfig& c) {
  cfg::checkRanges(c);  // every field against the field list's range
  for (int k = 0; k < 3; ++k) {
    const std::string s = "[" + std::to_string(k) + "]";
    if (!(c.joints.q_min_rad[k] < c.joints.q_max_rad[k]))
      fail("joints.q_max_rad" + s, "must exceed q_min_rad" + s);
  }
  if (c.terrain.type == TerrainConfig::Type::kRough &&
      c.terrain.scale_m < 2.0 * c.contact.foot_radius_m)
    fail("terrain.scale_m", "must be >= 2 x contact.foot_radius_m");
}

SimConfig simConfigFromYaml(const std::string& yaml_text) {
  SimConfig c;
  cfg::readYaml(cfg::parseYamlText(yaml_text, "sim config"), c);
  validateSimConfig(c);
  return c;
}

SimConfig loadSimConfig(const std::string& yaml_file, const std::vector<std::string>& overrides) {
  SimConfig c;
  cfg::readYaml(cfg::loadYamlFile(yaml_file), c);
  cfg::applyOverrides(c, overrides);
  validateSimConfig(c);
  return c;
}

std::string simConfigYaml(const SimConfig& c) { return cfg::toYamlText(c); }

}  // namespace pronk::sim
