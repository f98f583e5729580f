#include "pronk/common/feedforward.hpp"

#include <algorithm>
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
    // Compare in double before converting: t / dt may be huge or infinite (tiny dt), and a
    // double -> size_t conversion out of range is undefined behaviour.
    const double x = t / nominal_dt_s;
    if (x < static_cast<double>(nominal_Nm.size())) u = nominal_Nm[static_cast<std::size_t>(x)];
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
  if (!(variance_s2 >= kMinVariance_s2) || !std::isfinite(variance_s2))
    bad("variance_s2", "must be >= 1e-12 (finite Gaussian peak)");
  if (means_s.size() != weights.size()) bad("weights", "length must equal means_s length");
  for (double m : means_s)
    if (!std::isfinite(m)) bad("means_s", "not finite");
  for (double w : weights)
    if (!std::isfinite(w)) bad("weights", "not finite");
  if (!(nominal_dt_s >= 0.0) || !std::isfinite(nominal_dt_s)) bad("nominal_dt_s", "must be >= 0");
  if (nominal_dt_s > 0.0 && nominal_dt_s < kMinNominalDt_s)
    bad("nominal_dt_s", "must be 0 (no nominal part) or >= 1e-6");
  if (!std::isfinite(nominal_dt_s * static_cast<double>(nominal_Nm.size())))
    bad("nominal_dt_s", "grid end not finite");
  for (const auto& row : nominal_Nm)
    for (double v : row)
      if (!std::isfinite(v)) bad("nominal_Nm", "not finite");
}

const char* feedforwardRejectName(FeedforwardReject r) {
  switch (r) {
    case FeedforwardReject::kNone:
      return "none";
    case FeedforwardReject::kShape:
      return "shape";
    case FeedforwardReject::kColumns:
      return "columns";
    case FeedforwardReject::kSamples:
      return "samples";
    case FeedforwardReject::kNonFinite:
      return "non_finite";
    case FeedforwardReject::kTimeStep:
      return "time_step";
    case FeedforwardReject::kVariance:
      return "variance";
    case FeedforwardReject::kWindow:
      return "window";
    case FeedforwardReject::kTorque:
      return "torque";
    case FeedforwardReject::kTimeOrigin:
      return "time_origin";
    case FeedforwardReject::kStartTime:
      return "start_time";
    case FeedforwardReject::kMalformed:
      return "malformed";
    case FeedforwardReject::kExpired:
      return "expired";
    case FeedforwardReject::kCount:
      break;
  }
  return "?";
}

