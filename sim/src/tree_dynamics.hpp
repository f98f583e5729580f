// Internal: recursive rigid-body dynamics of the robot's tree (floating trunk + 12 pins),
// written for the fixed-step integrator. The model data (mobilizer frames, masses,
// centres of mass, inertias) are read from the Simbody model built from the URDF, which
// stays the model of record (construction, validation, energy, the CVODE path); the
// test SimTreeDynamics.* checks accelerations, qdot and positions against Simbody.
//
// Algorithms (Featherstone, spatial vectors in ground coordinates about the ground
// origin): kinematics, recursive Newton-Euler for the bias forces C(q, u) (gravity as a
// base acceleration), composite-rigid-body mass matrix M(q), udot = M^-1 (Q - C).
// Spatial inertias in compact form (m, m c, 3 x 3 inertia about the origin) and spatial
// vectors as pairs of 3-vectors, products written out (issue 19: the 6 x 6 form was ~40 %
// of the instructions); M is factorised in its arrow blocks (symmetric, LDL^T).
// The force law is the one of the Simbody force element (Model::jointTorques,
// Model::contactForce), with analytic partials of the generalized forces w.r.t. u and
// (joints, contacts) q for the linearly implicit step.
#pragma once

// The sim sources are compiled with -UNDEBUG (Simbody layout): keep Eigen's asserts off.
#ifndef EIGEN_NO_DEBUG
#define EIGEN_NO_DEBUG
#endif
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products
#include <array>

#include "model.hpp"

namespace pronk::sim::detail {

constexpr int kTreeNq = 19, kTreeNu = 18, kTreeNy = 37;
constexpr int kTreeNBodies = 13;  ///< trunk + 12 leg bodies

using Mat18 = Eigen::Matrix<double, kTreeNu, kTreeNu>;
using Vec18 = Eigen::Matrix<double, kTreeNu, 1>;

/// Direct solver for 18 x 18 matrices with the tree's sparsity (M, and the step matrix
/// M - g h D - g^2 h^2 K): the trunk block (0..5) couples to everything, leg l (6 + 3l ..
/// 8 + 3l) only to itself and the trunk. Block elimination of the four 3 x 3 leg blocks,
/// then a 6 x 6 LU with partial pivoting of the trunk Schur complement (no fill-in).
class ArrowSolver {
 public:
  /// False if a block is singular or not finite.
  bool compute(const Mat18& W);
  Vec18 solve(const Vec18& r) const;

 private:
  std::array<Eigen::Matrix3d, kNumLegs> Dinv_;
  std::array<Eigen::Matrix<double, 6, 3>, kNumLegs> BDinv_;
  std::array<Eigen::Matrix<double, 3, 6>, kNumLegs> C_;
  Eigen::Matrix<double, 6, 6> S_;
  std::array<int, 6> piv_{};
};

/// One evaluation at (t, y).
struct TreeEval {
  double t = 0.0;
  std::array<double, kTreeNy + 3> y{};     ///< the evaluated state (Simbody Y + 3 energies)
  std::array<double, kTreeNy + 3> ydot{};  ///< qdot (19), udot (18), the three powers
  Mat18 M;                                 ///< mass matrix (set only by a partials evaluation)
  Vec18 QmC;                               ///< applied generalized forces minus bias C
  Mat18 D;  ///< dQ/du (damping, friction, PD, stop and contact damping); partials only
  Mat18
      K;  ///< dQ/dq in u coordinates (springs, PD, stops, contact normal stiffness); partials only
  bool partials = false;
  ForceReport rep;
  std::array<double, 3> trunk_p{}, trunk_v{}, trunk_w{};
  Eigen::Matrix3d trunk_R;
  std::array<double, 3> com{}, com_v{};  ///< whole-body centre of mass
};

class TreeDynamics {
 public:
  /// Reads the tree from the (realized-Topology) Simbody model; throws if it is not a
  /// Free trunk with 12 pins in Unitree order.
  /// coordinate_axis_pins = false: every pin through the general rotation formula (tests).
  explicit TreeDynamics(const Model& model, bool coordinate_axis_pins = true);
  /// Pins evaluated as rotations about a coordinate axis of the parent (12 for ego.urdf).
  int coordinateAxisPins() const;

  /// ydot, M, Q - C and (partials = true) D and K at (t, y); y has 40 values.
  /// t_force: time for the inputs (feedforward), default t; the stepper passes the left /
  /// right limit at an input discontinuity.
  void evaluate(double t, const double* y, TreeEval& e, bool partials,
                double t_force = -1e300) const;
  /// The previous implementation of evaluate (full 6 x 6 spatial inertias, general arrow LU
  /// of M; tree_dynamics_reference.cpp): the check of evaluate in SimTreeDynamics.*. It sets
  /// M also without partials.
  void evaluateReference(double t, const double* y, TreeEval& e, bool partials,
                         double t_force = -1e300) const;
  /// Sagittal state (config point) from an evaluation.
  SagittalState sagittal(const TreeEval& e) const;
  /// Foot clearances from q alone (closed form), as Model::footGaps.
  void footGaps(const double* y, std::array<double, kNumLegs>& gaps) const;
  /// Quaternion rate -> angular velocity (N^+ of qdot = N(q) u), world frame.
  static void quatRateToAngVel(const double* q, const double* qdot, double* w);
  double totalMass() const { return total_mass_; }

 private:
  struct Body {
    int parent = -1;  ///< index into bodies_ (-1: ground)
    int dof = 0;      ///< u index (pins 6..17)
    Eigen::Matrix3d R_PF, R_MB;
    Eigen::Vector3d p_PF, p_MB;
    double m = 0.0;
    Eigen::Vector3d c_B;   ///< centre of mass in the body frame
    Eigen::Matrix3d Ic_B;  ///< inertia about the centre of mass, body frame
  };
  /// Constants of pin k for evaluate: R_PF Rz(th) R_MB = c A + s B + C0 and
  /// p_PF + R_PF Rz(th) p_MB = c pa + s pb + pc (c, s = cos, sin th); the pin axis in the
  /// parent frame is axis_P.
  struct Pin {
    Eigen::Matrix3d A, B, C0;
    Eigen::Vector3d pa, pb, pc, p_PF, axis_P;
    int axis = -1;  ///< >= 0: R_PF Rz(th) R_MB = rotation about parent axis `axis` by sign * th
    double sign = 1.0;
  };
  const Model& model_;
  std::array<Body, kTreeNBodies> b_;
  std::array<Pin, kTreeNBodies> pin_;              ///< index 0 (trunk) unused
  std::array<int, kNumLegs> calf_{};               ///< body index of each calf
  std::array<Eigen::Vector3d, kNumLegs> station_;  ///< foot sphere centre in the calf frame
  double total_mass_ = 0.0;
  double g_ = 9.81;
  bool secant_friction_ = false;  ///< ROS34PW2: secant friction Jacobian (Model::contactForce)
};

}  // namespace pronk::sim::detail
