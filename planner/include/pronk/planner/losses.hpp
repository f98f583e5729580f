// Planner model option "losses" (issue 13 goal 3, docs/energy.md "A planner model option"):
// energy the thesis model does not price but the robot pays, added to the NLP objective
//
//   CoT = (h sum (w+ + w-) + E_losses) / (m g x_N)
//
//   E_losses = takeoff_spring   * V(theta(x_to, p))            spring energy left at take-off
//            + touchdown_spring * V(theta(x_td, p))            spring energy placed at touchdown
//            + sum_{n = n_td}^{n_to - 1} h sum_i b_i thetadot_i(x_n)^2   stance joint damping
//
// with V(theta) = 0.5 sum_i k_i (theta_i - theta0_i)^2. Why (docs/energy.md, audit table): the
// model's massless legs take off with deflected springs (7.0 J on the elastic plan) that the
// robot's passive legs dissipate in flight, and touch down in a deflected posture (4.1 J) the
// passive legs (at rest in flight) do not have; its joints have no damping. All three are
// energy the motors must supply and the thesis objective gets for free. Off (all zero) is the
// thesis model, bit for bit: no block is registered and no term is evaluated.
#pragma once

#include <array>
#include <vector>

#include "pronk/planner/model.hpp"

namespace pronk::planner {

struct LossModelConfig {
  double takeoff_spring = 0.0;    // weight (0 or 1: off / counted) of V at take-off
  double touchdown_spring = 0.0;  // weight of V at touchdown
  /// Viscous damping of each lumped sagittal joint (a left/right pair: 2 x one 3D joint).
  std::array<double, 4> joint_damping_Nms_per_rad{0.0, 0.0, 0.0, 0.0};
  bool enabled() const;
};

/// The parts of E_losses (J) at one NLP point.
struct LossBreakdown {
  double takeoff_spring_J = 0.0;
  double touchdown_spring_J = 0.0;
  double damping_J = 0.0;
  double total() const { return takeoff_spring_J + touchdown_spring_J + damping_J; }
};

/// The objective part E_losses / (m g x_N) of the NLP: its value, gradient and Hessian blocks.
/// Variable indices are those of PronkNlp (passed in as plain index lists so that this file
/// needs nothing of the NLP class).
class LossTerms {
 public:
  struct Layout {
    int N = 0, n_td = 0, n_to = 0;
    std::vector<std::array<int, 6>> x;  // x[n][i] = index of state i of node n
    int h = 0, p = 0;
  };
  LossTerms(const ModelParams& model, const LossModelConfig& cfg, Layout layout);

  bool enabled() const { return enabled_; }
  /// Global variable indices of each Hessian block, in the order hessian() scatters them
  /// (lower triangle, row a >= col b of the block's local order).
  const std::vector<std::vector<int>>& blocks() const { return blocks_; }

  double objective(const double* v) const;
  void addGradient(const double* v, double* grad) const;
  /// Calls sink(value) for every entry of every block in blocks() order: the packed lower
  /// triangle (a >= b) of the block's Hessian times obj_factor.
  template <class Sink>
  void hessian(const double* v, double obj_factor, Sink&& sink) const {
    std::vector<double> H;
    for (std::size_t b = 0; b < blocks_.size(); ++b) {
      blockHessian(v, b, H);
      for (double x : H) sink(obj_factor * x);
    }
  }
  LossBreakdown breakdown(const double* v) const;

 private:
  // Value, gradient and packed Hessian (a >= b, row-major lower) of block b.
  void blockHessian(const double* v, std::size_t b, std::vector<double>& H) const;
  double blockValue(const double* v, std::size_t b, std::vector<double>* grad) const;

  ModelParams model_;
  LossModelConfig cfg_;
  Layout layout_;
  bool enabled_ = false;
  enum class Kind { kTakeoff, kTouchdown, kDamping };
  std::vector<Kind> kinds_;
  std::vector<int> nodes_;
  std::vector<std::vector<int>> blocks_;
};

}  // namespace pronk::planner
