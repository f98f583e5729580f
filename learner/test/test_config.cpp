// Strict loading of learner/config/*.yaml.
#include <gtest/gtest.h>

#include "pronk/common/config.hpp"
#include "pronk/learner/config.hpp"

namespace pronk::learner {
namespace {

const std::string kDir = PRONK_LEARNER_SOURCE_DIR "/config/";

TEST(Config, ShippedFilesLoad) {
  const FilcConfig e = loadFilcConfig(kDir + "episodic.yaml");
  EXPECT_EQ(e.instance_nodes, (std::vector<int>{75, 100, 150}));
  EXPECT_DOUBLE_EQ(e.variance_s2, 2e-4);
  EXPECT_FALSE(e.add_nominal);
  EXPECT_EQ(e.output_point, "com");
  EXPECT_EQ(e.reidentify_every, 10);
  EXPECT_EQ(e.sim_config, "sim/config/default.yaml");
  const FilcConfig t = loadFilcConfig(kDir + "episodic_thesis.yaml");
  EXPECT_DOUBLE_EQ(t.variance_s2, 4e-4);
  EXPECT_TRUE(t.add_nominal);
  EXPECT_EQ(t.output_point, "trunk_origin");
  EXPECT_EQ(t.model_update, FilcConfig::ModelUpdate::kFixed);
  EXPECT_EQ(t.step_control, FilcConfig::StepControl::kNone);
  EXPECT_FALSE(loadFilcConfig(kDir + "episodic_replace.yaml").add_nominal);
  const FilcConfig c = loadFilcConfig(kDir + "continuous.yaml");
  EXPECT_DOUBLE_EQ(c.q, 0.05);
  EXPECT_DOUBLE_EQ(c.w_scale[1], 10.0);
  EXPECT_DOUBLE_EQ(c.w_scale[0], 0.0);
  EXPECT_EQ(c.sim_config, "sim/config/ego_real.yaml");
  const FilcConfig ct = loadFilcConfig(kDir + "continuous_thesis.yaml");
  EXPECT_DOUBLE_EQ(ct.q, 0.05);
  EXPECT_EQ(ct.output_point, "trunk_origin");
  const FilcConfig d = loadFilcConfig(kDir + "double_stride.yaml");
  EXPECT_TRUE(d.double_stride);
  const FilcConfig dc = loadFilcConfig(kDir + "double_stride_com.yaml");
  EXPECT_TRUE(dc.double_stride);
  EXPECT_FALSE(dc.add_nominal);
  EXPECT_EQ(dc.output_point, "com");
  EXPECT_EQ(dc.instance_nodes.size(), 6u);
}

std::string valid() {
  return "filc:\n  instance_nodes: [75, 100, 150]\n  variance_s2: 0.0004\n  q: 1\n  s: 1\n"
         "  w_scale: [1, 1, 1, 1, 1, 1]\n  add_nominal: true\n  excitation_amplitude_Nms: 0.05\n"
         "  central_differences: false\n  weight_bound_Nms: 20\n  divergence_iterations: 8\n  "
         "double_stride: false\n";
}

void expectError(const std::string& yaml, const std::string& key) {
  try {
    filcConfigFromYaml(yaml);
    FAIL() << "accepted: " << yaml;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}

TEST(Config, RejectsUnknownMissingAndOutOfRange) {
  EXPECT_NO_THROW(filcConfigFromYaml(valid()));
  expectError(valid() + "  gain: 3\n", "filc.gain");
  expectError(valid() + "other: 1\n", "other");
  std::string missing = valid();
  missing.replace(missing.find("  q: 1\n"), 7, "");
  expectError(missing, "filc.q");
  std::string neg = valid();
  neg.replace(neg.find("variance_s2: 0.0004"), 19, "variance_s2: -1");
  expectError(neg, "filc.variance_s2");
  std::string frac = valid();
  frac.replace(frac.find("[75, 100, 150]"), 14, "[75.5, 100, 150]");
  expectError(frac, "filc.instance_nodes");
  std::string order = valid();
  order.replace(order.find("[75, 100, 150]"), 14, "[100, 75, 150]");
  expectError(order, "instance_nodes");
  std::string w = valid();
  w.replace(w.find("[1, 1, 1, 1, 1, 1]"), 18, "[1, 1, 1]");
  expectError(w, "filc.w_scale");
}

}  // namespace
}  // namespace pronk::learner

namespace pronk::learner {
namespace {

TEST(ConfigArchive, ShippedFilesRoundTripAndOverride) {
  for (const char* f :
       {"continuous.yaml", "continuous_rough.yaml", "continuous_thesis.yaml", "double_stride.yaml",
        "double_stride_com.yaml", "episodic.yaml", "episodic_efficient.yaml",
        "episodic_replace.yaml", "episodic_stiff.yaml", "episodic_thesis.yaml"}) {
    const FilcConfig c = loadFilcConfig(kDir + f);
    const std::string text = filcConfigYaml(c);
    const FilcConfig back = filcConfigFromYaml(text);
    EXPECT_EQ(filcConfigYaml(back), text) << f;
    EXPECT_EQ(back.q, c.q) << f;
    EXPECT_EQ(back.w_scale, c.w_scale) << f;
    EXPECT_EQ(back.feedforward_limit, c.feedforward_limit) << f;
    EXPECT_EQ(back.sim_config, c.sim_config) << f;
  }
  const FilcConfig o = loadFilcConfig(kDir + "episodic.yaml", {"filc.q=0.5", "filc.w_scale[1]=3"});
  EXPECT_EQ(o.q, 0.5);
  EXPECT_EQ(o.w_scale[1], 3.0);
  try {
    loadFilcConfig(kDir + "episodic.yaml", {"filc.variance_s2=0"});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("filc.variance_s2: expected a number in [1e-08, 10]"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(loadFilcConfig(kDir + "episodic.yaml", {"q=0.5"}), ConfigError);  // no filc.
}

}  // namespace
}  // namespace pronk::learner
