// Episode API boundary checks and the pronk-sim CLI.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>

#include <nlohmann/json.hpp>

#include "test_util.hpp"

namespace pronk::sim {
namespace {
using testing::defaultConfig;

TEST(SimApi, InvalidRequestsNameTheField) {
  Simulator sim(defaultConfig());
  EpisodeRequest r;
  r.duration_s = 0.1;
  r.kp[3] = std::numeric_limits<double>::quiet_NaN();
  EpisodeResult res = sim.run(r);
  EXPECT_EQ(res.status, Status::kInvalidRequest);
  EXPECT_NE(res.reason.find("kp"), std::string::npos);
  r = EpisodeRequest{};
  r.duration_s = -1;
  EXPECT_NE(sim.run(r).reason.find("duration_s"), std::string::npos);
  r = EpisodeRequest{};
  r.duration_s = 0.1;
  r.continue_from = {1.0, 2.0};
  EXPECT_NE(sim.run(r).reason.find("continue_from"), std::string::npos);
  r = EpisodeRequest{};
  r.duration_s = 0.1;
  r.output_times_s = {0.05, 0.02};
  EXPECT_NE(sim.run(r).reason.find("output_times_s"), std::string::npos);
  r = EpisodeRequest{};
  r.duration_s = 0.1;
  r.feedforward.means_s = {0.1};
  EXPECT_NE(sim.run(r).reason.find("feedforward.weights"), std::string::npos);
}

// Flight posture (EpisodeRequest::flight_q_ref): a leg off the ground tracks flight_q_ref, a leg
// on the ground q_ref. Dropped from 0.45 m on ego_real (Kp 60, thigh spring 16 N m/rad): in the
// fall the thighs settle where PD and spring balance, (60 x 0.55 + 16 x 0.785) / 76 rad (foot
// forward of the rest 0.785); after touchdown the rest-posture PD acts again. A wrong sign, a
// switch that never happens or one that stays on in stance fails.
TEST(SimApi, FlightReferenceActsOnLegsOffTheGroundOnly) {
  Simulator sim(loadSimConfig(PRONK_SIM_SOURCE_DIR "/config/ego_real.yaml"));
  auto drop = [&](bool flight) {
    EpisodeRequest r;
    r.initial = {0.0, 0.45, 0.0, 0.0, 0.0, 0.0};
    r.kp = sim.config().kp_default;
    r.kd = sim.config().kd_default;
    r.use_flight_q_ref = flight;
    r.flight_q_ref = r.q_ref;
    for (int leg = 0; leg < kNumLegs; ++leg) r.flight_q_ref[jointIndex(leg, kThigh)] = 0.55;
    r.duration_s = 1.5;
    r.sample_rate_hz = 500.0;
    return sim.run(r);
  };
  const EpisodeResult off = drop(false), on = drop(true);
  ASSERT_EQ(off.status, Status::kOk) << off.reason;
  ASSERT_EQ(on.status, Status::kOk) << on.reason;
  ASSERT_FALSE(on.touchdown_times_s.empty());
  const double t_td = on.touchdown_times_s.front();
  ASSERT_GT(t_td, 0.1);
  auto at = [](const EpisodeResult& r, double t) {
    for (const auto& s : r.trajectory)
      if (s.t_s >= t) return s;
    return r.trajectory.back();
  };
  const TrajectorySample a_on = at(on, t_td - 0.01), a_off = at(off, t_td - 0.01);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const int th = jointIndex(leg, kThigh);
    const double kp = sim.config().kp_default[th], k = sim.config().joints.spring_k_Nm_per_rad[th];
    const double rest = sim.config().joints.spring_rest_rad[th];
    EXPECT_NEAR(a_on.q[th], (kp * 0.55 + k * rest) / (kp + k), 0.01) << "leg " << leg;
    EXPECT_NEAR(a_off.q[th], kRestThighRad, 0.03) << "leg " << leg << " in flight, option off";
    for (bool c : a_on.contact) EXPECT_FALSE(c);
    // Standing at the end: every foot on the ground, the rest-posture PD again.
    const TrajectorySample& e_on = on.trajectory.back();
    const TrajectorySample& e_off = off.trajectory.back();
    EXPECT_TRUE(e_on.contact[leg]);
    // The feet landed further forward, so the stance differs a little from the option-off
    // run (measured 0.78 vs 0.73 rad), but it is the rest-posture PD's, not the flight angle's.
    EXPECT_NEAR(e_on.q[th], e_off.q[th], 0.1) << "leg " << leg << " standing";
    EXPECT_GT(e_on.q[th], 0.7) << "leg " << leg << " standing";
  }
  EpisodeRequest bad;
  bad.duration_s = 0.1;
  bad.flight_q_ref[4] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(sim.run(bad).reason.find("flight_q_ref"), std::string::npos);
}

TEST(SimApi, StreamingRejectsNanAndClampsOutOfRange) {
  Simulator sim(defaultConfig());
  sim.reset({0.0, 0.321, 0.0, 0.0, 0.0, 0.0});
  JointCommand cmd;
  cmd.q_ref = testing::restPosture();
  cmd.kp.fill(60.0);
  cmd.kd.fill(1.0);
  for (int k = 0; k < 20; ++k) ASSERT_TRUE(sim.step(0.002, cmd));
  EXPECT_EQ(sim.clampedCommandCount(), 0);
  JointCommand bad = cmd;
  bad.tau_ff[4] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(sim.step(0.002, bad), std::invalid_argument);
  JointCommand big = cmd;
  big.tau_ff[2] = 1e6;  // far over the 35.55 Nm calf limit
  big.q_ref[1] = 10.0;  // outside the thigh range
  ASSERT_TRUE(sim.step(0.002, big));
  EXPECT_EQ(sim.clampedCommandCount(), 1);
  const JointStateOut st = sim.currentState();
  EXPECT_NEAR(st.t_s, 0.042, 1e-12);
  EXPECT_LE(std::abs(st.tau_motor[2]), 35.55 + 1e-12);
  EXPECT_EQ(static_cast<int>(sim.fullState().size()), sim.numStates());
}

// setFeedforward(profile, start_s): a start in the past enters the profile part way, exactly as
// the same profile with its first samples dropped (no resampling); a start now does not.
TEST(SimApi, FeedforwardStartInThePastEntersTheProfilePartWay) {
  FeedforwardProfile p;
  p.nominal_dt_s = 0.01;
  for (int k = 0; k < 20; ++k) {
    const double u = k < 10 ? 0.0 : 3.0;
    p.nominal_Nm.push_back({u, u, u, u});
  }
  FeedforwardProfile tail = p;
  tail.nominal_Nm.erase(tail.nominal_Nm.begin(), tail.nominal_Nm.begin() + 10);
  JointCommand cmd;
  cmd.q_ref = testing::restPosture();
  cmd.kp.fill(20.0);
  cmd.kd.fill(0.5);
  Simulator a(defaultConfig()), b(defaultConfig()), c(defaultConfig());
  for (Simulator* s : {&a, &b, &c}) s->reset({0.0, 0.321, 0.0, 0.0, 0.0, 0.0});
  a.setFeedforward(p, -0.1);  // started 0.1 s ago: in its 3 N m part now
  b.setFeedforward(tail);
  c.setFeedforward(p);  // starts now: zero torque for 0.1 s
  for (int k = 0; k < 25; ++k)
    for (Simulator* s : {&a, &b, &c}) ASSERT_TRUE(s->step(0.002, cmd));
  const JointStateOut sa = a.currentState(), sb = b.currentState(), sc = c.currentState();
  const int calf = jointIndex(kFR, kCalf);
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_NEAR(sa.q[j], sb.q[j], 1e-9) << j;
    EXPECT_NEAR(sa.tau_motor[j], sb.tau_motor[j], 1e-7) << j;
  }
  // The profile's torque acts on a (and b) but not yet on c: a different calf torque.
  EXPECT_GT(std::abs(sa.tau_motor[calf] - sc.tau_motor[calf]), 0.5);
  EXPECT_THROW(a.setFeedforward(p, std::nan("")), std::invalid_argument);
}

