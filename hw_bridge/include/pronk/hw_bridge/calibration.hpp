// Strict YAML loading of the bridge calibration file (format in
// docs/hw_bridge.md and hw_bridge/config/*.yaml): HardwareSetup::serialize is the file's one
// field list (read, written and overridden by pronk/common/archive_yaml.hpp). Every error
// names the key path.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>
#include <type_traits>
#include <vector>

#include "pronk/common/archive.hpp"
#include "pronk/hw_bridge/bridge.hpp"

namespace pronk::hw_bridge {

struct HardwareSetup {
  BridgeConfig bridge;
  std::vector<std::string> interfaces;  ///< SocketCAN interface per bus index

  HardwareSetup() { bridge.models = can::builtinModels(); }

  template <class A>
  void serialize(A& a) {
    BridgeConfig& c = bridge;
    const cfg::Spec section = cfg::required();
    a.numbered("buses", "bus", interfaces, 1, kMaxBuses, section);
    a.group(
        "loop",
        [&](auto& l) {
          l.field("rate_Hz", c.rate_Hz, cfg::in(500.0, 1000.0));
          l.field("watchdog_timeout_s", c.watchdog_timeout_s, cfg::in(1e-4, 1.0));
          l.field("reply_timeout_s", c.reply_timeout_s, cfg::in(1e-4, 1.0));
          l.field("enable_timeout_s", c.enable_timeout_s, cfg::in(1e-3, 10.0));
          l.field("ramp_s", c.ramp_s, cfg::in(0.0, 10.0));
          l.field("disable_damping_s", c.disable_damping_s, cfg::in(0.0, 10.0));
          l.field("disabled_poll_Hz", c.disabled_poll_Hz, cfg::in(0.0, 1000.0));
        },
        section);
    a.group(
        "safety",
        [&](auto& s) {
          s.field("damping_kd_Nms_per_rad", c.damping_kd_Nms_per_rad, cfg::in(0.0, 10.0));
          s.field("max_temperature_C", c.max_temperature_C, cfg::in(0.0, 150.0));
          s.field("enobufs_fault_ticks", c.enobufs_fault_ticks, cfg::in(1, 100000));
          s.field("soft_stop_kp_Nm_per_rad", c.soft_stop_kp_Nm_per_rad, cfg::in(0.0, 1000.0));
          s.field("soft_stop_kd_Nms_per_rad", c.soft_stop_kd_Nms_per_rad, cfg::in(0.0, 10.0));
          s.field("hard_limit_margin_rad", c.hard_limit_margin_rad, cfg::in(0.0, 3.0));
          s.field("max_command_kp_Nm_per_rad", c.max_command_kp_Nm_per_rad, cfg::in(0.0, 1000.0));
          s.field("max_command_kd_Nms_per_rad", c.max_command_kd_Nms_per_rad, cfg::in(0.0, 100.0));
          s.field("max_command_qd_rad_s", c.max_command_qd_rad_s, cfg::in(0.0, 200.0));
          s.field("estop_wait_s", c.estop_wait_s, cfg::in(0.0, 10.0));
        },
        section);
    a.group("feedforward", [&](auto& f) {  // profile limits (docs/hw_bridge.md "Safety guarantees")
      f.field("max_columns", c.feedforward.max_columns, cfg::in(1, 1024));
      f.field("max_samples", c.feedforward.max_samples, cfg::in(1, 100000));
      f.field("dt_min_s", c.feedforward.dt_min_s, cfg::in(1e-6, 1.0));
      f.field("dt_max_s", c.feedforward.dt_max_s, cfg::in(1e-6, 1.0));
      f.field("max_window_s", c.feedforward.max_window_s, cfg::in(0.01, 10.0));
      f.field("max_start_delay_s", c.feedforward_max_start_delay_s, cfg::in(0.0, 10.0));
      f.field("torque_limit_factor", c.feedforward_torque_limit_factor, cfg::in(0.1, 10.0));
    });
    a.group("spring_compensation", [&](auto& s) {
      s.field("enabled", c.spring.enabled);
      s.field("kp_Nm_per_rad", c.spring.kp_Nm_per_rad, cfg::in(0.0, 500.0));
      s.field("kd_Nms_per_rad", c.spring.kd_Nms_per_rad, cfg::in(0.0, 10.0));
      s.field("include_hips", c.spring.include_hips);
    });
    // Adds to / replaces (by name) the built-in table.
    a.namedMap(
        "actuator_models", c.models, &can::ActuatorModel::name,
        [](auto& m, can::ActuatorModel& am) {
          using Ar = std::decay_t<decltype(m)>;
          using RF = can::ReplyFormat;
          m.field("p_max_rad", am.p_max_rad, cfg::in(0.1, 1000.0).required());
          m.field("v_max_rad_s", am.v_max_rad_s, cfg::in(0.1, 1000.0).required());
          m.field("t_max_Nm", am.t_max_Nm, cfg::in(0.01, 1000.0).required());
          m.field("kp_max_Nm_per_rad", am.kp_max_Nm_per_rad, cfg::in(0.01, 10000.0).required());
          m.field("kd_max_Nms_per_rad", am.kd_max_Nms_per_rad, cfg::in(0.001, 1000.0).required());
          if constexpr (Ar::kReading) am.reply_t_max_Nm = am.t_max_Nm;  // absent: t_max
          m.field("reply_t_max_Nm", am.reply_t_max_Nm, cfg::in(0.01, 1000.0));
          m.choice("reply_format", am.reply_format,
                   {{"tmotor", RF::kTMotor}, {"bgkatz", RF::kBgkatz}});
          m.field("v_bus_max_V", am.v_bus_max_V, cfg::in(1.0, 100.0));
        });
    const double last_bus = interfaces.empty() ? 0.0 : double(interfaces.size() - 1);
    a.group(
        "joints",
        [&](auto& js) {
          for (int j = 0; j < kNumJoints; ++j) {
            js.group(
                jointNames()[j].c_str(),
                [&](auto& m) {
                  JointCalibration& jc = c.joints[j];
                  m.field("bus", jc.bus, cfg::in(0, last_bus).required());
                  m.field("motor_id", jc.motor_id, cfg::in(1, 255).required());
                  m.field("model", jc.model, cfg::required());
                  m.field("zero_offset_rad", jc.zero_offset_rad, cfg::in(-100.0, 100.0).required());
                  m.field("direction", jc.direction, cfg::in(-1.0, 1.0).required());
                  m.field("gear_ratio", jc.gear_ratio, cfg::in(0.01, 100.0).required());
                  m.field("q_min_rad", jc.q_min_rad, cfg::in(-10.0, 10.0).required());
                  m.field("q_max_rad", jc.q_max_rad, cfg::in(-10.0, 10.0).required());
                  m.field("tau_max_Nm", jc.tau_max_Nm, cfg::positive().required());
                },
                section);
          }
        },
        section);
  }
};

/// Throws pronk::ConfigError naming the key on any problem. `path` prefixes the key paths.
HardwareSetup hardwareSetupFromYaml(const YAML::Node& root, const std::string& path = "");
/// `overrides` are `--set key.path=value` assignments read through the same field list.
HardwareSetup loadHardwareSetup(const std::string& filename,
                                const std::vector<std::string>& overrides = {});
/// The resolved calibration as YAML (every key, the built-in actuator models included).
std::string hardwareSetupYaml(const HardwareSetup& s);

}  // namespace pronk::hw_bridge
