// The theta_virt sweep's search for the lowest-CoT plan at every angle (docs/planner.md,
// "Sweep"): cold seeds dealt over workers, continuation from every plan that became the best
// at its angle (and, with lookahead, a few steps on from results that did not), lowest CoT
// per angle over the workers. Ipopt 3.11 + MUMPS is not thread-safe, so the workers run in
// forked processes.
#pragma once

#include <string>
#include <vector>

#include "pronk/planner/config.hpp"
#include "pronk/planner/planner.hpp"

namespace pronk::planner {

struct SweepOptions {
  // Search k: cold seeds at every seed_every[k]-th angle and the last, dealt alternately over
  // workers[k] workers (SweepConfig); each worker searches on its own.
  std::vector<int> seed_every{2};
  std::vector<int> workers{2};
  // Non-empty: instead of the two lists above, these groups of chains (SweepConfig search
  // "chains"), group k in process k mod processes: per chain a cold solve at `seed`, then
  // steps up to `up_to` and down to `down_to` (angle indices), each from the chain's last plan.
  struct Chain {
    int seed = 0, up_to = 0, down_to = 0;
    bool operator==(const Chain& o) const {
      return seed == o.seed && up_to == o.up_to && down_to == o.down_to;
    }
  };
  std::vector<std::vector<Chain>> chains;
  bool fork = true;  // run the workers in forked processes at once (else one after the other)
  // Forked processes: the cold seeds (each angle once) are dealt over them, then the seed
  // groups (a process's groups share its solves, SolveCache in sweep.cpp).
  int processes = 2;
  // Each distinct solve once per process (the same plans, fewer iterations); false: every
  // group solves on its own (the search before the cache, for the test that they agree).
  bool share_solves = true;
  int lookahead = 0;  // steps a chain goes on from a result that did not become the best
  // Iteration cap of one continuation step, which then has no fallback (0: the 250-iteration
  // warm start of solvePlan(config, previous) with its primal and cold fallbacks).
  int step_max_iter = 0;
  bool progress =
      false;  // print "sweep [k/n ...] theta_deg=... status" when an angle is first solved
  // Non-empty: append one line per solve actually run (path key, angle, status, CoT, speed,
  // iterations) to this file, from every process; to study strategies offline.
  std::string trace;
};

/// Where the search's iterations went.
struct SweepCounts {
  int cold_solves = 0, cold_iterations = 0;
  int kept_steps = 0, kept_iterations = 0;        // continuation steps that became the best
  int dropped_steps = 0, dropped_iterations = 0;  // converged higher or failed
  int failed_steps = 0;
  int shared_solves = 0;      // solves another seed group of the same process had already run
  double worker_cpu_s = 0.0;  // CPU of the cold and the group phase, all processes
  // Per phase the largest process's CPU, summed: the wall time on idle cores, one per process.
  double critical_cpu_s = 0.0;
  int iterations() const { return cold_iterations + kept_iterations + dropped_iterations; }
};

struct SweepPoint {
  SolveResult best;     // lowest-CoT converged plan, else the last failure
  int iterations = 0;   // over every solve of this angle
  double wall_s = 0.0;  // idem
  // How `best` was reached: "c<i>" = cold at angle index i, then ">j" per continuation step.
  std::string path;
};

struct SweepOutcome {
  std::vector<SweepPoint> points;  // one per theta
  SweepCounts counts;
};

/// The search of a config's `sweep` section on the grid theta_rad (ascending): seed lists,
/// lookahead; "chains" with each angle at the nearest grid angle.
SweepOptions sweepOptions(const SweepConfig& sweep, const std::vector<double>& theta_rad);

/// Lowest-CoT plan per angle of `theta_rad` (ascending). Deterministic: the same inputs give
/// the same plans with or without `fork` (bench_planner runs the workers in process).
SweepOutcome searchSweep(const PlannerConfig& base, const std::vector<double>& theta_rad,
                         const SweepOptions& options);

}  // namespace pronk::planner
