#include "fixed_step.hpp"

#include <algorithm>
#include <cmath>

namespace pronk::sim::detail {

namespace {
constexpr double kGamma = 1.0 + 0.70710678118654752440;

/// N(q) du: quaternion rate for the angular part, identity for the rest (19 <- 18).
void applyN(const double* q, const Vec18& du, double* out) {
  const double wx = du[0], wy = du[1], wz = du[2];
  out[0] = 0.5 * (-wx * q[1] - wy * q[2] - wz * q[3]);
  out[1] = 0.5 * (wx * q[0] + wy * q[3] - wz * q[2]);
  out[2] = 0.5 * (-wx * q[3] + wy * q[0] + wz * q[1]);
  out[3] = 0.5 * (wx * q[2] - wy * q[1] + wz * q[0]);
  for (int i = 3; i < kTreeNu; ++i) out[i + 1] = du[i];
}
/// N^+(q) dq (18 <- 19).
Vec18 applyNplus(const double* q, const double* dq) {
  Vec18 r;
  double w[3];
  TreeDynamics::quatRateToAngVel(q, dq, w);
  r[0] = w[0];
  r[1] = w[1];
  r[2] = w[2];
  for (int i = 3; i < kTreeNu; ++i) r[i] = dq[i + 1];
  return r;
}
/// A1 x1 + A2 x2 + A3 x3 for matrices with the tree's arrow sparsity (M, D, K: trunk rows and
/// columns dense, legs coupled only through the trunk), reading the nonzero blocks only (the
/// dense 18 x 18 products were ~7 % of the stride).
Vec18 arrowMul3(const Mat18& A1, const Vec18& x1, const Mat18& A2, const Vec18& x2, const Mat18& A3,
                const Vec18& x3) {
  Vec18 y;
  for (int r = 0; r < 6; ++r) {
    double s = 0.0;
    for (int j = 0; j < kTreeNu; ++j) s += A1(r, j) * x1[j] + A2(r, j) * x2[j] + A3(r, j) * x3[j];
    y[r] = s;
  }
  for (int l = 0; l < kNumLegs; ++l) {
    const int d0 = 6 + kJointsPerLeg * l;
    for (int r = d0; r < d0 + kJointsPerLeg; ++r) {
      double s = 0.0;
      for (int j = 0; j < 6; ++j) s += A1(r, j) * x1[j] + A2(r, j) * x2[j] + A3(r, j) * x3[j];
      for (int j = d0; j < d0 + kJointsPerLeg; ++j)
        s += A1(r, j) * x1[j] + A2(r, j) * x2[j] + A3(r, j) * x3[j];
      y[r] = s;
    }
  }
  return y;
}
}  // namespace

void FixedStepper::init(double t0, const double* y0, double step_s, Scheme scheme) {
  scheme_ = scheme;
  h_ = step_s;
  t0_ = t0;
  seg_start_ = t0;
  breaks_.clear();
  k_break_ = 0;
  fine_end_ = -1.0;
  tstop_ = 1e300;
  steps_ = 0;
  evals_ = 1;
  non_finite_ = false;
  pending_.clear();
  found_ = {};
  have_prev_ = false;
  dyn_.evaluate(t0, y0, *cur_, true);
}

void FixedStepper::interpolate(double t, double* y) const {
  const TreeEval& c = *cur_;
  if (!have_prev_ || t >= c.t) {
    for (int i = 0; i < kN; ++i) y[i] = c.y[i];
    return;
  }
  const TreeEval& p = *prev_;
  const double dt = c.t - p.t;
  const double s = std::clamp((t - p.t) / dt, 0.0, 1.0);
  const double s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = (s3 - 2 * s2 + s) * dt;
  const double h01 = -2 * s3 + 3 * s2, h11 = (s3 - s2) * dt;
  for (int i = 0; i < kN; ++i)
    y[i] = h00 * p.y[i] + h10 * p.ydot[i] + h01 * c.y[i] + h11 * c.ydot[i];
}

bool FixedStepper::stepRos2(double t_end, bool at_break, std::array<double, kN>& yn1) {
  const TreeEval& e = *cur_;
  const double dt = t_end - e.t;
  const double* qn = e.y.data();
  const Eigen::Map<const Vec18> un(e.y.data() + kTreeNq);
  const double gh = kGamma * dt;
  const Mat18 W = e.M - gh * e.D - gh * gh * e.K;
  ArrowSolver lu;  // W has the tree's sparsity (legs couple only through the trunk)
  if (!lu.compute(W)) {
    non_finite_ = true;
    return false;
  }
  // Stage 1: M r_u = Q - C, N^+ r_q = u.
  std::array<double, kN> k1, k2, y2;
  Vec18 k1u = lu.solve(e.QmC + gh * e.K * un);
  double Nk[kTreeNq];
  applyN(qn, k1u, Nk);
  for (int i = 0; i < kTreeNq; ++i) k1[i] = e.ydot[i] + gh * Nk[i];
  for (int i = 0; i < kTreeNu; ++i) k1[kTreeNq + i] = k1u[i];
  for (int i = kTreeNy; i < kN; ++i) k1[i] = e.ydot[i];
  for (int i = 0; i < kN; ++i) y2[i] = e.y[i] + dt * k1[i];
  // At a breakpoint the inputs jump at t_end: stage 2 belongs to this step and uses the
  // left limit (the ZOH value of the interval ending there); the end evaluation (the
  // next step's first stage) uses the right limit.
  const double eps = 1e-9 * dt;  // >> ulp(t): (k dt_zoh) / dt_zoh may round below k
  dyn_.evaluate(t_end, y2.data(), stage_, false, at_break ? t_end - eps : t_end);
  ++evals_;
  if (observer_) {
    observer_->onStage(e, e.t, t_end, 0.5);
    observer_->onStage(stage_, e.t, t_end, 0.5);
  }
  // Stage 2: r = f(y2) - 2 k1.
  std::array<double, kN> r;
  for (int i = 0; i < kN; ++i) r[i] = stage_.ydot[i] - 2.0 * k1[i];
  const Eigen::Map<const Vec18> ru(r.data() + kTreeNq);
  const Vec18 k2u = lu.solve(e.M * ru + gh * e.K * applyNplus(qn, r.data()));
  applyN(qn, k2u, Nk);
  for (int i = 0; i < kTreeNq; ++i) k2[i] = r[i] + gh * Nk[i];
  for (int i = 0; i < kTreeNu; ++i) k2[kTreeNq + i] = k2u[i];
  for (int i = kTreeNy; i < kN; ++i) k2[i] = r[i];
  for (int i = 0; i < kN; ++i) yn1[i] = e.y[i] + dt * (1.5 * k1[i] + 0.5 * k2[i]);
  return true;
}

bool FixedStepper::stepRos34pw2(double t_end, bool at_break, std::array<double, kN>& yn1) {
  // ROS34PW2 (Rang & Angermann 2005, BIT 45): k_i from
  //   (I - g h A) k_i = f(t + c_i h, y + h sum_j a_ij k_j) + h A sum_j g_ij k_j
  // and y_n+1 = y + h sum_i b_i k_i (b_i = a_4i + g_4i: stiffly accurate).
  constexpr double g = 4.3586652150845900e-01;
  constexpr double a[4][3] = {{0, 0, 0},
                              {8.7173304301691801e-01, 0, 0},
                              {8.4457060015369423e-01, -1.1299064236484185e-01, 0},
                              {0, 0, 1.0}};
  constexpr double gm[4][3] = {
      {0, 0, 0},
      {-8.7173304301691801e-01, 0, 0},
      {-9.0338057013044082e-01, 5.4180672388095326e-02, 0},
      {2.4212380706095346e-01, -1.2232505839045147e+00, 5.4526025533510214e-01}};
  constexpr double b[4] = {2.4212380706095346e-01, -1.2232505839045147e+00, 1.5452602553351020e+00,
                           4.3586652150845900e-01};
  const TreeEval& e = *cur_;
  const double dt = t_end - e.t;
  const double* qn = e.y.data();
  const double gh = g * dt;
  const Mat18 W = e.M - gh * e.D - gh * gh * e.K;
  ArrowSolver lu;
  if (!lu.compute(W)) {
    non_finite_ = true;
    return false;
  }
  std::array<std::array<double, kN>, 4> k;
  std::array<double, kN> Y, G;
  const double eps = 1e-9 * dt;
  for (int i = 0; i < 4; ++i) {
    const double* f = e.ydot.data();
    if (i > 0) {
      double c = 0.0;
      for (int j = 0; j < i; ++j) c += a[i][j];
      for (int n = 0; n < kN; ++n) {
        double s = 0.0;
        for (int j = 0; j < i; ++j) s += a[i][j] * k[j][n];
        Y[n] = e.y[n] + dt * s;
      }
      // A stage at the step end of a breakpoint takes the left limit of the inputs.
      const double ts = c >= 1.0 ? t_end : e.t + c * dt;
      dyn_.evaluate(ts, Y.data(), stage_, false, at_break && c >= 1.0 ? t_end - eps : ts);
      ++evals_;
      f = stage_.ydot.data();
      if (observer_) observer_->onStage(stage_, e.t, t_end, b[i]);
    } else if (observer_) {
      observer_->onStage(e, e.t, t_end, b[0]);
    }
    for (int n = 0; n < kN; ++n) {
      double s = 0.0;
      for (int j = 0; j < i; ++j) s += gm[i][j] * k[j][n];
      G[n] = s;
    }
    // r = f + h A G with A G = [N(q_n) G_u; M^-1 (K N^+ G_q + D G_u)]; the u rows are
    // solved through W k_u = M r_u + g h K N^+ r_q, so M^-1 cancels.
    const Eigen::Map<const Vec18> fu(f + kTreeNq), Gu(G.data() + kTreeNq);
    double NG[kTreeNq], rq[kTreeNq];
    applyN(qn, Gu, NG);
    for (int n = 0; n < kTreeNq; ++n) rq[n] = f[n] + dt * NG[n];
    const Vec18 NpG = applyNplus(qn, G.data());
    const Vec18 Npr = applyNplus(qn, rq);
    const Vec18 rhs = arrowMul3(e.M, fu, e.K, dt * NpG + gh * Npr, e.D, dt * Gu);
    const Vec18 ku = lu.solve(rhs);
    double Nk[kTreeNq];
    applyN(qn, ku, Nk);
    for (int n = 0; n < kTreeNq; ++n) k[i][n] = rq[n] + gh * Nk[n];
    for (int n = 0; n < kTreeNu; ++n) k[i][kTreeNq + n] = ku[n];
    for (int n = kTreeNy; n < kN; ++n) k[i][n] = f[n];
  }
  for (int n = 0; n < kN; ++n) {
    double s = 0.0;
    for (int i = 0; i < 4; ++i) s += b[i] * k[i][n];
    yn1[n] = e.y[n] + dt * s;
  }
  return true;
}

bool FixedStepper::step(double t_end, bool at_break) {
  const double dt = t_end - cur_->t;
  const double eps = 1e-9 * dt;  // left / right limit at a breakpoint (see stepRos2)
  std::array<double, kN> yn1;
  if (!(scheme_ == Scheme::kRos2 ? stepRos2(t_end, at_break, yn1)
                                 : stepRos34pw2(t_end, at_break, yn1)))
    return false;
  const double nq =
      std::sqrt(yn1[0] * yn1[0] + yn1[1] * yn1[1] + yn1[2] * yn1[2] + yn1[3] * yn1[3]);
  for (int i = 0; i < 4; ++i) yn1[i] /= nq;
  for (double v : yn1)
    if (!std::isfinite(v)) {
      non_finite_ = true;
      return false;
    }
  std::swap(cur_, prev_);
  have_prev_ = true;
  dyn_.evaluate(t_end, yn1.data(), *cur_, true, at_break ? t_end + eps : t_end);
  ++evals_;
  ++steps_;
  if (observer_) observer_->onStep(*prev_, *cur_);
  // Foot events between the two step ends.
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const double g0 = prev_->rep.gap_m[leg], g1 = cur_->rep.gap_m[leg];
    if ((g0 > 0.0 && g1 <= 0.0) || (g0 < 0.0 && g1 >= 0.0)) {
      const double tr = prev_->t + dt * std::clamp(g0 / (g0 - g1), 0.0, 1.0);
      pending_.push_back({tr, leg, g1 > g0 ? 1 : -1});
    }
  }
  std::sort(pending_.begin(), pending_.end(),
            [](const Root& a, const Root& b) { return a.t < b.t; });
  return true;
}

