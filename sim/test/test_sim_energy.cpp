// Energy audit (issue 13, docs/energy.md): the per-term split of the plant's work closes the
// mechanical energy balance, agrees with the integrator's own quadratures and with Simbody's
// energy, and each term has the physical sign.
#include <gtest/gtest.h>

#include <cmath>

#include "pronk/common/plan.hpp"
#include "pronk/sim/episode.hpp"
#include "test_util.hpp"

using namespace pronk;
using namespace pronk::sim;
using namespace pronk::sim::testing;

namespace {

JointArray jointOffsets() {
  JointArray dq{};
  for (int i = 0; i < kNumJoints; ++i) dq[i] = 0.05 * ((i % 3) - 1) + 0.02 * (i % 4);
  return dq;
}
JointArray jointRates() {
  JointArray qd{};
  for (int i = 0; i < kNumJoints; ++i) qd[i] = 1.5 * std::sin(1.0 + i);
  return qd;
}

Plan elasticPlan() {
  return readPlanFile(PRONK_SIM_SOURCE_DIR "/../planner/examples/elastic_plan.json");
}

EpisodeResult openLoop(const SimConfig& cfg, const Plan& plan) {
  Simulator sim(cfg);
  EpisodeRequest req = Simulator::requestFromPlan(plan, {75, 100, 150}, plan.strideTime());
  req.kp = cfg.kp_default;
  req.kd = cfg.kd_default;
  return sim.run(req);
}

/// |residual| of the balance after flipping the sign of one work term.
double residualWithFlippedTerm(const EnergyAudit& a, double term) {
  return std::abs(a.residual() + 2.0 * term);
}

}  // namespace

TEST(SimEnergyAudit, SplitSumsToTheIntegratorQuadratures) {
  const EpisodeResult r = openLoop(defaultConfig(), elasticPlan());
  ASSERT_EQ(r.status, Status::kOk) << r.reason;
  const EnergyAudit& a = r.energy_audit;
  ASSERT_TRUE(a.available);
  EXPECT_NEAR(a.motorAbs(), r.energy_J, 1e-9 * r.energy_J);
  EXPECT_NEAR(a.motorNet(), r.motor_work_J, 1e-9 * r.energy_J);
  // passive_work_J = losses + contact elastic work (it is not in Simbody's energy).
  EXPECT_NEAR(a.dissipated() + a.contact_elastic_J, r.passive_work_J, 1e-9 * r.energy_J);
  EXPECT_NEAR(a.stance_time_s + a.flight_time_s, r.t_end_s, 1e-9);
  EXPECT_GT(a.stance_time_s, 0.1);
  EXPECT_GT(a.flight_time_s, 0.1);
  double ff_plus_pd = 0.0;
  for (int i = 0; i < kNumJoints; ++i) ff_plus_pd += a.feedforward_J[i] + a.pd_J[i];
  EXPECT_NEAR(ff_plus_pd, r.motor_work_J, 1e-9 * r.energy_J);
}

TEST(SimEnergyAudit, ElasticOpenLoopStrideBalanceCloses) {
  // The residual is the integrator's numerical dissipation (docs/sim.md: it damps the
  // leg-spring oscillation in flight): within 2 % of the energy turnover at the default steps,
  // within 2 % of the motor energy on precise.yaml (ROS2, fine steps), and shrinking when the
  // default scheme's steps are divided by 4.
  const Plan plan = elasticPlan();
  const EpisodeResult r = openLoop(defaultConfig(), plan);
  ASSERT_EQ(r.status, Status::kOk) << r.reason;
  const EnergyAudit& a = r.energy_audit;
  EXPECT_LT(std::abs(a.residual()), 0.02 * a.turnover())
      << "residual " << a.residual() << " J, turnover " << a.turnover() << " J";
  const EpisodeResult rp =
      openLoop(loadSimConfig(PRONK_SIM_SOURCE_DIR "/config/precise.yaml"), plan);
  ASSERT_EQ(rp.status, Status::kOk) << rp.reason;
  const EnergyAudit& ap = rp.energy_audit;
  EXPECT_LT(std::abs(ap.residual()), 0.02 * ap.motorAbs())
      << "residual " << ap.residual() << " J, motor " << ap.motorAbs() << " J";
  SimConfig fine = defaultConfig();
  fine.integrator.fixed_step_s /= 4.0;
  fine.integrator.stance_step_s /= 4.0;
  const EpisodeResult rf = openLoop(fine, plan);
  ASSERT_EQ(rf.status, Status::kOk) << rf.reason;
  EXPECT_LT(std::abs(rf.energy_audit.residual()), 0.5 * std::abs(a.residual()))
      << "converges with the step: " << rf.energy_audit.residual() << " J vs " << a.residual();
  // A wrong sign on any large term breaks the balance far beyond the tolerance.
  for (double term : {ap.damping_J, ap.contact_damping_J, ap.contact_friction_J, ap.motorNet()})
    EXPECT_GT(residualWithFlippedTerm(ap, term), 0.02 * ap.motorAbs()) << "term " << term;
}

