#include "pronk/hw_bridge/calibration.hpp"

#include <stdexcept>

#include "pronk/common/archive_yaml.hpp"

namespace pronk::hw_bridge {
namespace {

// The checks across fields; the ranges are in the field list.
void validate(const HardwareSetup& s, const std::string& path) {
  const BridgeConfig& c = s.bridge;
  auto key = [&](const std::string& k) { return path.empty() ? k : path + "." + k; };
  if (c.feedforward.dt_max_s < c.feedforward.dt_min_s)
    throw ConfigError(key("feedforward.dt_max_s") + ": must be >= dt_min_s");
  for (int j = 0; j < kNumJoints; ++j) {
    const JointCalibration& jc = c.joints[j];
    const std::string jk = key("joints." + jointNames()[j]);
    bool known = false;
    for (const auto& m : c.models) known = known || m.name == jc.model;
    if (!known) throw ConfigError(jk + ".model: unknown actuator model '" + jc.model + "'");
    if (jc.direction != 1.0 && jc.direction != -1.0)
      throw ConfigError(jk + ".direction: must be 1 or -1");
    if (jc.q_min_rad >= jc.q_max_rad) throw ConfigError(jk + ".q_max_rad: must be > q_min_rad");
    for (int k = 0; k < j; ++k) {
      if (c.joints[k].bus == jc.bus && c.joints[k].motor_id == jc.motor_id) {
        throw ConfigError(jk + ".motor_id: duplicates " + jointNames()[k] + " on bus " +
                          std::to_string(jc.bus));
      }
    }
  }
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }
}

}  // namespace

HardwareSetup hardwareSetupFromYaml(const YAML::Node& root, const std::string& path) {
  HardwareSetup s;
  cfg::readYaml(root, s, path);
  validate(s, path);
  return s;
}

HardwareSetup loadHardwareSetup(const std::string& filename,
                                const std::vector<std::string>& overrides) {
  HardwareSetup s;
  cfg::readYaml(cfg::loadYamlFile(filename), s);
  cfg::applyOverrides(s, overrides);
  validate(s, "");
  return s;
}

std::string hardwareSetupYaml(const HardwareSetup& s) { return cfg::toYamlText(s); }

}  // namespace pronk::hw_bridge
