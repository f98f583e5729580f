#include "pronk/learner/continuous_limits.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace pronk::learner {

SagittalLimits sagittalTorqueLimits(const std::array<double, 3>& joint_limit_Nm) {
  SagittalLimits s{};
  for (int i = 0; i < kNumJoints; ++i) {
    const int k = sagittalInputForJoint(i);
    if (k >= 0) s[k] = joint_limit_Nm[i % kJointsPerLeg] / kSagittalTorqueShare;
  }
  return s;
}

FeedforwardLimiter::FeedforwardLimiter(const FilcProblem& problem, const SagittalLimits& limit_Nm,
                                       double grid_dt_s)
    : problem_(problem), limit_(limit_Nm), outside_peak_(kNumSagittalInputs, 0.0) {
  for (int i = 0; i < kNumSagittalInputs; ++i) {
    if (!(limit_[i] > 0.0) || !std::isfinite(limit_[i]))
      throw std::invalid_argument("feedforward limit of " + sagittalInputNames()[i] +
                                  ": must be > 0 N m");
  }
  if (!(grid_dt_s > 0.0)) throw std::invalid_argument("grid_dt_s: must be > 0");
  const FeedforwardProfile nominal = problem.profile(Eigen::VectorXd::Zero(problem.numColumns()));
  const double t0 = nominal.t_touchdown_s, t1 = nominal.t_takeoff_s;
  const int n = std::max(2, static_cast<int>(std::ceil((t1 - t0) / grid_dt_s)) + 1);
  inputs_.resize(kNumSagittalInputs);
  for (int c = 0; c < problem.numColumns(); ++c)
    inputs_[FeedforwardProfile::inputOfColumn(c)].columns.push_back(c);
  for (int i = 0; i < kNumSagittalInputs; ++i) {
    Input& in = inputs_[i];
    in.G.resize(n, static_cast<Eigen::Index>(in.columns.size()));
    in.upper.resize(n);
    in.lower.resize(n);
  }
  for (int p = 0; p < n; ++p) {
    const double t = std::min(t1, t0 + (t1 - t0) * p / (n - 1));
    const auto u0 = nominal.evaluate(t);
    for (int i = 0; i < kNumSagittalInputs; ++i) {
      Input& in = inputs_[i];
      for (std::size_t k = 0; k < in.columns.size(); ++k)
        in.G(p, static_cast<Eigen::Index>(k)) = nominal.basis(in.columns[k], t);
      const double bound = std::max(limit_[i], std::abs(u0[i]));
      in.upper(p) = bound - u0[i];
      in.lower(p) = -bound - u0[i];
    }
  }
  // The Gaussians act only in stance; outside it the nominal alone counts for peak().
  const double T = problem.duration();
  for (double t = 0.0; t <= T; t += grid_dt_s) {
    if (t >= t0 && t <= t1) continue;
    const auto u0 = nominal.evaluate(t);
    for (int i = 0; i < kNumSagittalInputs; ++i)
      outside_peak_[i] = std::max(outside_peak_[i], std::abs(u0[i]));
  }
}

SagittalLimits FeedforwardLimiter::peak(const Eigen::VectorXd& alpha) const {
  SagittalLimits pk{};
  for (int i = 0; i < kNumSagittalInputs; ++i) {
    const Input& in = inputs_[i];
    Eigen::VectorXd a(static_cast<Eigen::Index>(in.columns.size()));
    for (std::size_t k = 0; k < in.columns.size(); ++k)
      a(static_cast<Eigen::Index>(k)) = alpha(in.columns[k]);
    // u = nominal + G a, nominal = upper - (bound - nominal) ... recover nominal from the bounds.
    const Eigen::VectorXd nominal = -(in.upper + in.lower) / 2.0;
    const Eigen::VectorXd u = nominal + in.G * a;
    pk[i] = std::max(outside_peak_[i], u.cwiseAbs().maxCoeff());
  }
  return pk;
}

FeedforwardProfile FeedforwardLimiter::clipped(const Eigen::VectorXd& alpha,
                                               int subdivisions) const {
  if (subdivisions < 1) throw std::invalid_argument("subdivisions: must be >= 1");
  const FeedforwardProfile p = problem_.profile(alpha);
  // Without the plan torques (add_nominal: false) the ZOH grid is the plan's node grid.
  const double base_dt_s =
      p.nominal_dt_s > 0.0
          ? p.nominal_dt_s
          : problem_.duration() / static_cast<double>(problem_.referenceTimes().size() - 1);
  FeedforwardProfile q = p;
  std::fill(q.weights.begin(), q.weights.end(), 0.0);
  q.nominal_dt_s = base_dt_s / subdivisions;
  const auto n = static_cast<std::size_t>(std::ceil(problem_.duration() / q.nominal_dt_s - 1e-9));
  q.nominal_Nm.assign(n, {});
  for (std::size_t k = 0; k < n; ++k) {
    const auto u = p.evaluate((static_cast<double>(k) + 0.5) * q.nominal_dt_s);
    for (int i = 0; i < kNumSagittalInputs; ++i)
      q.nominal_Nm[k][static_cast<std::size_t>(i)] = std::clamp(u[i], -limit_[i], limit_[i]);
  }
  return q;
}

