// Test plant: a linear chain of three masses (wall-k-m1-k-m2-k-m3), state
// [p1, p2, p3, v1, v2, v3] (6 outputs like the sagittal state), three force
// inputs and one velocity source, integrated with classic RK4 at a fixed step. fILC provably
// converges on it (Eq. 21 with the identified H), so the learner must reach ~machine precision at
// the instances when H is square and full rank.
#pragma once

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>
#include <limits>

#include "pronk/common/plan.hpp"
#include "pronk/learner/plant.hpp"

namespace pronk::learner::test {

struct LinearChain {
  Eigen::Matrix<double, 6, 6> A;
  Eigen::Matrix<double, 6, 4> B;
  LinearChain(double m = 1.0, double k = 400.0, double c = 4.0) {
    A.setZero();
    A.block<3, 3>(0, 3).setIdentity();
    Eigen::Matrix3d K;
    K << 2 * k, -k, 0, -k, 2 * k, -k, 0, -k, k;
    A.block<3, 3>(3, 0) = -K / m;
    A.block<3, 3>(3, 3) = -(c / m) * Eigen::Matrix3d::Identity();
    B.setZero();
    B(3, 0) = 1.0 / m;  // input 0 -> mass 1
    B(4, 1) = 1.0 / m;  // input 1 -> mass 2
    B(5, 2) = 1.0 / m;  // input 2 -> mass 3
    B(0, 3) = 1.0;      // input 3 -> velocity source on mass 1 (keeps B full rank)
  }
};

class LinearPlant final : public EpisodicPlant {
 public:
  explicit LinearPlant(LinearChain sys = {}, double dt = 2.5e-4) : sys_(sys), dt_(dt) {}
  int runs = 0;
  bool inject_nan = false;

  PlantResult run(const EpisodeSpec& spec) override {
    ++runs;
    PlantResult r;
    Eigen::Matrix<double, 6, 1> x;
    for (int i = 0; i < 6; ++i) x(i) = spec.x0[static_cast<std::size_t>(i)];
    auto f = [&](double t, const Eigen::Matrix<double, 6, 1>& xs) {
      const auto u = spec.profile.evaluate(t);
      Eigen::Vector4d uv(u[0], u[1], u[2], u[3]);
      return Eigen::Matrix<double, 6, 1>(sys_.A * xs + sys_.B * uv);
    };
    double t = 0.0;
    std::size_t next = 0;
    const auto n_steps = static_cast<long>(std::llround(spec.duration_s / dt_));
    auto record = [&] {
      while (next < spec.output_times_s.size() && spec.output_times_s[next] <= t + 1e-9) {
        SagittalState s{};
        for (int i = 0; i < 6; ++i) s[static_cast<std::size_t>(i)] = x(i);
        if (inject_nan) s[1] = std::numeric_limits<double>::quiet_NaN();
        r.outputs.push_back(s);
        ++next;
      }
    };
    record();
    for (long k = 0; k < n_steps; ++k) {
      const auto k1 = f(t, x);
      const auto k2 = f(t + 0.5 * dt_, x + 0.5 * dt_ * k1);
      const auto k3 = f(t + 0.5 * dt_, x + 0.5 * dt_ * k2);
      const auto k4 = f(t + dt_, x + dt_ * k3);
      x += dt_ / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
      t = (k + 1) * dt_;
      record();
    }
    for (int i = 0; i < 6; ++i) r.final_state[static_cast<std::size_t>(i)] = x(i);
    r.duration_s = t;
    return r;
  }

  const LinearChain& system() const { return sys_; }

 private:
  LinearChain sys_;
  double dt_;
};

/// A plan on a uniform grid (h = 0.01 s, N = 150, stance nodes 50..100) whose
/// states are arbitrary targets: only x[0] and the instance nodes matter.
inline Plan linearTestPlan() {
  Plan p;
  p.case_name = "linear_test";
  p.N = 150;
  p.n_td = 50;
  p.n_to = 100;
  p.h = 0.01;
  p.t.resize(151);
  p.x.resize(151);
  p.u.assign(150, SagittalInput{0.0, 0.0, 0.0, 0.0});
  for (int k = 0; k <= 150; ++k) {
    p.t[static_cast<std::size_t>(k)] = 0.01 * k;
    const double s = 0.01 * k;
    p.x[static_cast<std::size_t>(k)] = {0.1 * std::sin(3 * s), -0.05 * s, 0.02 * std::cos(s),
                                        0.3 * std::cos(3 * s), -0.05,     -0.02 * std::sin(s)};
  }
  p.x[0] = {0.05, 0.0, -0.03, 0.0, 0.1, 0.0};
  for (int k = 0; k < 150; ++k) p.u[static_cast<std::size_t>(k)] = {0.2, -0.1, 0.0, 0.05 * (k % 3)};
  return p;
}

/// Analytic forced response H (Eq. 18) by quadrature of C e^{A (T - tau)} B pi(tau):
/// an independent path from the RK4 excitation.
inline Eigen::MatrixXd analyticH(const LinearChain& sys, const FeedforwardProfile& basis,
                                 const std::vector<double>& times) {
  const int n = static_cast<int>(basis.means_s.size());
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(6 * static_cast<int>(times.size()), n);
  const int steps = 4000;  // Simpson over the stance window
  for (std::size_t k = 0; k < times.size(); ++k) {
    const double T = times[k];
    const double a = basis.t_touchdown_s, b = std::min(T, basis.t_takeoff_s);
    if (b <= a) continue;
    const double hq = (b - a) / steps;
    for (int q = 0; q <= steps; ++q) {
      const double tau = a + q * hq;
      const double wq = (q == 0 || q == steps) ? 1.0 : (q % 2 ? 4.0 : 2.0);
      const Eigen::Matrix<double, 6, 6> Phi = (sys.A * (T - tau)).exp();
      const Eigen::Matrix<double, 6, 4> PB = Phi * sys.B;
      for (int i = 0; i < n; ++i) {
        const double v = basis.basis(i, tau);
        H.block(6 * static_cast<int>(k), i, 6, 1) +=
            (wq * hq / 3.0) * v * PB.col(FeedforwardProfile::inputOfColumn(i));
      }
    }
  }
  return H;
}

}  // namespace pronk::learner::test
