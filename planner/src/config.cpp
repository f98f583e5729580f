#include "pronk/planner/config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <optional>

#include "pronk/common/config.hpp"

namespace pronk::planner {
namespace {

constexpr double kDeg = M_PI / 180.0;

void readBounds(StrictMap& map, const std::string& key, Bounds& b, Range range = Range::Any()) {
  std::array<double, 2> v{b.lo, b.hi};
  map.optionalArray<2>(key, v, range);
  if (v[0] > v[1]) {
    throw ConfigError(map.keyPath(key) + ": lower bound " + formatNumber(v[0]) +
                      " exceeds upper bound " + formatNumber(v[1]));
  }
  b = {v[0], v[1]};
}

// Workaround for pronk::StrictMap::at() (common/src/config.cpp): it assigns
// each looked-up node to one static YAML::Node, and yaml-cpp's Node
// assignment rebinds the node referenced *before* the assignment, so the
// node of the previous lookup (e.g. the mapping returned by child()) is
// overwritten by the next lookup. We let child() consume and validate the key
// and read a deep copy (YAML::Clone) taken before any further lookup.
StrictMap childMap(StrictMap& parent, YAML::Node parent_node, const std::string& key) {
  parent.child(key);  // consumes the key, checks it is a mapping
  return StrictMap(YAML::Clone(parent_node[key]), parent.keyPath(key));
}

std::optional<StrictMap> optionalChildMap(StrictMap& parent, YAML::Node parent_node,
                                          const std::string& key) {
  if (!parent.has(key)) return std::nullopt;
  return childMap(parent, parent_node, key);
}

PlannerConfig parseNode(YAML::Node root) {
  PlannerConfig c;
  StrictMap top(root, "");
  c.case_name = top.requiredString("case");

  StrictMap m = childMap(top, root, "model");
  ModelParams& p = c.model;
  p.m_kg = m.requiredDouble("m_kg", Range::Positive());
  p.J_kgm2 = m.requiredDouble("J_kgm2", Range::Positive());
  p.g_mps2 = m.requiredDouble("g_mps2", Range::Positive());
  p.l_thigh_m = m.requiredDouble("l_thigh_m", {0.01, 2.0});
  p.l_calf_m = m.requiredDouble("l_calf_m", {0.01, 2.0});
  p.l_trunk_m = m.requiredDouble("l_trunk_m", {0.01, 2.0});
  p.l_virt_m = m.requiredDouble("l_virt_m", {0.01, 2.0});
  p.theta_virt_rad =
      m.requiredDouble("theta_virt_deg", {kThetaVirtMinDeg, kThetaVirtMaxDeg}) * kDeg;
  if (!m.has("k_Nm_per_rad")) throw ConfigError(m.keyPath("k_Nm_per_rad") + ": missing");
  m.optionalArray<4>("k_Nm_per_rad", p.k_Nm_per_rad, Range::NonNegative());
  if (!m.has("theta0_deg")) throw ConfigError(m.keyPath("theta0_deg") + ": missing");
  std::array<double, 4> theta0_deg{};
  m.optionalArray<4>("theta0_deg", theta0_deg, {-180.0, 180.0});
  for (int i = 0; i < 4; ++i) p.theta0_rad[i] = theta0_deg[i] * kDeg;
  m.finish();

  if (auto g = optionalChildMap(top, root, "grid")) {
    g->optionalInt("N", c.N, {3, 2000});
    g->optionalInt("n_td", c.n_td, {1, 2000});
    g->optionalInt("n_to", c.n_to, {2, 2000});
    g->finish();
  }
  if (auto b = optionalChildMap(top, root, "bounds")) {
    BoundsConfig& bc = c.bounds;
    readBounds(*b, "h_s", bc.h_s, Range::Positive());
    readBounds(*b, "x_m", bc.x_m);
    readBounds(*b, "z_m", bc.z_m);
    readBounds(*b, "pitch_rad", bc.pitch_rad);
    readBounds(*b, "xd_mps", bc.xd_mps);
    readBounds(*b, "zd_mps", bc.zd_mps);
    readBounds(*b, "pitch_rate_radps", bc.pitch_rate_radps);
    b->optionalArray<4>("tau_max_Nm", bc.tau_max_Nm, Range::NonNegative());
    b->finish();
  }
  if (auto s = optionalChildMap(top, root, "solver")) {
    SolverConfig& sc = c.solver;
    s->optionalDouble("tol", sc.tol, {1e-14, 1e-2});
    s->optionalDouble("constr_viol_tol", sc.constr_viol_tol, {1e-14, 1e-2});
    s->optionalInt("max_iter", sc.max_iter, {1, 100000});
    s->optionalInt("print_level", sc.print_level, {0, 12});
    s->optionalEnum("hessian", sc.hessian, {"exact", "limited-memory"});
    s->optionalEnum("mu_strategy", sc.mu_strategy, {"adaptive", "monotone"});
    s->optionalDouble("h_init_s", sc.h_init_s, Range::Positive());
    s->optionalDouble("feasibility_tol", sc.feasibility_tol, {1e-14, 1.0});
    s->optionalEnum("derivatives", sc.derivatives, {"direct", "lifted"});
    s->finish();
  }
  if (auto w = optionalChildMap(top, root, "sweep")) {
    auto intList = [&](const std::string& key, std::vector<int>& out) {
      std::vector<double> v(out.begin(), out.end());
      w->optionalVector(key, v, {1, 1000});
      if (v.empty()) throw ConfigError("sweep." + key + ": must not be empty");
      out.clear();
      for (double x : v) {
        if (x != std::floor(x)) throw ConfigError("sweep." + key + ": must be integers");
        out.push_back(static_cast<int>(x));
      }
    };
    intList("seed_every", c.sweep.seed_every);
    intList("workers", c.sweep.workers);
    if (c.sweep.seed_every.size() != c.sweep.workers.size()) {
      throw ConfigError("sweep.workers: must have as many entries as sweep.seed_every");
    }
    w->optionalInt("lookahead", c.sweep.lookahead, {0, 100});
    w->finish();
  }
  if (auto l = optionalChildMap(top, root, "losses")) {
    LossModelConfig& lc = c.losses;
    l->optionalDouble("takeoff_spring", lc.takeoff_spring, {0.0, 10.0});
    l->optionalDouble("touchdown_spring", lc.touchdown_spring, {0.0, 10.0});
    l->optionalArray<4>("joint_damping_Nms_per_rad", lc.joint_damping_Nms_per_rad, {0.0, 100.0});
    l->finish();
  }
  if (auto k = optionalChildMap(top, root, "contact")) {
    k->optionalDouble("friction_mu", c.contact.friction_mu, {0.0, 10.0});
    k->finish();
  }
  top.finish();
  c.validate();
  return c;
}

}  // namespace

void PlannerConfig::validate() const {
  if (!(0 < n_td && n_td < n_to && n_to < N)) {
    throw ConfigError("grid: need 0 < n_td < n_to < N, got n_td=" + std::to_string(n_td) +
                      " n_to=" + std::to_string(n_to) + " N=" + std::to_string(N));
  }
  const double reach = model.l_thigh_m + model.l_calf_m;
  if (model.l_virt_m >= reach) {
    throw ConfigError("model.l_virt_m: must be shorter than l_thigh_m + l_calf_m = " +
                      formatNumber(reach));
  }
  if (!std::isfinite(model.theta_virt_rad) || model.theta_virt_rad < kThetaVirtMinDeg * kDeg ||
      model.theta_virt_rad > kThetaVirtMaxDeg * kDeg) {
    throw ConfigError("model.theta_virt_deg: must be in [" + formatNumber(kThetaVirtMinDeg) + ", " +
                      formatNumber(kThetaVirtMaxDeg) + "]");
  }
  for (int i = 0; i < 4; ++i) {
    if (!(model.k_Nm_per_rad[i] >= 0.0)) {
      throw ConfigError("model.k_Nm_per_rad[" + std::to_string(i) + "]: must be >= 0");
    }
  }
  if (solver.h_init_s < bounds.h_s.lo || solver.h_init_s > bounds.h_s.hi) {
    throw ConfigError("solver.h_init_s: must lie inside bounds.h_s");
  }
}

PlannerConfig loadPlannerConfig(const std::string& filename) {
  return parseNode(StrictMap::LoadFile(filename));
}

PlannerConfig parsePlannerConfig(const std::string& yaml_text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin + ": " + e.what());
  }
  return parseNode(root);
}

}  // namespace pronk::planner
