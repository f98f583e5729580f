#include "tree_dynamics.hpp"

#include <Eigen/LU>  // 3 x 3 inverse
#include <cmath>
#include <stdexcept>

namespace pronk::sim::detail {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

namespace {

Matrix3d toEigen(const SimTK::Rotation& R) {
  Matrix3d m;
  const SimTK::Mat33 a = R.asMat33();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = a(i, j);
  return m;
}
Vector3d toEigen(const SimTK::Vec3& v) { return Vector3d(v[0], v[1], v[2]); }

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

bool isIdentity(const SimTK::Transform& X) {
  const SimTK::Mat33 d = X.R().asMat33() - SimTK::Mat33(1);
  double e = X.p().norm();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) e += std::abs(d(i, j));
  return e < 1e-14;
}

}  // namespace

TreeDynamics::TreeDynamics(const Model& model)
    : model_(model),
      g_(model.cfg().gravity_mps2),
      secant_friction_(model.cfg().integrator.scheme == IntegratorConfig::Scheme::kRos34pw2) {
  const SimTK::SimbodyMatterSubsystem& matter = model.matter();
  const SimTK::State& s = model.state();
  if (matter.getNumBodies() != kTreeNBodies + 1)
    throw std::runtime_error("tree dynamics: expected 13 mobilized bodies");
  for (int k = 0; k < kTreeNBodies; ++k) {
    const SimTK::MobilizedBody& mb = matter.getMobilizedBody(SimTK::MobilizedBodyIndex(k + 1));
    Body& b = b_[k];
    b.parent = static_cast<int>(mb.getParentMobilizedBody().getMobilizedBodyIndex()) - 1;
    if (b.parent >= k) throw std::runtime_error("tree dynamics: parents must precede children");
    b.dof = mb.getFirstUIndex(s);
    const SimTK::Transform X_PF = mb.getDefaultInboardFrame();
    const SimTK::Transform X_MB = ~mb.getDefaultOutboardFrame();
    b.R_PF = toEigen(X_PF.R());
    b.p_PF = toEigen(X_PF.p());
    b.R_MB = toEigen(X_MB.R());
    b.p_MB = toEigen(X_MB.p());
    if (k == 0) {
      if (b.parent != -1 || !isIdentity(X_PF) || !isIdentity(X_MB) || mb.getNumU(s) != 6)
        throw std::runtime_error("tree dynamics: trunk must be a Free mobilizer at the origin");
    } else if (mb.getNumU(s) != 1 || mb.getNumQ(s) != 1 || b.dof != 5 + k) {
      throw std::runtime_error("tree dynamics: leg bodies must be pins in Unitree order");
    }
    const SimTK::MassProperties mp = mb.getDefaultMassProperties();
    b.m = mp.getMass();
    b.c_B = toEigen(mp.getMassCenter());
    const SimTK::Inertia Ic = mp.calcCentralInertia();
    const SimTK::Mat33 I = Ic.toMat33();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) b.Ic_B(i, j) = I(i, j);
    total_mass_ += b.m;
  }
  for (int leg = 0; leg < kNumLegs; ++leg) {
    calf_[leg] = static_cast<int>(model.footBody(leg).getMobilizedBodyIndex()) - 1;
    station_[leg] = toEigen(model.footStation(leg));
  }
}

void TreeDynamics::quatRateToAngVel(const double* q, const double* qd, double* w) {
  // qdot = 0.5 (0, w) (x) q  =>  (0, w) = 2 qdot (x) conj(q) / |q|^2
  const double n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
  const double a0 = qd[0], a1 = qd[1], a2 = qd[2], a3 = qd[3];
  const double b0 = q[0], b1 = -q[1], b2 = -q[2], b3 = -q[3];
  w[0] = 2.0 * (a0 * b1 + a1 * b0 + a2 * b3 - a3 * b2) / n2;
  w[1] = 2.0 * (a0 * b2 - a1 * b3 + a2 * b0 + a3 * b1) / n2;
  w[2] = 2.0 * (a0 * b3 + a1 * b2 - a2 * b1 + a3 * b0) / n2;
}

void TreeDynamics::evaluate(double t, const double* y, TreeEval& e, bool partials,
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
  e.msolve.compute(M);
  Eigen::Map<Vec18> udot(e.ydot.data() + kTreeNq);
  udot = e.msolve.solve(e.QmC);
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

bool ArrowSolver::compute(const Mat18& W) {
  S_ = W.topLeftCorner<6, 6>();
  for (int l = 0; l < kNumLegs; ++l) {
    const int d0 = 6 + kJointsPerLeg * l;
    const Eigen::Matrix3d Dl = W.block<3, 3>(d0, d0);
    const double det = Dl.determinant();
    if (!(std::abs(det) > 0.0) || !std::isfinite(det)) return false;
    Dinv_[l] = Dl.inverse();
    C_[l] = W.block<3, 6>(d0, 0);
    BDinv_[l] = W.block<6, 3>(0, d0) * Dinv_[l];
    S_.noalias() -= BDinv_[l] * C_[l];
  }
  // In-place 6 x 6 LU with partial pivoting (row swaps recorded in piv_).
  for (int k = 0; k < 6; ++k) {
    int p = k;
    for (int i = k + 1; i < 6; ++i)
      if (std::abs(S_(i, k)) > std::abs(S_(p, k))) p = i;
    piv_[k] = p;
    if (p != k) S_.row(k).swap(S_.row(p));
    const double pivot = S_(k, k);
    if (!(std::abs(pivot) > 0.0) || !std::isfinite(pivot)) return false;
    for (int i = k + 1; i < 6; ++i) {
      const double m = S_(i, k) / pivot;
      S_(i, k) = m;
      for (int j = k + 1; j < 6; ++j) S_(i, j) -= m * S_(k, j);
    }
  }
  return true;
}

Vec18 ArrowSolver::solve(const Vec18& r) const {
  Eigen::Matrix<double, 6, 1> y = r.head<6>();
  for (int l = 0; l < kNumLegs; ++l) y.noalias() -= BDinv_[l] * r.segment<3>(6 + kJointsPerLeg * l);
  for (int k = 0; k < 6; ++k)
    if (piv_[k] != k) std::swap(y[k], y[piv_[k]]);
  for (int i = 1; i < 6; ++i)
    for (int j = 0; j < i; ++j) y[i] -= S_(i, j) * y[j];
  for (int i = 5; i >= 0; --i) {
    for (int j = i + 1; j < 6; ++j) y[i] -= S_(i, j) * y[j];
    y[i] /= S_(i, i);
  }
  Vec18 x;
  x.head<6>() = y;
  for (int l = 0; l < kNumLegs; ++l) {
    const int d0 = 6 + kJointsPerLeg * l;
    x.segment<3>(d0) = Dinv_[l] * (r.segment<3>(d0) - C_[l] * y);
  }
  return x;
}

SagittalState TreeDynamics::sagittal(const TreeEval& e) const {
  const double pitch = std::asin(std::clamp(-e.trunk_R(2, 0), -1.0, 1.0));
  if (model_.cfg().outputs.point == OutputConfig::Point::kCenterOfMass)
    return {e.com[0], e.com[2], pitch, e.com_v[0], e.com_v[2], e.trunk_w[1]};
  return {e.trunk_p[0], e.trunk_p[2], pitch, e.trunk_v[0], e.trunk_v[2], e.trunk_w[1]};
}

void TreeDynamics::footGaps(const double* y, std::array<double, kNumLegs>& gaps) const {
  model_.footGaps(y, gaps);
}

}  // namespace pronk::sim::detail
