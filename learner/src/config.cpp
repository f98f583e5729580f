#include "pronk/ilc/config.hpp"

#include <cmath>

#include "pronk/common/config.hpp"

namespace pronk::ilc {
namespace {

FilcConfig fromNode(const YAML::Node& root) {
  if (!root.IsMap()) throw ConfigError("document: expected a mapping");
  if (!root["filc"].IsDefined()) throw ConfigError("filc: missing required key");
  // Work-around for pronk::StrictMap::at() (common/src/config.cpp): it returns a
  // thread_local YAML::Node that is re-assigned on every call, and yaml-cpp's
  // Node::operator= re-points the *referenced* node, so a map obtained through
  // child() is overwritten by its own first lookup. Read the section from an
  // independent handle first and only then consume "filc" at the top level.
  const YAML::Node section = root["filc"];
  StrictMap m(section, "filc");
  FilcConfig c;
  std::vector<double> nodes;
  if (!m.has("instance_nodes"))
    throw ConfigError(m.keyPath("instance_nodes") + ": missing required key");
  m.optionalVector("instance_nodes", nodes, Range{1.0, 100000.0});
  c.instance_nodes.clear();
  for (double n : nodes) {
    if (n != std::floor(n))
      throw ConfigError(m.keyPath("instance_nodes") + ": node indices must be integers");
    c.instance_nodes.push_back(static_cast<int>(n));
  }
  c.variance_s2 = m.requiredDouble("variance_s2", Range{1e-8, 10.0});
  c.q = m.requiredDouble("q", Range{1e-12, 1e12});
  c.s = m.requiredDouble("s", Range{0.0, 1e12});
  if (!m.has("w_scale")) throw ConfigError(m.keyPath("w_scale") + ": missing required key");
  m.optionalArray<kNumOutputs>("w_scale", c.w_scale, Range{0.0, 1e6});
  c.add_nominal = m.requiredBool("add_nominal");
  c.excitation_amplitude = m.requiredDouble("excitation_amplitude_Nms", Range{1e-9, 100.0});
  c.central_differences = m.requiredBool("central_differences");
  c.weight_bound = m.requiredDouble("weight_bound_Nms", Range{1e-6, 1e6});
  c.divergence_iterations = m.requiredInt("divergence_iterations", Range{1.0, 1e6});
  c.double_stride = m.requiredBool("double_stride");
  // Extensions (optional; absent = thesis behaviour, docs/learner.md).
  std::string mu = "fixed";
  m.optionalEnum("model_update", mu, {"fixed", "broyden"});
  c.model_update =
      mu == "broyden" ? FilcConfig::ModelUpdate::kBroyden : FilcConfig::ModelUpdate::kFixed;
  std::string sc = "none";
  m.optionalEnum("step_control", sc, {"none", "backtrack"});
  c.step_control =
      sc == "backtrack" ? FilcConfig::StepControl::kBacktrack : FilcConfig::StepControl::kNone;
  m.optionalDouble("step_shrink", c.step_shrink, Range{1e-3, 0.999});
  m.optionalEnum("output_point", c.output_point, {"com", "trunk_origin"});
  m.optionalInt("reidentify_every", c.reidentify_every, Range{0.0, 1e6});
  m.optionalBool("sync_touchdown", c.sync_touchdown);
  m.optionalDouble("weight_leak", c.weight_leak, Range{0.0, 0.999});
  std::string fl = "none";
  m.optionalEnum("feedforward_limit", fl, {"none", "project", "clip"});
  c.feedforward_limit = fl == "project" ? FilcConfig::FeedforwardLimit::kProject
                        : fl == "clip"  ? FilcConfig::FeedforwardLimit::kClip
                                        : FilcConfig::FeedforwardLimit::kNone;
  m.optionalString("sim_config", c.sim_config);
  m.optionalInt("reidentify_after_rejections", c.reidentify_after_rejections, Range{0.0, 1e6});
  m.optionalDouble("input_weight", c.input_weight, Range{0.0, 1e12});
  std::string ic = "torque";
  m.optionalEnum("input_cost", ic, {"torque", "power"});
  c.input_cost = ic == "power" ? FilcConfig::InputCost::kPower : FilcConfig::InputCost::kTorque;
  m.finish();
  StrictMap top(root, "");
  (void)top.child("filc");
  top.finish();
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("filc.") + e.what());
  }
  return c;
}

}  // namespace

FilcConfig loadFilcConfig(const std::string& yaml_file) {
  return fromNode(StrictMap::LoadFile(yaml_file));
}

FilcConfig filcConfigFromYaml(const std::string& yaml_text) {
  YAML::Node n;
  try {
    n = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(std::string("invalid YAML: ") + e.what());
  }
  return fromNode(n);
}

}  // namespace pronk::ilc
