#include "pronk/common/feedforward.hpp"

#include <cmath>
#include <stdexcept>

namespace pronk {

std::vector<double> FeedforwardProfile::evenlySpacedMeans(double t_td, double t_to, int n_columns) {
  std::vector<double> means(static_cast<std::size_t>(n_columns));
  if (n_columns == 1) {
    means[0] = 0.5 * (t_td + t_to);
    return means;
  }
  for (int i = 0; i < n_columns; ++i) {
    means[static_cast<std::size_t>(i)] = t_td + (t_to - t_td) * i / (n_columns - 1);
  }
  return means;
}

double FeedforwardProfile::basis(int column, double t) const {
  if (t < t_touchdown_s || t > t_takeoff_s) return 0.0;
  const double sigma = std::sqrt(variance_s2);
  const double d = (t - means_s[static_cast<std::size_t>(column)]) / sigma;
  return std::exp(-0.5 * d * d) / (sigma * std::sqrt(2.0 * M_PI));
}

std::array<double, kNumSagittalInputs> FeedforwardProfile::evaluate(double t) const {
  std::array<double, kNumSagittalInputs> u{};
  if (nominal_dt_s > 0.0 && t >= 0.0) {
    const auto k = static_cast<std::size_t>(t / nominal_dt_s);
    if (k < nominal_Nm.size()) u = nominal_Nm[k];
  }
  if (t >= t_touchdown_s && t <= t_takeoff_s) {
    for (std::size_t i = 0; i < weights.size(); ++i) {
      u[static_cast<std::size_t>(inputOfColumn(static_cast<int>(i)))] +=
          weights[i] * basis(static_cast<int>(i), t);
    }
  }
  return u;
}

void FeedforwardProfile::validate() const {
  auto bad = [](const std::string& field, const std::string& why) {
    throw std::invalid_argument("feedforward." + field + ": " + why);
  };
  if (!std::isfinite(t_touchdown_s) || !std::isfinite(t_takeoff_s))
    bad("t_touchdown_s", "not finite");
  if (t_takeoff_s < t_touchdown_s) bad("t_takeoff_s", "must not precede t_touchdown_s");
  if (!(variance_s2 > 0.0) || !std::isfinite(variance_s2)) bad("variance_s2", "must be > 0");
  if (means_s.size() != weights.size()) bad("weights", "length must equal means_s length");
  for (double m : means_s)
    if (!std::isfinite(m)) bad("means_s", "not finite");
  for (double w : weights)
    if (!std::isfinite(w)) bad("weights", "not finite");
  if (!(nominal_dt_s >= 0.0) || !std::isfinite(nominal_dt_s)) bad("nominal_dt_s", "must be >= 0");
  for (const auto& row : nominal_Nm)
    for (double v : row)
      if (!std::isfinite(v)) bad("nominal_Nm", "not finite");
}

}  // namespace pronk
