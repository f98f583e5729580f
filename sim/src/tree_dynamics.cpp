// Size (~530 lines): evaluate() is one pass (kinematics, Newton-Euler bias forces, composite-body
// mass matrix, the arrow-block solve) written out by hand for the fixed-step hot loop (issue 19).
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

inline Vector3d cross(const Vector3d& a, const Vector3d& b) {
  return Vector3d(a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]);
}
inline Vector3d mul(const Matrix3d& A, const Vector3d& x) {
  return Vector3d(A(0, 0) * x[0] + A(0, 1) * x[1] + A(0, 2) * x[2],
                  A(1, 0) * x[0] + A(1, 1) * x[1] + A(1, 2) * x[2],
                  A(2, 0) * x[0] + A(2, 1) * x[1] + A(2, 2) * x[2]);
}
inline Matrix3d mul(const Matrix3d& A, const Matrix3d& B) {
  Matrix3d C;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) C(i, j) = A(i, 0) * B(0, j) + A(i, 1) * B(1, j) + A(i, 2) * B(2, j);
  return C;
}

Matrix3d skew(const Vector3d& v) {
  Matrix3d s;
  s << 0, -v[2], v[1], v[2], 0, -v[0], -v[1], v[0], 0;
  return s;
}

bool isIdentity(const SimTK::Transform& X) {
  const SimTK::Mat33 d = X.R().asMat33() - SimTK::Mat33(1);
  double e = X.p().norm();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) e += std::abs(d(i, j));
  return e < 1e-14;
}

}  // namespace

TreeDynamics::TreeDynamics(const Model& model, bool coordinate_axis_pins)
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
    // evaluate() keeps M in arrow blocks: each foot's chain must be its own leg's 3 pins.
    int n = 0;
    for (int k = calf_[leg]; k > 0; k = b_[k].parent, ++n)
      if (b_[k].dof - 6 - kJointsPerLeg * leg != kJointsPerLeg - 1 - n)
        throw std::runtime_error("tree dynamics: each leg must be a hip-thigh-calf chain");
    if (n != kJointsPerLeg) throw std::runtime_error("tree dynamics: each leg must have 3 pins");
  }
  // Pin k: R_k = R_P R_PF Rz(th) R_MB with Rz = c Pc + s Ps + P3 (constant Pc, Ps, P3).
  Matrix3d Pc = Matrix3d::Zero(), Ps = Matrix3d::Zero(), P3 = Matrix3d::Zero();
  Pc(0, 0) = Pc(1, 1) = 1.0;
  Ps(1, 0) = 1.0;
  Ps(0, 1) = -1.0;
  P3(2, 2) = 1.0;
  for (int k = 1; k < kTreeNBodies; ++k) {
    const Body& b = b_[k];
    Pin& j = pin_[k];
    j.A = b.R_PF * Pc * b.R_MB;
    j.B = b.R_PF * Ps * b.R_MB;
    j.C0 = b.R_PF * P3 * b.R_MB;
    j.pa = b.R_PF * Pc * b.p_MB;
    j.pb = b.R_PF * Ps * b.p_MB;
    j.pc = b.p_PF + b.R_PF * P3 * b.p_MB;
    j.p_PF = b.p_PF;
    j.axis_P = b.R_PF.col(2);
    // URDF pins about a coordinate axis of the parent link with the body origin on the axis
    // (the Go1 legs): R_PF Rz(th) R_MB = Rot_i(+-th), p_MB = 0 (cheaper kinematics).
    for (int i = 0; i < 3 && j.axis < 0 && coordinate_axis_pins; ++i) {
      Matrix3d Ei = Matrix3d::Zero();
      Ei(i, i) = 1.0;
      Vector3d ei = Vector3d::Zero();
      ei[i] = 1.0;
      for (double sign : {1.0, -1.0}) {
        const double err =
            (j.C0 - Ei).cwiseAbs().sum() + (j.A - (Matrix3d::Identity() - Ei)).cwiseAbs().sum() +
            (j.B - sign * skew(ei)).cwiseAbs().sum() + (j.axis_P - sign * ei).cwiseAbs().sum() +
            j.pa.cwiseAbs().sum() + j.pb.cwiseAbs().sum() + (j.pc - j.p_PF).cwiseAbs().sum();
        if (err < 1e-14) {
          j.axis = i;
          j.sign = sign;
          break;
        }
      }
    }
  }
}

