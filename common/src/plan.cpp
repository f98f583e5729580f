#include "pronk/common/plan.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace pronk {
namespace {

using nlohmann::json;

void requireFinite(double v, const std::string& field) {
  if (!std::isfinite(v)) throw std::invalid_argument("plan." + field + ": not finite");
}

template <std::size_t N>
json toJson(const std::array<double, N>& a) {
  return json(std::vector<double>(a.begin(), a.end()));
}

template <std::size_t N>
std::array<double, N> arrayFrom(const json& j, const std::string& field) {
  if (!j.is_array() || j.size() != N) {
    throw std::invalid_argument("plan." + field + ": expected " + std::to_string(N) + " numbers");
  }
  std::array<double, N> a{};
  for (std::size_t i = 0; i < N; ++i) a[i] = j[i].get<double>();
  return a;
}

const json& field(const json& j, const std::string& key, const std::string& ctx) {
  auto it = j.find(key);
  if (it == j.end()) throw std::invalid_argument("plan." + ctx + key + ": missing");
  return *it;
}

}  // namespace

void Plan::validate() const {
  if (format != "pronk.plan/1") throw std::invalid_argument("plan.format: expected pronk.plan/1");
  if (N <= 0 || n_td <= 0 || n_to <= n_td || n_to >= N) {
    throw std::invalid_argument("plan.n_td/n_to: need 0 < n_td < n_to < N");
  }
  const auto n1 = static_cast<std::size_t>(N + 1);
  if (t.size() != n1) throw std::invalid_argument("plan.t: expected N+1 entries");
  if (x.size() != n1) throw std::invalid_argument("plan.x: expected N+1 rows");
  if (u.size() != static_cast<std::size_t>(N))
    throw std::invalid_argument("plan.u: expected N rows");
  if (!joint_angles.empty() && joint_angles.size() != n1) {
    throw std::invalid_argument("plan.joint_angles: expected N+1 rows");
  }
  requireFinite(h, "h");
  for (double v : t) requireFinite(v, "t");
  for (const auto& r : x)
    for (double v : r) requireFinite(v, "x");
  for (const auto& r : u)
    for (double v : r) requireFinite(v, "u");
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (!(t[i] > t[i - 1])) throw std::invalid_argument("plan.t: must increase strictly");
  }
}

std::string planToJson(const Plan& p, int indent) {
  json j;
  j["format"] = p.format;
  j["case"] = p.case_name;
  json par;
  par["m"] = p.params.m_kg;
  par["J"] = p.params.J_kgm2;
  par["g"] = p.params.g_mps2;
  par["l_thigh"] = p.params.l_thigh_m;
  par["l_calf"] = p.params.l_calf_m;
  par["l_trunk"] = p.params.l_trunk_m;
  par["l_virt"] = p.params.l_virt_m;
  par["theta_virt"] = p.params.theta_virt_rad;
  par["k"] = toJson(p.params.k_Nm_per_rad);
  par["theta0"] = toJson(p.params.theta0_rad);
  par["joint_order"] =
      std::vector<std::string>(sagittalInputNames().begin(), sagittalInputNames().end());
  par["units"] = {{"m", "kg"},      {"J", "kg m^2"},   {"g", "m/s^2"},
                  {"lengths", "m"}, {"angles", "rad"}, {"k", "N m/rad"}};
  j["params"] = par;
  j["N"] = p.N;
  j["n_td"] = p.n_td;
  j["n_to"] = p.n_to;
  j["h"] = p.h;
  j["t"] = p.t;
  json xs = json::array();
  for (const auto& r : p.x) xs.push_back(toJson(r));
  j["x"] = xs;
  json us = json::array();
  for (const auto& r : p.u) us.push_back(toJson(r));
  j["u"] = us;
  json ja = json::array();
  for (const auto& r : p.joint_angles) ja.push_back(r ? toJson(*r) : json(nullptr));
  j["joint_angles"] = ja;
  j["foot_x"] = {{"hind", p.foot_x_hind_m}, {"front", p.foot_x_front_m}};
  j["cot"] = p.cot;
  j["energy_J"] = p.energy_J;
  j["distance_m"] = p.distance_m;
  j["avg_speed_mps"] = p.avg_speed_mps;
  j["solver"] = {{"status", p.solver.status},
                 {"iterations", p.solver.iterations},
                 {"wall_s", p.solver.wall_s},
                 {"constraint_violation", p.solver.constraint_violation}};
  return j.dump(indent);
}

