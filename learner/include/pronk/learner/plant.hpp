// The learner's view of a plant: something that executes a FeedforwardProfile
// from a sagittal initial state and reports the sagittal outputs at requested
// times. pronk::learner depends only on these interfaces; adapters bind them to
// pronk::sim (sim_plant.hpp) or, in tests, to a linear system.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pronk/common/feedforward.hpp"
#include "pronk/common/plan.hpp"

namespace pronk::learner {

/// Outcome of one episode or stride. `ok == false` means the run ended early
/// (fall, NaN, integrator failure); `status` then holds the reason.
struct PlantResult {
  bool ok = true;
  std::string status = "ok";
  /// Sagittal state at each requested output time, same order as requested.
  std::vector<SagittalState> outputs;
  double energy_J = 0.0;    ///< actuator energy, sum of integral |tau qd| dt
  double cot = 0.0;         ///< energy / (m g distance)
  double distance_m = 0.0;  ///< forward CoM displacement over the run
  double duration_s = 0.0;  ///< simulated time actually run
  SagittalState final_state{};
  /// Optional trajectory samples (only when requested).
  std::vector<double> t_s;
  std::vector<SagittalState> x;
  std::vector<SagittalInput> u_Nm;  ///< sagittal feedforward torques actually applied
  /// Energy audit of the run, (name, value) as pronk::sim::energyAuditTerms (docs/energy.md);
  /// empty when the plant does not provide one.
  std::vector<std::pair<std::string, double>> energy_audit;
};

/// PD reference per joint that holds a leg off the ground at the flight posture `q_rad`
/// ([hind_thigh, hind_calf, front_thigh, front_calf]) against its parallel spring: the
/// equilibrium of kp (q_ref - q) + k (rest - q) = 0 is q, so q_ref = q + k / kp (q - rest).
/// Hips (and joints with kp = 0) keep `hold_q_ref`.
std::array<double, kNumJoints> flightPdReference(const SagittalInput& q_rad,
                                                 const std::array<double, kNumJoints>& kp,
                                                 const std::array<double, kNumJoints>& spring_k,
                                                 const std::array<double, kNumJoints>& spring_rest,
                                                 const std::array<double, kNumJoints>& hold_q_ref);

/// One reset-based episode: start at x0, apply `profile` for `duration_s`.
struct EpisodeSpec {
  SagittalState x0{};
  FeedforwardProfile profile;
  std::vector<double> output_times_s;
  double duration_s = 0.0;
  bool record_trajectory = false;
  /// false: keep simulating after a fall (flagged in status, outputs complete),
  /// used for the open-loop baseline.
  bool stop_on_fall = true;
  /// Flight posture (FilcConfig::flight_posture): PD reference of a leg off the ground,
  /// [hind_thigh, hind_calf, front_thigh, front_calf] rad; empty = the rest posture always.
  std::optional<SagittalInput> flight_q_rad;
  /// With flight_q_rad: the posture from the episode start to each leg's first touchdown only.
  bool flight_until_touchdown = false;
};

/// A plant that resets before every episode (thesis Sec. VII-B).
class EpisodicPlant {
 public:
  virtual ~EpisodicPlant() = default;
  virtual PlantResult run(const EpisodeSpec& spec) = 0;
  /// Runs several independent episodes; results in input order. The default
  /// runs them one after the other; ParallelEpisodicPlant spreads them.
  virtual std::vector<PlantResult> runBatch(const std::vector<EpisodeSpec>& specs);
  /// Number of episodes that can run at once (1 for a serial plant).
  virtual int concurrency() const { return 1; }
};

/// Owns one EpisodicPlant per worker thread (each plant instance must be
/// independent, e.g. its own Simbody system and CVODE memory) and runs a
/// batch with one std::thread per worker. Single episodes use worker 0.
class ParallelEpisodicPlant final : public EpisodicPlant {
 public:
  using Factory = std::function<std::unique_ptr<EpisodicPlant>()>;
  ParallelEpisodicPlant(const Factory& factory, int workers);
  PlantResult run(const EpisodeSpec& spec) override;
  std::vector<PlantResult> runBatch(const std::vector<EpisodeSpec>& specs) override;
  int concurrency() const override { return static_cast<int>(workers_.size()); }

 private:
  std::vector<std::unique_ptr<EpisodicPlant>> workers_;
};

/// Shifts a profile's time origin by dt_s (later start): Gaussian means and the
/// stance window move by -dt_s; the nominal ZOH samples are dropped by
/// round(dt_s / nominal_dt_s) samples (dt_s must be a multiple of the grid).
FeedforwardProfile shiftProfile(const FeedforwardProfile& p, double dt_s);

/// When a stride ends in continuous (no-reset) mode. A stride starts where the
/// previous one ended. It ends at the first apex after `min_end_s` (vertical
/// velocity crossing zero from above, i.e. zd(t-) > 0 >= zd(t), while airborne),
/// or at `max_end_s` if no apex occurs (e.g. still standing at the start).
struct StrideSpec {
  FeedforwardProfile profile;          ///< time origin = stride start
  std::vector<double> output_times_s;  ///< relative to stride start
  double min_end_s = 0.0;
  double max_end_s = 0.0;
  bool end_at_apex = true;
  bool record_trajectory = false;
  /// Extension: touchdown-synchronised stance. When true, the plant lets the robot
  /// fly with the profile's flight part (Gaussian weights zero) until the first foot
  /// touchdown t_c (rounded up to the nominal grid), and from then on plays the
  /// profile delayed by delta = t_c - planned_touchdown_s, so the stance basis starts
  /// at the actual touchdown; output times and min_end_s are delayed by delta too.
  /// (The hardware/real-time analogue is TIME_ORIGIN_NEXT_TOUCHDOWN.)
  bool sync_touchdown = false;
  double planned_touchdown_s = 0.0;  ///< touchdown time of the profile (relative to stride start)
  std::optional<SagittalInput> flight_q_rad;  ///< flight posture, as EpisodeSpec::flight_q_rad
  bool flight_until_touchdown = false;        ///< from the stride start to each leg's touchdown
};

/// Result of one stride: outputs are absolute sagittal states; the learner
/// subtracts `start_state.x` itself. An output time after the stride end is
/// reported as the end state (the final apex instance is the stride end).
struct StrideResult : PlantResult {
  SagittalState start_state{};
  double start_time_s = 0.0;  ///< plant time at stride start
};

/// A plant that is not reset between strides (thesis Sec. VI-C).
class ContinuousPlant {
 public:
  virtual ~ContinuousPlant() = default;
  /// Puts the robot at rest on the ground (standstill) or at a given apex state.
  virtual void resetStanding() = 0;
  virtual void resetTo(const SagittalState& x0) = 0;
  virtual StrideResult runStride(const StrideSpec& spec) = 0;
  /// Optional: continue from a complete plant state (e.g. the end of a previous
  /// learning cycle). Returns false if the plant cannot (default).
  virtual bool resetToFullState(const std::vector<double>& /*full_state*/) { return false; }
  /// Optional: the complete plant state now (empty if not available).
  virtual std::vector<double> fullState() const { return {}; }
};

}  // namespace pronk::learner
