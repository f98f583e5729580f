// Sagittal single-rigid-body pronking model of the thesis (Sec. IV-B, App. A):
// a trunk with mass m and pitch inertia J, two massless two-link legs
// (hind, front) with parallel elastic thigh and calf joints.
//
// Conventions (pronk/common/robot_layout.hpp): state [x, z, pitch, xd, zd,
// pitch_rate]; pitch and joint angles are rotations about +y (positive pitch
// = nose down, positive thigh swings the foot backward, calf negative with
// the knee behind). The thesis' alpha is nose-up positive: alpha = -pitch.
// Inputs are the motor torques [hind_thigh, hind_calf, front_thigh,
// front_calf] (N m).
//
// Every function is templated on the scalar so that Eigen's AutoDiffScalar
// (also nested, for Hessians) can differentiate it.
#pragma once

#include <Eigen/Core>

#include <array>
#include <cmath>

namespace pronk::planner {

/// Model parameters (Table I). The 2D model lumps a left/right leg pair:
/// stiffness and torque limits are twice those of one 3D joint.
struct ModelParams {
  double m_kg = 12.013;
  double J_kgm2 = 0.103;
  double g_mps2 = 9.81;
  double l_thigh_m = 0.213;
  double l_calf_m = 0.213;
  double l_trunk_m = 0.188;  // half trunk length: CoM to hip
  double l_virt_m = 0.301;   // virtual TSLIP leg length
  double theta_virt_rad = 13.0 * M_PI / 180.0;
  std::array<double, 4> k_Nm_per_rad{100.0, 100.0, 100.0, 100.0};
  std::array<double, 4> theta0_rad{M_PI / 4, -M_PI / 2, M_PI / 4, -M_PI / 2};
  /// Numerics, not physics: the planner's second-order pass evaluates the stance kinematics
  /// in 4 variables and lifts them by the chain rule (solver.derivatives: lifted; nlp.cpp).
  bool lift_kinematics_derivatives = false;
};

template <typename T>
using Vec6 = Eigen::Matrix<T, 6, 1>;
template <typename T>
using Vec4 = Eigen::Matrix<T, 4, 1>;
template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;

/// Hip position of the front (sign +1) or hind (sign -1) leg in the world.
template <typename T>
void hipPosition(const ModelParams& p, const T& x, const T& z, const T& pitch, double sign, T& hx,
                 T& hz) {
  using std::cos;
  using std::sin;
  hx = x + sign * p.l_trunk_m * cos(pitch);
  hz = z - sign * p.l_trunk_m * sin(pitch);
}

/// Foot position relative to the hip (world axes) for joint angles q1 (thigh,
/// relative to the trunk) and q2 (calf, relative to the thigh).
template <typename T>
void legForwardKinematics(const ModelParams& p, const T& pitch, const T& q1, const T& q2, T& ex,
                          T& ez) {
  using std::cos;
  using std::sin;
  const T a = pitch + q1;  // absolute thigh angle about +y
  ex = -(p.l_thigh_m * sin(a) + p.l_calf_m * sin(a + q2));
  ez = -(p.l_thigh_m * cos(a) + p.l_calf_m * cos(a + q2));
}

/// Two-link inverse kinematics (knee backward, q2 < 0) of one leg whose foot
/// is at (foot_x, 0). Writes the joint angles and, if J != nullptr, their
/// derivatives with respect to q = (x, z, pitch) (2x3).
template <typename T>
void legInverseKinematics(const ModelParams& p, const T& x, const T& z, const T& pitch,
                          const T& foot_x, double sign, T& q1, T& q2,
                          Eigen::Matrix<T, 2, 3>* J = nullptr) {
  using std::atan2;
  using std::cos;
  using std::sin;
  using std::sqrt;
  const double l1 = p.l_thigh_m;
  const double l2 = p.l_calf_m;
  T hx, hz;
  hipPosition(p, x, z, pitch, sign, hx, hz);
  const T ex = foot_x - hx;
  const T ez = T(0.0) - hz;
  const T d2 = ex * ex + ez * ez;
  const T c = (d2 - (l1 * l1 + l2 * l2)) / (2.0 * l1 * l2);
  const T s = -sqrt(T(1.0) - c * c);  // knee behind the hip
  q2 = atan2(s, c);
  const T gamma = atan2(T(0.0) - ex, T(0.0) - ez);
  const T a = gamma - atan2(l2 * s, l1 + l2 * c);
  q1 = a - pitch;
  if (J == nullptr) return;
  // e = -(l1 sin a + l2 sin(a+q2), l1 cos a + l2 cos(a+q2)); L = de/d(a, q2).
  const T ca = cos(a), sa = sin(a), caq = cos(a + q2), saq = sin(a + q2);
  const T L00 = -(l1 * ca + l2 * caq), L01 = -l2 * caq;
  const T L10 = l1 * sa + l2 * saq, L11 = l2 * saq;
  const T det = L00 * L11 - L01 * L10;
  // de/dq = -d(hip)/dq, d(hip)/dq = [[1, 0, -sign l sin], [0, 1, -sign l cos]].
  const T sp = sign * p.l_trunk_m * sin(pitch);
  const T cp = sign * p.l_trunk_m * cos(pitch);
  Eigen::Matrix<T, 2, 3> de;
  de << T(-1.0), T(0.0), sp, T(0.0), T(-1.0), cp;
  for (int k = 0; k < 3; ++k) {
    const T da = (L11 * de(0, k) - L01 * de(1, k)) / det;
    const T dq2 = (-L10 * de(0, k) + L00 * de(1, k)) / det;
    (*J)(0, k) = da - (k == 2 ? T(1.0) : T(0.0));
    (*J)(1, k) = dq2;
  }
}

/// Hind and front foot x for a virtual foot at `virt_x` (Eq. 32).
inline double hindFootX(const ModelParams& p, double virt_x) { return virt_x - p.l_trunk_m; }
inline double frontFootX(const ModelParams& p, double virt_x) { return virt_x + p.l_trunk_m; }

/// Joint angles theta(q) [hind_thigh, hind_calf, front_thigh, front_calf] and
/// J_h = d theta / d q (4x3) for feet fixed around the virtual foot `virt_x`.
template <typename T>
void stanceKinematicsDirect(const ModelParams& p, const Vec3<T>& q, const T& virt_x, Vec4<T>& theta,
                            Eigen::Matrix<T, 4, 3>* Jh = nullptr) {
  Eigen::Matrix<T, 2, 3> Jhind, Jfront;
  legInverseKinematics<T>(p, q(0), q(1), q(2), virt_x - p.l_trunk_m, -1.0, theta(0), theta(1),
                          Jh ? &Jhind : nullptr);
  legInverseKinematics<T>(p, q(0), q(1), q(2), virt_x + p.l_trunk_m, +1.0, theta(2), theta(3),
                          Jh ? &Jfront : nullptr);
  if (Jh) {
    Jh->template topRows<2>() = Jhind;
    Jh->template bottomRows<2>() = Jfront;
  }
}
template <typename T>
void stanceKinematics(const ModelParams& p, const Vec3<T>& q, const T& virt_x, Vec4<T>& theta,
                      Eigen::Matrix<T, 4, 3>* Jh = nullptr) {
  stanceKinematicsDirect<T>(p, q, virt_x, theta, Jh);
}

/// Flight (ballistic) dynamics xdot = f(x).
template <typename T>
Vec6<T> flightDynamics(const ModelParams& p, const Vec6<T>& s) {
  Vec6<T> f;
  f << s(3), s(4), s(5), T(0.0), T(-p.g_mps2), T(0.0);
  return f;
}

/// Stance dynamics: M qdd = J_h^T (tau - K (theta - theta0)) - G, the
/// generalised forces of the joint torques by virtual work (feet fixed,
/// massless legs), equivalent to thesis Eq. 38-42.
template <typename T>
Vec6<T> stanceDynamics(const ModelParams& p, const Vec6<T>& s, const Vec4<T>& tau,
                       const T& virt_x) {
  Vec4<T> theta;
  Eigen::Matrix<T, 4, 3> Jh;
  const Vec3<T> q = s.template head<3>();
  stanceKinematics<T>(p, q, virt_x, theta, &Jh);
  Vec4<T> joint_torque;
  for (int i = 0; i < 4; ++i) {
    joint_torque(i) = tau(i) - p.k_Nm_per_rad[i] * (theta(i) - p.theta0_rad[i]);
  }
  const Vec3<T> Q = Jh.transpose() * joint_torque;
  Vec6<T> f;
  f << s(3), s(4), s(5), Q(0) / p.m_kg, Q(1) / p.m_kg - p.g_mps2, Q(2) / p.J_kgm2;
  return f;
}

/// Joint velocities thetadot = J_h(q) qdot in stance.
template <typename T>
Vec4<T> stanceJointVelocities(const ModelParams& p, const Vec6<T>& s, const T& virt_x) {
  Vec4<T> theta;
  Eigen::Matrix<T, 4, 3> Jh;
  const Vec3<T> q = s.template head<3>();
  stanceKinematics<T>(p, q, virt_x, theta, &Jh);
  const Vec3<T> qd = s.template tail<3>();
  return Jh * qd;
}

/// One RK4 step of length h (thesis Eq. 9), zero-order-hold input.
template <typename T>
Vec6<T> flightStep(const ModelParams& p, const Vec6<T>& s, const T& h) {
  const Vec6<T> k1 = flightDynamics<T>(p, s);
  const Vec6<T> k2 = flightDynamics<T>(p, Vec6<T>(s + (0.5 * h) * k1));
  const Vec6<T> k3 = flightDynamics<T>(p, Vec6<T>(s + (0.5 * h) * k2));
  const Vec6<T> k4 = flightDynamics<T>(p, Vec6<T>(s + h * k3));
  return s + (h / 6.0) * (k1 + k2 * T(2.0) + k3 * T(2.0) + k4);
}

template <typename T>
Vec6<T> stanceStep(const ModelParams& p, const Vec6<T>& s, const Vec4<T>& tau, const T& h,
                   const T& virt_x) {
  const Vec6<T> k1 = stanceDynamics<T>(p, s, tau, virt_x);
  const Vec6<T> k2 = stanceDynamics<T>(p, Vec6<T>(s + (0.5 * h) * k1), tau, virt_x);
  const Vec6<T> k3 = stanceDynamics<T>(p, Vec6<T>(s + (0.5 * h) * k2), tau, virt_x);
  const Vec6<T> k4 = stanceDynamics<T>(p, Vec6<T>(s + h * k3), tau, virt_x);
  return s + (h / 6.0) * (k1 + k2 * T(2.0) + k3 * T(2.0) + k4);
}

/// Kinetic + gravitational energy of the trunk (J).
template <typename T>
T trunkEnergy(const ModelParams& p, const Vec6<T>& s) {
  return 0.5 * p.m_kg * (s(3) * s(3) + s(4) * s(4)) + 0.5 * p.J_kgm2 * s(5) * s(5) +
         p.m_kg * p.g_mps2 * s(1);
}

/// Trunk energy + spring energy 0.5 sum k (theta - theta0)^2 in stance (J).
template <typename T>
T stanceEnergy(const ModelParams& p, const Vec6<T>& s, const T& virt_x) {
  Vec4<T> theta;
  const Vec3<T> q = s.template head<3>();
  stanceKinematics<T>(p, q, virt_x, theta, nullptr);
  T e = trunkEnergy<T>(p, s);
  for (int i = 0; i < 4; ++i) {
    const T d = theta(i) - p.theta0_rad[i];
    e += 0.5 * p.k_Nm_per_rad[i] * d * d;
  }
  return e;
}

}  // namespace pronk::planner
