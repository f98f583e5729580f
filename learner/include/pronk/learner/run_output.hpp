// The output files of a learning run, written once for both learners: `pronk-learn` (in process,
// learner/app) and `pronk-learner` (over DDS, learner/node). Columns and summary.json keys are
// spelled here only; each executable adds the rows/keys only it has (docs/learner.md "Outputs").
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "pronk/learner/filc.hpp"
#include "pronk/learner/learning.hpp"
#include "pronk/learner/metered_plant.hpp"

namespace pronk::learner {

/// learning.csv of an episodic run, one row per iteration (flushed, so a killed run keeps
/// its rows): iteration,mae,cot,wall_s,weighted_mae,clamped,plant_status, then (energy_audit)
/// the plant's energy audit columns (docs/energy.md; empty where the plant has none).
class LearningCsv {
 public:
  LearningCsv(const std::string& path, bool energy_audit);
  void write(const IterationRecord& r);
  void close() { f_.close(); }

 private:
  std::ofstream f_;
  bool audit_;
};

/// strides.csv of a continuous run, one row per stride: the columns both learners write
/// (iteration .. xd_end_mps), then (feedforward_and_audit) the feedforward peaks, ff_projected
/// and the energy audit, plant_status (after every number: a fall reason may contain commas),
/// then the caller's trailing columns.
class StridesCsv {
 public:
  struct Columns {
    bool feedforward_and_audit = false;
    std::vector<std::string> trailing;  ///< names; write() gets one value per name
  };
  StridesCsv(const std::string& path, const Columns& columns);
  void write(const IterationRecord& r, const std::vector<double>& trailing = {});
  void close() { f_.close(); }

 private:
  std::ofstream f_;
  Columns columns_;
};

/// Time series of a plant result: t_s, the sagittal state, the four sagittal torques.
void writeTrajectoryCsv(const std::string& path, const PlantResult& r);
/// The reference at every plan node (instance = 1 where it is an output instance).
void writeReferenceCsv(const std::string& path, const FilcProblem& p);
/// A feedforward profile sampled every 2 ms over [0, duration_s].
void writeProfileCsv(const std::string& path, const FeedforwardProfile& profile, double duration_s);
/// com_path.csv: t_s, the sagittal state, terrain_z_m (terrain_z_m(x); 0 without it).
void writeComPathCsv(const std::string& path, const std::vector<double>& t_s,
                     const std::vector<SagittalState>& x,
                     const std::function<double(double)>& terrain_z_m = {});
/// weights.json (pronk.ilc_weights/1), atomically; mode "episodic" | "continuous".
void writeWeightsJson(const std::string& path, const FilcProblem& p, const Eigen::VectorXd& alpha,
                      const std::string& mode, const std::string& note);

/// The per-phase table of MeteredEpisodicPlant as summary.json "phases".
nlohmann::json phasesJson(const std::vector<PhaseStats>& phases);
/// The last iteration with a plant result (nullptr if none).
const IterationRecord* lastPlantOk(const std::vector<IterationRecord>& history);

/// The summary.json keys both learners write for an episodic run.
struct EpisodicSummary {
  std::string plan_case, status;
  double last_iteration_mae = 0.0;
  double open_loop_mae = 0.0, open_loop_cot = 0.0;
  bool add_nominal = true;
  ConvergenceReport convergence;
  double h_identification_wall_s = 0.0, total_wall_s = 0.0, total_cpu_s = 0.0;
  std::vector<PhaseStats> phases;
  /// The open-loop run's energy audit (PlantResult::energy_audit; empty where the plant has
  /// none): "open_loop_energy_audit"; "final_energy_audit" comes from out.final_run.
  std::vector<std::pair<std::string, double>> open_loop_energy_audit;
};
nlohmann::json episodicSummaryJson(const EpisodicOutcome& out, const EpisodicSummary& s);
/// An energy audit (PlantResult::energy_audit, docs/energy.md) as a JSON object name -> J.
nlohmann::json energyAuditJson(const std::vector<std::pair<std::string, double>>& audit);

/// The summary.json keys both learners write for a continuous run (final_mae: last stride with
/// a plant result).
struct ContinuousSummary {
  std::string plan_case, status, weights_in;
  int falls = 0;
  double wall_s = 0.0;
};
nlohmann::json continuousSummaryJson(const ContinuousOutcome& out, const ContinuousSummary& s);

/// summary.json (and any other JSON output): indented by one, newline-terminated.
void writeJsonFile(const std::string& path, const nlohmann::json& j);

}  // namespace pronk::learner
