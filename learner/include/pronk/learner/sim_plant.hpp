// Adapters from the learner's plant interfaces to pronk::sim::Simulator.
// Built only when the sim component is part of the build (target pronk::learner_sim).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "pronk/learner/plant.hpp"
#include "pronk/sim/episode.hpp"

namespace pronk::learner {

/// One Simulator, reset before every episode. Gains are the config's kp/kd defaults.
class SimEpisodicPlant final : public EpisodicPlant {
 public:
  explicit SimEpisodicPlant(const sim::SimConfig& config);
  PlantResult run(const EpisodeSpec& spec) override;
  sim::Simulator& simulator() { return *sim_; }
  /// Sim work counters summed over all episodes run so far.
  long rhsEvals() const { return rhs_evals_; }

 private:
  std::unique_ptr<sim::Simulator> sim_;
  long rhs_evals_ = 0;
};

/// `workers` independent Simulators, one thread each, for batched episodes
/// (H identification). workers <= 0 = std::thread::hardware_concurrency().
std::unique_ptr<EpisodicPlant> makeSimEpisodicPlant(const sim::SimConfig& config, int workers);

/// Continuous (no-reset) plant on the Simulator's continue_from mechanism.
///
/// Stride definition (docs/learner.md): a stride starts at the previous
/// stride's end state. It is simulated in segments on the profile's nominal
/// grid: segment A runs to min_end_s (the plan take-off time); then, while the
/// trunk is airborne-rising (zd > 0), segments of ceil(zd / g) (rounded up to
/// the grid) predict the ballistic apex. The stride ends at the first segment
/// end with zd <= apex_tolerance_mps after min_end_s, or at max_end_s.
/// Outputs requested after the stride end are reported as the end state.
class SimContinuousPlant final : public ContinuousPlant {
 public:
  explicit SimContinuousPlant(const sim::SimConfig& config);
  void resetStanding() override;
  void resetTo(const SagittalState& x0) override;
  StrideResult runStride(const StrideSpec& spec) override;
  /// Continues from a sim full state (37 values, EpisodeResult::final_full_state layout).
  bool resetToFullState(const std::vector<double>& full_state) override;
  std::vector<double> fullState() const override { return full_; }
  sim::Simulator& simulator() { return *sim_; }
  double time() const { return t_; }

  /// Standing height used by resetStanding (trunk origin, before settling).
  double standing_drop_height_m = 0.32;
  double settle_time_s = 1.0;
  double apex_tolerance_mps = 0.03;

 private:
  std::unique_ptr<sim::Simulator> sim_;
  SagittalState x0_{};
  std::vector<double> full_;  // empty -> start from x0_
  double t_ = 0.0;
};

}  // namespace pronk::learner
