#include "energy_audit.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace pronk::sim {

namespace {
double sum(const EnergyAudit::Joints& a) {
  double s = 0.0;
  for (double v : a) s += v;
  return s;
}
double sumAbs(const EnergyAudit::Joints& a) {
  double s = 0.0;
  for (double v : a) s += std::abs(v);
  return s;
}
}  // namespace

double EnergyAudit::motorAbsStance() const {
  return sumAbs(motor_pos_stance_J) + sumAbs(motor_neg_stance_J);
}
double EnergyAudit::motorAbs() const {
  return motorAbsStance() + sumAbs(motor_pos_flight_J) + sumAbs(motor_neg_flight_J);
}
double EnergyAudit::motorNet() const {
  return sum(motor_pos_stance_J) + sum(motor_neg_stance_J) + sum(motor_pos_flight_J) +
         sum(motor_neg_flight_J);
}
double EnergyAudit::dissipated() const {
  return damping_J + friction_J + stop_dissipation_J + contact_damping_J + contact_friction_J;
}
double EnergyAudit::residual() const {
  return (energy_end_J - energy_start_J) - (motorNet() + dissipated());
}
double EnergyAudit::turnover() const {
  return motorAbs() + std::abs(damping_J) + std::abs(friction_J) + std::abs(stop_dissipation_J) +
         std::abs(contact_damping_J) + std::abs(contact_friction_J);
}

void appendEnergyAudit(EnergyAudit& into, const EnergyAudit& n) {
  if (!into.available) {
    into = n;
    return;
  }
  if (!n.available) return;
  auto add = [](EnergyAudit::Joints& a, const EnergyAudit::Joints& b) {
    for (int i = 0; i < kNumJoints; ++i) a[i] += b[i];
  };
  add(into.motor_pos_stance_J, n.motor_pos_stance_J);
  add(into.motor_neg_stance_J, n.motor_neg_stance_J);
  add(into.motor_pos_flight_J, n.motor_pos_flight_J);
  add(into.motor_neg_flight_J, n.motor_neg_flight_J);
  add(into.feedforward_J, n.feedforward_J);
  add(into.pd_J, n.pd_J);
  add(into.pd_abs_J, n.pd_abs_J);
  add(into.spring_J, n.spring_J);
  into.spring_stored_J += n.spring_stored_J;
  into.spring_returned_J += n.spring_returned_J;
  into.damping_J += n.damping_J;
  into.damping_flight_J += n.damping_flight_J;
  into.friction_J += n.friction_J;
  into.stop_dissipation_J += n.stop_dissipation_J;
  into.stop_elastic_J += n.stop_elastic_J;
  into.contact_elastic_J += n.contact_elastic_J;
  into.contact_damping_J += n.contact_damping_J;
  into.contact_friction_J += n.contact_friction_J;
  into.motor_abs_planned_stance_J += n.motor_abs_planned_stance_J;
  into.energy_end_J = n.energy_end_J;
  into.kinetic_end_J = n.kinetic_end_J;
  into.gravity_end_J = n.gravity_end_J;
  into.spring_pe_end_J = n.spring_pe_end_J;
  into.contact_pe_end_J = n.contact_pe_end_J;
  into.leg_ke_peak_flight_J = std::max(into.leg_ke_peak_flight_J, n.leg_ke_peak_flight_J);
  if (n.leg_ke_touchdown_J > 0.0 && into.leg_ke_touchdown_J == 0.0)
    into.leg_ke_touchdown_J = n.leg_ke_touchdown_J;
  if (n.leg_ke_takeoff_J > 0.0) into.leg_ke_takeoff_J = n.leg_ke_takeoff_J;
  into.stance_time_s += n.stance_time_s;
  into.flight_time_s += n.flight_time_s;
}

