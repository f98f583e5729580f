#include "pronk/services/convert.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace pronk::services {
namespace {

void finite(double v, const std::string& field) {
  if (!std::isfinite(v)) throw std::invalid_argument(field + ": non-finite value");
}

template <typename Seq>
void allFinite(const Seq& s, const std::string& field) {
  for (std::size_t i = 0; i < s.size(); ++i) finite(s[i], field + "[" + std::to_string(i) + "]");
}

void size(std::size_t got, std::size_t want, const std::string& field) {
  if (got != want) {
    throw std::invalid_argument(field + ": expected " + std::to_string(want) + " elements, got " +
                                std::to_string(got));
  }
}

template <typename F>
auto rethrowAs(const std::string& prefix, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(prefix + ": " + e.what());
  }
}

}  // namespace

pronk_msgs::msg::FeedforwardProfile toMsg(const FeedforwardProfile& p) {
  pronk_msgs::msg::FeedforwardProfile m;
  m.t_touchdown_s(p.t_touchdown_s);
  m.t_takeoff_s(p.t_takeoff_s);
  m.variance_s2(p.variance_s2);
  m.means_s(p.means_s);
  m.weights(p.weights);
  m.nominal_dt_s(p.nominal_dt_s);
  m.nominal_torque().reserve(p.nominal_Nm.size() * kNumSagittalInputs);
  for (const auto& u : p.nominal_Nm)
    m.nominal_torque().insert(m.nominal_torque().end(), u.begin(), u.end());
  return m;
}

FeedforwardProfile fromMsg(const pronk_msgs::msg::FeedforwardProfile& m) {
  const std::string f = "FeedforwardProfile.";
  finite(m.t_touchdown_s(), f + "t_touchdown_s");
  finite(m.t_takeoff_s(), f + "t_takeoff_s");
  finite(m.variance_s2(), f + "variance_s2");
  finite(m.nominal_dt_s(), f + "nominal_dt_s");
  allFinite(m.means_s(), f + "means_s");
  allFinite(m.weights(), f + "weights");
  allFinite(m.nominal_torque(), f + "nominal_torque");
  size(m.weights().size(), m.means_s().size(), f + "weights");
  if (m.nominal_torque().size() % kNumSagittalInputs != 0) {
    throw std::invalid_argument(f + "nominal_torque: length " +
                                std::to_string(m.nominal_torque().size()) +
                                " is not a multiple of 4");
  }
  FeedforwardProfile p = copyFeedforwardFields(m);
  rethrowAs("FeedforwardProfile", [&] { p.validate(); });
  return p;
}

FeedforwardProfile copyFeedforwardFields(const pronk_msgs::msg::FeedforwardProfile& m) {
  FeedforwardProfile p;
  p.t_touchdown_s = m.t_touchdown_s();
  p.t_takeoff_s = m.t_takeoff_s();
  p.variance_s2 = m.variance_s2();
  p.means_s = m.means_s();
  p.weights = m.weights();
  p.nominal_dt_s = m.nominal_dt_s();
  const std::size_t n = m.nominal_torque().size() / kNumSagittalInputs;
  p.nominal_Nm.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    for (int i = 0; i < kNumSagittalInputs; ++i)
      p.nominal_Nm[k][i] = m.nominal_torque()[k * kNumSagittalInputs + i];
  }
  return p;
}

pronk_msgs::msg::Plan toMsg(const Plan& p) {
  pronk_msgs::msg::Plan m;
  m.format(p.format);
  m.case_name(p.case_name);
  auto& q = m.params();
  q.m_kg(p.params.m_kg);
  q.j_kgm2(p.params.J_kgm2);
  q.g_mps2(p.params.g_mps2);
  q.l_thigh_m(p.params.l_thigh_m);
  q.l_calf_m(p.params.l_calf_m);
  q.l_trunk_m(p.params.l_trunk_m);
  q.l_virt_m(p.params.l_virt_m);
  q.theta_virt_rad(p.params.theta_virt_rad);
  for (int i = 0; i < 4; ++i) {
    q.k_nm_per_rad()[i] = p.params.k_Nm_per_rad[i];
    q.theta0_rad()[i] = p.params.theta0_rad[i];
  }
  m.n_nodes(p.N);
  m.n_td(p.n_td);
  m.n_to(p.n_to);
  m.h_s(p.h);
  m.t_s(p.t);
  for (const auto& x : p.x) m.x().insert(m.x().end(), x.begin(), x.end());
  for (const auto& u : p.u) m.u().insert(m.u().end(), u.begin(), u.end());
  for (const auto& ja : p.joint_angles) {
    if (ja) {
      m.joint_angles_rad().insert(m.joint_angles_rad().end(), ja->begin(), ja->end());
    } else {
      m.joint_angles_rad().insert(m.joint_angles_rad().end(), kNumSagittalInputs, 0.0);
    }
    m.joint_angles_valid().push_back(ja.has_value());
  }
  m.foot_x_hind_m(p.foot_x_hind_m);
  m.foot_x_front_m(p.foot_x_front_m);
  m.cot(p.cot);
  m.energy_j(p.energy_J);
  m.distance_m(p.distance_m);
  m.avg_speed_mps(p.avg_speed_mps);
  m.solver().status(p.solver.status);
  m.solver().iterations(p.solver.iterations);
  m.solver().wall_s(p.solver.wall_s);
  m.solver().constraint_violation(p.solver.constraint_violation);
  return m;
}

