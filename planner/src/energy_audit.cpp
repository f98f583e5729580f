#include "pronk/planner/energy_audit.hpp"

#include <cmath>

#include "pronk/planner/model.hpp"

namespace pronk::planner {

namespace {
ModelParams modelOf(const Plan& plan) {
  ModelParams mp;
  mp.m_kg = plan.params.m_kg;
  mp.J_kgm2 = plan.params.J_kgm2;
  mp.g_mps2 = plan.params.g_mps2;
  mp.l_thigh_m = plan.params.l_thigh_m;
  mp.l_calf_m = plan.params.l_calf_m;
  mp.l_trunk_m = plan.params.l_trunk_m;
  mp.l_virt_m = plan.params.l_virt_m;
  mp.theta_virt_rad = plan.params.theta_virt_rad;
  for (int i = 0; i < 4; ++i) {
    mp.k_Nm_per_rad[i] = plan.params.k_Nm_per_rad[i];
    mp.theta0_rad[i] = plan.params.theta0_rad[i];
  }
  return mp;
}
Vec6<double> stateOf(const Plan& plan, int n) {
  Vec6<double> s;
  for (int i = 0; i < 6; ++i) s(i) = plan.x[static_cast<std::size_t>(n)][i];
  return s;
}
double sum(const PlanEnergyAudit::Joints& a) { return a[0] + a[1] + a[2] + a[3]; }
}  // namespace

PlanEnergyAudit auditPlan(const Plan& plan) {
  plan.validate();
  const ModelParams mp = modelOf(plan);
  const double virt_x = plan.foot_x_hind_m + mp.l_trunk_m;
  PlanEnergyAudit a;
  auto thetaAt = [&](int n) {
    const Vec6<double> s = stateOf(plan, n);
    Vec4<double> th;
    stanceKinematics<double>(mp, Vec3<double>(s.head<3>()), virt_x, th, nullptr);
    return th;
  };
  auto springPe = [&](const Vec4<double>& th) {
    double e = 0.0;
    for (int i = 0; i < 4; ++i) {
      const double d = th(i) - mp.theta0_rad[i];
      e += 0.5 * mp.k_Nm_per_rad[i] * d * d;
    }
    return e;
  };
  for (int n = plan.n_td; n < plan.n_to; ++n) {
    const double h = plan.t[static_cast<std::size_t>(n + 1)] - plan.t[static_cast<std::size_t>(n)];
    const Vec4<double> thd = stanceJointVelocities<double>(mp, stateOf(plan, n), virt_x);
    const Vec4<double> th0 = thetaAt(n), th1 = thetaAt(n + 1);
    {  // the same interval on 32 sub-steps of the model (midpoint of each sub-step)
      constexpr int kSub = 32;
      Vec6<double> s = stateOf(plan, n);
      Vec4<double> u;
      for (int i = 0; i < 4; ++i) u(i) = plan.u[static_cast<std::size_t>(n)][i];
      const double hs = h / kSub;
      for (int k = 0; k < kSub; ++k) {
        const Vec6<double> mid = stanceStep<double>(mp, s, u, 0.5 * hs, virt_x);
        const Vec4<double> v = stanceJointVelocities<double>(mp, mid, virt_x);
        for (int i = 0; i < 4; ++i) a.motor_fine_abs_J += hs * std::abs(u(i) * v(i));
        s = stanceStep<double>(mp, s, u, hs, virt_x);
      }
    }
    for (int i = 0; i < 4; ++i) {
      const double u = plan.u[static_cast<std::size_t>(n)][i];
      const double p = h * u * thd(i);
      (p >= 0.0 ? a.motor_pos_J : a.motor_neg_J)[i] += p;
      a.energy_planner_J += std::abs(p);
      const double w = u * (th1(i) - th0(i));
      (w >= 0.0 ? a.motor_exact_pos_J : a.motor_exact_neg_J)[i] += w;
      a.motor_exact_abs_J += std::abs(w);
      a.motor_exact_net_J += w;
      const double k = mp.k_Nm_per_rad[i], r = mp.theta0_rad[i];
      const double ws = -0.5 * k * ((th1(i) - r) * (th1(i) - r) - (th0(i) - r) * (th0(i) - r));
      a.spring_J[i] += ws;
      (ws >= 0.0 ? a.spring_returned_J : a.spring_stored_J) += std::abs(ws);
    }
  }
  a.trunk_energy_touchdown_J = trunkEnergy<double>(mp, stateOf(plan, plan.n_td));
  a.trunk_energy_takeoff_J = trunkEnergy<double>(mp, stateOf(plan, plan.n_to));
  a.spring_pe_touchdown_J = springPe(thetaAt(plan.n_td));
  a.spring_pe_takeoff_J = springPe(thetaAt(plan.n_to));
  a.stance_time_s =
      plan.t[static_cast<std::size_t>(plan.n_to)] - plan.t[static_cast<std::size_t>(plan.n_td)];
  a.flight_time_s = plan.t.back() - plan.t.front() - a.stance_time_s;
  a.distance_m = plan.x.back()[0] - plan.x.front()[0];
  const double mgd = mp.m_kg * mp.g_mps2 * a.distance_m;
  a.cot = mgd > 0.0 ? a.energy_planner_J / mgd : 0.0;
  a.residual_J = (a.trunk_energy_takeoff_J - a.trunk_energy_touchdown_J) +
                 (a.spring_pe_takeoff_J - a.spring_pe_touchdown_J) - a.motor_exact_net_J;
  return a;
}

std::vector<std::pair<std::string, double>> planEnergyAuditTerms(const PlanEnergyAudit& a) {
  std::vector<std::pair<std::string, double>> t;
  static const char* kType[2] = {"thigh", "calf"};
  t.emplace_back("motor_abs_J", a.energy_planner_J);
  t.emplace_back("motor_net_J", sum(a.motor_pos_J) + sum(a.motor_neg_J));
  t.emplace_back("motor_abs_stance_J", a.energy_planner_J);
  t.emplace_back("motor_abs_flight_J", 0.0);
  t.emplace_back("motor_pos_stance_J", sum(a.motor_pos_J));
  t.emplace_back("motor_neg_stance_J", sum(a.motor_neg_J));
  for (int type = 0; type < 2; ++type) {
    const std::string n = kType[type];
    t.emplace_back(n + "_motor_pos_stance_J", a.motor_pos_J[type] + a.motor_pos_J[2 + type]);
    t.emplace_back(n + "_motor_neg_stance_J", a.motor_neg_J[type] + a.motor_neg_J[2 + type]);
    t.emplace_back(n + "_spring_J", a.spring_J[type] + a.spring_J[2 + type]);
  }
  t.emplace_back("motor_exact_abs_J", a.motor_exact_abs_J);
  t.emplace_back("motor_exact_net_J", a.motor_exact_net_J);
  t.emplace_back("motor_fine_abs_J", a.motor_fine_abs_J);
  t.emplace_back("spring_net_J", sum(a.spring_J));
  t.emplace_back("spring_stored_J", a.spring_stored_J);
  t.emplace_back("spring_returned_J", a.spring_returned_J);
  t.emplace_back("dissipated_J", 0.0);
  t.emplace_back("leg_ke_peak_flight_J", 0.0);
  t.emplace_back("trunk_energy_touchdown_J", a.trunk_energy_touchdown_J);
  t.emplace_back("trunk_energy_takeoff_J", a.trunk_energy_takeoff_J);
  t.emplace_back("spring_pe_touchdown_J", a.spring_pe_touchdown_J);
  t.emplace_back("spring_pe_takeoff_J", a.spring_pe_takeoff_J);
  t.emplace_back("stance_time_s", a.stance_time_s);
  t.emplace_back("flight_time_s", a.flight_time_s);
  t.emplace_back("distance_m", a.distance_m);
  t.emplace_back("cot", a.cot);
  t.emplace_back("balance_residual_J", a.residual_J);
  return t;
}

}  // namespace pronk::planner
