#include "pronk/learner/run_output.hpp"

#include <algorithm>
#include <cmath>
#include <ostream>

namespace pronk::learner {
namespace {

const char* const kStateHeader = "x_m,z_m,pitch_rad,xd_mps,zd_mps,pitch_rate_radps";
const char* const kTorqueHeader =
    "tau_hind_thigh_Nm,tau_hind_calf_Nm,tau_front_thigh_Nm,tau_front_calf_Nm";

// Energy audit columns of learning.csv / strides.csv (docs/energy.md; empty without audit).
const char* const kAuditColumns[] = {"motor_abs_stance_J", "motor_abs_flight_J",
                                     "motor_neg_stance_J", "dissipated_J",
                                     "damping_flight_J",   "balance_residual_J"};

std::string auditHeader() {
  std::string h;
  for (const char* c : kAuditColumns) h += std::string(",") + c;
  return h;
}

void writeAudit(std::ostream& o, const std::vector<std::pair<std::string, double>>& audit) {
  for (const char* c : kAuditColumns) {
    o << ',';
    for (const auto& [name, value] : audit)
      if (name == c) o << value;
  }
}

std::ofstream openCsv(const std::string& path) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write " + path);
  f.precision(10);
  return f;
}

}  // namespace

LearningCsv::LearningCsv(const std::string& path, bool energy_audit)
    : f_(openCsv(path)), audit_(energy_audit) {
  f_ << "iteration,mae,cot,wall_s,weighted_mae,clamped,plant_status"
     << (audit_ ? auditHeader() : std::string()) << '\n';
}

void LearningCsv::write(const IterationRecord& r) {
  f_ << r.iteration << ',' << r.mae << ',' << r.cot << ',' << r.wall_s << ',' << r.weighted_mae
     << ',' << r.clamped << ',' << r.plant_status;
  if (audit_) writeAudit(f_, r.energy_audit);
  f_ << '\n';
  f_.flush();
}

StridesCsv::StridesCsv(const std::string& path, const Columns& columns)
    : f_(openCsv(path)), columns_(columns) {
  f_ << "iteration,mae,weighted_mae,distance_m,stride_time_s,cot,wall_s,z_end_m,xd_end_mps";
  if (columns_.feedforward_and_audit) {
    for (const auto& nm : sagittalInputNames()) f_ << ",ff_peak_" << nm << "_Nm";
    f_ << ",ff_projected" << auditHeader();
  }
  f_ << ",plant_status";
  for (const auto& c : columns_.trailing) f_ << ',' << c;
  f_ << '\n';
}

void StridesCsv::write(const IterationRecord& r, const std::vector<double>& trailing) {
  if (trailing.size() != columns_.trailing.size())
    throw std::invalid_argument("StridesCsv::write: " + std::to_string(trailing.size()) +
                                " trailing values for " + std::to_string(columns_.trailing.size()) +
                                " columns");
  f_ << r.iteration << ',' << r.mae << ',' << r.weighted_mae << ',' << r.distance_m << ','
     << r.stride_time_s << ',' << r.cot << ',' << r.wall_s << ',' << r.end_state[1] << ','
     << r.end_state[3];
  if (columns_.feedforward_and_audit) {
    for (double v : r.ff_peak_Nm) f_ << ',' << v;
    f_ << ',' << r.ff_projected;
    writeAudit(f_, r.energy_audit);
  }
  f_ << ',' << r.plant_status;
  for (double v : trailing) f_ << ',' << v;
  f_ << '\n';
  f_.flush();
}

void writeTrajectoryCsv(const std::string& path, const PlantResult& r) {
  std::ofstream f = openCsv(path);
  f << "t_s," << kStateHeader << ',' << kTorqueHeader << '\n';
  for (std::size_t i = 0; i < r.t_s.size(); ++i) {
    f << r.t_s[i];
    for (double v : r.x[i]) f << ',' << v;
    for (double v : r.u_Nm[i]) f << ',' << v;
    f << '\n';
  }
}

void writeReferenceCsv(const std::string& path, const FilcProblem& p) {
  std::ofstream f = openCsv(path);
  f << "node,t_s," << kStateHeader << ",instance\n";
  const auto& t = p.referenceTimes();
  const auto& x = p.referenceStates();
  for (std::size_t k = 0; k < t.size(); ++k) {
    const bool inst =
        std::find(p.nodes().begin(), p.nodes().end(), static_cast<int>(k)) != p.nodes().end();
    f << k << ',' << t[k];
    for (double v : x[k]) f << ',' << v;
    f << ',' << (inst ? 1 : 0) << '\n';
  }
}

