// The planner's solver worker: one forked process that runs Ipopt (3.11 + MUMPS is not
// thread-safe) one solve at a time, kept between requests (its primal-dual end points make
// re-plans cheap), killed (SIGKILL) on timeout or shutdown and forked again when needed.
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "pronk/common/plan.hpp"
#include "pronk/planner/config.hpp"

namespace pronk::planner::node {

struct ChildOutcome {
  bool ok = false;
  std::string status;  // converged | <solver status> | timeout | crashed | shutdown
  std::string message;
  std::string start;  // cold | primal | primal-dual (how the worker started the solve)
  Plan plan;
};

/// Parent side of the worker.
class SolverWorker {
 public:
  explicit SolverWorker(std::size_t max_states) : max_states_(max_states) {}
  ~SolverWorker() { stop(); }
  SolverWorker(const SolverWorker&) = delete;
  SolverWorker& operator=(const SolverWorker&) = delete;

  /// Solves cfg (cache id `id`), warm-started from `warm_id`'s solver state or `warm_plan`.
  /// Gives up (status timeout / shutdown) after timeout_s or once shutdown is requested.
  ChildOutcome solve(const PlannerConfig& cfg, std::uint64_t id, std::uint64_t warm_id,
                     const Plan* warm_plan, double timeout_s);
  /// Kills the worker (if any); `wstatus` receives its wait status.
  void stop(int* wstatus = nullptr);

 private:
  bool start(ChildOutcome& out);

  std::size_t max_states_;
  pid_t pid_ = -1;
  int to_ = -1, from_ = -1;
};

}  // namespace pronk::planner::node