TEST(SimApi, MeanAbsoluteErrorIsThesisEq29) {
  std::vector<SagittalState> a(2), b(2);
  b[0][1] = 0.6;
  b[1][5] = -1.2;
  EXPECT_NEAR(meanAbsoluteError(a, b), 1.8 / 12.0, 1e-15);
  EXPECT_THROW(meanAbsoluteError(a, {}), std::invalid_argument);
}

int runCli(const std::string& args, const std::string& log) {
  const std::string cmd = std::string(PRONK_SIM_CLI) + " " + args + " > " + log + " 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string readAll(const std::string& path) {
  std::ifstream f(path);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

TEST(SimCli, StandAndPlanWriteOutputs) {
  // Per process: other checkouts on the same machine run this test into the same /tmp.
  const std::string dir = ::testing::TempDir() + "/pronk_sim_cli_" + std::to_string(::getpid());
  std::filesystem::remove_all(dir);
  ASSERT_EQ(runCli("--stand --duration 0.3 --no-plot --out " + dir + "/stand", dir + ".log1"), 0)
      << readAll(dir + ".log1");
  EXPECT_TRUE(std::filesystem::exists(dir + "/stand/trajectory.csv"));
  const std::string plan_file =
      ::testing::TempDir() + "/synthetic_plan_" + std::to_string(::getpid()) + ".json";
  writePlanFile(syntheticPronkPlan(), plan_file);
  ASSERT_EQ(runCli("--plan " + plan_file + " --duration 0.4 --out " + dir + "/plan", dir + ".log2"),
            0)
      << readAll(dir + ".log2");
  const auto summary = nlohmann::json::parse(readAll(dir + "/plan/summary.json"));
  EXPECT_EQ(summary["status"], "ok");
  // The CLI's figures are those of the same episode run in-process (results are bit-identical
  // for identical config and request), not merely positive.
  const Plan plan = readPlanFile(plan_file);
  const std::vector<int> nodes = summary["output_nodes"].get<std::vector<int>>();
  ASSERT_FALSE(nodes.empty());
  Simulator sim(defaultConfig());
  EpisodeRequest req = Simulator::requestFromPlan(plan, nodes, 0.4);
  req.kp = sim.config().kp_default;
  req.kd = sim.config().kd_default;
  const EpisodeResult res = sim.run(req);
  ASSERT_EQ(res.status, Status::kOk) << res.reason;
  std::vector<SagittalState> ref;
  for (int n : nodes) ref.push_back(plan.x[static_cast<std::size_t>(n)]);
  const double mae = meanAbsoluteError(ref, res.outputs);
  EXPECT_GT(mae, 0.0);
  EXPECT_NEAR(summary["mae"].get<double>(), mae, 1e-12 * mae);
  EXPECT_GT(res.cot, 0.0);
  EXPECT_NEAR(summary["cot"].get<double>(), res.cot, 1e-12 * res.cot);
  EXPECT_NEAR(summary["distance_m"].get<double>(), res.distance_m, 1e-12);
  EXPECT_NEAR(summary["energy_J"].get<double>(), res.energy_J, 1e-12 * res.energy_J);
  // outputs.csv: a header and one row per output node; the stand trajectory covers 0.3 s.
  int rows = -1;
  {
    std::ifstream f(dir + "/plan/outputs.csv");
    for (std::string l; std::getline(f, l);) ++rows;
  }
  EXPECT_EQ(rows, static_cast<int>(nodes.size()));
  std::string last_row;
  {
    std::ifstream f(dir + "/stand/trajectory.csv");
    for (std::string l; std::getline(f, l);)
      if (!l.empty()) last_row = l;
  }
  EXPECT_NEAR(std::stod(last_row.substr(0, last_row.find(','))), 0.3, 1e-9) << last_row;
  EXPECT_GT(std::filesystem::file_size(dir + "/plan/sim.png"), 1000u);
  std::filesystem::remove_all(dir);
  std::filesystem::remove(plan_file);
  for (const char* l : {".log1", ".log2"}) std::filesystem::remove(dir + l);
}

TEST(SimCli, BadInputExitsTwoNamingTheField) {
  const std::string log = ::testing::TempDir() + "/pronk_sim_bad.log";
  EXPECT_EQ(runCli("--stand --duration -3 --out /tmp/x", log), 2);
  EXPECT_NE(readAll(log).find("--duration"), std::string::npos);
  const std::string cfg = ::testing::TempDir() + "/bad_sim.yaml";
  std::string y = readAll(PRONK_SIM_SOURCE_DIR "/config/default.yaml");
  y.replace(y.find("friction_mu: 0.8"), 16, "friction_mu: 9.0");
  std::ofstream(cfg) << y;
  EXPECT_EQ(runCli("--config " + cfg + " --stand --duration 0.1 --out /tmp/x", log), 2);
  EXPECT_NE(readAll(log).find("contact.friction_mu"), std::string::npos) << readAll(log);
  EXPECT_EQ(runCli("--plan /nonexistent.json --duration 0.1 --out /tmp/x", log), 2);
  EXPECT_EQ(runCli("--stand --bogus --duration 0.1 --out /tmp/x", log), 2);
}

}  // namespace
}  // namespace pronk::sim
