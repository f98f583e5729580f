#include "pronk/learner/config.hpp"

#include <stdexcept>

#include "pronk/common/archive_yaml.hpp"

namespace pronk::learner {
namespace {

FilcConfig validated(const FilcFile& f) {
  try {
    f.filc.validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("filc.") + e.what());
  }
  return f.filc;
}

}  // namespace

FilcConfig loadFilcConfig(const std::string& yaml_file, const std::vector<std::string>& overrides) {
  FilcFile f;
  cfg::readYaml(cfg::loadYamlFile(yaml_file), f);
  cfg::applyOverrides(f, overrides);
  return validated(f);
}

FilcConfig filcConfigFromYaml(const std::string& yaml_text) {
  FilcFile f;
  cfg::readYaml(cfg::parseYamlText(yaml_text, "learner config"), f);
  return validated(f);
}

std::string filcConfigYaml(const FilcConfig& c) { return cfg::toYamlText(FilcFile{c}); }

}  // namespace pronk::learner