Plan fromMsg(const pronk_msgs::msg::Plan& m) {
  const std::string f = "Plan.";
  if (m.n_nodes() < 1)
    throw std::invalid_argument(f + "n_nodes: must be >= 1, got " + std::to_string(m.n_nodes()));
  const std::size_t n = static_cast<std::size_t>(m.n_nodes());
  size(m.t_s().size(), n + 1, f + "t_s");
  size(m.x().size(), (n + 1) * kNumSagittalStates, f + "x");
  size(m.u().size(), n * kNumSagittalInputs, f + "u");
  size(m.joint_angles_valid().size(), n + 1, f + "joint_angles_valid");
  size(m.joint_angles_rad().size(), (n + 1) * kNumSagittalInputs, f + "joint_angles_rad");
  allFinite(m.t_s(), f + "t_s");
  allFinite(m.x(), f + "x");
  allFinite(m.u(), f + "u");
  const auto& q = m.params();
  for (const auto& [v, name] : {std::pair<double, const char*>{q.m_kg(), "m_kg"},
                                {q.j_kgm2(), "j_kgm2"},
                                {q.g_mps2(), "g_mps2"},
                                {q.l_thigh_m(), "l_thigh_m"},
                                {q.l_calf_m(), "l_calf_m"},
                                {q.l_trunk_m(), "l_trunk_m"},
                                {q.l_virt_m(), "l_virt_m"},
                                {q.theta_virt_rad(), "theta_virt_rad"}}) {
    finite(v, f + "params." + name);
  }
  allFinite(q.k_nm_per_rad(), f + "params.k_nm_per_rad");
  allFinite(q.theta0_rad(), f + "params.theta0_rad");
  for (const auto& [v, name] : {std::pair<double, const char*>{m.h_s(), "h_s"},
                                {m.foot_x_hind_m(), "foot_x_hind_m"},
                                {m.foot_x_front_m(), "foot_x_front_m"},
                                {m.cot(), "cot"},
                                {m.energy_j(), "energy_j"},
                                {m.distance_m(), "distance_m"},
                                {m.avg_speed_mps(), "avg_speed_mps"}}) {
    finite(v, f + name);
  }
  Plan p;
  p.format = m.format();
  p.case_name = m.case_name();
  p.params.m_kg = q.m_kg();
  p.params.J_kgm2 = q.j_kgm2();
  p.params.g_mps2 = q.g_mps2();
  p.params.l_thigh_m = q.l_thigh_m();
  p.params.l_calf_m = q.l_calf_m();
  p.params.l_trunk_m = q.l_trunk_m();
  p.params.l_virt_m = q.l_virt_m();
  p.params.theta_virt_rad = q.theta_virt_rad();
  for (int i = 0; i < 4; ++i) {
    p.params.k_Nm_per_rad[i] = q.k_nm_per_rad()[i];
    p.params.theta0_rad[i] = q.theta0_rad()[i];
  }
  p.N = m.n_nodes();
  p.n_td = m.n_td();
  p.n_to = m.n_to();
  p.h = m.h_s();
  p.t = m.t_s();
  p.x.resize(n + 1);
  for (std::size_t k = 0; k <= n; ++k) {
    for (int i = 0; i < kNumSagittalStates; ++i) p.x[k][i] = m.x()[k * kNumSagittalStates + i];
  }
  p.u.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    for (int i = 0; i < kNumSagittalInputs; ++i) p.u[k][i] = m.u()[k * kNumSagittalInputs + i];
  }
  p.joint_angles.resize(n + 1);
  for (std::size_t k = 0; k <= n; ++k) {
    if (!m.joint_angles_valid()[k]) continue;
    SagittalInput a{};
    for (int i = 0; i < kNumSagittalInputs; ++i) {
      a[i] = m.joint_angles_rad()[k * kNumSagittalInputs + i];
      finite(a[i], f + "joint_angles_rad[" + std::to_string(k * kNumSagittalInputs + i) + "]");
    }
    p.joint_angles[k] = a;
  }
  p.foot_x_hind_m = m.foot_x_hind_m();
  p.foot_x_front_m = m.foot_x_front_m();
  p.cot = m.cot();
  p.energy_J = m.energy_j();
  p.distance_m = m.distance_m();
  p.avg_speed_mps = m.avg_speed_mps();
  p.solver.status = m.solver().status();
  p.solver.iterations = m.solver().iterations();
  p.solver.wall_s = m.solver().wall_s();
  p.solver.constraint_violation = m.solver().constraint_violation();
  rethrowAs("Plan", [&] { p.validate(); });
  return p;
}

}  // namespace pronk::services