int TreeDynamics::coordinateAxisPins() const {
  int n = 0;
  for (int k = 1; k < kTreeNBodies; ++k) n += pin_[k].axis >= 0 ? 1 : 0;
  return n;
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
  // --- kinematics (ground frame). Spatial quantities about the ground origin are stored as
  // pairs of 3-vectors: velocity V = [w; v_O], motion subspace S = [sa; sb], force [n; f].
  std::array<Matrix3d, kTreeNBodies> R;
  std::array<Vector3d, kTreeNBodies> p, Vw, Vv, sa, sb;
  const double qn = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  {
    const double qw = q[0] / qn, qx = q[1] / qn, qy = q[2] / qn, qz = q[3] / qn;
    R[0] << 1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qw * qz), 2 * (qx * qz + qw * qy),
        2 * (qx * qy + qw * qz), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qw * qx),
        2 * (qx * qz - qw * qy), 2 * (qy * qz + qw * qx), 1 - 2 * (qx * qx + qy * qy);
  }
  p[0] = Vector3d(q[4], q[5], q[6]);
  const Vector3d w0(u[0], u[1], u[2]), v0(u[3], u[4], u[5]);
  Vw[0] = w0;
  Vv[0] = v0 + cross(p[0], w0);
  for (int k = 1; k < kTreeNBodies; ++k) {
    const Pin& j = pin_[k];
    const int P = b_[k].parent;
    const double th = q[b_[k].dof + 1], thd = u[b_[k].dof];
    const double c = std::cos(th), sn = std::sin(th);
    const Vector3d o = p[P] + mul(R[P], j.p_PF);
    if (j.axis >= 0) {  // rotation about a coordinate axis of the parent: mix two columns
      const int i = j.axis, i1 = (i + 1) % 3, i2 = (i + 2) % 3;
      const double s1 = j.sign * sn;
      R[k].col(i) = R[P].col(i);
      R[k].col(i1) = c * R[P].col(i1) + s1 * R[P].col(i2);
      R[k].col(i2) = c * R[P].col(i2) - s1 * R[P].col(i1);
      p[k] = o;
      sa[k] = j.sign * R[P].col(i);
    } else {
      Matrix3d Rl;  // R_PF Rz(th) R_MB = c A + s B + C0
      for (int i = 0; i < 9; ++i)
        Rl.data()[i] = c * j.A.data()[i] + sn * j.B.data()[i] + j.C0.data()[i];
      R[k] = mul(R[P], Rl);
      p[k] = p[P] + mul(R[P], Vector3d(c * j.pa + sn * j.pb + j.pc));
      sa[k] = mul(R[P], j.axis_P);
    }
    sb[k] = cross(o, sa[k]);
    Vw[k] = Vw[P] + sa[k] * thd;
    Vv[k] = Vv[P] + sb[k] * thd;
  }
  // Spatial inertias about the ground origin: mass m, first moment h = m c, rotational
  // inertia Ib = R Ic R^T + m (|c|^2 1 - c c^T) (the 6 x 6 form is [[Ib, [h]x], [-[h]x, m 1]]).
  std::array<Vector3d, kTreeNBodies> h;
  std::array<Matrix3d, kTreeNBodies> Ib;
  Vector3d mc = Vector3d::Zero(), mvc = Vector3d::Zero();
  for (int k = 0; k < kTreeNBodies; ++k) {
    const Body& b = b_[k];
    const Vector3d c = p[k] + mul(R[k], b.c_B);
    h[k] = b.m * c;
    const Matrix3d T = mul(R[k], b.Ic_B);
    const double hc = h[k].dot(c);
    Matrix3d& I = Ib[k];
    for (int r = 0; r < 3; ++r)
      for (int s = r; s < 3; ++s) {
        const double x = T(r, 0) * R[k](s, 0) + T(r, 1) * R[k](s, 1) + T(r, 2) * R[k](s, 2) -
                         h[k][r] * c[s] + (r == s ? hc : 0.0);
        I(r, s) = x;
        I(s, r) = x;
      }
    mc += h[k];
    mvc += b.m * Vv[k] + cross(Vw[k], h[k]);  // m (v_O + w x c)
  }
  for (int i = 0; i < 3; ++i) {
    e.com[i] = mc[i] / total_mass_;
    e.com_v[i] = mvc[i] / total_mass_;
    e.trunk_p[i] = p[0][i];
    e.trunk_v[i] = v0[i];
    e.trunk_w[i] = w0[i];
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
    const Vector3d pf = p[cb] + mul(R[cb], station_[leg]);
    ContactGeom g;
    model_.contactGeometry(pf.data(), g);
    rep.gap_m[leg] = g.gap;
    rep.force_z_N[leg] = 0.0;
    if (g.gap >= 0.0) continue;
    const Vector3d r(g.point[0], g.point[1], g.point[2]);
    const Vector3d d = r - p[0];
    // Point Jacobian over the chain: trunk [-[d]x, 1] and the leg's three pin columns
    // sb + sa x r (the velocity of the ground point at r is v_O + w x r).
    const int d0 = 6 + kJointsPerLeg * leg;
    Matrix3d Jl;
    Vector3d vp = v0 + cross(w0, d);
    for (int k = cb; k > 0; k = b_[k].parent) {
      const Vector3d col = sb[k] + cross(sa[k], r);
      Jl.col(b_[k].dof - d0) = col;
      vp += col * u[b_[k].dof];
    }
    double f[3], dfdv[9], dfdp[9];
    model_.contactForce(g, vp.data(), f, partials ? dfdv : nullptr, partials ? dfdp : nullptr,
                        secant_friction_);
    const Vector3d F(f[0], f[1], f[2]);
    Q.head<3>() += cross(d, F);
    Q.segment<3>(3) += F;
    for (int i = 0; i < kJointsPerLeg; ++i) Q[d0 + i] += Jl.col(i).dot(F);
    rep.p_passive_W += F.dot(vp);
    addContactPower(model_.cfg().contact, g, vp.data(), f, rep);
    rep.force_z_N[leg] = f[2];
    if (partials && (f[0] != 0.0 || f[1] != 0.0 || f[2] != 0.0)) {
      // J^T G J on the trunk + this leg's columns, with the trunk part of J = [-[d]x, I]
      // used in closed form and the blocks added in place.
      const Matrix3d dx = skew(d);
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
  std::array<Vector3d, kTreeNBodies> Aw, Av, Fn, Ff;
  Aw[0] = Vector3d::Zero();
  Av[0] = Vector3d(0.0, 0.0, g_) + cross(v0, w0);  // gravity + d/dt(S0) u0
  for (int k = 1; k < kTreeNBodies; ++k) {
    const int P = b_[k].parent;
    const double thd = u[b_[k].dof];
    // A = A_P + (V x S) qd, V x [a; b] = [w x a; w x b + v x a]
    Aw[k] = Aw[P] + cross(Vw[k], sa[k]) * thd;
    Av[k] = Av[P] + (cross(Vw[k], sb[k]) + cross(Vv[k], sa[k])) * thd;
  }
  for (int k = 0; k < kTreeNBodies; ++k) {
    const double m = b_[k].m;
    // F = I A + V x* (I V), I [a; b] = [Ib a + h x b; m b - h x a], V x* [n; f] = [w x n + v x f; w
    // x f]
    const Vector3d n1 = mul(Ib[k], Vw[k]) + cross(h[k], Vv[k]);
    const Vector3d f1 = m * Vv[k] - cross(h[k], Vw[k]);
    Fn[k] = mul(Ib[k], Aw[k]) + cross(h[k], Av[k]) + cross(Vw[k], n1) + cross(Vv[k], f1);
    Ff[k] = m * Av[k] - cross(h[k], Aw[k]) + cross(Vw[k], f1);
  }
  for (int k = kTreeNBodies - 1; k > 0; --k) {
    Fn[b_[k].parent] += Fn[k];
    Ff[b_[k].parent] += Ff[k];
  }
  Vec18& QmC = e.QmC;
  for (int k = 1; k < kTreeNBodies; ++k)
    QmC[b_[k].dof] = Q[b_[k].dof] - sa[k].dot(Fn[k]) - sb[k].dot(Ff[k]);
  // Trunk: S0 = [[I, 0], [[p0]x, I]] -> S0^T F = [n - p0 x f; f].
  QmC.head<3>() = Q.head<3>() - (Fn[0] - cross(p[0], Ff[0]));
  QmC.segment<3>(3) = Q.segment<3>(3) - Ff[0];

  // --- mass matrix: composite rigid bodies on the compact inertias, kept in the arrow
  // blocks (trunk T, trunk-leg B_l, leg D_l) that the factorization below reads ---
  std::array<double, kTreeNBodies> cm;
  for (int k = 0; k < kTreeNBodies; ++k) cm[k] = b_[k].m;
  for (int k = kTreeNBodies - 1; k > 0; --k) {
    const int P = b_[k].parent;
    cm[P] += cm[k];
    h[P] += h[k];
    Ib[P] += Ib[k];
  }
  Mat6 T;
  std::array<Eigen::Matrix<double, 6, 3>, kNumLegs> B;
  std::array<Matrix3d, kNumLegs> Dl;
  for (int k = 1; k < kTreeNBodies; ++k) {
    const int dk = b_[k].dof, leg = (dk - 6) / kJointsPerLeg, i = dk - 6 - kJointsPerLeg * leg;
    const Vector3d n = mul(Ib[k], sa[k]) + cross(h[k], sb[k]);
    const Vector3d f = cm[k] * sb[k] - cross(h[k], sa[k]);
    Dl[leg](i, i) = sa[k].dot(n) + sb[k].dot(f);
    for (int j = b_[k].parent; j > 0; j = b_[j].parent) {
      const int jj = b_[j].dof - 6 - kJointsPerLeg * leg;
      Dl[leg](i, jj) = Dl[leg](jj, i) = sa[j].dot(n) + sb[j].dot(f);
    }
    B[leg].block<3, 1>(0, i) = n - cross(p[0], f);
    B[leg].block<3, 1>(3, i) = f;
  }
  {
    // S0^T I S0: the composite inertia about the trunk origin p0.
    const Vector3d& p0 = p[0];
    const Vector3d hp = h[0] - cm[0] * p0;
    const double hp0 = h[0].dot(p0), pp = p0.dot(p0);
    for (int r = 0; r < 3; ++r)
      for (int s = 0; s < 3; ++s)
        T(r, s) = Ib[0](r, s) + p0[r] * h[0][s] + h[0][r] * p0[s] - cm[0] * p0[r] * p0[s] +
                  (r == s ? cm[0] * pp - 2.0 * hp0 : 0.0);
    const Matrix3d hx = skew(hp);
    T.topRightCorner<3, 3>() = hx;
    T.bottomLeftCorner<3, 3>() = -hx;
    T.bottomRightCorner<3, 3>() = cm[0] * Matrix3d::Identity();
  }
  if (partials) {
    Mat18& M = e.M;
    M.setZero();  // unrelated legs do not couple
    M.topLeftCorner<6, 6>() = T;
    for (int l = 0; l < kNumLegs; ++l) {
      const int d0 = 6 + kJointsPerLeg * l;
      M.block<6, 3>(0, d0) = B[l];
      M.block<3, 6>(d0, 0) = B[l].transpose();
      M.block<3, 3>(d0, d0) = Dl[l];
    }
  }
  // --- udot = M^-1 (Q - C): symmetric block elimination of the legs, then LDL^T of the
  // 6 x 6 trunk Schur complement (M is symmetric positive definite: no pivoting) ---
  std::array<Matrix3d, kNumLegs> Dinv;
  std::array<Eigen::Matrix<double, 6, 3>, kNumLegs> E;  // B D^-1
  Mat6 S = T;
  for (int l = 0; l < kNumLegs; ++l) {
    const Matrix3d& D = Dl[l];
    Matrix3d& Di = Dinv[l];
    Di(0, 0) = D(1, 1) * D(2, 2) - D(1, 2) * D(1, 2);
    Di(0, 1) = D(0, 2) * D(1, 2) - D(0, 1) * D(2, 2);
    Di(0, 2) = D(0, 1) * D(1, 2) - D(0, 2) * D(1, 1);
    Di(1, 1) = D(0, 0) * D(2, 2) - D(0, 2) * D(0, 2);
    Di(1, 2) = D(0, 1) * D(0, 2) - D(0, 0) * D(1, 2);
    Di(2, 2) = D(0, 0) * D(1, 1) - D(0, 1) * D(0, 1);
    const double inv_det = 1.0 / (D(0, 0) * Di(0, 0) + D(0, 1) * Di(0, 1) + D(0, 2) * Di(0, 2));
    for (int r = 0; r < 3; ++r)
      for (int s = r; s < 3; ++s) Di(s, r) = Di(r, s) = Di(r, s) * inv_det;
    for (int r = 0; r < 6; ++r)
      for (int s = 0; s < 3; ++s)
        E[l](r, s) = B[l](r, 0) * Di(0, s) + B[l](r, 1) * Di(1, s) + B[l](r, 2) * Di(2, s);
    for (int r = 0; r < 6; ++r)
      for (int s = 0; s <= r; ++s)
        S(r, s) -= E[l](r, 0) * B[l](s, 0) + E[l](r, 1) * B[l](s, 1) + E[l](r, 2) * B[l](s, 2);
  }
  // LDL^T in the lower triangle of S: S(r, s) = L(r, s) D_s for s < r, S(r, r) = D_r.
  double inv_d[6];
  for (int r = 0; r < 6; ++r) {
    for (int s = 0; s < r; ++s) {
      double x = S(r, s);
      for (int k = 0; k < s; ++k) x -= S(r, k) * S(s, k) * inv_d[k];
      S(r, s) = x;
    }
    double dr = S(r, r);
    for (int k = 0; k < r; ++k) dr -= S(r, k) * S(r, k) * inv_d[k];
    inv_d[r] = 1.0 / dr;
  }
  double yb[6];
  for (int r = 0; r < 6; ++r) {
    double x = QmC[r];
    for (int l = 0; l < kNumLegs; ++l) {
      const int d0 = 6 + kJointsPerLeg * l;
      x -= E[l](r, 0) * QmC[d0] + E[l](r, 1) * QmC[d0 + 1] + E[l](r, 2) * QmC[d0 + 2];
    }
    for (int k = 0; k < r; ++k) x -= S(r, k) * inv_d[k] * yb[k];  // L z = b
    yb[r] = x;
  }
  for (int r = 5; r >= 0; --r) {  // L^T y = D^-1 z
    double x = yb[r] * inv_d[r];
    for (int k = r + 1; k < 6; ++k) x -= S(k, r) * inv_d[r] * yb[k];
    yb[r] = x;
  }
  double* udot = e.ydot.data() + kTreeNq;
  for (int r = 0; r < 6; ++r) udot[r] = yb[r];
  for (int l = 0; l < kNumLegs; ++l) {
    const int d0 = 6 + kJointsPerLeg * l;
    for (int r = 0; r < 3; ++r) {
      double x =
          Dinv[l](r, 0) * QmC[d0] + Dinv[l](r, 1) * QmC[d0 + 1] + Dinv[l](r, 2) * QmC[d0 + 2];
      for (int s = 0; s < 6; ++s) x -= E[l](s, r) * yb[s];
      udot[d0 + r] = x;
    }
  }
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
