// Planner model option "contact" (issue 13 goal 3, docs/energy.md "A planner model option"):
// unilateral contact and a friction cone on each foot in stance,
//
//   mu F_z - F_x >= 0,  mu F_z + F_x >= 0   (so F_z >= 0)
//
// F = the ground's force on the foot of one massless leg, from its net joint torques
// tau_net = u - K (theta - theta0) by virtual work: J^T F = -tau_net, J = d(foot - hip)/d(q1, q2)
// in world axes. Evaluated at both ends of every stance interval (the zero-order-hold torque u_n
// with the states x_n and x_n+1). Why: the thesis plan pulls on the ground at touchdown (front
// foot F_z = -75 N) and its |F_x| / F_z is unbounded near touchdown and take-off; the robot's
// feet cannot do either and slip or lift instead (contact friction 11.6 J open loop). Off
// (friction_mu 0) adds no row: the thesis NLP.
#pragma once

#include <array>
#include <vector>

#include "pronk/planner/model.hpp"

namespace pronk::planner {

struct ContactModelConfig {
  double friction_mu = 0.0;  // 0 = off (thesis: feet fixed, any force)
  bool enabled() const { return friction_mu > 0.0; }
};

/// Ground force on the hind (leg 0) and front (leg 1) foot in stance, world (x, z), N.
template <typename T>
void stanceFootForces(const ModelParams& mp, const T& pitch, const Vec4<T>& theta, const Vec4<T>& u,
                      std::array<T, 2>& fx, std::array<T, 2>& fz) {
  using std::cos;
  using std::sin;
  for (int leg = 0; leg < 2; ++leg) {
    const int i = 2 * leg, j = 2 * leg + 1;
    const T a = pitch + theta(i);
    const T q2 = theta(j);
    // e = -(l1 sin a + l2 sin(a + q2), l1 cos a + l2 cos(a + q2)); columns de/dq1, de/dq2.
    const T c1 = cos(a), s1 = sin(a), c12 = cos(a + q2), s12 = sin(a + q2);
    const T J00 = -(mp.l_thigh_m * c1 + mp.l_calf_m * c12),
            J10 = mp.l_thigh_m * s1 + mp.l_calf_m * s12;
    const T J01 = -mp.l_calf_m * c12, J11 = mp.l_calf_m * s12;
    const T b0 = -(u(i) - mp.k_Nm_per_rad[i] * (theta(i) - mp.theta0_rad[i]));
    const T b1 = -(u(j) - mp.k_Nm_per_rad[j] * (theta(j) - mp.theta0_rad[j]));
    // J^T F = b: [[J00, J10], [J01, J11]] F = b.
    const T det = J00 * J11 - J10 * J01;
    fx[leg] = (b0 * J11 - J10 * b1) / det;
    fz[leg] = (J00 * b1 - J01 * b0) / det;
  }
}

/// The cone rows of the NLP: 4 per evaluation point (hind -, hind +, front -, front +),
/// 2 points per stance interval. Variable indices are those of PronkNlp.
class FrictionCone {
 public:
  struct Layout {
    int n_td = 0, n_to = 0;
    std::vector<std::array<int, 3>> q;  // q[n] = indices of x, z, pitch of node n
    std::vector<std::array<int, 4>> u;  // u[n] = indices of the torques of interval n
    int p = 0;
  };
  FrictionCone(const ModelParams& model, const ContactModelConfig& cfg, Layout layout);

  bool enabled() const { return cfg_.enabled(); }
  int numRows() const { return static_cast<int>(blocks_.size()) * 4; }
  /// Global variables of each block (8: x, z, pitch, u0..u3, p); rows 4b..4b+3 depend on block b.
  const std::vector<std::array<int, 8>>& blocks() const { return blocks_; }

  void constraints(const double* v, double* g) const;
  /// Dense 4 x 8 Jacobian of each block, row-major, blocks in order.
  void jacobian(const double* v, double* values) const;
  /// Packed lower triangle (36 entries) of sum_r lambda_r d2g_r for every block, via sink(x).
  template <class Sink>
  void hessian(const double* v, const double* lambda, Sink&& sink) const {
    std::array<double, 36> H;
    for (std::size_t b = 0; b < blocks_.size(); ++b) {
      blockHessian(v, b, lambda + 4 * b, H);
      for (double x : H) sink(x);
    }
  }

 private:
  void blockHessian(const double* v, std::size_t b, const double* lambda,
                    std::array<double, 36>& H) const;
  ModelParams model_;
  ContactModelConfig cfg_;
  std::vector<std::array<int, 8>> blocks_;
};

}  // namespace pronk::planner