std::vector<std::pair<std::string, double>> energyAuditTerms(const EnergyAudit& a) {
  std::vector<std::pair<std::string, double>> t;
  if (!a.available) return t;
  auto legSum = [](const EnergyAudit::Joints& j, int type) {
    double s = 0.0;
    for (int leg = 0; leg < kNumLegs; ++leg) s += j[jointIndex(leg, type)];
    return s;
  };
  t.emplace_back("motor_abs_J", a.motorAbs());
  t.emplace_back("motor_net_J", a.motorNet());
  t.emplace_back("motor_abs_stance_J", a.motorAbsStance());
  t.emplace_back("motor_abs_flight_J", a.motorAbs() - a.motorAbsStance());
  t.emplace_back("motor_abs_planned_stance_J", a.motor_abs_planned_stance_J);
  t.emplace_back("motor_pos_stance_J", sum(a.motor_pos_stance_J));
  t.emplace_back("motor_neg_stance_J", sum(a.motor_neg_stance_J));
  t.emplace_back("motor_pos_flight_J", sum(a.motor_pos_flight_J));
  t.emplace_back("motor_neg_flight_J", sum(a.motor_neg_flight_J));
  static const char* kType[3] = {"hip", "thigh", "calf"};
  for (int type = 0; type < kJointsPerLeg; ++type) {
    const std::string n = kType[type];
    t.emplace_back(n + "_motor_pos_stance_J", legSum(a.motor_pos_stance_J, type));
    t.emplace_back(n + "_motor_neg_stance_J", legSum(a.motor_neg_stance_J, type));
    t.emplace_back(n + "_motor_pos_flight_J", legSum(a.motor_pos_flight_J, type));
    t.emplace_back(n + "_motor_neg_flight_J", legSum(a.motor_neg_flight_J, type));
    t.emplace_back(n + "_spring_J", legSum(a.spring_J, type));
    t.emplace_back(n + "_pd_abs_J", legSum(a.pd_abs_J, type));
  }
  t.emplace_back("feedforward_net_J", sum(a.feedforward_J));
  t.emplace_back("pd_net_J", sum(a.pd_J));
  t.emplace_back("pd_abs_J", sum(a.pd_abs_J));
  t.emplace_back("spring_net_J", sum(a.spring_J));
  t.emplace_back("spring_stored_J", a.spring_stored_J);
  t.emplace_back("spring_returned_J", a.spring_returned_J);
  t.emplace_back("damping_J", a.damping_J);
  t.emplace_back("damping_flight_J", a.damping_flight_J);
  t.emplace_back("friction_J", a.friction_J);
  t.emplace_back("stop_dissipation_J", a.stop_dissipation_J);
  t.emplace_back("stop_elastic_J", a.stop_elastic_J);
  t.emplace_back("contact_elastic_J", a.contact_elastic_J);
  t.emplace_back("contact_damping_J", a.contact_damping_J);
  t.emplace_back("contact_friction_J", a.contact_friction_J);
  t.emplace_back("dissipated_J", a.dissipated());
  t.emplace_back("energy_start_J", a.energy_start_J);
  t.emplace_back("energy_end_J", a.energy_end_J);
  t.emplace_back("kinetic_start_J", a.kinetic_start_J);
  t.emplace_back("kinetic_end_J", a.kinetic_end_J);
  t.emplace_back("gravity_start_J", a.gravity_start_J);
  t.emplace_back("gravity_end_J", a.gravity_end_J);
  t.emplace_back("spring_pe_start_J", a.spring_pe_start_J);
  t.emplace_back("spring_pe_end_J", a.spring_pe_end_J);
  t.emplace_back("contact_pe_start_J", a.contact_pe_start_J);
  t.emplace_back("contact_pe_end_J", a.contact_pe_end_J);
  t.emplace_back("leg_ke_peak_flight_J", a.leg_ke_peak_flight_J);
  t.emplace_back("leg_ke_touchdown_J", a.leg_ke_touchdown_J);
  t.emplace_back("leg_ke_takeoff_J", a.leg_ke_takeoff_J);
  t.emplace_back("stance_time_s", a.stance_time_s);
  t.emplace_back("flight_time_s", a.flight_time_s);
  t.emplace_back("balance_residual_J", a.residual());
  t.emplace_back("balance_turnover_J", a.turnover());
  return t;
}

