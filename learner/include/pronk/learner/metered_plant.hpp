// Per-phase accounting of a plant's episodes (bench_learner, summary.json "phases"): how many
// episodes each phase of a learning run asked for, and the wall and CPU time spent in the plant.
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "pronk/learner/plant.hpp"

namespace pronk::learner {

/// CPU time of this process (all threads), s.
double processCpuSeconds();

struct PhaseStats {
  std::string name;
  int calls = 0;        ///< run() + runBatch() calls
  int episodes = 0;     ///< episodes in those calls
  double wall_s = 0.0;  ///< wall time inside the plant
  double cpu_s = 0.0;   ///< CPU time of this process inside the plant (all threads)
  double episodesPerSecond() const { return wall_s > 0.0 ? episodes / wall_s : 0.0; }
};

/// Forwards to `inner` and books every call on the current phase (setPhase). Not thread-safe:
/// one caller at a time, as the learning loops use a plant.
class MeteredEpisodicPlant final : public EpisodicPlant {
 public:
  explicit MeteredEpisodicPlant(EpisodicPlant& inner, const std::string& first_phase = "plant");
  void setPhase(const std::string& name);
  PlantResult run(const EpisodeSpec& spec) override;
  std::vector<PlantResult> runBatch(const std::vector<EpisodeSpec>& specs) override;
  int concurrency() const override { return inner_.concurrency(); }
  /// Phases in the order they were first used.
  const std::vector<PhaseStats>& phases() const { return phases_; }
  const PhaseStats* phase(const std::string& name) const;
  PhaseStats total() const;

 private:
  PhaseStats& current();
  EpisodicPlant& inner_;
  std::vector<PhaseStats> phases_;
  std::size_t current_ = 0;
};

/// Text table: one line per phase (episodes, wall, CPU, episodes/s, ms/episode), the plant total,
/// and "learner" = run wall / CPU outside the plant (gain, updates, files) when run_wall_s > 0.
std::string formatPhaseTable(const std::vector<PhaseStats>& phases, double run_wall_s,
                             double run_cpu_s);

}  // namespace pronk::learner
