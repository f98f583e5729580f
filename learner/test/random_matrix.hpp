// Seeded standard-normal matrices for the learner's algebra tests.
#pragma once

#include <Eigen/Dense>

#include <random>

namespace pronk::learner::test {

inline Eigen::MatrixXd randomMatrix(int rows, int cols, unsigned seed) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::MatrixXd m(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) m(i, j) = n(gen);
  return m;
}

}  // namespace pronk::learner::test