int FixedStepper::advance(double tout, double* y_out, double* t_ret) {
  for (;;) {
    if (!pending_.empty() && pending_.front().t <= tout) {
      const double tr = pending_.front().t;
      found_ = {};
      while (!pending_.empty() && pending_.front().t == tr) {
        found_[pending_.front().leg] = pending_.front().dir;
        pending_.erase(pending_.begin());
      }
      interpolate(tr, y_out);
      *t_ret = tr;
      return kRoot;
    }
    const double t = cur_->t;
    if (t >= tout) {
      interpolate(tout, y_out);
      *t_ret = tout;
      return kSuccess;
    }
    // Next segment end: breakpoint or stop time; equal steps <= h inside the segment.
    while (k_break_ < breaks_.size() && breaks_[k_break_] <= t + 1e-9 * h_) ++k_break_;
    double b = k_break_ < breaks_.size() ? breaks_[k_break_] : 1e300;
    if (tstop_ > t + 1e-9 * h_ && tstop_ < b) b = tstop_;
    double tn;
    const double h_ = seg_start_ >= fine_begin_ && seg_start_ < fine_end_ ? h_fine_ : this->h_;
    if (b >= 1e299) {
      const double k = std::floor((t - seg_start_) / h_ + 1e-6) + 1.0;
      tn = seg_start_ + k * h_;
    } else {
      const double seg = b - seg_start_;
      const double hs = seg / std::max(1.0, std::ceil(seg / h_ - 1e-9));
      double k = std::floor((t - seg_start_) / hs + 1e-6) + 1.0;
      tn = seg_start_ + k * hs;
      if (tn - t < 0.1 * hs) tn += hs;  // off-grid start (stop time moved): no sliver step
      if (tn >= b - 1e-6 * hs) tn = b;
    }
    if (!step(tn, tn == b)) return kFailure;
    if (tn == b) seg_start_ = b;
  }
}

void FixedStepper::setBreakpoints(std::vector<double> times) {
  std::sort(times.begin(), times.end());
  breaks_ = std::move(times);
  k_break_ = 0;
}

void FixedStepper::setFineWindow(double t_begin, double t_end, double step_s) {
  fine_begin_ = t_begin;
  fine_end_ = t_end;
  h_fine_ = step_s;
  breaks_.push_back(t_begin);
  breaks_.push_back(t_end);
  setBreakpoints(breaks_);
}

void FixedStepper::rootInfo(int* found) const {
  for (int leg = 0; leg < kNumLegs; ++leg) found[leg] = found_[leg];
}

}  // namespace pronk::sim::detail
