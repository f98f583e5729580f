// Heavy template code (nested Eigen AutoDiffScalar) lives in this one
// translation unit to keep builds short.
#include "pronk/planner/nlp.hpp"

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <stdexcept>

#include "hyperdual.hpp"

namespace pronk::planner {

// The stance kinematics (joint angles and J_h: two inverse-kinematics legs with atan2, sqrt
// and trig) depend on 4 of a block's 11-12 variables (x, z, pitch, virtual foot). Evaluated
// in HyperDual<4> and lifted by the chain rule they take ~45 % fewer instructions than the
// direct HyperDual<12>/<11> evaluation (callgrind, docs/planner.md); same derivatives to
// rounding (test_planner_derivatives). Off by default (solver.derivatives: direct): the last
// bits move Ipopt's path, and the demo's continuous learning depends on the exact elastic
// plan (docs/planner.md, issue 12).
namespace {
template <int N>
void liftedStanceKinematics(const ModelParams& p, const Vec3<hd::HyperDual<N>>& q,
                            const hd::HyperDual<N>& virt_x, Vec4<hd::HyperDual<N>>& theta,
                            Eigen::Matrix<hd::HyperDual<N>, 4, 3>* Jh) {
  using H4 = hd::HyperDual<4>;
  using HN = hd::HyperDual<N>;
  constexpr int kH = HN::kH;
  const Vec3<H4> q4(H4::variable(q(0).v, 0), H4::variable(q(1).v, 1), H4::variable(q(2).v, 2));
  const H4 v4 = H4::variable(virt_x.v, 3);
  Vec4<H4> th4;
  Eigen::Matrix<H4, 4, 3> J4;
  stanceKinematics<H4>(p, q4, v4, th4, Jh ? &J4 : nullptr);
  const int n_out = Jh ? 16 : 4;
  std::array<const H4*, 16> o{};
  for (int i = 0; i < 4; ++i) o[i] = &th4(i);
  for (int r = 0; r < 4 && Jh; ++r) {
    for (int c = 0; c < 3; ++c) o[4 + 3 * r + c] = &J4(r, c);
  }
  // Chain rule for all outputs at once, as two small matrix products:
  //   g_out = G c1,  H_out = B [c1; c2]
  // G (N x 4): the inner variables' gradients y_k'; B: their Hessians y_k'' and the 10
  // symmetric outer products y_k' y_l'^T + y_l' y_k'^T (k > l) / y_k' y_k'^T, packed;
  // c1 = o' and c2 = o'' (packed) of each output o.
  const std::array<const HN*, 4> y{&q(0), &q(1), &q(2), &virt_x};
  Eigen::Matrix<double, N, 4> G;
  Eigen::Matrix<double, kH, 14> B;
  for (int k = 0; k < 4; ++k) {
    for (int i = 0; i < N; ++i) G(i, k) = y[k]->g[i];
    for (int h = 0; h < kH; ++h) B(h, k) = y[k]->H[h];
  }
  for (int k = 0; k < 4; ++k) {
    for (int l = 0; l <= k; ++l) {
      const int col = 4 + H4::hindex(k, l);
      int h = 0;
      for (int i = 0; i < N; ++i) {
        for (int j = 0; j <= i; ++j, ++h) {
          B(h, col) = k == l ? G(i, k) * G(j, k) : G(i, k) * G(j, l) + G(i, l) * G(j, k);
        }
      }
    }
  }
  Eigen::Matrix<double, 14, 16> C;
  if (n_out < 16) C.setZero();
  for (int m = 0; m < n_out; ++m) {
    for (int k = 0; k < 4; ++k) C(k, m) = o[m]->g[k];
    for (int h = 0; h < H4::kH; ++h) C(4 + h, m) = o[m]->H[h];
  }
  const Eigen::Matrix<double, N, 16> g_out = G.lazyProduct(C.template topRows<4>());
  const Eigen::Matrix<double, kH, 16> H_out = B.lazyProduct(C);
  for (int m = 0; m < n_out; ++m) {
    HN& out = m < 4 ? theta(m) : (*Jh)((m - 4) / 3, (m - 4) % 3);
    out.v = o[m]->v;
    for (int i = 0; i < N; ++i) out.g[i] = g_out(i, m);
    for (int h = 0; h < kH; ++h) out.H[h] = H_out(h, m);
  }
}
}  // namespace

template <>
void stanceKinematics<hd::HyperDual<12>>(const ModelParams& p, const Vec3<hd::HyperDual<12>>& q,
                                         const hd::HyperDual<12>& virt_x,
                                         Vec4<hd::HyperDual<12>>& theta,
                                         Eigen::Matrix<hd::HyperDual<12>, 4, 3>* Jh) {
  if (!p.lift_kinematics_derivatives) return stanceKinematicsDirect(p, q, virt_x, theta, Jh);
  liftedStanceKinematics<12>(p, q, virt_x, theta, Jh);
}
template <>
void stanceKinematics<hd::HyperDual<11>>(const ModelParams& p, const Vec3<hd::HyperDual<11>>& q,
                                         const hd::HyperDual<11>& virt_x,
                                         Vec4<hd::HyperDual<11>>& theta,
                                         Eigen::Matrix<hd::HyperDual<11>, 4, 3>* Jh) {
  if (!p.lift_kinematics_derivatives) return stanceKinematicsDirect(p, q, virt_x, theta, Jh);
  liftedStanceKinematics<11>(p, q, virt_x, theta, Jh);
}

namespace {

template <int NV>
using AD1 = Eigen::AutoDiffScalar<Eigen::Matrix<double, NV, 1>>;
template <int NV>
using AD2 = Eigen::AutoDiffScalar<Eigen::Matrix<AD1<NV>, NV, 1>>;

/// Value and Jacobian of f: R^NV -> R^NO by forward-mode AD.
template <int NV, int NO, class F>
void valueAndJacobian(const F& f, const Eigen::Matrix<double, NV, 1>& v,
                      Eigen::Matrix<double, NO, 1>* value, Eigen::Matrix<double, NO, NV>* jac) {
  Eigen::Matrix<AD1<NV>, NV, 1> a;
  for (int i = 0; i < NV; ++i) a(i) = AD1<NV>(v(i), NV, i);
  const Eigen::Matrix<AD1<NV>, NO, 1> r = f(a);
  for (int o = 0; o < NO; ++o) {
    if (value) (*value)(o) = r(o).value();
    if (jac) jac->row(o) = r(o).derivatives().transpose();
  }
}

/// Hessian of lambda^T f by nested forward-mode AD.
template <int NV, int NO, class F>
Eigen::Matrix<double, NV, NV> lagrangianHessian(const F& f, const Eigen::Matrix<double, NV, 1>& v,
                                                const Eigen::Matrix<double, NO, 1>& lambda) {
  Eigen::Matrix<AD2<NV>, NV, 1> a;
  for (int i = 0; i < NV; ++i) {
    a(i).value() = AD1<NV>(v(i), NV, i);
    for (int j = 0; j < NV; ++j) {
      a(i).derivatives()(j) = AD1<NV>(i == j ? 1.0 : 0.0);
    }
  }
  const Eigen::Matrix<AD2<NV>, NO, 1> r = f(a);
  Eigen::Matrix<double, NV, NV> H = Eigen::Matrix<double, NV, NV>::Zero();
  for (int o = 0; o < NO; ++o) {
    if (lambda(o) == 0.0) continue;
    for (int j = 0; j < NV; ++j)
      H.row(j) += lambda(o) * r(o).derivatives()(j).derivatives().transpose();
  }
  return H;
}

// Block functions. Stance: v = [x(6), u(4), h, p]; flight: v = [x(6), h];
// power: v = [x(6), u(4), p]; take-off: v = [x, z, p].
struct StanceBlock {
  const ModelParams* p;
  template <class V>
  Eigen::Matrix<typename V::Scalar, 6, 1> operator()(const V& v) const {
    using T = typename V::Scalar;
    const Vec6<T> s = v.template head<6>();
    const Vec4<T> u = v.template segment<4>(6);
    return stanceStep<T>(*p, s, u, v(10), v(11));
  }
};
struct FlightBlock {
  const ModelParams* p;
  template <class V>
  Eigen::Matrix<typename V::Scalar, 6, 1> operator()(const V& v) const {
    using T = typename V::Scalar;
    const Vec6<T> s = v.template head<6>();
    return flightStep<T>(*p, s, v(6));
  }
};
struct PowerBlock {
  const ModelParams* p;
  template <class V>
  Eigen::Matrix<typename V::Scalar, 4, 1> operator()(const V& v) const {
    using T = typename V::Scalar;
    const Vec6<T> s = v.template head<6>();
    const Vec4<T> thd = stanceJointVelocities<T>(*p, s, v(10));
    Eigen::Matrix<T, 4, 1> out;
    for (int i = 0; i < 4; ++i) out(i) = v(6 + i) * thd(i);
    return out;
  }
};
struct TakeoffBlock {
  const ModelParams* p;
  template <class V>
  Eigen::Matrix<typename V::Scalar, 1, 1> operator()(const V& v) const {
    using T = typename V::Scalar;
    using std::sqrt;
    const T dx = v(0) - v(2);
    Eigen::Matrix<T, 1, 1> out;
    out(0) = sqrt(dx * dx + v(1) * v(1)) - p->l_virt_m;
    return out;
  }
};

/// Value, Jacobian (NO x NV, row-major) and the NO packed Hessians of f in
/// one second-order forward pass.
template <int NV, int NO, class F>
void secondOrderBlock(const F& f, const Eigen::Matrix<double, NV, 1>& v, double* jac,
                      double* hess) {
  using HD = hd::HyperDual<NV>;
  Eigen::Matrix<HD, NV, 1> a;
  for (int i = 0; i < NV; ++i) a(i) = HD::variable(v(i), i);
  const Eigen::Matrix<HD, NO, 1> r = f(a);
  for (int o = 0; o < NO; ++o) {
    std::memcpy(jac + o * NV, r(o).g.data(), sizeof(double) * NV);
    std::memcpy(hess + o * HD::kH, r(o).H.data(), sizeof(double) * HD::kH);
  }
}

constexpr double kInf = 1e19;  // Ipopt's default nlp_upper_bound_inf is 1e19

}  // namespace

PronkNlp::PronkNlp(const PlannerConfig& config) : cfg_(config) {
  cfg_.validate();
  cfg_.model.lift_kinematics_derivatives = cfg_.solver.derivatives == "lifted";
  N_ = cfg_.N;
  n_td_ = cfg_.n_td;
  n_to_ = cfg_.n_to;
  n_stance_ = n_to_ - n_td_;
  num_vars_ = 6 * (N_ + 1) + 4 * N_ + 2 + 8 * n_stance_;
  row_per_ = 6 * N_;
  row_td_ = row_per_ + 5;
  row_to_ = row_td_ + 1;
  row_foot_ = row_to_ + 1;
  row_pow_ = row_foot_ + 1;
  num_cons_ = row_pow_ + 4 * n_stance_;
  {  // contact model option (contact.hpp): friction-cone rows after the thesis rows, none when off
    FrictionCone::Layout lay{n_td_, n_to_, {}, {}, ip()};
    for (int n = 0; n <= N_; ++n) lay.q.push_back({ix(n, 0), ix(n, 1), ix(n, 2)});
    for (int n = 0; n < N_; ++n) lay.u.push_back({iu(n, 0), iu(n, 1), iu(n, 2), iu(n, 3)});
    cone_ = std::make_shared<const FrictionCone>(cfg_.model, cfg_.contact, std::move(lay));
    row_cone_ = num_cons_;
    num_cons_ += cone_->numRows();
  }
  stance_jac_.resize(static_cast<std::size_t>(n_stance_) * 6 * 12);
  stance_hess_.resize(static_cast<std::size_t>(n_stance_) * 6 * 78);
  power_jac_.resize(static_cast<std::size_t>(n_stance_) * 4 * 11);
  power_hess_.resize(static_cast<std::size_t>(n_stance_) * 4 * 66);

  // Jacobian structure (the fill order of jacobian() must match).
  auto jac = [this](int r, int c) {
    jac_rows_.push_back(r);
    jac_cols_.push_back(c);
  };
  for (int n = 0; n < N_; ++n) {
    const bool st = isStanceInterval(n);
    for (int i = 0; i < 6; ++i) {
      const int r = 6 * n + i;
      for (int j = 0; j < 6; ++j) jac(r, ix(n, j));
      if (st) {
        for (int j = 0; j < 4; ++j) jac(r, iu(n, j));
      }
      jac(r, ih());
      if (st) jac(r, ip());
      jac(r, ix(n + 1, i));
    }
  }
  for (int j = 0; j < 5; ++j) {
    jac(row_per_ + j, ix(0, j + 1));
    jac(row_per_ + j, ix(N_, j + 1));
  }
  jac(row_td_, ix(n_td_, 1));
  jac(row_to_, ix(n_to_, 0));
  jac(row_to_, ix(n_to_, 1));
  jac(row_to_, ip());
  jac(row_foot_, ix(n_td_, 0));
  jac(row_foot_, ip());
  for (int k = 0; k < n_stance_; ++k) {
    const int n = n_td_ + k;
    for (int i = 0; i < 4; ++i) {
      const int r = row_pow_ + 4 * k + i;
      for (int j = 0; j < 6; ++j) jac(r, ix(n, j));
      jac(r, iu(n, i));
      jac(r, ip());
      jac(r, iw(k, i, 0));
      jac(r, iw(k, i, 1));
    }
  }
  for (std::size_t b = 0; b < cone_->blocks().size(); ++b) {
    for (int k = 0; k < 4; ++k) {
      for (int idx : cone_->blocks()[b]) jac(row_cone_ + 4 * static_cast<int>(b) + k, idx);
    }
  }

  // Hessian structure: dense lower triangles of the per-block Hessians,
  // duplicates (shared h, p, nodes in several blocks) merged into one entry.
  std::map<std::pair<int, int>, int> index;
  auto block = [&](const std::vector<int>& globals) {
    for (std::size_t a = 0; a < globals.size(); ++a) {
      for (std::size_t b = 0; b <= a; ++b) {
        const int r = std::max(globals[a], globals[b]);
        const int c = std::min(globals[a], globals[b]);
        auto it = index.find({r, c});
        if (it == index.end()) {
          it = index.emplace(std::make_pair(r, c), static_cast<int>(hess_rows_.size())).first;
          hess_rows_.push_back(r);
          hess_cols_.push_back(c);
        }
        hess_slots_.push_back(it->second);
      }
    }
  };
  for (int n = 0; n < N_; ++n) {
    std::vector<int> g;
    for (int j = 0; j < 6; ++j) g.push_back(ix(n, j));
    if (isStanceInterval(n)) {
      for (int j = 0; j < 4; ++j) g.push_back(iu(n, j));
      g.push_back(ih());
      g.push_back(ip());
    } else {
      g.push_back(ih());
    }
    block(g);
  }
  block({ix(n_to_, 0), ix(n_to_, 1), ip()});
  for (int k = 0; k < n_stance_; ++k) {
    const int n = n_td_ + k;
    std::vector<int> g;
    for (int j = 0; j < 6; ++j) g.push_back(ix(n, j));
    for (int j = 0; j < 4; ++j) g.push_back(iu(n, j));
    g.push_back(ip());
    block(g);
  }
  {  // loss model option (losses.hpp): its objective blocks, none when off
    LossTerms::Layout lay{N_, n_td_, n_to_, {}, ih(), ip()};
    for (int n = 0; n <= N_; ++n)
      lay.x.push_back({ix(n, 0), ix(n, 1), ix(n, 2), ix(n, 3), ix(n, 4), ix(n, 5)});
    losses_ = std::make_shared<const LossTerms>(cfg_.model, cfg_.losses, std::move(lay));
    for (const std::vector<int>& g : losses_->blocks()) block(g);
  }
  for (const auto& g : cone_->blocks()) block(std::vector<int>(g.begin(), g.end()));
  // Objective: f = h S / (m g xN); entries (h,xN), (xN,xN), (w,h), (w,xN).
  auto pair_entry = [&](int a, int b) {
    const int r = std::max(a, b), c = std::min(a, b);
    auto it = index.find({r, c});
    if (it == index.end()) {
      it = index.emplace(std::make_pair(r, c), static_cast<int>(hess_rows_.size())).first;
      hess_rows_.push_back(r);
      hess_cols_.push_back(c);
    }
    obj_slots_.push_back(it->second);
  };
  const int xN = ix(N_, 0);
  pair_entry(ih(), xN);
  pair_entry(xN, xN);
  for (int k = 0; k < n_stance_; ++k) {
    for (int i = 0; i < 4; ++i) {
      for (int s = 0; s < 2; ++s) {
        pair_entry(iw(k, i, s), ih());
        pair_entry(iw(k, i, s), xN);
      }
    }
  }
}

void PronkNlp::bounds(std::vector<double>& xl, std::vector<double>& xu, std::vector<double>& gl,
                      std::vector<double>& gu) const {
  const BoundsConfig& b = cfg_.bounds;
  xl.assign(num_vars_, -kInf);
  xu.assign(num_vars_, kInf);
  const Bounds sb[6] = {b.x_m, b.z_m, b.pitch_rad, b.xd_mps, b.zd_mps, b.pitch_rate_radps};
  for (int n = 0; n <= N_; ++n) {
    for (int i = 0; i < 6; ++i) {
      xl[ix(n, i)] = sb[i].lo;
      xu[ix(n, i)] = sb[i].hi;
    }
  }
  xl[ix(0, 0)] = xu[ix(0, 0)] = 0.0;  // x_0 = 0
  xl[ix(0, 4)] = xu[ix(0, 4)] = 0.0;  // zd_0 = 0 (apex)
  for (int n = 0; n < N_; ++n) {
    for (int j = 0; j < 4; ++j) {
      const double t = isStanceInterval(n) ? b.tau_max_Nm[j] : 0.0;
      xl[iu(n, j)] = -t;
      xu[iu(n, j)] = t;
    }
  }
  xl[ih()] = b.h_s.lo;
  xu[ih()] = b.h_s.hi;
  for (int k = 0; k < n_stance_; ++k) {
    for (int i = 0; i < 4; ++i) {
      xl[iw(k, i, 0)] = 0.0;
      xl[iw(k, i, 1)] = 0.0;
    }
  }
  gl.assign(num_cons_, 0.0);
  gu.assign(num_cons_, 0.0);
  std::fill(gu.begin() + row_cone_, gu.end(), kInf);  // friction cone: g >= 0
}

std::vector<double> PronkNlp::initialGuess(const Plan* warm) const {
  const ModelParams& mp = cfg_.model;
  std::vector<double> v(num_vars_, 0.0);
  const double th = mp.theta_virt_rad;
  const double l = mp.l_virt_m;
  const double g = mp.g_mps2;
  if (warm != nullptr && warm->N == N_ && warm->n_td == n_td_ && warm->n_to == n_to_ &&
      static_cast<int>(warm->x.size()) == N_ + 1 && static_cast<int>(warm->u.size()) == N_) {
    for (int n = 0; n <= N_; ++n) {
      for (int i = 0; i < 6; ++i) v[ix(n, i)] = warm->x[n][i];
    }
    for (int n = 0; n < N_; ++n) {
      for (int j = 0; j < 4; ++j) v[iu(n, j)] = isStanceInterval(n) ? warm->u[n][j] : 0.0;
    }
    v[ih()] = std::clamp(warm->h, cfg_.bounds.h_s.lo, cfg_.bounds.h_s.hi);
    v[ip()] = v[ix(n_td_, 0)] + l * std::sin(th);
    // Different springs in the warm plan: keep its trajectory dynamically
    // feasible by adding the spring-torque difference to the motor torques,
    // tau_new = tau_warm + (K_new - K_warm)(theta - theta0) (clamped to limits).
    const double warm_virt = 0.5 * (warm->foot_x_hind_m + warm->foot_x_front_m);
    for (int n = n_td_; n < n_to_; ++n) {
      const Vec3<double> q(v[ix(n, 0)], v[ix(n, 1)], v[ix(n, 2)]);
      Vec4<double> theta;
      stanceKinematics<double>(mp, q, warm_virt, theta, nullptr);
      for (int j = 0; j < 4; ++j) {
        const double dk = mp.k_Nm_per_rad[j] - warm->params.k_Nm_per_rad[j];
        const double dtheta0 = mp.theta0_rad[j] - warm->params.theta0_rad[j];
        double u = v[iu(n, j)] + dk * (theta(j) - mp.theta0_rad[j]) -
                   warm->params.k_Nm_per_rad[j] * dtheta0;
        u = std::clamp(u, -cfg_.bounds.tau_max_Nm[j], cfg_.bounds.tau_max_Nm[j]);
        v[iu(n, j)] = u;
      }
    }
  } else {
    // Cold start: apex at node 0, ballistic fall to the touchdown height,
    // a half sine in z during stance that reverses zd (spring-mass bounce), the
    // mirrored flight; constant forward speed chosen so that the take-off
    // leg length equals l_virt; pitch 0; torques 0.
    const double h = cfg_.solver.h_init_s;
    const double Tf = n_td_ * h;
    const double Ts = n_stance_ * h;
    const double z_td = l * std::cos(th);
    const double vz = g * Tf;
    const double z0 = z_td + 0.5 * g * Tf * Tf;
    const double vx = std::max(2.0 * l * std::sin(th) / Ts, 0.05);
    for (int n = 0; n <= N_; ++n) {
      const double t = n * h;
      double z, zd;
      if (n <= n_td_) {
        z = z0 - 0.5 * g * t * t;
        zd = -g * t;
      } else if (n <= n_to_) {
        // Spring-mass-like half oscillation that reverses zd.
        const double w = M_PI / Ts;
        const double tau = t - Tf;
        z = z_td - (vz / w) * std::sin(w * tau);
        zd = -vz * std::cos(w * tau);
      } else {
        const double tau = t - Tf - Ts;
        z = z_td + vz * tau - 0.5 * g * tau * tau;
        zd = vz - g * tau;
      }
      v[ix(n, 0)] = vx * t;
      v[ix(n, 1)] = z;
      v[ix(n, 2)] = 0.0;
      v[ix(n, 3)] = vx;
      v[ix(n, 4)] = (n == 0) ? 0.0 : zd;
      v[ix(n, 5)] = 0.0;
    }
    v[ih()] = h;
    v[ip()] = v[ix(n_td_, 0)] + l * std::sin(th);
  }
  // Power split consistent with the guessed torques and velocities.
  for (int k = 0; k < n_stance_; ++k) {
    const int n = n_td_ + k;
    Vec6<double> s;
    for (int i = 0; i < 6; ++i) s(i) = v[ix(n, i)];
    const Vec4<double> thd = stanceJointVelocities<double>(mp, s, v[ip()]);
    for (int i = 0; i < 4; ++i) {
      const double w = v[iu(n, i)] * thd(i);
      v[iw(k, i, 0)] = std::max(w, 0.0);
      v[iw(k, i, 1)] = std::max(-w, 0.0);
    }
  }
  return v;
}

std::vector<double> PronkNlp::warmPoint(const std::vector<double>& x) const {
  std::vector<double> v = x;
  const ModelParams& mp = cfg_.model;
  // Measured: moving the foot with the new angle (and leaving the trajectory) gives 15
  // iterations for +1 deg, keeping the old foot 25 (docs/planner.md).
  v[ip()] = v[ix(n_td_, 0)] + mp.l_virt_m * std::sin(mp.theta_virt_rad);
  v[ih()] = std::clamp(v[ih()], cfg_.bounds.h_s.lo, cfg_.bounds.h_s.hi);
  return v;
}

double PronkNlp::objective(const double* v) const {
  double S = 0.0;
  for (int k = 0; k < n_stance_; ++k) {
    for (int i = 0; i < 4; ++i) S += v[iw(k, i, 0)] + v[iw(k, i, 1)];
  }
  const double c = cfg_.model.m_kg * cfg_.model.g_mps2;
  const double f = v[ih()] * S / (c * v[ix(N_, 0)]);
  return losses_->enabled() ? f + losses_->objective(v) : f;
}

void PronkNlp::gradient(const double* v, double* grad) const {
  std::fill(grad, grad + num_vars_, 0.0);
  double S = 0.0;
  for (int k = 0; k < n_stance_; ++k) {
    for (int i = 0; i < 4; ++i) S += v[iw(k, i, 0)] + v[iw(k, i, 1)];
  }
  const double c = cfg_.model.m_kg * cfg_.model.g_mps2;
  const double h = v[ih()];
  const double xN = v[ix(N_, 0)];
  grad[ih()] = S / (c * xN);
  grad[ix(N_, 0)] = -h * S / (c * xN * xN);
  for (int k = 0; k < n_stance_; ++k) {
    for (int i = 0; i < 4; ++i) {
      grad[iw(k, i, 0)] = h / (c * xN);
      grad[iw(k, i, 1)] = h / (c * xN);
    }
  }
  losses_->addGradient(v, grad);
}

void PronkNlp::constraints(const double* v, double* g) const {
  const ModelParams& mp = cfg_.model;
  for (int n = 0; n < N_; ++n) {
    Vec6<double> s;
    for (int i = 0; i < 6; ++i) s(i) = v[ix(n, i)];
    Vec6<double> next;
    if (isStanceInterval(n)) {
      Vec4<double> u;
      for (int j = 0; j < 4; ++j) u(j) = v[iu(n, j)];
      next = stanceStep<double>(mp, s, u, v[ih()], v[ip()]);
    } else {
      next = flightStep<double>(mp, s, v[ih()]);
    }
    for (int i = 0; i < 6; ++i) g[6 * n + i] = next(i) - v[ix(n + 1, i)];
  }
  for (int j = 0; j < 5; ++j) g[row_per_ + j] = v[ix(N_, j + 1)] - v[ix(0, j + 1)];
  g[row_td_] = v[ix(n_td_, 1)] - mp.l_virt_m * std::cos(mp.theta_virt_rad);
  const double dx = v[ix(n_to_, 0)] - v[ip()];
  const double z = v[ix(n_to_, 1)];
  g[row_to_] = std::sqrt(dx * dx + z * z) - mp.l_virt_m;
  g[row_foot_] = v[ip()] - v[ix(n_td_, 0)] - mp.l_virt_m * std::sin(mp.theta_virt_rad);
  for (int k = 0; k < n_stance_; ++k) {
    const int n = n_td_ + k;
    Vec6<double> s;
    for (int i = 0; i < 6; ++i) s(i) = v[ix(n, i)];
    const Vec4<double> thd = stanceJointVelocities<double>(mp, s, v[ip()]);
    for (int i = 0; i < 4; ++i) {
      g[row_pow_ + 4 * k + i] = v[iw(k, i, 0)] - v[iw(k, i, 1)] - v[iu(n, i)] * thd(i);
    }
  }
  if (cone_->enabled()) cone_->constraints(v, g + row_cone_);
}

void PronkNlp::evaluateBlocks(const double* v) const {
  const std::size_t nv = static_cast<std::size_t>(num_vars_);
  if (cache_v_.size() == nv && std::memcmp(cache_v_.data(), v, nv * sizeof(double)) == 0) return;
  cache_v_.clear();  // invalid while being filled
  const ModelParams& mp = cfg_.model;
  for (int k = 0; k < n_stance_; ++k) {
    const int n = n_td_ + k;
    Eigen::Matrix<double, 12, 1> a;
    for (int j = 0; j < 6; ++j) a(j) = v[ix(n, j)];
    for (int j = 0; j < 4; ++j) a(6 + j) = v[iu(n, j)];
    a(10) = v[ih()];
    a(11) = v[ip()];
    secondOrderBlock<12, 6>(StanceBlock{&mp}, a, &stance_jac_[k * 6 * 12],
                            &stance_hess_[k * 6 * 78]);
    Eigen::Matrix<double, 11, 1> b;
    for (int j = 0; j < 10; ++j) b(j) = a(j);
    b(10) = v[ip()];
    secondOrderBlock<11, 4>(PowerBlock{&mp}, b, &power_jac_[k * 4 * 11], &power_hess_[k * 4 * 66]);
  }
  cache_v_.assign(v, v + nv);
}

void PronkNlp::jacobian(const double* v, double* values) const {
  const ModelParams& mp = cfg_.model;
  evaluateBlocks(v);
  int c = 0;
  for (int n = 0; n < N_; ++n) {
    if (isStanceInterval(n)) {
      const double* J = &stance_jac_[(n - n_td_) * 6 * 12];
      for (int i = 0; i < 6; ++i) {
        for (int j = 0; j < 12; ++j) values[c++] = J[i * 12 + j];
        values[c++] = -1.0;
      }
    } else {
      Eigen::Matrix<double, 7, 1> a;
      for (int j = 0; j < 6; ++j) a(j) = v[ix(n, j)];
      a(6) = v[ih()];
      Eigen::Matrix<double, 6, 7> J;
      valueAndJacobian<7, 6>(FlightBlock{&mp}, a, nullptr, &J);
      for (int i = 0; i < 6; ++i) {
        for (int j = 0; j < 7; ++j) values[c++] = J(i, j);
        values[c++] = -1.0;
      }
    }
  }
  for (int j = 0; j < 5; ++j) {
    values[c++] = -1.0;
    values[c++] = 1.0;
  }
  values[c++] = 1.0;
  {
    Eigen::Matrix<double, 3, 1> a(v[ix(n_to_, 0)], v[ix(n_to_, 1)], v[ip()]);
    Eigen::Matrix<double, 1, 3> J;
    valueAndJacobian<3, 1>(TakeoffBlock{&mp}, a, nullptr, &J);
    for (int j = 0; j < 3; ++j) values[c++] = J(0, j);
  }
  values[c++] = -1.0;
  values[c++] = 1.0;
  for (int k = 0; k < n_stance_; ++k) {
    const double* J = &power_jac_[k * 4 * 11];
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 6; ++j) values[c++] = -J[i * 11 + j];
      values[c++] = -J[i * 11 + 6 + i];
      values[c++] = -J[i * 11 + 10];
      values[c++] = 1.0;
      values[c++] = -1.0;
    }
  }
  if (cone_->enabled()) {
    cone_->jacobian(v, values + c);
    c += 32 * static_cast<int>(cone_->blocks().size());
  }
  if (c != static_cast<int>(jac_rows_.size())) throw std::logic_error("jacobian fill mismatch");
}

