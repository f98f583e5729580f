#include <gtest/gtest.h>

#include <cmath>

#include "pronk/common/feedforward.hpp"

namespace pronk {
namespace {

TEST(Feedforward, GaussianIntegratesToOneInsideWindow) {
  FeedforwardProfile p;
  p.t_touchdown_s = 0.0;
  p.t_takeoff_s = 1.0;
  p.variance_s2 = 0.001;
  p.means_s = {0.5};
  p.weights = {1.0};
  double integral = 0.0;
  const double dt = 1e-5;
  for (double t = 0.0; t <= 1.0; t += dt) integral += p.basis(0, t) * dt;
  EXPECT_NEAR(integral, 1.0, 1e-3);
  EXPECT_EQ(p.basis(0, -0.01), 0.0);
  EXPECT_EQ(p.basis(0, 1.01), 0.0);
}

TEST(Feedforward, ColumnsCycleOverInputs) {
  FeedforwardProfile p;
  p.t_touchdown_s = 0.1;
  p.t_takeoff_s = 0.3;
  p.variance_s2 = 1e-3;
  p.means_s = FeedforwardProfile::evenlySpacedMeans(0.1, 0.3, 18);
  EXPECT_DOUBLE_EQ(p.means_s.front(), 0.1);
  EXPECT_DOUBLE_EQ(p.means_s.back(), 0.3);
  p.weights.assign(18, 0.0);
  p.weights[5] = 2.0;  // column 5 drives input 1 (hind calf)
  const double t = p.means_s[5];
  auto u = p.evaluate(t);
  EXPECT_EQ(u[0], 0.0);
  EXPECT_NEAR(u[1], 2.0 * p.basis(5, t), 1e-12);
  EXPECT_EQ(u[2], 0.0);
  EXPECT_EQ(u[3], 0.0);
}

TEST(Feedforward, NominalZeroOrderHold) {
  FeedforwardProfile p;
  p.t_takeoff_s = -1.0;
  p.t_touchdown_s = -2.0;
  p.nominal_dt_s = 0.01;
  p.nominal_Nm = {{1, 2, 3, 4}, {5, 6, 7, 8}};
  EXPECT_EQ(p.evaluate(0.005)[0], 1.0);
  EXPECT_EQ(p.evaluate(0.015)[3], 8.0);
  EXPECT_EQ(p.evaluate(0.025)[3], 0.0);
}

TEST(Feedforward, ValidateRejectsNaNAndSizeMismatch) {
  FeedforwardProfile p;
  p.t_takeoff_s = 1.0;
  p.means_s = {0.5};
  p.weights = {NAN};
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p.weights = {1.0, 2.0};
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p.weights = {1.0};
  EXPECT_NO_THROW(p.validate());
}

}  // namespace
}  // namespace pronk
