#include "pronk/planner/config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <optional>
#include <string>
#include <utility>

#include "pronk/common/archive_yaml.hpp"

namespace pronk::planner {
namespace {
constexpr double kDeg = M_PI / 180.0;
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
  if (sweep.seed_every.size() != sweep.workers.size()) {
    throw ConfigError("sweep.workers: must have as many entries as sweep.seed_every");
  }
  for (const auto& [key, size] :
       {std::pair<const char*, std::size_t>{"up_to_deg", sweep.up_to_deg.size()},
        {"down_to_deg", sweep.down_to_deg.size()},
        {"seed_group", sweep.seed_group.size()}}) {
    if (size != sweep.seeds_deg.size()) {
      throw ConfigError(std::string("sweep.") + key +
                        ": must have as many entries as sweep.seeds_deg");
    }
  }
  for (std::size_t i = 0; i < sweep.seeds_deg.size(); ++i) {
    if (sweep.up_to_deg[i] < sweep.seeds_deg[i]) {
      throw ConfigError("sweep.up_to_deg[" + std::to_string(i) + "]: must be >= sweep.seeds_deg[" +
                        std::to_string(i) + "]");
    }
    if (sweep.down_to_deg[i] > sweep.seeds_deg[i]) {
      throw ConfigError("sweep.down_to_deg[" + std::to_string(i) +
                        "]: must be <= sweep.seeds_deg[" + std::to_string(i) + "]");
    }
  }
  if (solver.h_init_s < bounds.h_s.lo || solver.h_init_s > bounds.h_s.hi) {
    throw ConfigError("solver.h_init_s: must lie inside bounds.h_s");
  }
}

PlannerConfig loadPlannerConfig(const std::string& filename,
                                const std::vector<std::string>& overrides) {
  PlannerConfig c;
  cfg::readYaml(cfg::loadYamlFile(filename), c);
  cfg::applyOverrides(c, overrides);
  c.validate();
  return c;
}

PlannerConfig parsePlannerConfig(const std::string& yaml_text, const std::string& origin) {
  PlannerConfig c;
  cfg::readYaml(cfg::parseYamlText(yaml_text, origin), c);
  c.validate();
  return c;
}

std::string plannerConfigYaml(const PlannerConfig& c) { return cfg::toYamlText(c); }

}  // namespace pronk::planner