void PronkNlp::hessian(const double* v, double obj_factor, const double* lambda,
                       double* values) const {
  const ModelParams& mp = cfg_.model;
  evaluateBlocks(v);
  std::fill(values, values + hess_rows_.size(), 0.0);
  int c = 0;
  auto scatter = [&](const auto& H) {
    const int nv = static_cast<int>(H.rows());
    for (int a = 0; a < nv; ++a) {
      for (int b = 0; b <= a; ++b) values[hess_slots_[c++]] += H(a, b);
    }
  };
  // Packed lower triangles (same a >= b order) of NO outputs, weighted by lam.
  auto scatterPacked = [&](const double* Hs, int no, int nh, const double* lam) {
    for (int k = 0; k < nh; ++k) {
      double s = 0.0;
      for (int o = 0; o < no; ++o) s += lam[o] * Hs[o * nh + k];
      values[hess_slots_[c++]] += s;
    }
  };
  for (int n = 0; n < N_; ++n) {
    Eigen::Matrix<double, 6, 1> lam;
    for (int i = 0; i < 6; ++i) lam(i) = lambda[6 * n + i];
    if (isStanceInterval(n)) {
      scatterPacked(&stance_hess_[(n - n_td_) * 6 * 78], 6, 78, lam.data());
    } else {
      // RK4 is exact on the ballistic ODE: F = (x + h xd, z + h zd - g h^2/2,
      // pitch + h pitch_rate, xd, zd - g h, pitch_rate); analytic Hessian
      // (checked against finite differences in test_planner_derivatives).
      Eigen::Matrix<double, 7, 7> H = Eigen::Matrix<double, 7, 7>::Zero();
      H(6, 3) = lam(0);
      H(6, 4) = lam(1);
      H(6, 5) = lam(2);
      H(6, 6) = -mp.g_mps2 * lam(1);
      scatter(H);
    }
  }
  {
    Eigen::Matrix<double, 3, 1> a(v[ix(n_to_, 0)], v[ix(n_to_, 1)], v[ip()]);
    Eigen::Matrix<double, 1, 1> lam;
    lam(0) = lambda[row_to_];
    scatter(lagrangianHessian<3, 1>(TakeoffBlock{&mp}, a, lam));
  }
  for (int k = 0; k < n_stance_; ++k) {
    double lam[4];
    for (int i = 0; i < 4; ++i) lam[i] = -lambda[row_pow_ + 4 * k + i];
    scatterPacked(&power_hess_[k * 4 * 66], 4, 66, lam);
  }
  if (losses_->enabled()) {
    losses_->hessian(v, obj_factor, [&](double x) { values[hess_slots_[c++]] += x; });
  }
  if (cone_->enabled()) {
    cone_->hessian(v, lambda + row_cone_, [&](double x) { values[hess_slots_[c++]] += x; });
  }
  if (c != static_cast<int>(hess_slots_.size())) throw std::logic_error("hessian fill mismatch");
  // Objective f = h S / (C xN).
  double S = 0.0;
  for (int k = 0; k < n_stance_; ++k) {
    for (int i = 0; i < 4; ++i) S += v[iw(k, i, 0)] + v[iw(k, i, 1)];
  }
  const double C = mp.m_kg * mp.g_mps2;
  const double h = v[ih()];
  const double xN = v[ix(N_, 0)];
  int o = 0;
  values[obj_slots_[o++]] += obj_factor * (-S / (C * xN * xN));
  values[obj_slots_[o++]] += obj_factor * (2.0 * h * S / (C * xN * xN * xN));
  for (int k = 0; k < n_stance_; ++k) {
    for (int i = 0; i < 4; ++i) {
      for (int s = 0; s < 2; ++s) {
        values[obj_slots_[o++]] += obj_factor / (C * xN);
        values[obj_slots_[o++]] += obj_factor * (-h / (C * xN * xN));
      }
    }
  }
}

