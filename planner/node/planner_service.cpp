#include "planner_service.hpp"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

#include "plan_overrides.hpp"
#include "pronk/common/archive_yaml.hpp"
#include "pronk/planner/planner.hpp"
#include "pronk/services/convert.hpp"
#include "pronk/services/ros_args.hpp"

namespace pronk::planner::node {
namespace {
constexpr double kDeg = M_PI / 180.0;
}  // namespace

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

bool validCaseName(const std::string& name) {
  if (name.empty() || name.size() > 64) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
}

void loadParams(const std::string& file, NodeParams& p) {
  cfg::readYaml(services::loadNodeParameters(file, "planner"), p, "planner.ros__parameters");
}

PlannerService::PlannerService(const NodeParams& p, services::Node& node)
    : params_(p),
      node_(node),
      reference_pub_(
          node.createPublisher<pronk_msgs::msg::Plan>(p.reference_topic, services::Qos::Latched())),
      worker_(static_cast<std::size_t>(p.max_cache_entries)) {}

void PlannerService::handle(const Request& req, Response& res) {
  std::lock_guard<std::mutex> lock(mu_);
  const auto t0 = std::chrono::steady_clock::now();
  res.ok(false);
  if (services::shutdownRequested()) {
    res.status("shutdown");
    res.message("planner is shutting down");
    return;
  }
  PlannerConfig cfg;
  std::string overrides;
  try {
    cfg = buildConfig(req, overrides);
  } catch (const std::exception& e) {
    res.status("invalid_request");
    res.message(e.what());
    node_.logger().warn(std::string("rejected /pronk/plan request: ") + e.what());
    return;
  }
  const double theta = cfg.model.theta_virt_rad;
  // Cache lookup (exact key).
  for (CacheEntry& e : cache_) {
    if (e.case_name == cfg.case_name && e.overrides == overrides && e.theta_rad == theta) {
      e.last_used = ++clock_;
      reply(e.plan, res,
            "served from cache (solved earlier in " + fmt(e.plan.solver.wall_s) + " s)");
      node_.logger().info("plan " + describe(cfg.case_name, overrides, theta) + ": cache hit");
      return;
    }
  }
  // Warm start: nearest theta in the same case; same overrides preferred.
  const CacheEntry* warm = nullptr;
  for (const CacheEntry& e : cache_) {
    if (e.case_name != cfg.case_name || e.plan.N != cfg.N || e.plan.n_td != cfg.n_td ||
        e.plan.n_to != cfg.n_to) {
      continue;
    }
    if (!warm) {
      warm = &e;
      continue;
    }
    const bool same = e.overrides == overrides, wsame = warm->overrides == overrides;
    if ((same && !wsame) ||
        (same == wsame && std::abs(e.theta_rad - theta) < std::abs(warm->theta_rad - theta))) {
      warm = &e;
    }
  }
  const std::string start =
      warm ? "warm start from theta_virt " + fmt(warm->theta_rad / kDeg) + " deg" : "cold start";
  node_.logger().info("solving " + describe(cfg.case_name, overrides, theta) + " (" + start + ")");
  const std::uint64_t id = ++next_id_;
  ChildOutcome r = worker_.solve(cfg, id, warm ? warm->id : 0, warm ? &warm->plan : nullptr,
                                 params_.solve_timeout_s);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!r.ok) {
    res.status(r.status);
    res.message(r.message + " (" + start + ", " + fmt(wall) + " s)");
    node_.logger().warn("plan " + describe(cfg.case_name, overrides, theta) +
                        " failed: " + r.status + ": " + r.message);
    return;
  }
  CacheEntry entry{cfg.case_name, overrides, theta, std::move(r.plan), ++clock_, id};
  insert(std::move(entry));
  const Plan& plan = cache_.back().plan;
  reply(plan, res,
        "solved (" + start + (warm ? " [" + r.start + "]" : "") + ", " +
            std::to_string(plan.solver.iterations) + " iterations, " + fmt(wall) + " s)");
  node_.logger().info("plan " + describe(cfg.case_name, overrides, theta) + ": cot " +
                      fmt(plan.cot) + ", " + std::to_string(plan.solver.iterations) +
                      " iterations, " + fmt(wall) + " s");
}

