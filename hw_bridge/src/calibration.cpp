#include "pronk/hw_bridge/calibration.hpp"

#include <stdexcept>

#include "pronk/common/config.hpp"

namespace pronk::hw {
namespace {

// A child section over its own deep copy. Works around StrictMap::at()
// (common/src/config.cpp) assigning through a thread_local YAML::Node: each
// read re-points the previously returned node, which destroys a mapping
// returned by child() as soon as its first key is read. Cloning the section
// before marking it consumed keeps our copy intact.
struct Section {
  YAML::Node node;
  StrictMap map;
};

Section section(StrictMap& parent, const YAML::Node& parent_node, const std::string& key) {
  const YAML::Node& pn = parent_node;
  YAML::Node copy = pn[key].IsDefined() ? YAML::Clone(pn[key]) : YAML::Node();
  parent.child(key);  // throws when missing or not a mapping; marks the key consumed
  return Section{copy, StrictMap(copy, parent.keyPath(key))};
}

}  // namespace

HardwareSetup hardwareSetupFromYaml(const YAML::Node& root_in, const std::string& path) {
  HardwareSetup s;
  BridgeConfig& c = s.bridge;
  const YAML::Node root = YAML::Clone(root_in);
  StrictMap top(root, path);

  Section buses_s = section(top, root, "buses");
  StrictMap& buses = buses_s.map;
  for (int b = 0; b < kMaxBuses; ++b) {
    const std::string key = "bus" + std::to_string(b);
    if (!buses.has(key)) break;
    s.interfaces.push_back(buses.requiredString(key));
  }
  buses.finish();
  if (s.interfaces.empty())
    throw ConfigError(top.keyPath("buses") + ": needs bus0 (bus0..bus3 in order)");

  Section loop_s = section(top, root, "loop");
  StrictMap& loop = loop_s.map;
  loop.optionalDouble("rate_Hz", c.rate_Hz, {500.0, 1000.0});
  loop.optionalDouble("watchdog_timeout_s", c.watchdog_timeout_s, {1e-4, 1.0});
  loop.optionalDouble("reply_timeout_s", c.reply_timeout_s, {1e-4, 1.0});
  loop.optionalDouble("enable_timeout_s", c.enable_timeout_s, {1e-3, 10.0});
  loop.optionalDouble("ramp_s", c.ramp_s, {0.0, 10.0});
  loop.optionalDouble("disable_damping_s", c.disable_damping_s, {0.0, 10.0});
  loop.optionalDouble("disabled_poll_Hz", c.disabled_poll_Hz, {0.0, 1000.0});
  loop.finish();

  Section safety_s = section(top, root, "safety");
  StrictMap& safety = safety_s.map;
  safety.optionalDouble("damping_kd_Nms_per_rad", c.damping_kd_Nms_per_rad, {0.0, 10.0});
  safety.optionalDouble("max_temperature_C", c.max_temperature_C, {0.0, 150.0});
  safety.optionalInt("enobufs_fault_ticks", c.enobufs_fault_ticks, {1, 100000});
  safety.optionalDouble("soft_stop_kp_Nm_per_rad", c.soft_stop_kp_Nm_per_rad, {0.0, 1000.0});
  safety.optionalDouble("soft_stop_kd_Nms_per_rad", c.soft_stop_kd_Nms_per_rad, {0.0, 10.0});
  safety.optionalDouble("hard_limit_margin_rad", c.hard_limit_margin_rad, {0.0, 3.0});
  safety.optionalDouble("max_command_kp_Nm_per_rad", c.max_command_kp_Nm_per_rad, {0.0, 1000.0});
  safety.optionalDouble("max_command_kd_Nms_per_rad", c.max_command_kd_Nms_per_rad, {0.0, 100.0});
  safety.optionalDouble("max_command_qd_rad_s", c.max_command_qd_rad_s, {0.0, 200.0});
  safety.optionalDouble("estop_wait_s", c.estop_wait_s, {0.0, 10.0});
  safety.finish();

  if (top.has("feedforward")) {  // profile limits (docs/hw_bridge.md "Safety guarantees")
    Section ff_s = section(top, root, "feedforward");
    StrictMap& ff = ff_s.map;
    ff.optionalInt("max_columns", c.feedforward.max_columns, {1, 1024});
    ff.optionalInt("max_samples", c.feedforward.max_samples, {1, 100000});
    ff.optionalDouble("dt_min_s", c.feedforward.dt_min_s, {1e-6, 1.0});
    ff.optionalDouble("dt_max_s", c.feedforward.dt_max_s, {1e-6, 1.0});
    if (c.feedforward.dt_max_s < c.feedforward.dt_min_s)
      throw ConfigError(ff.keyPath("dt_max_s") + ": must be >= dt_min_s");
    ff.optionalDouble("max_window_s", c.feedforward.max_window_s, {0.01, 10.0});
    ff.optionalDouble("max_start_delay_s", c.feedforward_max_start_delay_s, {0.0, 10.0});
    ff.optionalDouble("torque_limit_factor", c.feedforward_torque_limit_factor, {0.1, 10.0});
    ff.finish();
  }

  if (top.has("spring_compensation")) {
    Section sp_s = section(top, root, "spring_compensation");
    StrictMap* sp = &sp_s.map;
    sp->optionalBool("enabled", c.spring.enabled);
    sp->optionalDouble("kp_Nm_per_rad", c.spring.kp_Nm_per_rad, {0.0, 500.0});
    sp->optionalDouble("kd_Nms_per_rad", c.spring.kd_Nms_per_rad, {0.0, 10.0});
    sp->optionalBool("include_hips", c.spring.include_hips);
    sp->finish();
  }

  c.models = can::builtinModels();
  if (top.has("actuator_models")) {
    Section models_s = section(top, root, "actuator_models");
    std::vector<std::string> names;
    for (const auto& kv : models_s.node) names.push_back(kv.first.as<std::string>());
    for (const std::string& name : names) {
      Section m_s = section(models_s.map, models_s.node, name);
      StrictMap& m = m_s.map;
      can::ActuatorModel am;
      am.name = name;
      am.p_max_rad = m.requiredDouble("p_max_rad", {0.1, 1000.0});
      am.v_max_rad_s = m.requiredDouble("v_max_rad_s", {0.1, 1000.0});
      am.t_max_Nm = m.requiredDouble("t_max_Nm", {0.01, 1000.0});
      am.kp_max_Nm_per_rad = m.requiredDouble("kp_max_Nm_per_rad", {0.01, 10000.0});
      am.kd_max_Nms_per_rad = m.requiredDouble("kd_max_Nms_per_rad", {0.001, 1000.0});
      am.reply_t_max_Nm = am.t_max_Nm;
      m.optionalDouble("reply_t_max_Nm", am.reply_t_max_Nm, {0.01, 1000.0});
      std::string fmt = "tmotor";
      m.optionalEnum("reply_format", fmt, {"tmotor", "bgkatz"});
      am.reply_format = fmt == "bgkatz" ? can::ReplyFormat::kBgkatz : can::ReplyFormat::kTMotor;
      m.optionalDouble("v_bus_max_V", am.v_bus_max_V, {1.0, 100.0});
      m.finish();
      bool replaced = false;
      for (auto& existing : c.models) {
        if (existing.name == name) {
          existing = am;
          replaced = true;
        }
      }
      if (!replaced) c.models.push_back(am);
    }
    models_s.map.finish();
  }

  Section joints_s = section(top, root, "joints");
  StrictMap& joints = joints_s.map;
  for (int j = 0; j < kNumJoints; ++j) {
    Section jm_s = section(joints, joints_s.node, jointNames()[j]);
    StrictMap& jm = jm_s.map;
    JointCalibration& jc = c.joints[j];
    jc.bus = jm.requiredInt("bus", {0, double(s.interfaces.size() - 1)});
    jc.motor_id = jm.requiredInt("motor_id", {1, 255});
    jc.model = jm.requiredString("model");
    bool known = false;
    for (const auto& m : c.models) known = known || m.name == jc.model;
    if (!known)
      throw ConfigError(jm.keyPath("model") + ": unknown actuator model '" + jc.model + "'");
    jc.zero_offset_rad = jm.requiredDouble("zero_offset_rad", {-100.0, 100.0});
    jc.direction = jm.requiredDouble("direction", {-1.0, 1.0});
    if (jc.direction != 1.0 && jc.direction != -1.0) {
      throw ConfigError(jm.keyPath("direction") + ": must be 1 or -1");
    }
    jc.gear_ratio = jm.requiredDouble("gear_ratio", {0.01, 100.0});
    jc.q_min_rad = jm.requiredDouble("q_min_rad", {-10.0, 10.0});
    jc.q_max_rad = jm.requiredDouble("q_max_rad", {-10.0, 10.0});
    if (jc.q_min_rad >= jc.q_max_rad)
      throw ConfigError(jm.keyPath("q_max_rad") + ": must be > q_min_rad");
    jc.tau_max_Nm = jm.requiredDouble("tau_max_Nm", Range::Positive());
    jm.finish();
    for (int k = 0; k < j; ++k) {
      if (c.joints[k].bus == jc.bus && c.joints[k].motor_id == jc.motor_id) {
        throw ConfigError(jm.keyPath("motor_id") + ": duplicates " + jointNames()[k] + " on bus " +
                          std::to_string(jc.bus));
      }
    }
  }
  joints.finish();
  top.finish();
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }
  return s;
}

HardwareSetup loadHardwareSetup(const std::string& filename) {
  return hardwareSetupFromYaml(StrictMap::LoadFile(filename), "");
}

}  // namespace pronk::hw
