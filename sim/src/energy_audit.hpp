// Internal: the energy audit's accumulator (public result: pronk/sim/energy_audit.hpp).
// Observes the fixed-step integrator: per step, the power terms of the step's two stages
// (ForceReport::split) are integrated with the integrator's own trapezoid, and the
// mechanical energy of the step ends is evaluated from the same recursive dynamics.
#pragma once

#include "fixed_step.hpp"
#include "pronk/sim/energy_audit.hpp"
#include "tree_dynamics.hpp"

namespace pronk::sim::detail {

/// Kinetic + gravity + parallel springs + stops + contact elastic energy at an evaluation.
struct EnergyParts {
  double kinetic = 0.0, gravity = 0.0, spring = 0.0, stop = 0.0, contact = 0.0;
  double total() const { return kinetic + gravity + spring + stop + contact; }
};
EnergyParts mechanicalEnergyParts(const SimConfig& cfg, double mass, const TreeEval& e);
/// 0.5 qd^T (M_jj - M_jb M_bb^-1 M_bj) qd: kinetic energy of the joint motion with the
/// whole-body momentum removed.
double legInternalKineticEnergy(const TreeEval& e);

class EnergyAccumulator final : public StepObserver {
 public:
  EnergyAccumulator(const SimConfig& cfg, double mass) : cfg_(cfg), mass_(mass) {}
  /// Starts an episode at the evaluation e0; [t_td, t_to] = the request's planned stance.
  void begin(const TreeEval& e0, double t_td, double t_to);
  void onStage(const TreeEval& stage, double t0, double t1, double weight) override;
  void onStep(const TreeEval& start, const TreeEval& end) override;
  /// The audit up to the last step end (energy_end from it).
  EnergyAudit result() const { return a_; }

 private:
  void addPoint(const TreeEval& e, double w, double w_window);
  const SimConfig& cfg_;
  double mass_;
  double t_td_ = 0.0, t_to_ = -1.0;
  bool last_stance_ = false, seen_touchdown_ = false;
  double last_flight_ke_ = 0.0;
  EnergyAudit a_;
};

}  // namespace pronk::sim::detail