FeedforwardCheck checkFeedforward(const FeedforwardProfile& p, const FeedforwardLimits& lim) {
  FeedforwardCheck c;
  auto reject = [&](FeedforwardReject r, std::string detail) {
    c.reason = r;
    c.detail = std::move(detail);
    return c;
  };
  // Sizes first: everything below is O(size) only once the sizes are bounded.
  if (p.means_s.size() != p.weights.size())
    return reject(FeedforwardReject::kShape, "weights: length must equal means_s length");
  if (p.weights.size() > static_cast<std::size_t>(lim.max_columns))
    return reject(
        FeedforwardReject::kColumns,
        std::to_string(p.weights.size()) + " basis columns > " + std::to_string(lim.max_columns));
  if (p.nominal_Nm.size() > static_cast<std::size_t>(lim.max_samples))
    return reject(FeedforwardReject::kSamples, std::to_string(p.nominal_Nm.size()) +
                                                   " nominal samples > " +
                                                   std::to_string(lim.max_samples));
  bool finite = std::isfinite(p.t_touchdown_s) && std::isfinite(p.t_takeoff_s) &&
                std::isfinite(p.variance_s2) && std::isfinite(p.nominal_dt_s);
  for (double m : p.means_s) finite = finite && std::isfinite(m);
  for (double w : p.weights) finite = finite && std::isfinite(w);
  for (const auto& row : p.nominal_Nm)
    for (double v : row) finite = finite && std::isfinite(v);
  if (!finite) return reject(FeedforwardReject::kNonFinite, "a field is NaN or infinite");
  if (!p.nominal_Nm.empty() && !(p.nominal_dt_s >= lim.dt_min_s && p.nominal_dt_s <= lim.dt_max_s))
    return reject(FeedforwardReject::kTimeStep, "nominal_dt_s " + std::to_string(p.nominal_dt_s) +
                                                    " outside [" + std::to_string(lim.dt_min_s) +
                                                    ", " + std::to_string(lim.dt_max_s) + "]");
  if (p.t_takeoff_s < p.t_touchdown_s)
    return reject(FeedforwardReject::kWindow, "t_takeoff_s precedes t_touchdown_s");
  const double nominal_end =
      p.nominal_Nm.empty() ? 0.0 : p.nominal_dt_s * static_cast<double>(p.nominal_Nm.size());
  const bool has_basis = !p.weights.empty();
  c.window_end_s = std::max(nominal_end, has_basis ? p.t_takeoff_s : 0.0);
  if (c.window_end_s > lim.max_window_s || (has_basis && p.t_touchdown_s < -lim.max_window_s))
    return reject(FeedforwardReject::kWindow, "execution window " + std::to_string(c.window_end_s) +
                                                  " s > " + std::to_string(lim.max_window_s) +
                                                  " s");
  // Torque bound per sagittal input over all t. Outside the stance window (and without basis)
  // u is the nominal part alone: the largest sample whose ZOH interval reaches out there.
  const std::size_t n_nom = p.nominal_Nm.size();
  const double dt = p.nominal_dt_s;
  std::array<double, kNumSagittalInputs>& bound = c.torque_bound_Nm;
  for (std::size_t k = 0; k < n_nom; ++k) {
    const double t0 = dt * static_cast<double>(k), t1 = t0 + dt;
    if (has_basis && t0 >= p.t_touchdown_s && t1 <= p.t_takeoff_s) continue;
    for (std::size_t i = 0; i < bound.size(); ++i)
      bound[i] = std::max(bound[i], std::abs(p.nominal_Nm[k][i]));
  }
  if (has_basis) {
    if (!(p.variance_s2 >= FeedforwardProfile::kMinVariance_s2))
      return reject(FeedforwardReject::kVariance, "variance_s2 must be >= 1e-12");
    const double sigma = std::sqrt(p.variance_s2);
    const double peak = 1.0 / (sigma * std::sqrt(2.0 * M_PI));
    std::array<double, kNumSagittalInputs> slope{};
    for (std::size_t k = 0; k < p.weights.size(); ++k) {
      const auto i = static_cast<std::size_t>(FeedforwardProfile::inputOfColumn(int(k)));
      const double a = std::abs(p.weights[k]) * peak;
      if (a > lim.max_abs_torque_Nm[i])
        return reject(FeedforwardReject::kTorque, "column " + std::to_string(k) + " peak " +
                                                      std::to_string(a) + " N m > " +
                                                      std::to_string(lim.max_abs_torque_Nm[i]));
      slope[i] += a * std::exp(-0.5) / sigma;
    }
    // Inside the window: cells of width h around grid points t_g (<= 2048 of them). In a cell
    // |u(t)| <= max_k |nominal_k + S(t_g)| + L h / 2 over the nominal samples k (or 0 beyond the
    // grid) the cell touches, S the signed Gaussian sum, L its slope bound. Cost: <= 2048 x
    // columns exp() plus <= 2 x (2048 + samples) sample visits, whatever the profile.
    const double w = p.t_takeoff_s - p.t_touchdown_s;
    const int n =
        w > 0.0 ? static_cast<int>(std::min(2048.0, std::ceil(16.0 * w / sigma) + 1.0)) : 1;
    const double h = n > 1 ? w / (n - 1) : 0.0;
    const double nominal_end = dt * static_cast<double>(n_nom);
    for (int g = 0; g < n; ++g) {
      const double t = p.t_touchdown_s + h * g;
      std::array<double, kNumSagittalInputs> sum{};
      for (std::size_t k = 0; k < p.weights.size(); ++k) {
        const double d = (t - p.means_s[k]) / sigma;
        sum[static_cast<std::size_t>(FeedforwardProfile::inputOfColumn(int(k)))] +=
            p.weights[k] * peak * std::exp(-0.5 * d * d);
      }
      const double lo = std::max(t - 0.5 * h, p.t_touchdown_s);
      const double hi = std::min(t + 0.5 * h, p.t_takeoff_s);
      std::array<double, kNumSagittalInputs> m{};
      if (n_nom == 0 || lo < 0.0 || hi >= nominal_end) {  // the cell reaches where nominal = 0
        for (std::size_t i = 0; i < m.size(); ++i) m[i] = std::abs(sum[i]);
      }
      if (n_nom > 0 && hi >= 0.0 && lo < nominal_end) {
        const double last = static_cast<double>(n_nom - 1);
        const auto k0 =
            static_cast<std::size_t>(std::min(last, std::floor(std::max(lo, 0.0) / dt)));
        const auto k1 = static_cast<std::size_t>(std::min(last, std::floor(hi / dt)));
        for (std::size_t k = k0; k <= k1; ++k)
          for (std::size_t i = 0; i < m.size(); ++i)
            m[i] = std::max(m[i], std::abs(p.nominal_Nm[k][i] + sum[i]));
      }
      for (std::size_t i = 0; i < m.size(); ++i)
        bound[i] = std::max(bound[i], m[i] + slope[i] * h / 2.0);
    }
  }
  for (std::size_t i = 0; i < bound.size(); ++i) {
    if (!(bound[i] <= lim.max_abs_torque_Nm[i]))
      return reject(FeedforwardReject::kTorque, "sagittal input " + std::to_string(i) + " bound " +
                                                    std::to_string(bound[i]) + " N m > " +
                                                    std::to_string(lim.max_abs_torque_Nm[i]));
  }
  return c;
}

}  // namespace pronk
