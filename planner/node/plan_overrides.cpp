#include "plan_overrides.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <stdexcept>

namespace pronk::planner::node {
namespace {
constexpr double kDeg = M_PI / 180.0;
}  // namespace

std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

namespace {
std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}
}  // namespace

const std::vector<LeafKey>& schema() {
  static const std::vector<LeafKey> keys = {
      {"model", "m_kg", 0, false},
      {"model", "J_kgm2", 0, false},
      {"model", "g_mps2", 0, false},
      {"model", "l_thigh_m", 0, false},
      {"model", "l_calf_m", 0, false},
      {"model", "l_trunk_m", 0, false},
      {"model", "l_virt_m", 0, false},
      {"model", "theta_virt_deg", 0, false},
      {"model", "k_Nm_per_rad", 4, false},
      {"model", "theta0_deg", 4, false},
      {"grid", "N", 0, true},
      {"grid", "n_td", 0, true},
      {"grid", "n_to", 0, true},
      {"bounds", "h_s", 2, false},
      {"bounds", "x_m", 2, false},
      {"bounds", "z_m", 2, false},
      {"bounds", "pitch_rad", 2, false},
      {"bounds", "xd_mps", 2, false},
      {"bounds", "zd_mps", 2, false},
      {"bounds", "pitch_rate_radps", 2, false},
      {"bounds", "tau_max_Nm", 4, false},
      {"solver", "tol", 0, false},
      {"solver", "constr_viol_tol", 0, false},
      {"solver", "max_iter", 0, true},
      {"solver", "h_init_s", 0, false},
      {"solver", "feasibility_tol", 0, false},
  };
  return keys;
}

/// Throws std::invalid_argument naming the key when it is not an override key.
ResolvedKey resolveKey(const std::string& name) {
  std::string s = name;
  int index = -1;
  const auto lb = s.find('[');
  if (lb != std::string::npos) {
    if (s.back() != ']' || lb + 2 > s.size() - 1) {
      throw std::invalid_argument("override '" + name + "': malformed index");
    }
    const std::string idx = s.substr(lb + 1, s.size() - lb - 2);
    if (idx.empty() || !std::all_of(idx.begin(), idx.end(), ::isdigit) || idx.size() > 3) {
      throw std::invalid_argument("override '" + name + "': malformed index");
    }
    index = std::stoi(idx);
    s = s.substr(0, lb);
  }
  std::string section;
  const auto dot = s.find('.');
  if (dot != std::string::npos) {
    section = lower(s.substr(0, dot));
    s = s.substr(dot + 1);
  }
  const LeafKey* found = nullptr;
  for (const LeafKey& k : schema()) {
    if (lower(k.key) == lower(s) && (section.empty() || section == k.section)) {
      if (found)
        throw std::invalid_argument("override '" + name + "': ambiguous, give the section");
      found = &k;
    }
  }
  if (!found) throw std::invalid_argument("override '" + name + "': unknown override key");
  if (found->size == 0 && index >= 0) {
    throw std::invalid_argument("override '" + name + "': " + found->key + " is not a list");
  }
  if (found->size > 0 && (index < 0 || index >= found->size)) {
    throw std::invalid_argument("override '" + name + "': index must be in [0, " +
                                std::to_string(found->size - 1) + "]");
  }
  return {found, index};
}

YAML::Node toYaml(const PlannerConfig& c) {
  YAML::Node root;
  root["case"] = c.case_name;
  YAML::Node m = root["model"];
  m["m_kg"] = fmt(c.model.m_kg);
  m["J_kgm2"] = fmt(c.model.J_kgm2);
  m["g_mps2"] = fmt(c.model.g_mps2);
  m["l_thigh_m"] = fmt(c.model.l_thigh_m);
  m["l_calf_m"] = fmt(c.model.l_calf_m);
  m["l_trunk_m"] = fmt(c.model.l_trunk_m);
  m["l_virt_m"] = fmt(c.model.l_virt_m);
  m["theta_virt_deg"] = fmt(c.model.theta_virt_rad / kDeg);
  for (int i = 0; i < 4; ++i) {
    m["k_Nm_per_rad"].push_back(fmt(c.model.k_Nm_per_rad[i]));
    m["theta0_deg"].push_back(fmt(c.model.theta0_rad[i] / kDeg));
  }
  YAML::Node g = root["grid"];
  g["N"] = c.N;
  g["n_td"] = c.n_td;
  g["n_to"] = c.n_to;
  YAML::Node b = root["bounds"];
  auto pair = [&](const char* key, const Bounds& v) {
    b[key].push_back(fmt(v.lo));
    b[key].push_back(fmt(v.hi));
  };
  pair("h_s", c.bounds.h_s);
  pair("x_m", c.bounds.x_m);
  pair("z_m", c.bounds.z_m);
  pair("pitch_rad", c.bounds.pitch_rad);
  pair("xd_mps", c.bounds.xd_mps);
  pair("zd_mps", c.bounds.zd_mps);
  pair("pitch_rate_radps", c.bounds.pitch_rate_radps);
  for (int i = 0; i < 4; ++i) b["tau_max_Nm"].push_back(fmt(c.bounds.tau_max_Nm[i]));
  YAML::Node s = root["solver"];
  s["tol"] = fmt(c.solver.tol);
  s["constr_viol_tol"] = fmt(c.solver.constr_viol_tol);
  s["max_iter"] = c.solver.max_iter;
  s["print_level"] = c.solver.print_level;
  s["hessian"] = c.solver.hessian;
  s["mu_strategy"] = c.solver.mu_strategy;
  s["h_init_s"] = fmt(c.solver.h_init_s);
  s["feasibility_tol"] = fmt(c.solver.feasibility_tol);
  return root;
}

}  // namespace pronk::planner::node
