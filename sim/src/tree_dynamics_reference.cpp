// The previous implementation of TreeDynamics::evaluate (issue 19, sessions 1-5): composite
// rigid bodies with full 6 x 6 spatial inertias and a general arrow LU of M. Kept only as the
// reference that SimTreeDynamics.FastEvaluationMatchesReference checks evaluate against.
#include <cmath>

#include "tree_dynamics.hpp"

namespace pronk::sim::detail {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

namespace {

Matrix3d skew(const Vector3d& v) {
  Matrix3d s;
  s << 0, -v[2], v[1], v[2], 0, -v[0], -v[1], v[0], 0;
  return s;
}

/// Spatial motion cross product [w; v] x [a; b] = [w x a; w x b + v x a].
Vec6 crm(const Vec6& V, const Vec6& m) {
  Vec6 r;
  const Vector3d w = V.head<3>(), v = V.tail<3>(), a = m.head<3>(), b = m.tail<3>();
  r.head<3>() = w.cross(a);
  r.tail<3>() = w.cross(b) + v.cross(a);
  return r;
}
/// Spatial force cross product [w; v] x* [n; f] = [w x n + v x f; w x f].
Vec6 crf(const Vec6& V, const Vec6& F) {
  Vec6 r;
  const Vector3d w = V.head<3>(), v = V.tail<3>(), n = F.head<3>(), f = F.tail<3>();
  r.head<3>() = w.cross(n) + v.cross(f);
  r.tail<3>() = w.cross(f);
  return r;
}

}  // namespace

void TreeDynamics::evaluateReference(double t, const double* y, TreeEval& e, bool partials,
                                     double t_force) const {
  e.t = t;
  for (int i = 0; i < kTreeNy + 3; ++i) e.y[i] = y[i];
  const double* q = y;
  const double* u = y + kTreeNq;
  // --- kinematics (ground frame) ---
  std::array<Matrix3d, kTreeNBodies> R;
  std::array<Vector3d, kTreeNBodies> p, w, v;
  std::array<Vec6, kTreeNBodies> S;  // pins: motion subspace [a; o x a]
  const double qn = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  {
    const double qw = q[0] / qn, qx = q[1] / qn, qy = q[2] / qn, qz = q[3] / qn;
    R[0] << 1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qw * qz), 2 * (qx * qz + qw * qy),
        2 * (qx * qy + qw * qz), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qw * qx),
        2 * (qx * qz - qw * qy), 2 * (qy * qz + qw * qx), 1 - 2 * (qx * qx + qy * qy);
  }
  p[0] = Vector3d(q[4], q[5], q[6]);
  w[0] = Vector3d(u[0], u[1], u[2]);
  v[0] = Vector3d(u[3], u[4], u[5]);
  for (int k = 1; k < kTreeNBodies; ++k) {
    const Body& b = b_[k];
    const int P = b.parent;
    const double th = q[b.dof + 1], thd = u[b.dof];
    const Matrix3d R_F = R[P] * b.R_PF;
    const Vector3d o = p[P] + R[P] * b.p_PF;
    const double c = std::cos(th), sn = std::sin(th);
    Matrix3d R_FM;  // R_F * Rz(th): only the first two columns rotate
    R_FM.col(0) = c * R_F.col(0) + sn * R_F.col(1);
    R_FM.col(1) = c * R_F.col(1) - sn * R_F.col(0);
    R_FM.col(2) = R_F.col(2);
    R[k] = R_FM * b.R_MB;
    p[k] = o + R_FM * b.p_MB;
    const Vector3d a = R_F.col(2);
    w[k] = w[P] + a * thd;
    v[k] = v[P] + w[P].cross(p[k] - p[P]) + (a * thd).cross(p[k] - o);
    S[k].head<3>() = a;
    S[k].tail<3>() = o.cross(a);
  }
  // Spatial velocities and inertias about the ground origin.
  std::array<Vec6, kTreeNBodies> V;
  std::array<Mat6, kTreeNBodies> I6;
  Vector3d mc = Vector3d::Zero(), mv = Vector3d::Zero();
  for (int k = 0; k < kTreeNBodies; ++k) {
    const Body& b = b_[k];
    V[k].head<3>() = w[k];
    V[k].tail<3>() = v[k] + p[k].cross(w[k]);
    const Vector3d rc = R[k] * b.c_B;
    const Vector3d c = p[k] + rc;
    const Matrix3d cx = skew(c);
    I6[k].topLeftCorner<3, 3>() = R[k] * b.Ic_B * R[k].transpose() - b.m * cx * cx;
    I6[k].topRightCorner<3, 3>() = b.m * cx;
    I6[k].bottomLeftCorner<3, 3>() = -b.m * cx;
    I6[k].bottomRightCorner<3, 3>() = b.m * Matrix3d::Identity();
    mc += b.m * c;
    mv += b.m * (v[k] + w[k].cross(rc));
  }
  for (int i = 0; i < 3; ++i) {
    e.com[i] = mc[i] / total_mass_;
    e.com_v[i] = mv[i] / total_mass_;
    e.trunk_p[i] = p[0][i];
    e.trunk_v[i] = v[0][i];
    e.trunk_w[i] = w[0][i];
  }
  e.trunk_R = R[0];

  // --- applied generalized forces Q ---
  Vec18 Q = Vec18::Zero();
  JointArray jq, jqd, tau, dq, dqd;
  for (int i = 0; i < kNumJoints; ++i) {
    jq[i] = q[7 + i];
    jqd[i] = u[6 + i];
  }
  ForceReport& rep = e.rep;
  model_.jointTorques(t_force > -1e299 ? t_force : t, jq, jqd, tau, rep, partials ? &dq : nullptr,
                      partials ? &dqd : nullptr);
  for (int i = 0; i < kNumJoints; ++i) Q[6 + i] = tau[i];
  e.partials = partials;
  if (partials) {
    e.D.setZero();
    e.K.setZero();
    for (int i = 0; i < kNumJoints; ++i) {
      e.D(6 + i, 6 + i) = dqd[i];
      e.K(6 + i, 6 + i) = dq[i];
    }
  }
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const int cb = calf_[leg];
    const Vector3d pf = p[cb] + R[cb] * station_[leg];
    ContactGeom g;
    model_.contactGeometry(pf.data(), g);
    rep.gap_m[leg] = g.gap;
    rep.force_z_N[leg] = 0.0;
    if (g.gap >= 0.0) continue;
    const Vector3d r(g.point[0], g.point[1], g.point[2]);
    // Point Jacobian over the chain: trunk (6) + the leg's three pins.
    Eigen::Matrix<double, 3, kTreeNu> J = Eigen::Matrix<double, 3, kTreeNu>::Zero();
    J.leftCols<3>() = -skew(r - p[0]);  // w x (r - p0)
    J.block<3, 3>(0, 3) = Matrix3d::Identity();
    for (int k = cb; k > 0; k = b_[k].parent) {
      const Vec6& s = S[k];
      J.col(b_[k].dof) = s.tail<3>() + s.head<3>().cross(r);
    }
    const Vector3d vp = J * Eigen::Map<const Vec18>(u);
    double f[3], dfdv[9], dfdp[9];
    model_.contactForce(g, vp.data(), f, partials ? dfdv : nullptr, partials ? dfdp : nullptr,
                        secant_friction_);
    const Vector3d F(f[0], f[1], f[2]);
    Q += J.transpose() * F;
    rep.p_passive_W += F.dot(vp);
    addContactPower(model_.cfg().contact, g, vp.data(), f, rep);
    rep.force_z_N[leg] = f[2];
    if (partials && (f[0] != 0.0 || f[1] != 0.0 || f[2] != 0.0)) {
      // J^T G J on the trunk + this leg's columns, with the trunk part of J = [-[d]x, I]
      // (d = r - p0) used in closed form and the blocks added in place (these products were
      // ~16 % of the stepper's instructions through Eigen's blocked GEMM kernel).
      const int d0 = 6 + kJointsPerLeg * leg;
      const Matrix3d dx = skew(r - p[0]);
      const Matrix3d Jl = J.block<3, 3>(0, d0);
      auto addJtGJ = [&](Mat18& T, const Matrix3d& G) {
        Eigen::Matrix<double, 3, 9> X;  // G J
        X.leftCols<3>().noalias() = -G * dx;
        X.middleCols<3>(3) = G;
        X.rightCols<3>().noalias() = G * Jl;
        Eigen::Matrix<double, 9, 9> P;  // J^T G J, rows (-[d]x)^T = [d]x, I, Jl^T
        P.topRows<3>().noalias() = dx * X;
        P.middleRows<3>(3) = X;
        P.bottomRows<3>().noalias() = Jl.transpose() * X;
        T.topLeftCorner<6, 6>() += P.topLeftCorner<6, 6>();
        T.block<6, 3>(0, d0) += P.topRightCorner<6, 3>();
        T.block<3, 6>(d0, 0) += P.bottomLeftCorner<3, 6>();
        T.block<3, 3>(d0, d0) += P.bottomRightCorner<3, 3>();
      };
      addJtGJ(e.D, Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(dfdv));
      addJtGJ(e.K, Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(dfdp));
    }
  }

  // --- bias forces: recursive Newton-Euler with udot = 0, gravity as base acceleration ---
  std::array<Vec6, kTreeNBodies> A, F;
  Vec6 a0 = Vec6::Zero();
  a0[5] = g_;
  a0.tail<3>() += v[0].cross(w[0]);  // d/dt(S0) u0
  A[0] = a0;
  for (int k = 1; k < kTreeNBodies; ++k) A[k] = A[b_[k].parent] + crm(V[k], S[k]) * u[b_[k].dof];
  for (int k = 0; k < kTreeNBodies; ++k) F[k] = I6[k] * A[k] + crf(V[k], I6[k] * V[k]);
  for (int k = kTreeNBodies - 1; k > 0; --k) F[b_[k].parent] += F[k];
  Vec18 C;
  for (int k = 1; k < kTreeNBodies; ++k) C[b_[k].dof] = S[k].dot(F[k]);
  // Trunk: S0 = [[I, 0], [skew(p0), I]] -> S0^T F = [n + p0 x f ... ] with skew^T = -skew.
  C.head<3>() = F[0].head<3>() - p[0].cross(F[0].tail<3>());
  C.segment<3>(3) = F[0].tail<3>();

  // --- mass matrix: composite rigid bodies ---
  std::array<Mat6, kTreeNBodies> Ic = I6;
  for (int k = kTreeNBodies - 1; k > 0; --k) Ic[b_[k].parent] += Ic[k];
  Mat18& M = e.M;
  M.setZero();  // unrelated legs do not couple
  Eigen::Matrix<double, 6, 6> S0 = Eigen::Matrix<double, 6, 6>::Identity();
  S0.bottomLeftCorner<3, 3>() = skew(p[0]);
  for (int k = 1; k < kTreeNBodies; ++k) {
    const Vec6 Fk = Ic[k] * S[k];
    const int dk = b_[k].dof;
    M(dk, dk) = S[k].dot(Fk);
    for (int j = b_[k].parent; j > 0; j = b_[j].parent) {
      M(dk, b_[j].dof) = M(b_[j].dof, dk) = S[j].dot(Fk);
    }
    const Vec6 top = S0.transpose() * Fk;
    M.block<6, 1>(0, dk) = top;
    M.block<1, 6>(dk, 0) = top.transpose();
  }
  M.topLeftCorner<6, 6>() = S0.transpose() * Ic[0] * S0;
  e.QmC = Q - C;
  ArrowSolver msolve;
  msolve.compute(M);
  Eigen::Map<Vec18> udot(e.ydot.data() + kTreeNq);
  udot = msolve.solve(e.QmC);
  // qdot: quaternion 0.5 (0, w) (x) q (Simbody: unnormalised q as stored), position, pins.
  const double wx = u[0], wy = u[1], wz = u[2];
  e.ydot[0] = 0.5 * (-wx * q[1] - wy * q[2] - wz * q[3]);
  e.ydot[1] = 0.5 * (wx * q[0] + wy * q[3] - wz * q[2]);
  e.ydot[2] = 0.5 * (-wx * q[3] + wy * q[0] + wz * q[1]);
  e.ydot[3] = 0.5 * (wx * q[2] - wy * q[1] + wz * q[0]);
  e.ydot[4] = u[3];
  e.ydot[5] = u[4];
  e.ydot[6] = u[5];
  for (int i = 0; i < kNumJoints; ++i) e.ydot[7 + i] = u[6 + i];
  e.ydot[kTreeNy] = rep.p_motor_abs_W;
  e.ydot[kTreeNy + 1] = rep.p_motor_W;
  e.ydot[kTreeNy + 2] = rep.p_passive_W;
}

}  // namespace pronk::sim::detail
