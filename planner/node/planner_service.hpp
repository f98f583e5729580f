// The planner node's service: pronk_msgs/srv/PlanRequest -> validated config (case file +
// overrides + theta_virt) -> cache lookup, else a solve in the worker process warm-started from
// the cached plan of the same case with the nearest theta_virt; converged plans are cached by
// (case, overrides, theta_virt) and latched on the reference topic.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "pronk/common/archive.hpp"
#include "pronk/common/data_dir.hpp"
#include "pronk/common/plan.hpp"
#include "pronk/msgs/all.hpp"
#include "pronk/planner/config.hpp"
#include "pronk/services/runtime.hpp"
#include "solver_worker.hpp"

namespace pronk::planner::node {

using Request = pronk_msgs::srv::PlanRequest_Request;
using Response = pronk_msgs::srv::PlanRequest_Response;

/// Allowed range of solve_timeout_s / --timeout-s [s].
inline constexpr double kSolveTimeoutMinS = 0.1;
inline constexpr double kSolveTimeoutMaxS = 3600.0;

/// The node's parameters (ROS-style file, node name "planner"; command-line flags override).
struct NodeParams {
  std::string config_dir = pronk::dataPath("planner/config");
  std::string default_case = "elastic";
  double solve_timeout_s = 120.0;
  int max_cache_entries = 64;
  std::string preload;  // comma-separated case names
  std::string service = "/pronk/plan";
  std::string reference_topic = "/pronk/reference";

  template <class A>
  void serialize(A& a) {
    a.field("config_dir", config_dir);
    a.field("default_case", default_case);
    a.field("solve_timeout_s", solve_timeout_s, cfg::in(kSolveTimeoutMinS, kSolveTimeoutMaxS));
    a.field("max_cache_entries", max_cache_entries, cfg::in(1, 100000));
    a.field("preload", preload);
    a.field("service", service);
    a.field("reference_topic", reference_topic);
  }
};

/// Reads `file`'s planner.ros__parameters strictly into `p` (throws pronk::ConfigError).
void loadParams(const std::string& file, NodeParams& p);
/// "a,b,,c" -> {a, b, c}.
std::vector<std::string> splitList(const std::string& s);
/// [A-Za-z0-9_-]{1,64}.
bool validCaseName(const std::string& name);

struct CacheEntry {
  std::string case_name;
  std::string overrides;  // canonical "key=value;..." (sorted, last value of a key wins)
  double theta_rad = 0.0;
  Plan plan;
  std::uint64_t last_used = 0;
  std::uint64_t id = 0;  // key of the worker's solver state
};

class PlannerService {
 public:
  PlannerService(const NodeParams& p, services::Node& node);

  /// Handles one request (serialised by a mutex; also used for --preload from main).
  void handle(const Request& req, Response& res);
  /// Waits for an in-flight solve (which aborts promptly once shutdown is requested), then
  /// stops the solver worker.
  void drain();

 private:
  /// Request -> validated config; throws with a message naming the offending field.
  PlannerConfig buildConfig(const Request& req, std::string& canonical_overrides) const;
  void reply(const Plan& plan, Response& res, const std::string& message);
  void insert(CacheEntry e);
  static std::string describe(const std::string& c, const std::string& ov, double theta);

  NodeParams params_;
  services::Node& node_;
  std::shared_ptr<services::Publisher<pronk_msgs::msg::Plan>> reference_pub_;
  std::mutex mu_;
  SolverWorker worker_;
  std::vector<CacheEntry> cache_;
  std::uint64_t clock_ = 0;
  std::uint64_t next_id_ = 0;
};

}  // namespace pronk::planner::node