Plan planFromJson(const std::string& text) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw std::invalid_argument(std::string("plan: invalid JSON: ") + e.what());
  }
  Plan p;
  try {
    p.format = field(j, "format", "").get<std::string>();
    p.case_name = field(j, "case", "").get<std::string>();
    const json& par = field(j, "params", "");
    p.params.m_kg = field(par, "m", "params.").get<double>();
    p.params.J_kgm2 = field(par, "J", "params.").get<double>();
    p.params.g_mps2 = field(par, "g", "params.").get<double>();
    p.params.l_thigh_m = field(par, "l_thigh", "params.").get<double>();
    p.params.l_calf_m = field(par, "l_calf", "params.").get<double>();
    p.params.l_trunk_m = field(par, "l_trunk", "params.").get<double>();
    p.params.l_virt_m = field(par, "l_virt", "params.").get<double>();
    p.params.theta_virt_rad = field(par, "theta_virt", "params.").get<double>();
    p.params.k_Nm_per_rad = arrayFrom<4>(field(par, "k", "params."), "params.k");
    p.params.theta0_rad = arrayFrom<4>(field(par, "theta0", "params."), "params.theta0");
    p.N = field(j, "N", "").get<int>();
    p.n_td = field(j, "n_td", "").get<int>();
    p.n_to = field(j, "n_to", "").get<int>();
    p.h = field(j, "h", "").get<double>();
    p.t = field(j, "t", "").get<std::vector<double>>();
    for (const auto& r : field(j, "x", "")) p.x.push_back(arrayFrom<6>(r, "x"));
    for (const auto& r : field(j, "u", "")) p.u.push_back(arrayFrom<4>(r, "u"));
    if (j.contains("joint_angles")) {
      for (const auto& r : j["joint_angles"]) {
        if (r.is_null()) {
          p.joint_angles.emplace_back(std::nullopt);
        } else {
          p.joint_angles.emplace_back(arrayFrom<4>(r, "joint_angles"));
        }
      }
    }
    const json& fx = field(j, "foot_x", "");
    p.foot_x_hind_m = field(fx, "hind", "foot_x.").get<double>();
    p.foot_x_front_m = field(fx, "front", "foot_x.").get<double>();
    p.cot = field(j, "cot", "").get<double>();
    p.energy_J = field(j, "energy_J", "").get<double>();
    p.distance_m = field(j, "distance_m", "").get<double>();
    p.avg_speed_mps = field(j, "avg_speed_mps", "").get<double>();
    const json& s = field(j, "solver", "");
    p.solver.status = field(s, "status", "solver.").get<std::string>();
    p.solver.iterations = field(s, "iterations", "solver.").get<int>();
    p.solver.wall_s = field(s, "wall_s", "solver.").get<double>();
    p.solver.constraint_violation = field(s, "constraint_violation", "solver.").get<double>();
  } catch (const json::exception& e) {
    throw std::invalid_argument(std::string("plan: wrong field type: ") + e.what());
  }
  p.validate();
  return p;
}

Plan readPlanFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("plan: cannot open " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return planFromJson(ss.str());
}

void writePlanFile(const Plan& plan, const std::string& path) {
  plan.validate();
  // Write to a temporary and rename, so a crash never leaves a half plan behind.
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw std::runtime_error("plan: cannot write " + tmp);
    out << planToJson(plan) << "\n";
    if (!out) throw std::runtime_error("plan: write failed for " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    throw std::runtime_error("plan: cannot rename " + tmp + " to " + path);
  }
}

}  // namespace pronk