double PronkNlp::constraintViolation(const double* v) const {
  std::vector<double> xl, xu, gl, gu, g(num_cons_);
  bounds(xl, xu, gl, gu);
  constraints(v, g.data());
  double worst = 0.0;
  for (int j = 0; j < num_cons_; ++j) {
    if (!std::isfinite(g[j])) return std::numeric_limits<double>::infinity();
    worst = std::max({worst, gl[j] - g[j], g[j] - gu[j]});
  }
  for (int i = 0; i < num_vars_; ++i) {
    if (!std::isfinite(v[i])) return std::numeric_limits<double>::infinity();
    worst = std::max({worst, xl[i] - v[i], v[i] - xu[i]});
  }
  return worst;
}

Plan PronkNlp::extractPlan(const double* v) const {
  const ModelParams& mp = cfg_.model;
  Plan plan;
  plan.case_name = cfg_.case_name;
  plan.params.m_kg = mp.m_kg;
  plan.params.J_kgm2 = mp.J_kgm2;
  plan.params.g_mps2 = mp.g_mps2;
  plan.params.l_thigh_m = mp.l_thigh_m;
  plan.params.l_calf_m = mp.l_calf_m;
  plan.params.l_trunk_m = mp.l_trunk_m;
  plan.params.l_virt_m = mp.l_virt_m;
  plan.params.theta_virt_rad = mp.theta_virt_rad;
  for (int i = 0; i < 4; ++i) {
    plan.params.k_Nm_per_rad[i] = mp.k_Nm_per_rad[i];
    plan.params.theta0_rad[i] = mp.theta0_rad[i];
  }
  plan.N = N_;
  plan.n_td = n_td_;
  plan.n_to = n_to_;
  plan.h = v[ih()];
  plan.t.resize(N_ + 1);
  plan.x.resize(N_ + 1);
  plan.u.resize(N_);
  plan.joint_angles.assign(N_ + 1, std::nullopt);
  for (int n = 0; n <= N_; ++n) {
    plan.t[n] = n * plan.h;
    for (int i = 0; i < 6; ++i) plan.x[n][i] = v[ix(n, i)];
    if (n >= n_td_ && n <= n_to_) {
      Vec4<double> theta;
      const Vec3<double> q(v[ix(n, 0)], v[ix(n, 1)], v[ix(n, 2)]);
      stanceKinematics<double>(mp, q, v[ip()], theta, nullptr);
      plan.joint_angles[n] = SagittalInput{theta(0), theta(1), theta(2), theta(3)};
    }
  }
  double energy = 0.0;
  for (int n = 0; n < N_; ++n) {
    for (int j = 0; j < 4; ++j) plan.u[n][j] = isStanceInterval(n) ? v[iu(n, j)] : 0.0;
    if (isStanceInterval(n)) {
      Vec6<double> s;
      for (int i = 0; i < 6; ++i) s(i) = v[ix(n, i)];
      const Vec4<double> thd = stanceJointVelocities<double>(mp, s, v[ip()]);
      for (int j = 0; j < 4; ++j) energy += plan.h * std::abs(plan.u[n][j] * thd(j));
    }
  }
  plan.foot_x_hind_m = hindFootX(mp, v[ip()]);
  plan.foot_x_front_m = frontFootX(mp, v[ip()]);
  // With the loss model the plan's energy and CoT are the model's objective (losses.hpp).
  if (losses_->enabled()) energy += losses_->breakdown(v).total();
  plan.energy_J = energy;
  plan.distance_m = v[ix(N_, 0)] - v[ix(0, 0)];
  plan.cot = energy / (mp.m_kg * mp.g_mps2 * plan.distance_m);
  plan.avg_speed_mps = plan.distance_m / plan.t[N_];
  return plan;
}

}  // namespace pronk::planner
