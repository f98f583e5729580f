// Shared by energy_table (bench) and test_learner_energy: the three strides of the energy audit
// (docs/energy.md) for one plan: the plan on the planner's model, the plan torques open loop on
// the learner's plant, and a learned feedforward (weights file) on the same plant.
#pragma once

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "pronk/learner/config.hpp"
#include "pronk/learner/filc.hpp"
#include "pronk/learner/sim_plant.hpp"
#include "pronk/planner/energy_audit.hpp"
#include "pronk/sim/episode.hpp"

namespace pronk::learner::energy {

struct Stride {
  sim::EpisodeResult result;
  double mae = std::nan("");
};

/// The learner's plant for a learner config: its sim_config (relative to the source root)
/// with the config's output point.
inline sim::SimConfig learnerPlant(const std::string& source_dir, const learner::FilcConfig& cfg) {
  const std::string rel = cfg.sim_config.empty() ? "sim/config/default.yaml" : cfg.sim_config;
  sim::SimConfig sc = sim::loadSimConfig(rel.front() == '/' ? rel : source_dir + "/" + rel);
  sc.outputs.point = cfg.output_point == "com" ? sim::OutputConfig::Point::kCenterOfMass
                                               : sim::OutputConfig::Point::kTrunkOrigin;
  return sc;
}

/// One episode from the plan's apex with `profile`, samples at the plan grid (1 / h).
inline Stride runStride(const sim::SimConfig& sc, const learner::FilcProblem& problem,
                        const FeedforwardProfile& profile, double sample_rate_hz) {
  sim::Simulator sim(sc);
  sim::EpisodeRequest req;
  req.initial = problem.initialState();
  req.feedforward = profile;
  req.duration_s = problem.duration();
  req.output_times_s = problem.outputTimes();
  req.kp = sc.kp_default;
  req.kd = sc.kd_default;
  req.sample_rate_hz = sample_rate_hz;
  req.stop_on_fall = false;
  Stride s;
  s.result = sim.run(req);
  if (s.result.outputs.size() == problem.outputTimes().size())
    s.mae = learner::meanAbsoluteError(problem.reference() - problem.stack(s.result.outputs));
  return s;
}

/// The planner's energy definition applied to a sim trajectory sampled on the plan grid:
/// sum over the planned stance nodes n of h sum_j |tau_j(t_n) qd_j(t_n)| over the thigh and
/// calf joints (the planner has no hips), tau_j the feedforward's joint torque on interval n
/// (thighs and calves have no PD on these plants). With the 2D -> 3D mapping each joint
/// carries half of its pair's torque at the pair's rate, so for a symmetric gait this is the
/// planner's sum over its 4 sagittal joints.
/// `sub` > 1: the same rule on sub points per interval (weights h / sub; the trajectory must
/// be sampled at sub / h), i.e. the planner's definition with a finer grid.
inline double plannerDefinitionOnSim(const Plan& plan, const FeedforwardProfile& profile,
                                     const sim::EpisodeResult& r, int sub = 1) {
  double e = 0.0;
  for (int n = plan.n_td; n < plan.n_to; ++n) {
    const double h = plan.t[static_cast<std::size_t>(n + 1)] - plan.t[static_cast<std::size_t>(n)];
    const auto tau = sagittalToJointTorques(
        profile.evaluate(plan.t[static_cast<std::size_t>(n)] - plan.t[0] + 1e-3 * h));
    for (int k = 0; k < sub; ++k) {
      const double tn = plan.t[static_cast<std::size_t>(n)] - plan.t[0] + k * h / sub;
      const sim::TrajectorySample* best = nullptr;
      for (const auto& s : r.trajectory)
        if (!best || std::abs(s.t_s - tn) < std::abs(best->t_s - tn)) best = &s;
      if (!best) return std::nan("");
      for (int j = 0; j < kNumJoints; ++j)
        if (j % kJointsPerLeg != kHip) e += h / sub * std::abs(tau[j] * best->qd[j]);
    }
  }
  return e;
}

}  // namespace pronk::learner::energy
