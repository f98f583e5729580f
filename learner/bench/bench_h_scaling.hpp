// bench_learner --h-repeat: the H identification batch alone, repeated, over DDS and in process,
// with the same worker processes kept alive (docs/learner.md "Speed").
#pragma once

#include <string>
#include <vector>

#include "pronk/learner/filc.hpp"
#include "pronk/sim/episode.hpp"

namespace pronk::learner::bench {

struct HScalingOptions {
  std::vector<int> workers{1, 2, 4};  // DDS worker counts and in-process thread counts
  int repeat = 30;                    // timed rounds (after one warm-up round)
  std::vector<int> in_flight{2};      // pronk-learner --in-flight depths
  std::string bin;                    // directory of pronk-sim-node
  std::string out_dir;                // worker logs
  std::string worker_sim_config;      // the workers' --config (outputs.point set)
};

/// Starts max(workers) `pronk-sim-node episode` processes once, then per round (the order of
/// the counts rotates from round to round) runs identifyLiftedModel on a DdsEpisodicPlant over
/// the first n workers and on the in-process plant with n threads, for every n. Prints the walls'
/// median and quartiles, the per-round speed-ups against n = the first count, where the
/// 2-or-more-worker batch's time goes, and whether H is identical for every n. Returns false
/// when a worker did not come up or H differed between worker counts.
bool runHScaling(const FilcProblem& problem, const sim::SimConfig& sim_cfg,
                 const HScalingOptions& opt);

}  // namespace pronk::learner::bench
