// Strict YAML loading of SimConfig (keys documented in sim/config/default.yaml).
#include <fstream>
#include <optional>
#include <sstream>

#include "pronk/common/config.hpp"
#include "pronk/common/data_dir.hpp"
#include "pronk/sim/episode.hpp"

namespace pronk::sim {

std::string defaultModelFile() { return pronk::dataPath("sim/models/ego.urdf"); }

namespace {

void fail(const std::string& key, const std::string& why) { throw ConfigError(key + ": " + why); }

void checkRange(const std::string& key, double v, double lo, double hi) {
  if (!(v >= lo && v <= hi) || !std::isfinite(v)) {
    fail(key,
         "must be in [" + formatNumber(lo) + ", " + formatNumber(hi) + "], got " + formatNumber(v));
  }
}

// pronk::StrictMap::at() keeps a thread_local YAML::Node and assigns to it;
// yaml-cpp's Node::operator= re-points the previously returned node, so a map
// obtained with child() is overwritten by the first key read from it. Work on
// a deep copy of each section, taken before child() marks it consumed.
StrictMap section(StrictMap& parent, const YAML::Node& parent_node, const std::string& key) {
  YAML::Node copy = YAML::Clone(parent_node[key]);
  parent.child(key);  // marks consumed; throws if missing / not a mapping
  return StrictMap(copy, parent.keyPath(key));
}

std::optional<StrictMap> optionalSection(StrictMap& parent, const YAML::Node& parent_node,
                                         const std::string& key) {
  if (!parent.has(key)) return std::nullopt;
  return section(parent, parent_node, key);
}

SimConfig fromNode(const YAML::Node& root_in) {
  SimConfig c;
  const YAML::Node root = YAML::Clone(root_in);
  StrictMap m(root, "");
  m.optionalString("model_file", c.model_file);
  m.optionalDouble("gravity_mps2", c.gravity_mps2, {0.0, 20.0});
  {
    StrictMap j = section(m, root, "joints");
    j.optionalArray("spring_k_Nm_per_rad", c.joints.spring_k_Nm_per_rad, {0.0, 1e4});
    j.optionalArray("spring_rest_rad", c.joints.spring_rest_rad, {-M_PI, M_PI});
    j.optionalDouble("damping_Nms_per_rad", c.joints.damping_Nms_per_rad, {0.0, 100.0});
    j.optionalDouble("friction_Nm", c.joints.friction_Nm, {0.0, 20.0});
    j.optionalDouble("friction_vel_rad_per_s", c.joints.friction_vel_rad_per_s, {1e-4, 10.0});
    j.optionalDouble("stop_stiffness_Nm_per_rad", c.joints.stop_stiffness_Nm_per_rad, {0.0, 1e5});
    j.optionalDouble("stop_damping_s", c.joints.stop_damping_s, {0.0, 10.0});
    j.optionalArray("q_min_rad", c.joints.q_min_rad, {-2 * M_PI, 2 * M_PI});
    j.optionalArray("q_max_rad", c.joints.q_max_rad, {-2 * M_PI, 2 * M_PI});
    j.optionalArray("torque_limit_Nm", c.joints.torque_limit_Nm, {0.0, 1000.0});
    j.finish();
  }
  {
    StrictMap k = section(m, root, "contact");
    k.optionalDouble("foot_radius_m", c.contact.foot_radius_m, {1e-3, 0.2});
    k.optionalDouble("stiffness_N_per_m1p5", c.contact.stiffness_N_per_m1p5, {1e2, 1e9});
    k.optionalDouble("dissipation_s_per_m", c.contact.dissipation_s_per_m, {0.0, 100.0});
    k.optionalDouble("friction_mu", c.contact.friction_mu, {0.0, 5.0});
    k.optionalDouble("friction_vel_mps", c.contact.friction_vel_mps, {1e-5, 1.0});
    k.finish();
  }
  {
    StrictMap t = section(m, root, "terrain");
    const std::string type = t.requiredEnum("type", {"flat", "rough"});
    c.terrain.type = type == "flat" ? TerrainConfig::Type::kFlat : TerrainConfig::Type::kRough;
    int seed = static_cast<int>(c.terrain.seed);
    t.optionalInt("seed", seed, {0.0, 2147483647.0});
    c.terrain.seed = static_cast<std::uint32_t>(seed);
    t.optionalDouble("amplitude_m", c.terrain.amplitude_m, {0.0, 0.2});
    t.optionalDouble("scale_m", c.terrain.scale_m, {0.02, 5.0});
    t.optionalDouble("extent_m", c.terrain.extent_m, {1.0, 200.0});
    t.finish();
  }
  {
    StrictMap i = section(m, root, "integrator");
    std::string method = "fixed_step";
    i.optionalEnum("method", method, {"fixed_step", "cvode_bdf"});
    c.integrator.method = method == "cvode_bdf" ? IntegratorConfig::Method::kCvodeBdf
                                                : IntegratorConfig::Method::kFixedStep;
    std::string scheme = "ros2";
    i.optionalEnum("fixed_step_scheme", scheme, {"ros2", "ros34pw2"});
    c.integrator.scheme = scheme == "ros34pw2" ? IntegratorConfig::Scheme::kRos34pw2
                                               : IntegratorConfig::Scheme::kRos2;
    i.optionalDouble("fixed_step_s", c.integrator.fixed_step_s, {1e-6, 5e-3});
    i.optionalDouble("stance_step_s", c.integrator.stance_step_s, {1e-6, 5e-3});
    i.optionalDouble("stance_margin_s", c.integrator.stance_margin_s, {0.0, 1.0});
    i.optionalDouble("rtol", c.integrator.rtol, {1e-10, 1e-1});
    i.optionalDouble("atol_position_m", c.integrator.atol_position_m, {1e-12, 1e-1});
    i.optionalDouble("atol_quaternion", c.integrator.atol_quaternion, {1e-12, 1e-1});
    i.optionalDouble("atol_velocity", c.integrator.atol_velocity, {1e-12, 1.0});
    i.optionalDouble("atol_energy_J", c.integrator.atol_energy_J, {1e-12, 10.0});
    i.optionalDouble("max_step_s", c.integrator.max_step_s, {1e-6, 0.1});
    i.optionalInt("max_steps", c.integrator.max_steps, {100.0, 1e8});
    i.finish();
  }
  if (auto ctl = optionalSection(m, root, "control")) {
    ctl->optionalDouble("rate_hz", c.control.rate_hz, {0.0, 100000.0});
    ctl->finish();
  }
  if (auto f = optionalSection(m, root, "fall")) {
    f->optionalDouble("min_trunk_height_m", c.fall.min_trunk_height_m, {-10.0, 10.0});
    f->optionalDouble("max_abs_pitch_rad", c.fall.max_abs_pitch_rad, {0.01, M_PI});
    f->optionalDouble("max_abs_roll_rad", c.fall.max_abs_roll_rad, {0.01, M_PI});
    f->finish();
  }
  if (auto o = optionalSection(m, root, "outputs")) {
    std::string point = "trunk_origin";
    o->optionalEnum("point", point, {"trunk_origin", "com"});
    c.outputs.point =
        point == "com" ? OutputConfig::Point::kCenterOfMass : OutputConfig::Point::kTrunkOrigin;
    o->finish();
  }
  if (auto g = optionalSection(m, root, "gains")) {
    g->optionalArray("kp_Nm_per_rad", c.kp_default, {0.0, 1e4});
    g->optionalArray("kd_Nms_per_rad", c.kd_default, {0.0, 1e3});
    g->finish();
  }
  m.finish();
  validateSimConfig(c);
  return c;
}

}  // namespace

void validateSimConfig(const SimConfig& c) {
  checkRange("gravity_mps2", c.gravity_mps2, 0.0, 20.0);
  for (int i = 0; i < kNumJoints; ++i) {
    checkRange("joints.spring_k_Nm_per_rad[" + std::to_string(i) + "]",
               c.joints.spring_k_Nm_per_rad[i], 0, 1e4);
    checkRange("joints.spring_rest_rad[" + std::to_string(i) + "]", c.joints.spring_rest_rad[i],
               -M_PI, M_PI);
  }
  checkRange("joints.damping_Nms_per_rad", c.joints.damping_Nms_per_rad, 0, 100);
  checkRange("joints.friction_Nm", c.joints.friction_Nm, 0, 20);
  checkRange("joints.friction_vel_rad_per_s", c.joints.friction_vel_rad_per_s, 1e-4, 10);
  checkRange("joints.stop_stiffness_Nm_per_rad", c.joints.stop_stiffness_Nm_per_rad, 0, 1e5);
  checkRange("joints.stop_damping_s", c.joints.stop_damping_s, 0, 10);
  for (int k = 0; k < 3; ++k) {
    const std::string s = "[" + std::to_string(k) + "]";
    checkRange("joints.q_min_rad" + s, c.joints.q_min_rad[k], -2 * M_PI, 2 * M_PI);
    checkRange("joints.q_max_rad" + s, c.joints.q_max_rad[k], -2 * M_PI, 2 * M_PI);
    if (!(c.joints.q_min_rad[k] < c.joints.q_max_rad[k]))
      fail("joints.q_max_rad" + s, "must exceed q_min_rad" + s);
    checkRange("joints.torque_limit_Nm" + s, c.joints.torque_limit_Nm[k], 0, 1000);
  }
  checkRange("contact.foot_radius_m", c.contact.foot_radius_m, 1e-3, 0.2);
  checkRange("contact.stiffness_N_per_m1p5", c.contact.stiffness_N_per_m1p5, 1e2, 1e9);
  checkRange("contact.dissipation_s_per_m", c.contact.dissipation_s_per_m, 0, 100);
  checkRange("contact.friction_mu", c.contact.friction_mu, 0, 5);
  checkRange("contact.friction_vel_mps", c.contact.friction_vel_mps, 1e-5, 1);
  if (c.terrain.type == TerrainConfig::Type::kRough) {
    checkRange("terrain.amplitude_m", c.terrain.amplitude_m, 0, 0.2);
    checkRange("terrain.scale_m", c.terrain.scale_m, 0.02, 5);
    checkRange("terrain.extent_m", c.terrain.extent_m, 1, 200);
    if (c.terrain.scale_m < 2.0 * c.contact.foot_radius_m)
      fail("terrain.scale_m", "must be >= 2 x contact.foot_radius_m");
  }
  checkRange("integrator.fixed_step_s", c.integrator.fixed_step_s, 1e-6, 5e-3);
  checkRange("integrator.stance_step_s", c.integrator.stance_step_s, 1e-6, 5e-3);
  checkRange("integrator.stance_margin_s", c.integrator.stance_margin_s, 0.0, 1.0);
  checkRange("integrator.rtol", c.integrator.rtol, 1e-10, 1e-1);
  checkRange("integrator.atol_position_m", c.integrator.atol_position_m, 1e-12, 1e-1);
  checkRange("integrator.atol_quaternion", c.integrator.atol_quaternion, 1e-12, 1e-1);
  checkRange("integrator.atol_velocity", c.integrator.atol_velocity, 1e-12, 1);
  checkRange("integrator.atol_energy_J", c.integrator.atol_energy_J, 1e-12, 10);
  checkRange("integrator.max_step_s", c.integrator.max_step_s, 1e-6, 0.1);
  checkRange("integrator.max_steps", c.integrator.max_steps, 100, 1e8);
  checkRange("control.rate_hz", c.control.rate_hz, 0, 100000);
  checkRange("fall.max_abs_pitch_rad", c.fall.max_abs_pitch_rad, 0.01, M_PI);
  checkRange("fall.max_abs_roll_rad", c.fall.max_abs_roll_rad, 0.01, M_PI);
  checkRange("fall.min_trunk_height_m", c.fall.min_trunk_height_m, -10, 10);
  for (int i = 0; i < kNumJoints; ++i) {
    checkRange("gains.kp_Nm_per_rad[" + std::to_string(i) + "]", c.kp_default[i], 0, 1e4);
    checkRange("gains.kd_Nms_per_rad[" + std::to_string(i) + "]", c.kd_default[i], 0, 1e3);
  }
}

SimConfig simConfigFromYaml(const std::string& yaml_text) {
  YAML::Node n;
  try {
    n = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(std::string("yaml parse error: ") + e.what());
  }
  return fromNode(n);
}

SimConfig loadSimConfig(const std::string& yaml_file) {
  return fromNode(StrictMap::LoadFile(yaml_file));
}

}  // namespace pronk::sim
