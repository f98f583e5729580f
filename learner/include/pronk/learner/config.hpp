// Strict YAML loading of the learner configuration (learner/config/*.yaml): the `filc:`
// section's one field list (FilcFile::serialize), read, written and overridden by the archives
// of pronk/common/archive_yaml.hpp.
#pragma once

#include <string>
#include <vector>

#include "pronk/common/archive.hpp"
#include "pronk/learner/filc.hpp"

namespace pronk::learner {

/// A learner config file: `filc:` (every thesis key required; the extensions optional,
/// absent = thesis behaviour, docs/learner.md).
struct FilcFile {
  FilcConfig filc;

  template <class A>
  void serialize(A& a) {
    a.group(
        "filc",
        [&](auto& m) {
          FilcConfig& c = filc;
          using MU = FilcConfig::ModelUpdate;
          using SC = FilcConfig::StepControl;
          using FL = FilcConfig::FeedforwardLimit;
          using IC = FilcConfig::InputCost;
          using FP = FilcConfig::FlightPosture;
          const cfg::Spec req = cfg::required();
          m.field("instance_nodes", c.instance_nodes, cfg::in(1.0, 100000.0).required());
          m.field("variance_s2", c.variance_s2, cfg::in(1e-8, 10.0).required());
          m.field("q", c.q, cfg::in(1e-12, 1e12).required());
          m.field("s", c.s, cfg::in(0.0, 1e12).required());
          m.field("w_scale", c.w_scale, cfg::in(0.0, 1e6).required());
          m.field("add_nominal", c.add_nominal, req);
          m.field("excitation_amplitude_Nms", c.excitation_amplitude,
                  cfg::in(1e-9, 100.0).required());
          m.field("central_differences", c.central_differences, req);
          m.field("weight_bound_Nms", c.weight_bound, cfg::in(1e-6, 1e6).required());
          m.field("divergence_iterations", c.divergence_iterations, cfg::in(1.0, 1e6).required());
          m.field("double_stride", c.double_stride, req);
          // Extensions (optional; absent = thesis behaviour, docs/learner.md).
          m.choice("model_update", c.model_update,
                   {{"fixed", MU::kFixed}, {"broyden", MU::kBroyden}});
          m.choice("step_control", c.step_control,
                   {{"none", SC::kNone}, {"backtrack", SC::kBacktrack}});
          m.field("step_shrink", c.step_shrink, cfg::in(1e-3, 0.999));
          m.choice("output_point", c.output_point,
                   {{"com", "com"}, {"trunk_origin", "trunk_origin"}});
          m.field("reidentify_every", c.reidentify_every, cfg::in(0.0, 1e6));
          m.field("sync_touchdown", c.sync_touchdown);
          m.choice("flight_posture", c.flight_posture,
                   {{"none", FP::kNone}, {"flight", FP::kFlight}, {"descent", FP::kDescent}});
          m.field("weight_leak", c.weight_leak, cfg::in(0.0, 0.999));
          m.choice("feedforward_limit", c.feedforward_limit,
                   {{"none", FL::kNone}, {"project", FL::kProject}, {"clip", FL::kClip}});
          m.field("sim_config", c.sim_config);
          m.field("reidentify_after_rejections", c.reidentify_after_rejections, cfg::in(0.0, 1e6));
          m.field("input_weight", c.input_weight, cfg::in(0.0, 1e12));
          m.choice("input_cost", c.input_cost, {{"torque", IC::kTorque}, {"power", IC::kPower}});
        },
        cfg::required());
  }
};

/// Reads the `filc:` section; every thesis key is required, unknown keys and
/// out-of-range values throw pronk::ConfigError naming the key. `overrides` are
/// `--set filc.key=value` assignments read through the same field list.
FilcConfig loadFilcConfig(const std::string& yaml_file,
                          const std::vector<std::string>& overrides = {});
FilcConfig filcConfigFromYaml(const std::string& yaml_text);
/// The resolved config as YAML (every key); filcConfigFromYaml reads it back exactly.
std::string filcConfigYaml(const FilcConfig& c);

}  // namespace pronk::learner