int FeedforwardLimiter::backCalculate(Eigen::VectorXd& alpha) const {
  int clipped_inputs = 0;
  for (int i = 0; i < kNumSagittalInputs; ++i) {
    const Input& in = inputs_[i];
    const auto m = static_cast<Eigen::Index>(in.columns.size());
    Eigen::VectorXd a(m);
    for (Eigen::Index k = 0; k < m; ++k) a(k) = alpha(in.columns[static_cast<std::size_t>(k)]);
    const Eigen::VectorXd g = in.G * a;
    const Eigen::VectorXd target = g.cwiseMin(in.upper).cwiseMax(in.lower);
    if ((target - g).cwiseAbs().maxCoeff() <= 1e-9) continue;
    ++clipped_inputs;
    a = in.G.colPivHouseholderQr().solve(target);
    for (Eigen::Index k = 0; k < m; ++k) alpha(in.columns[static_cast<std::size_t>(k)]) = a(k);
  }
  return clipped_inputs;
}

int FeedforwardLimiter::project(Eigen::VectorXd& alpha) const {
  if (alpha.size() != problem_.numColumns())
    throw std::invalid_argument("weights: expected " + std::to_string(problem_.numColumns()) +
                                " entries");
  constexpr double kTol = 1e-9;  // N m
  int changed = 0;
  for (int i = 0; i < kNumSagittalInputs; ++i) {
    const Input& in = inputs_[i];
    const auto m = static_cast<Eigen::Index>(in.columns.size());
    Eigen::VectorXd x(m);
    for (Eigen::Index k = 0; k < m; ++k) x(k) = alpha(in.columns[static_cast<std::size_t>(k)]);
    const Eigen::VectorXd x0 = x;
    auto violation = [&](const Eigen::VectorXd& a) {
      const Eigen::VectorXd g = in.G * a;
      return std::max((g - in.upper).maxCoeff(), (in.lower - g).maxCoeff());
    };
    if (violation(x) <= kTol) continue;
    // Primal active-set QP: min |a - x0|^2 subject to n_c a <= b_c (each grid point gives an
    // upper row G_p and a lower row -G_p). a = 0 (the nominal alone) is feasible by construction
    // of the bounds; a blocking row is independent of the working set, so N_W keeps full rank.
    const Eigen::Index n = in.G.rows();
    auto row = [&](Eigen::Index c) -> Eigen::VectorXd {
      return c < n ? Eigen::VectorXd(in.G.row(c).transpose())
                   : Eigen::VectorXd(-in.G.row(c - n).transpose());
    };
    auto rhs = [&](Eigen::Index c) { return c < n ? in.upper(c) : -in.lower(c - n); };
    Eigen::VectorXd a = Eigen::VectorXd::Zero(m);
    std::vector<Eigen::Index> work;
    for (int it = 0; it < 200; ++it) {
      Eigen::MatrixXd N(static_cast<Eigen::Index>(work.size()), m);
      for (std::size_t w = 0; w < work.size(); ++w)
        N.row(static_cast<Eigen::Index>(w)) = row(work[w]).transpose();
      const Eigen::VectorXd r = x0 - a;
      Eigen::VectorXd p = r, lambda;
      if (!work.empty()) {
        lambda = (N * N.transpose()).ldlt().solve(N * r);
        p = r - N.transpose() * lambda;
      }
      if (p.norm() <= 1e-12 * (1.0 + x0.norm())) {
        // Stationary on the working set: done if every multiplier is >= 0, else drop the worst.
        if (work.empty()) break;
        Eigen::Index worst = 0;
        if (lambda.minCoeff(&worst) >= -1e-12) break;
        work.erase(work.begin() + worst);
        continue;
      }
      double step = 1.0;
      Eigen::Index block = -1;
      for (Eigen::Index c = 0; c < 2 * n; ++c) {
        if (std::find(work.begin(), work.end(), c) != work.end()) continue;
        const Eigen::VectorXd nc = row(c);
        const double np = nc.dot(p);
        if (np <= 1e-15) continue;
        const double t = std::max(0.0, (rhs(c) - nc.dot(a)) / np);
        if (t < step) {
          step = t;
          block = c;
        }
      }
      a += step * p;
      if (block >= 0) work.push_back(block);  // else: at the minimum on W, check multipliers next
    }
    x = a;
    for (Eigen::Index k = 0; k < m; ++k) {
      if (x(k) != x0(k)) ++changed;
      alpha(in.columns[static_cast<std::size_t>(k)]) = x(k);
    }
  }
  return changed;
}

}  // namespace pronk::learner