namespace detail {

void addContactPower(const ContactConfig& cc, const ContactGeom& g, const double* v,
                     const double* f, ForceReport& rep) {
  if (g.gap >= 0.0) return;
  // fn = k d^1.5 (1 - c vn): elastic k d^1.5 vn, damping -k d^1.5 c vn^2; the rest of F.v
  // is the tangential (friction) part.
  const double d = -g.gap;
  const double* n = g.n.data();
  const double vn = v[0] * n[0] + v[1] * n[1] + v[2] * n[2];
  const double kd15 = cc.stiffness_N_per_m1p5 * d * std::sqrt(d);
  if (f[0] == 0.0 && f[1] == 0.0 && f[2] == 0.0) {
    // A penetrating foot leaving faster than 1 / c: fn = k d^1.5 (1 - c vn) <= 0 is clipped to
    // 0, the damping cancels the contact spring exactly. The spring energy 0.4 k d^2.5 still
    // decays (at k d^1.5 vn) with no force doing work: a loss, booked as contact damping
    // (without it the stiff stride's balance missed 1.7 J, docs/energy.md).
    const double p_el = kd15 * vn;
    rep.split.contact_elastic += p_el;
    rep.split.contact_damping -= p_el;
    rep.split.contact_pe += 0.4 * kd15 * d;
    return;
  }
  const double fn = f[0] * n[0] + f[1] * n[1] + f[2] * n[2];
  const double fv = f[0] * v[0] + f[1] * v[1] + f[2] * v[2];
  const double p_el = kd15 * vn;
  rep.split.contact_elastic += p_el;
  rep.split.contact_damping += fn * vn - p_el;
  rep.split.contact_friction += fv - fn * vn;
  rep.split.contact_pe += 0.4 * kd15 * d;
}

EnergyParts mechanicalEnergyParts(const SimConfig& cfg, double mass, const TreeEval& e) {
  EnergyParts p;
  const Eigen::Map<const Vec18> u(e.y.data() + kTreeNq);
  p.kinetic = 0.5 * u.dot(e.M * u);
  p.gravity = mass * cfg.gravity_mps2 * e.com[2];
  const JointConfig& jc = cfg.joints;
  for (int i = 0; i < kNumJoints; ++i) {
    const int type = i % kJointsPerLeg;
    const double q = e.y[7 + i];
    const double s = q - jc.spring_rest_rad[i];
    p.spring += 0.5 * jc.spring_k_Nm_per_rad[i] * s * s;
    const double lo = jc.q_min_rad[type], hi = jc.q_max_rad[type];
    const double d = q < lo ? lo - q : (q > hi ? q - hi : 0.0);
    p.stop += 0.5 * jc.stop_stiffness_Nm_per_rad * d * d;
  }
  p.contact = e.rep.split.contact_pe;
  return p;
}

double legInternalKineticEnergy(const TreeEval& e) {
  const Eigen::Map<const Eigen::Matrix<double, kNumJoints, 1>> uj(e.y.data() + kTreeNq + 6);
  const Eigen::Matrix<double, 6, 1> b = e.M.block<6, kNumJoints>(0, 6) * uj;
  const Eigen::Matrix<double, 6, 1> x = e.M.topLeftCorner<6, 6>().ldlt().solve(b);
  return 0.5 * (uj.dot(e.M.bottomRightCorner<kNumJoints, kNumJoints>() * uj) - b.dot(x));
}

namespace {
bool inStance(const TreeEval& e) {
  for (double g : e.rep.gap_m)
    if (g < 0.0) return true;
  return false;
}
}  // namespace

void EnergyAccumulator::begin(const TreeEval& e0, double t_td, double t_to) {
  a_ = EnergyAudit{};
  a_.available = true;
  t_td_ = t_td;
  t_to_ = t_to;
  const EnergyParts p = mechanicalEnergyParts(cfg_, mass_, e0);
  a_.energy_start_J = a_.energy_end_J = p.total();
  a_.kinetic_start_J = a_.kinetic_end_J = p.kinetic;
  a_.gravity_start_J = a_.gravity_end_J = p.gravity;
  a_.spring_pe_start_J = a_.spring_pe_end_J = p.spring;
  a_.contact_pe_start_J = a_.contact_pe_end_J = p.contact;
  last_stance_ = inStance(e0);
  seen_touchdown_ = false;
  last_flight_ke_ = last_stance_ ? 0.0 : legInternalKineticEnergy(e0);
  if (!last_stance_) a_.leg_ke_peak_flight_J = last_flight_ke_;
}

void EnergyAccumulator::addPoint(const TreeEval& e, double w, double w_window) {
  const ForceReport::Split& s = e.rep.split;
  const bool stance = inStance(e);
  for (int i = 0; i < kNumJoints; ++i) {
    const double pm = s.motor[i];
    if (stance)
      (pm >= 0.0 ? a_.motor_pos_stance_J : a_.motor_neg_stance_J)[i] += w * pm;
    else
      (pm >= 0.0 ? a_.motor_pos_flight_J : a_.motor_neg_flight_J)[i] += w * pm;
    a_.feedforward_J[i] += w * s.ff[i];
    a_.pd_J[i] += w * (pm - s.ff[i]);
    a_.pd_abs_J[i] += w * std::abs(pm - s.ff[i]);
    a_.spring_J[i] += w * s.spring[i];
    (s.spring[i] >= 0.0 ? a_.spring_returned_J : a_.spring_stored_J) += w * std::abs(s.spring[i]);
    a_.motor_abs_planned_stance_J += w_window * std::abs(pm);
  }
  a_.damping_J += w * s.damping;
  if (!stance) a_.damping_flight_J += w * s.damping;
  a_.friction_J += w * s.friction;
  a_.stop_dissipation_J += w * s.stop_diss;
  a_.stop_elastic_J += w * s.stop_elastic;
  a_.contact_elastic_J += w * s.contact_elastic;
  a_.contact_damping_J += w * s.contact_damping;
  a_.contact_friction_J += w * s.contact_friction;
  (stance ? a_.stance_time_s : a_.flight_time_s) += w;
}

void EnergyAccumulator::onStage(const TreeEval& stage, double t0, double t1, double weight) {
  // The integrator's own quadrature of its energy states: y_E += dt sum_i b_i P(stage i).
  const double dt = t1 - t0;
  const double w = weight * dt;
  const double overlap =
      dt > 0.0 ? std::max(0.0, std::min(t1, t_to_) - std::max(t0, t_td_)) / dt : 0.0;
  addPoint(stage, w, w * overlap);
}

void EnergyAccumulator::onStep(const TreeEval& /*start*/, const TreeEval& end) {
  const EnergyParts p = mechanicalEnergyParts(cfg_, mass_, end);
  a_.energy_end_J = p.total();
  a_.kinetic_end_J = p.kinetic;
  a_.gravity_end_J = p.gravity;
  a_.spring_pe_end_J = p.spring;
  a_.contact_pe_end_J = p.contact;
  const bool stance = inStance(end);
  if (!stance) {
    const double ke = legInternalKineticEnergy(end);
    a_.leg_ke_peak_flight_J = std::max(a_.leg_ke_peak_flight_J, ke);
    if (last_stance_) a_.leg_ke_takeoff_J = ke;  // the last take-off of the episode
    last_flight_ke_ = ke;
  } else if (!last_stance_ && !seen_touchdown_) {
    a_.leg_ke_touchdown_J = last_flight_ke_;  // the first touchdown of the episode
    seen_touchdown_ = true;
  }
  last_stance_ = stance;
}

}  // namespace detail
}  // namespace pronk::sim