TEST(SimEnergyAudit, TermsHaveThePhysicalSign) {
  const EpisodeResult r =
      openLoop(loadSimConfig(PRONK_SIM_SOURCE_DIR "/config/precise.yaml"), elasticPlan());
  ASSERT_EQ(r.status, Status::kOk) << r.reason;
  const EnergyAudit& a = r.energy_audit;
  EXPECT_LT(a.damping_J, 0.0);
  EXPECT_LT(a.contact_damping_J, 0.0);
  EXPECT_LT(a.contact_friction_J, 0.0);
  EXPECT_LE(a.stop_dissipation_J, 1e-12);
  // Spring work = -(change of spring energy): the spring gives back what it stored.
  double w_spring = 0.0;
  for (double w : a.spring_J) w_spring += w;
  EXPECT_NEAR(w_spring, -(a.spring_pe_end_J - a.spring_pe_start_J),
              0.01 * (a.spring_stored_J + 0.1));
  EXPECT_NEAR(a.spring_returned_J - a.spring_stored_J, w_spring, 1e-9 * a.spring_stored_J);
  // Contact elastic work = -(change of contact elastic energy).
  EXPECT_NEAR(a.contact_elastic_J, -(a.contact_pe_end_J - a.contact_pe_start_J),
              0.02 * std::abs(a.contact_damping_J) + 1e-3);
  for (int i = 0; i < kNumJoints; ++i) {
    EXPECT_GE(a.motor_pos_stance_J[i], 0.0);
    EXPECT_LE(a.motor_neg_stance_J[i], 0.0);
    EXPECT_GE(a.motor_pos_flight_J[i], 0.0);
    EXPECT_LE(a.motor_neg_flight_J[i], 0.0);
  }
  // The legs swing in flight after take-off: their own kinetic energy is not zero.
  EXPECT_GT(a.leg_ke_peak_flight_J, 0.0);
}

TEST(SimEnergyAudit, EnergyEqualsSimbodysAndContinues) {
  // The audit's energy of a state (recursive dynamics) equals Simbody's calcEnergy (kinetic
  // + gravity + springs + stops) plus the contact elastic energy, at the end of a stride,
  // and a continued episode starts where the previous ended.
  const SimConfig cfg = defaultConfig();
  Simulator sim(cfg);
  const Plan plan = elasticPlan();
  EpisodeRequest req = Simulator::requestFromPlan(plan, {}, 0.2);
  req.kp = cfg.kp_default;
  req.kd = cfg.kd_default;
  const EpisodeResult r = sim.run(req);
  ASSERT_EQ(r.status, Status::kOk) << r.reason;
  const EnergyAudit& a = r.energy_audit;
  EXPECT_GT(a.contact_pe_end_J, 0.0) << "t = 0.2 s is in stance";
  const double e_simbody = sim.mechanicalEnergy(r.final_full_state);
  EXPECT_NEAR(a.energy_end_J - a.contact_pe_end_J, e_simbody, 1e-9 * std::abs(e_simbody));
  EpisodeRequest next;
  next.continue_from = r.final_full_state;
  next.duration_s = 0.05;
  next.kp = cfg.kp_default;
  next.kd = cfg.kd_default;
  const EpisodeResult r2 = sim.run(next);
  ASSERT_EQ(r2.status, Status::kOk) << r2.reason;
  EXPECT_NEAR(r2.energy_audit.energy_start_J, a.energy_end_J, 1e-9 * std::abs(a.energy_end_J));
  EnergyAudit both = a;
  appendEnergyAudit(both, r2.energy_audit);
  EXPECT_NEAR(both.motorAbs(), r.energy_J + r2.energy_J, 1e-9 * r.energy_J);
  EXPECT_NEAR(both.residual(), a.residual() + r2.energy_audit.residual(), 1e-9 * r.energy_J);
}

TEST(SimEnergyAudit, LosslessFlightHasOnlyConservativeExchange) {
  Simulator sim(losslessConfig());
  EpisodeRequest r;
  r.continue_from = airborneState(sim, 3.0, jointOffsets(), jointRates());
  r.duration_s = 0.1;
  r.sample_rate_hz = 0;
  const EpisodeResult res = sim.run(r);
  ASSERT_EQ(res.status, Status::kOk) << res.reason;
  const EnergyAudit& a = res.energy_audit;
  EXPECT_EQ(a.damping_J, 0.0);
  EXPECT_EQ(a.contact_damping_J + a.contact_friction_J + a.contact_elastic_J, 0.0);
  EXPECT_EQ(a.motorAbs(), 0.0);
  EXPECT_GT(a.spring_stored_J + a.spring_returned_J, 0.1);
  EXPECT_GT(a.leg_ke_peak_flight_J, 0.0);
  EXPECT_LT(std::abs(a.residual()), 0.02 * (a.spring_stored_J + a.spring_returned_J));
}

TEST(SimEnergyAudit, NotAvailableOnTheCvodePath) {
  Simulator sim(loadSimConfig(PRONK_SIM_SOURCE_DIR "/config/cvode.yaml"));
  EpisodeRequest r;
  r.initial = {0.0, 0.4, 0.0, 0.0, 0.0, 0.0};
  r.duration_s = 0.01;
  const EpisodeResult res = sim.run(r);
  EXPECT_FALSE(res.energy_audit.available);
  EXPECT_TRUE(energyAuditTerms(res.energy_audit).empty());
}
