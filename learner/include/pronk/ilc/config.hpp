// Strict YAML loading of the learner configuration (learner/config/*.yaml).
#pragma once

#include <string>

#include "pronk/ilc/filc.hpp"

namespace pronk::ilc {

/// Reads the `filc:` section; every key is required, unknown keys and
/// out-of-range values throw pronk::ConfigError naming the key.
FilcConfig loadFilcConfig(const std::string& yaml_file);
FilcConfig filcConfigFromYaml(const std::string& yaml_text);

}  // namespace pronk::ilc
