// Internal: deterministic fixed-step integrator of the plant (integrator.method
// fixed_step, the default; docs/sim.md "Integration").
//
// Scheme: ROS2 (Verwer, Spee, Blom, Hundsdorfer 1999), a two-stage linearly implicit
// Rosenbrock-W method of order 2 for ANY approximation A of the Jacobian (so A only
// needs the stiff part), L-stable for the exact one:
//   (I - g h A) k1 = f(t_n, y_n)
//   (I - g h A) k2 = f(t_n + h, y_n + h k1) - 2 k1,   g = 1 + 1/sqrt(2)
//   y_n+1 = y_n + 3/2 h k1 + 1/2 h k2
// A = [[0, N(q)], [M^-1 K, M^-1 D]] on (q, u): D = dQ/du (joint damping, friction, PD,
// stop damping, contact damping and regularised friction), K = dQ/dq (springs, PD, stops,
// contact normal stiffness); the quadratures are explicit. The linear solve reduces to one
// 18 x 18 system (M - g h D - g^2 h^2 K) k_u = ... per stage. Quaternion normalised after
// every step (smooth projection).
//
// Scheme kRos34pw2 (integrator.fixed_step_scheme ros34pw2): ROS34PW2 (Rang & Angermann
// 2005), a four-stage Rosenbrock-W method of order 3 for any A (same W, one factorization
// per step), L-stable and stiffly accurate. Three stage evaluations per step instead of
// one, but the error constant is far smaller (docs/sim.md "Integration").
//
// No error control and no Newton iteration: the step sequence is the uniform grid
// t0 + k h (split only at stop times: ZOH ticks, streaming step ends, the episode end), so
// it never depends on the inputs and the input-output map is as smooth as the force law.
// Outputs between steps: cubic Hermite on (y, f) at both ends (the end evaluation is the
// next step's first stage, so it is free). Foot events: sign changes of the clearances
// between steps, located by linear interpolation (they do not influence the integration).
#pragma once

#include <array>
#include <vector>

#include "tree_dynamics.hpp"

namespace pronk::sim::detail {

/// Sees every stage evaluation of a step with its quadrature weight and every step end (energy
/// audit, energy_audit.cpp): the integrator's extra energy states are y_E += dt sum_i b_i P(stage i),
/// so an observer summing weight * dt * P over the stages reproduces them exactly, whatever the
/// scheme (ROS2: the trapezoid of the step start and the predictor end; ROS34PW2: four stages).
struct StepObserver {
  virtual ~StepObserver() = default;
  /// One stage of the step [t0, t1]: b_i of the scheme (may be negative).
  virtual void onStage(const TreeEval& stage, double t0, double t1, double weight) = 0;
  /// After the step's stages: the new step end (energies, phase bookkeeping).
  virtual void onStep(const TreeEval& start, const TreeEval& end) = 0;
};

class FixedStepper {
 public:
  static constexpr int kN = kTreeNy + 3;
  enum Flag { kSuccess = 0, kRoot = 2, kFailure = -1 };
  enum class Scheme { kRos2, kRos34pw2 };

  explicit FixedStepper(const TreeDynamics& dyn) : dyn_(dyn) { pending_.reserve(16); }

  void init(double t0, const double* y0, double step_s, Scheme scheme = Scheme::kRos2);
  void setStopTime(double t) { tstop_ = t; }
  /// Input discontinuities (ZOH edges of the nominal torques, stance-window edges):
  /// steps end exactly on them; each interval between breakpoints / stops is divided into
  /// equal steps <= the step size. They depend on the timing only, never on torque values.
  void setBreakpoints(std::vector<double> times);
  /// Finer step inside [t_begin, t_end) (the contact phase of a planned stride; both
  /// edges become breakpoints). Timing only: the sequence never depends on the inputs.
  void setFineWindow(double t_begin, double t_end, double step_s);
  /// Re-evaluates the current step end after a change of the controls (ZOH tick, new
  /// streaming command); the next step starts from the new forces.
  void refresh() {
    dyn_.evaluate(cur_->t, cur_->y.data(), *cur_, true);
    ++evals_;
  }
  /// CVODE CV_NORMAL semantics: integrate until tout (y interpolated there) or return
  /// the next foot event (y at the event). Internal steps never pass the stop time.
  int advance(double tout, double* y_out, double* t_ret);
  void rootInfo(int* found) const;
  /// Latest evaluation at the internal step end (for samples landing on it).
  const TreeEval& current() const { return *cur_; }
  double internalTime() const { return cur_->t; }
  long steps() const { return steps_; }
  long evaluations() const { return evals_; }
  bool sawNonFinite() const { return non_finite_; }
  void setObserver(StepObserver* o) { observer_ = o; }

 private:
  bool step(double t_end, bool at_break);
  bool stepRos2(double t_end, bool at_break, std::array<double, kN>& yn1);
  bool stepRos34pw2(double t_end, bool at_break, std::array<double, kN>& yn1);
  void interpolate(double t, double* y) const;

  const TreeDynamics& dyn_;
  TreeEval a_, b_, stage_;
  TreeEval* cur_ = &a_;
  TreeEval* prev_ = &b_;
  bool have_prev_ = false;
  Scheme scheme_ = Scheme::kRos2;
  double h_ = 1e-3, t0_ = 0.0, tstop_ = 1e300, seg_start_ = 0.0;
  std::vector<double> breaks_;
  double fine_begin_ = 0.0, fine_end_ = -1.0, h_fine_ = 1e-3;
  std::size_t k_break_ = 0;
  long steps_ = 0, evals_ = 0;
  bool non_finite_ = false;
  StepObserver* observer_ = nullptr;
  struct Root {
    double t;
    int leg, dir;
  };
  std::vector<Root> pending_;
  std::array<int, kNumLegs> found_{};
};

}  // namespace pronk::sim::detail