void writeProfileCsv(const std::string& path, const FeedforwardProfile& profile,
                     double duration_s) {
  std::ofstream f = openCsv(path);
  f << "t_s," << kTorqueHeader << '\n';
  for (double t = 0.0; t <= duration_s + 1e-12; t += 0.002) {
    const auto u = profile.evaluate(t);
    f << t << ',' << u[0] << ',' << u[1] << ',' << u[2] << ',' << u[3] << '\n';
  }
}

void writeComPathCsv(const std::string& path, const std::vector<double>& t_s,
                     const std::vector<SagittalState>& x,
                     const std::function<double(double)>& terrain_z_m) {
  std::ofstream f = openCsv(path);
  f << "t_s," << kStateHeader << ",terrain_z_m\n";
  for (std::size_t i = 0; i < t_s.size(); ++i) {
    f << t_s[i];
    for (double v : x[i]) f << ',' << v;
    f << ',' << (terrain_z_m ? terrain_z_m(x[i][0]) : 0.0) << '\n';
  }
}

void writeWeightsJson(const std::string& path, const FilcProblem& p, const Eigen::VectorXd& alpha,
                      const std::string& mode, const std::string& note) {
  saveWeights(weightsFileFor(p, alpha, mode, note), path);
}

nlohmann::json phasesJson(const std::vector<PhaseStats>& phases) {
  nlohmann::json ph = nlohmann::json::array();
  for (const PhaseStats& p : phases)
    ph.push_back({{"phase", p.name},
                  {"calls", p.calls},
                  {"episodes", p.episodes},
                  {"wall_s", p.wall_s},
                  {"cpu_s", p.cpu_s},
                  {"episodes_per_s", p.episodesPerSecond()}});
  return ph;
}

const IterationRecord* lastPlantOk(const std::vector<IterationRecord>& history) {
  const IterationRecord* last = nullptr;
  for (const auto& r : history)
    if (r.plant_ok) last = &r;
  return last;
}

nlohmann::json episodicSummaryJson(const EpisodicOutcome& out, const EpisodicSummary& s) {
  nlohmann::json j;
  j["mode"] = "episodic";
  j["plan_case"] = s.plan_case;
  j["iterations_run"] = out.history.size();
  j["status"] = s.status;
  j["last_iteration_mae"] = s.last_iteration_mae;
  j["best_mae"] = out.best_mae;
  j["open_loop_mae"] = s.open_loop_mae;
  j["open_loop_cot"] = s.open_loop_cot;
  j["add_nominal"] = s.add_nominal;
  j["spectral_radius"] = s.convergence.spectral_radius;
  j["h_condition"] = s.convergence.h_condition;
  j["h_identification_wall_s"] = s.h_identification_wall_s;
  j["total_wall_s"] = s.total_wall_s;
  j["total_cpu_s"] = s.total_cpu_s;
  j["reused_episodes"] = out.reused_episodes;
  j["phases"] = phasesJson(s.phases);
  j["final_energy_audit"] = energyAuditJson(out.final_run.energy_audit);  // docs/energy.md
  j["open_loop_energy_audit"] = energyAuditJson(s.open_loop_energy_audit);
  return j;
}

nlohmann::json energyAuditJson(const std::vector<std::pair<std::string, double>>& audit) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [name, value] : audit) j[name] = value;
  return j;
}

nlohmann::json continuousSummaryJson(const ContinuousOutcome& out, const ContinuousSummary& s) {
  const IterationRecord* last_ok = lastPlantOk(out.history);
  nlohmann::json j;
  j["mode"] = "continuous";
  j["plan_case"] = s.plan_case;
  j["strides"] = out.history.size();
  j["distance_m"] = out.distance_m;
  j["falls"] = s.falls;
  j["status"] = s.status;
  j["final_mae"] = last_ok ? last_ok->mae : std::nan("");
  j["final_weighted_mae"] = last_ok ? last_ok->weighted_mae : std::nan("");
  j["spectral_radius"] = out.convergence.spectral_radius;
  j["learned_subspace_radius"] = out.convergence.learned_radius;
  j["unlearned_directions"] = out.convergence.unlearned_directions;
  j["clamped_total"] = out.clamp_count;
  j["wall_s"] = s.wall_s;
  j["weights_in"] = s.weights_in;
  return j;
}

void writeJsonFile(const std::string& path, const nlohmann::json& j) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write " + path);
  f << j.dump(1) << '\n';
}

}  // namespace pronk::learner
