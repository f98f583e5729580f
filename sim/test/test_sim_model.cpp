// Model, kinematics, config and terrain tests for pronk::sim.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <regex>

#include "pronk/common/config.hpp"
#include "test_util.hpp"

namespace pronk::sim {
namespace {
using testing::defaultConfig;
using testing::restPosture;

TEST(SimModel, TotalMassFromUrdfIsThesisMass) {
  Simulator sim(defaultConfig());
  EXPECT_NEAR(sim.totalMass(), 12.013, 1e-9);
  EXPECT_EQ(sim.numStates(), 37);
}

TEST(SimModel, RestPostureMatchesPlannerSagittalModel) {
  Simulator sim(defaultConfig());
  const SagittalState s{0.5, 0.4, 0.0, 0.0, 0.0, 0.0};
  const auto hips = sim.hipPositions(s);
  const auto feet = sim.footPositions(s, restPosture());
  const double l_virt = 0.213 * std::sqrt(2.0);  // 0.301 m, planner's virtual leg
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const double sx = isFrontLeg(leg) ? 1.0 : -1.0;
    const double sy = (leg == kFL || leg == kRL) ? 1.0 : -1.0;
    EXPECT_NEAR(hips[leg][0], 0.5 + sx * 0.1881, 1e-12) << leg;  // l_trunk of the planner
    EXPECT_NEAR(hips[leg][1], sy * 0.04675, 1e-12);
    EXPECT_NEAR(hips[leg][2], 0.4, 1e-12);
    EXPECT_NEAR(feet[leg][0], hips[leg][0], 1e-12) << "foot directly below the hip";
    EXPECT_NEAR(feet[leg][1], sy * (0.04675 + 0.08), 1e-12);
    EXPECT_NEAR(hips[leg][2] - feet[leg][2], l_virt, 1e-12);
  }
  // Contact surface of the sphere is l_virt + r below the hips.
  EXPECT_NEAR(0.4 - feet[0][2] + sim.config().contact.foot_radius_m, 0.30125 + 0.02, 1e-4);
}

TEST(SimModel, SignConventionsPitchAndThigh) {
  Simulator sim(defaultConfig());
  // Positive pitch = nose down: front hips lower than hind hips.
  const auto hips = sim.hipPositions({0.0, 0.4, 0.2, 0, 0, 0});
  EXPECT_NEAR(hips[kFR][2], 0.4 - 0.1881 * std::sin(0.2), 1e-9);
  EXPECT_NEAR(hips[kRR][2], 0.4 + 0.1881 * std::sin(0.2), 1e-9);
  // Positive thigh angle swings the foot backward (-x).
  JointArray q = restPosture();
  q[jointIndex(kFL, kThigh)] += 0.3;
  const auto feet0 = sim.footPositions({0, 0.4, 0, 0, 0, 0}, restPosture());
  const auto feet1 = sim.footPositions({0, 0.4, 0, 0, 0, 0}, q);
  EXPECT_LT(feet1[kFL][0], feet0[kFL][0] - 0.05);
  // Positive hip angle = rotation about +x: a left foot swings outward (+y).
  q = restPosture();
  q[jointIndex(kFL, kHip)] = 0.2;
  const auto feet2 = sim.footPositions({0, 0.4, 0, 0, 0, 0}, q);
  const double l = 0.213 * std::sqrt(2.0);
  EXPECT_NEAR(feet2[kFL][1], 0.04675 + 0.08 * std::cos(0.2) + l * std::sin(0.2), 1e-9);
  EXPECT_NEAR(feet2[kFL][2], 0.4 + 0.08 * std::sin(0.2) - l * std::cos(0.2), 1e-9);
}

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

void expectConfigError(const std::string& yaml, const std::string& key) {
  try {
    simConfigFromYaml(yaml);
    ADD_FAILURE() << "no error for " << key;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}

std::string defaultYaml() {
  std::ifstream f(PRONK_SIM_SOURCE_DIR "/config/default.yaml");
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

TEST(SimConfig, DefaultFilesLoad) {
  for (const char* f : {"default.yaml", "ego_real.yaml", "rough.yaml", "stiff.yaml", "precise.yaml",
                        "fast.yaml", "cvode.yaml"}) {
    EXPECT_NO_THROW(loadSimConfig(std::string(PRONK_SIM_SOURCE_DIR "/config/") + f)) << f;
  }
  const SimConfig real = loadSimConfig(PRONK_SIM_SOURCE_DIR "/config/ego_real.yaml");
  EXPECT_EQ(real.joints.spring_k_Nm_per_rad[jointIndex(kFL, kThigh)], 16.0);
  EXPECT_EQ(real.joints.spring_k_Nm_per_rad[jointIndex(kFL, kCalf)], 6.0);
  EXPECT_EQ(real.kp_default[0], 60.0);
  const SimConfig stiff = loadSimConfig(PRONK_SIM_SOURCE_DIR "/config/stiff.yaml");
  for (double k : stiff.joints.spring_k_Nm_per_rad) EXPECT_EQ(k, 0.0);
}

TEST(SimConfig, BadValuesNameTheKey) {
  const std::string y = defaultYaml();
  expectConfigError(std::regex_replace(y, std::regex("friction_mu: 0.8"), "friction_mu: -1"),
                    "contact.friction_mu");
  expectConfigError(std::regex_replace(y, std::regex("type: flat"), "type: lava"), "terrain.type");
  expectConfigError(
      std::regex_replace(y, std::regex("rtol: 1.0e-5"), "rtol: 1.0e-5\n  bogus_key: 3"),
      "integrator.bogus_key");
  expectConfigError(std::regex_replace(y, std::regex("contact:"), "contactz:"), "contact");
  expectConfigError(std::regex_replace(y, std::regex("amplitude_m: 0.02"), "amplitude_m: 5"),
                    "terrain.amplitude_m");
  expectConfigError(std::regex_replace(y, std::regex("torque_limit_Nm: \\[23.7, 23.7, 35.55\\]"),
                                       "torque_limit_Nm: [23.7, 35.55]"),
                    "joints.torque_limit_Nm");
  expectConfigError(
      std::regex_replace(y, std::regex("fixed_step_scheme: ros34pw2"), "fixed_step_scheme: rk4"),
      "integrator.fixed_step_scheme");
  EXPECT_EQ(simConfigFromYaml(y).integrator.scheme, IntegratorConfig::Scheme::kRos34pw2);
  const SimConfig fast = loadSimConfig(PRONK_SIM_SOURCE_DIR "/config/fast.yaml");
  EXPECT_EQ(fast.integrator.scheme, IntegratorConfig::Scheme::kRos34pw2);
  EXPECT_GT(fast.integrator.stance_step_s, simConfigFromYaml(y).integrator.stance_step_s);
}

TEST(SimConfig, BadModelNamesTheProblem) {
  SimConfig c = defaultConfig();
  c.model_file = "/nonexistent/robot.urdf";
  try {
    Simulator sim(c);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("model_file"), std::string::npos);
  }
  std::ifstream f(defaultModelFile());
  std::string urdf((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  c.model_file = writeTemp("renamed.urdf",
                           std::regex_replace(urdf, std::regex("RL_calf_joint"), "RL_knee_joint"));
  try {
    Simulator sim(c);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("RL_calf_joint"), std::string::npos) << e.what();
  }
  c.model_file = writeTemp("garbage.urdf", "<robot name='x'><link></robot>");
  EXPECT_THROW(Simulator sim(c), ConfigError);
}

TEST(SimTerrain, RoughIsSeededBoundedAndSmooth) {
  SimConfig c = defaultConfig();
  c.terrain.type = TerrainConfig::Type::kRough;
  c.terrain.amplitude_m = 0.03;
  c.terrain.scale_m = 0.25;
  Simulator a(c), b(c);
  c.terrain.seed = 7;
  Simulator other(c);
  double max_abs = 0.0, diff = 0.0;
  for (double x = 0.5; x < 5.0; x += 0.037) {
    for (double y = -0.5; y < 0.5; y += 0.041) {
      const double h = a.terrainHeight(x, y);
      EXPECT_EQ(h, b.terrainHeight(x, y));
      max_abs = std::max(max_abs, std::abs(h));
      diff = std::max(diff, std::abs(h - other.terrainHeight(x, y)));
    }
  }
  EXPECT_GT(max_abs, 0.01);
  EXPECT_LE(max_abs, 0.03 * 1.25);  // Catmull-Rom overshoot is bounded
  EXPECT_GT(diff, 0.005);
  EXPECT_EQ(a.terrainHeight(-0.5, 0.0), 0.0);  // level start area
  // Continuity across grid lines.
  EXPECT_NEAR(a.terrainHeight(1.0 - 1e-9, 0.1), a.terrainHeight(1.0 + 1e-9, 0.1), 1e-8);
  Simulator flat(defaultConfig());
  EXPECT_EQ(flat.terrainHeight(1.3, 0.2), 0.0);
}

}  // namespace
}  // namespace pronk::sim

namespace pronk::sim {
namespace {

TEST(SimConfigArchive, ShippedFilesRoundTripAndOverride) {
  for (const char* f : {"default.yaml", "ego_real.yaml", "rough.yaml", "stiff.yaml", "precise.yaml",
                        "fast.yaml", "cvode.yaml"}) {
    const SimConfig c = loadSimConfig(std::string(PRONK_SIM_SOURCE_DIR "/config/") + f);
    const std::string text = simConfigYaml(c);
    const SimConfig back = simConfigFromYaml(text);
    EXPECT_EQ(simConfigYaml(back), text) << f;
    EXPECT_EQ(back.joints.spring_k_Nm_per_rad, c.joints.spring_k_Nm_per_rad) << f;
    EXPECT_EQ(back.integrator.scheme, c.integrator.scheme) << f;
    EXPECT_EQ(back.terrain.seed, c.terrain.seed) << f;
  }
  const SimConfig o = loadSimConfig(PRONK_SIM_SOURCE_DIR "/config/default.yaml",
                                    {"terrain.type=rough", "contact.friction_mu=0.5"});
  EXPECT_EQ(o.terrain.type, TerrainConfig::Type::kRough);
  EXPECT_EQ(o.contact.friction_mu, 0.5);
  try {
    loadSimConfig(PRONK_SIM_SOURCE_DIR "/config/default.yaml", {"contact.friction_mu=-1"});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(
        std::string(e.what()).find("contact.friction_mu: expected a number in [0, 5], got -1"),
        std::string::npos)
        << e.what();
  }
}

TEST(SimConfigArchive, CodeBuiltConfigsAreCheckedAgainstTheSameRanges) {
  SimConfig c;
  c.contact.friction_mu = 7;
  try {
    validateSimConfig(c);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("contact.friction_mu: expected a number in [0, 5], got 7"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace pronk::sim