void PlannerService::drain() {
  std::lock_guard<std::mutex> lock(mu_);
  worker_.stop();
}

PlannerConfig PlannerService::buildConfig(const Request& req,
                                          std::string& canonical_overrides) const {
  const std::string case_name = req.case_name().empty() ? params_.default_case : req.case_name();
  if (!validCaseName(case_name)) {
    throw std::invalid_argument("case_name: unknown case '" + case_name + "'");
  }
  const std::string file = params_.config_dir + "/" + case_name + ".yaml";
  if (::access(file.c_str(), R_OK) != 0) {
    throw std::invalid_argument("case_name: unknown case '" + case_name + "' (no " + file + ")");
  }
  if (req.override_names().size() != req.override_values().size()) {
    throw std::invalid_argument(
        "override_values: length " + std::to_string(req.override_values().size()) +
        " differs from override_names length " + std::to_string(req.override_names().size()));
  }
  if (req.set_theta_virt()) {
    const double th = req.theta_virt_rad();
    if (!std::isfinite(th)) throw std::invalid_argument("theta_virt_rad: non-finite value");
    if (th < kThetaVirtMinDeg * kDeg || th > kThetaVirtMaxDeg * kDeg) {
      throw std::invalid_argument("theta_virt_rad: must be in [" + fmt(kThetaVirtMinDeg * kDeg) +
                                  ", " + fmt(kThetaVirtMaxDeg * kDeg) + "] rad (" +
                                  fmt(kThetaVirtMinDeg) + " to " + fmt(kThetaVirtMaxDeg) +
                                  " deg), got " + fmt(th));
    }
  }
  std::map<std::string, std::pair<ResolvedKey, double>> ov;
  for (std::size_t i = 0; i < req.override_names().size(); ++i) {
    const ResolvedKey k = resolveKey(req.override_names()[i]);
    const double v = req.override_values()[i];
    if (!std::isfinite(v)) {
      throw std::invalid_argument("override '" + k.canonical() + "': non-finite value");
    }
    if (k.leaf->integer && v != std::floor(v)) {
      throw std::invalid_argument("override '" + k.canonical() + "': must be an integer");
    }
    ov[k.canonical()] = {k, v};
  }
  PlannerConfig base;
  try {
    base = loadPlannerConfig(file);
  } catch (const std::exception& e) {
    throw std::invalid_argument("case_name: case '" + case_name + "' does not load: " + e.what());
  }
  canonical_overrides.clear();
  PlannerConfig c = base;
  if (!ov.empty()) {
    // Overrides go through the config's field list (every range check of the files applies).
    std::vector<std::string> sets;
    for (const auto& [name, kv] : ov) {
      const auto& [k, v] = kv;
      sets.push_back(name + "=" +
                     (k.leaf->integer ? std::to_string(static_cast<long long>(v)) : fmt(v)));
      canonical_overrides += name + "=" + fmt(v) + ";";
    }
    try {
      cfg::applyOverrides(c, sets);
      c.validate();
    } catch (const ConfigError& e) {
      throw ConfigError(case_name + " + overrides: " + std::string(e.what()).substr(14));
    }
  }
  // theta_virt is set numerically (range checked above), never through YAML text.
  if (req.set_theta_virt()) c.model.theta_virt_rad = req.theta_virt_rad();
  return c;
}

void PlannerService::reply(const Plan& plan, Response& res, const std::string& message) {
  res.ok(true);
  res.status(plan.solver.status);
  res.message(message);
  res.plan(services::toMsg(plan));
  res.plan().stamp(services::now());
  reference_pub_->publish(res.plan());
}

void PlannerService::insert(CacheEntry e) {
  if (static_cast<int>(cache_.size()) >= params_.max_cache_entries) {
    auto lru = std::min_element(cache_.begin(), cache_.end(), [](const auto& a, const auto& b) {
      return a.last_used < b.last_used;
    });
    cache_.erase(lru);
  }
  cache_.push_back(std::move(e));
}

std::string PlannerService::describe(const std::string& c, const std::string& ov, double theta) {
  return "'" + c + "'" + (ov.empty() ? "" : " [" + ov + "]") + " theta_virt " + fmt(theta / kDeg) +
         " deg";
}

}  // namespace pronk::planner::node
