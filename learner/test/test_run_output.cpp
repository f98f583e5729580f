// The learners' shared output writers (run_output.hpp): the columns and summary keys both
// pronk-learn and pronk-learner write, and the rows they put under them.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "pronk/learner/run_output.hpp"

namespace pronk::learner {
namespace {

std::vector<std::string> lines(const std::string& path) {
  std::ifstream f(path);
  std::vector<std::string> out;
  for (std::string l; std::getline(f, l);) out.push_back(l);
  return out;
}

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("pronk_run_output_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

IterationRecord record() {
  IterationRecord r;
  r.iteration = 3;
  r.mae = 0.25;
  r.cot = 1.5;
  r.wall_s = 2.0;
  r.weighted_mae = 0.125;
  r.clamped = 4;
  r.plant_status = "fell: pitch 1.2, limit 1.0";
  r.distance_m = 0.75;
  r.stride_time_s = 0.5;
  r.end_state = {1.0, 0.31, 0.0, 1.2, 0.0, 0.0};
  r.ff_peak_Nm = {10.0, 20.0, 30.0, 40.0};
  r.ff_projected = 2;
  r.energy_audit = {{"dissipated_J", 7.5}};
  return r;
}

TEST(LearningCsv, EpisodicColumnsWithAndWithoutTheEnergyAudit) {
  const std::string path = tempPath("learning.csv");
  {
    LearningCsv csv(path, false);
    csv.write(record());
  }
  auto l = lines(path);
  ASSERT_EQ(l.size(), 2u);
  EXPECT_EQ(l[0], "iteration,mae,cot,wall_s,weighted_mae,clamped,plant_status");
  EXPECT_EQ(l[1], "3,0.25,1.5,2,0.125,4,fell: pitch 1.2, limit 1.0");
  {
    LearningCsv csv(path, true);
    csv.write(record());
  }
  l = lines(path);
  ASSERT_EQ(l.size(), 2u);
  EXPECT_EQ(l[0],
            "iteration,mae,cot,wall_s,weighted_mae,clamped,plant_status,motor_abs_stance_J,"
            "motor_abs_flight_J,motor_neg_stance_J,dissipated_J,damping_flight_J,"
            "balance_residual_J");
  // Only the audit entry the plant reported has a value, in its own column.
  EXPECT_EQ(l[1], "3,0.25,1.5,2,0.125,4,fell: pitch 1.2, limit 1.0,,,,7.5,,");
  std::remove(path.c_str());
}

TEST(StridesCsv, SharedColumnsThenEachLearnersOwn) {
  const std::string path = tempPath("strides.csv");
  {
    StridesCsv csv(path, {false, {"ended_at_apex", "t_start_s"}});
    csv.write(record(), {1.0, 0.5});
    EXPECT_THROW(csv.write(record(), {1.0}), std::invalid_argument);
  }
  auto l = lines(path);
  ASSERT_EQ(l.size(), 2u);
  EXPECT_EQ(l[0],
            "iteration,mae,weighted_mae,distance_m,stride_time_s,cot,wall_s,z_end_m,xd_end_mps,"
            "plant_status,ended_at_apex,t_start_s");
  EXPECT_EQ(l[1], "3,0.25,0.125,0.75,0.5,1.5,2,0.31,1.2,fell: pitch 1.2, limit 1.0,1,0.5");
  {
    StridesCsv csv(path, {true, {}});
    csv.write(record());
  }
  l = lines(path);
  ASSERT_EQ(l.size(), 2u);
  EXPECT_EQ(l[0].rfind("iteration,mae,weighted_mae,distance_m,stride_time_s,cot,wall_s,z_end_m,"
                       "xd_end_mps,ff_peak_",
                       0),
            0u)
      << l[0];
  EXPECT_NE(l[0].find(",ff_projected,motor_abs_stance_J,"), std::string::npos) << l[0];
  EXPECT_EQ(l[0].substr(l[0].size() - 32), ",balance_residual_J,plant_status") << l[0];
  EXPECT_NE(l[1].find(",10,20,30,40,2,,,,7.5,,,fell: pitch"), std::string::npos) << l[1];
  std::remove(path.c_str());
}

TEST(ComPathCsv, TerrainColumnIsZeroWithoutATerrain) {
  const std::string path = tempPath("com_path.csv");
  const std::vector<double> t{0.0, 0.5};
  const std::vector<SagittalState> x{{0.0, 0.3, 0.0, 1.0, 0.0, 0.0},
                                     {0.5, 0.3, 0.0, 1.0, 0.0, 0.0}};
  writeComPathCsv(path, t, x);
  auto l = lines(path);
  ASSERT_EQ(l.size(), 3u);
  EXPECT_EQ(l[0], "t_s,x_m,z_m,pitch_rad,xd_mps,zd_mps,pitch_rate_radps,terrain_z_m");
  EXPECT_EQ(l[2], "0.5,0.5,0.3,0,1,0,0,0");
  writeComPathCsv(path, t, x, [](double x_m) { return 0.1 * x_m; });
  l = lines(path);
  EXPECT_EQ(l[2], "0.5,0.5,0.3,0,1,0,0,0.05");
  std::remove(path.c_str());
}

TEST(RunSummary, SharedKeysComeFromTheOutcome) {
  EpisodicOutcome out;
  out.history.resize(5);
  out.best_mae = 0.01;
  out.reused_episodes = 2;
  EpisodicSummary s;
  s.plan_case = "elastic";
  s.status = "completed";
  s.last_iteration_mae = 0.02;
  s.convergence.spectral_radius = 0.9;
  s.phases = {PhaseStats{"H identification"}};
  s.phases[0].episodes = 19;
  const nlohmann::json j = episodicSummaryJson(out, s);
  EXPECT_EQ(j["mode"], "episodic");
  EXPECT_EQ(j["iterations_run"], 5);
  EXPECT_EQ(j["best_mae"], 0.01);
  EXPECT_EQ(j["reused_episodes"], 2);
  EXPECT_EQ(j["spectral_radius"], 0.9);
  ASSERT_EQ(j["phases"].size(), 1u);
  EXPECT_EQ(j["phases"][0]["episodes"], 19);
  // The energy audit (issue 13) is written by this shared writer for both learners: empty
  // objects where the plant has none, name -> value where it has one.
  EXPECT_TRUE(j.at("final_energy_audit").is_object());
  EXPECT_TRUE(j.at("final_energy_audit").empty());
  EXPECT_TRUE(j.at("open_loop_energy_audit").empty());
  out.final_run.energy_audit = {{"motor_abs_J", 12.5}, {"damping_J", -3.0}};
  s.open_loop_energy_audit = {{"motor_abs_J", 20.0}};
  const nlohmann::json a = episodicSummaryJson(out, s);
  EXPECT_EQ(a["final_energy_audit"]["motor_abs_J"], 12.5);
  EXPECT_EQ(a["final_energy_audit"]["damping_J"], -3.0);
  EXPECT_EQ(a["open_loop_energy_audit"]["motor_abs_J"], 20.0);

  ContinuousOutcome c;
  c.history.resize(3);
  c.history[0].mae = 0.4;
  c.history[1].mae = 0.3;
  c.history[2].plant_ok = false;  // the fall: final_mae is the last stride with a result
  c.distance_m = 2.5;
  ContinuousSummary cs;
  cs.status = "plant_failed";
  cs.falls = 1;
  const nlohmann::json k = continuousSummaryJson(c, cs);
  EXPECT_EQ(k["mode"], "continuous");
  EXPECT_EQ(k["strides"], 3);
  EXPECT_EQ(k["final_mae"], 0.3);
  EXPECT_EQ(k["falls"], 1);
  EXPECT_EQ(k["distance_m"], 2.5);
}

}  // namespace
}  // namespace pronk::learner
