#include <gtest/gtest.h>

#include <string>

#include "pronk/common/config.hpp"
#include "pronk/hw_bridge/calibration.hpp"

using namespace pronk;
using namespace pronk::hw_bridge;

namespace {
std::string file(const std::string& name) { return std::string(PRONK_HW_CONFIG_DIR) + "/" + name; }

void expectError(YAML::Node n, const std::string& needle) {
  try {
    hardwareSetupFromYaml(n);
    ADD_FAILURE() << "no error, expected " << needle;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}
}  // namespace

TEST(Calibration, ShippedFilesLoad) {
  for (const char* f : {"go1_4bus.yaml", "go1_2bus.yaml", "vcan_4bus.yaml", "sim_4bus.yaml"}) {
    const HardwareSetup s = loadHardwareSetup(file(f));
    EXPECT_GE(s.interfaces.size(), 2u) << f;
    EXPECT_DOUBLE_EQ(s.bridge.spring.kp_Nm_per_rad, 60.0);
    EXPECT_DOUBLE_EQ(s.bridge.spring.kd_Nms_per_rad, 1.0);
  }
  const HardwareSetup s = loadHardwareSetup(file("go1_4bus.yaml"));
  EXPECT_EQ(s.interfaces[3], "can3");
  EXPECT_EQ(s.bridge.joints[5].bus, 1);
  EXPECT_EQ(s.bridge.joints[5].motor_id, 3);
  EXPECT_EQ(s.bridge.joints[5].model, "Go1-calf");
  EXPECT_DOUBLE_EQ(s.bridge.joints[3].direction, -1.0);
  bool custom = false;
  for (const auto& m : s.bridge.models) custom = custom || m.name == "Go1-calf-geared";
  EXPECT_TRUE(custom);
  EXPECT_EQ(loadHardwareSetup(file("go1_2bus.yaml")).bridge.rate_Hz, 500.0);
}

TEST(Calibration, StrictErrorsNameTheKey) {
  const YAML::Node base = YAML::LoadFile(file("go1_4bus.yaml"));
  YAML::Node n = YAML::Clone(base);
  n["joints"]["FR_calf"]["gear"] = 2;
  expectError(n, "joints.FR_calf.gear");
  n = YAML::Clone(base);
  n["joints"]["RL_hip"].remove("motor_id");
  expectError(n, "joints.RL_hip.motor_id");
  n = YAML::Clone(base);
  n["joints"]["FL_thigh"]["direction"] = 0.5;
  expectError(n, "joints.FL_thigh.direction");
  n = YAML::Clone(base);
  n["joints"]["FL_thigh"]["model"] = "AK99-1";
  expectError(n, "joints.FL_thigh.model");
  n = YAML::Clone(base);
  n["joints"]["FL_thigh"]["bus"] = 7;
  expectError(n, "joints.FL_thigh.bus");
  n = YAML::Clone(base);
  n["joints"]["FL_thigh"]["motor_id"] = 1;  // FL_hip has id 1 on bus 1
  expectError(n, "duplicates FL_hip");
  n = YAML::Clone(base);
  n["loop"]["rate_Hz"] = 2000;
  expectError(n, "loop.rate_Hz");
  n = YAML::Clone(base);
  n["joints"].remove("RR_calf");
  expectError(n, "joints.RR_calf");
  n = YAML::Clone(base);
  n["actuator_models"]["Go1-calf-geared"]["reply_format"] = "can-fd";
  expectError(n, "actuator_models.Go1-calf-geared.reply_format");
  n = YAML::Clone(base);
  n["safety"]["max_temperature_C"] = std::nan("");
  expectError(n, "safety.max_temperature_C");
}

namespace pronk::hw_bridge {
namespace {

TEST(CalibrationArchive, ShippedFilesRoundTripAndOverride) {
  for (const char* f : {"go1_4bus.yaml", "go1_2bus.yaml", "vcan_4bus.yaml", "sim_4bus.yaml"}) {
    const HardwareSetup s = loadHardwareSetup(file(f));
    const std::string text = hardwareSetupYaml(s);
    const HardwareSetup back = hardwareSetupFromYaml(YAML::Load(text));
    EXPECT_EQ(hardwareSetupYaml(back), text) << f;
    EXPECT_EQ(back.interfaces, s.interfaces) << f;
    EXPECT_EQ(back.bridge.models.size(), s.bridge.models.size()) << f;
    EXPECT_EQ(back.bridge.joints[5].zero_offset_rad, s.bridge.joints[5].zero_offset_rad) << f;
  }
  const HardwareSetup o = loadHardwareSetup(
      file("vcan_4bus.yaml"), {"buses.bus0=vcan9", "joints.FR_hip.zero_offset_rad=0.25"});
  EXPECT_EQ(o.interfaces[0], "vcan9");
  EXPECT_EQ(o.bridge.joints[0].zero_offset_rad, 0.25);
  try {
    loadHardwareSetup(file("vcan_4bus.yaml"), {"joints.FR_hip.bus=7"});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("joints.FR_hip.bus: expected an integer in [0, 3], got 7"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace pronk::hw_bridge
