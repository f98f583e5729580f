// Strict YAML loading of the bridge calibration file (format in
// docs/hw_bridge.md and hw_bridge/config/*.yaml). Every error names the key.
#pragma once

#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "pronk/hw_bridge/bridge.hpp"

namespace pronk::hw {

struct HardwareSetup {
  BridgeConfig bridge;
  std::vector<std::string> interfaces;  ///< SocketCAN interface per bus index
};

/// Throws pronk::ConfigError naming the key on any problem.
HardwareSetup hardwareSetupFromYaml(const YAML::Node& root, const std::string& path = "");
HardwareSetup loadHardwareSetup(const std::string& filename);

}  // namespace pronk::hw
