// Shared by the planner's derivative tests (test_nlp_derivatives, test_losses, test_contact): a
// small grid, a random NLP point with nonzero torques, the exact Hessian as a (row, col) map,
// and its comparison against central differences of an exact gradient.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <utility>
#include <vector>

#include "pronk/planner/config.hpp"
#include "pronk/planner/nlp.hpp"

namespace pronk::planner::test {

/// The thesis model on a 12-node grid (touchdown 4, take-off 8): every block type, small KKT.
inline PlannerConfig smallGridConfig() {
  PlannerConfig c;
  c.N = 12;
  c.n_td = 4;
  c.n_to = 8;
  return c;
}

/// The initial guess perturbed by 0.01, torques of up to 10 N m at every node, h = 4 ms.
inline std::vector<double> randomPoint(const PronkNlp& nlp, unsigned seed) {
  std::vector<double> v = nlp.initialGuess();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int i = 0; i < nlp.numVariables(); ++i) v[i] += 0.01 * U(rng);
  for (int n = 0; n < nlp.N(); ++n) {
    for (int j = 0; j < 4; ++j) v[nlp.iu(n, j)] = 10.0 * U(rng);
  }
  v[nlp.ih()] = 0.004;
  return v;
}

using SparseHessian = std::map<std::pair<int, int>, double>;

/// Hessian of sigma f + lambda^T g at x, duplicates summed; checks it is lower triangular.
inline SparseHessian exactHessian(const PronkNlp& nlp, const double* x, double sigma,
                                  const double* lambda) {
  std::vector<double> hv(nlp.hessianRows().size());
  nlp.hessian(x, sigma, lambda, hv.data());
  SparseHessian H;
  for (std::size_t k = 0; k < hv.size(); ++k) {
    EXPECT_GE(nlp.hessianRows()[k], nlp.hessianCols()[k]) << "must be lower triangular";
    H[{nlp.hessianRows()[k], nlp.hessianCols()[k]}] += hv[k];
  }
  return H;
}

struct FdComparison {
  double worst_relative = 0.0;  ///< max |fd - exact| / (1 + |fd|) over the lower triangle
  int nonzero = 0;              ///< entries with |fd| > the threshold (the check saw real terms)
};

/// Every lower-triangle entry of H against central differences (step eps) of grad(x), the exact
/// gradient of the same function.
template <class Gradient>
FdComparison compareWithCentralDifferences(const SparseHessian& H, const std::vector<double>& v,
                                           double eps, double nonzero_threshold, Gradient grad) {
  FdComparison r;
  const int n = static_cast<int>(v.size());
  for (int j = 0; j < n; ++j) {
    std::vector<double> a = v, b = v;
    a[j] += eps;
    b[j] -= eps;
    const std::vector<double> ga = grad(a), gb = grad(b);
    for (int i = j; i < n; ++i) {
      const double fd = (ga[i] - gb[i]) / (2 * eps);
      auto it = H.find({i, j});
      const double exact = it == H.end() ? 0.0 : it->second;
      if (std::abs(fd) > nonzero_threshold) ++r.nonzero;
      r.worst_relative = std::max(r.worst_relative, std::abs(fd - exact) / (1.0 + std::abs(fd)));
    }
  }
  return r;
}

}  // namespace pronk::planner::test
