#include "pronk/learner/sim_plant.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <thread>

namespace pronk::learner {
namespace {

void appendTrajectory(const sim::EpisodeResult& r, double t_offset, PlantResult* out) {
  for (const auto& s : r.trajectory) {
    if (!out->t_s.empty() && t_offset + s.t_s <= out->t_s.back()) continue;  // segment joints
    out->t_s.push_back(t_offset + s.t_s);
    out->x.push_back(s.sagittal);
    out->u_Nm.push_back(jointToSagittalTorques(s.tau_motor));
  }
}

sim::EpisodeRequest baseRequest(const sim::SimConfig& cfg) {
  sim::EpisodeRequest req;
  req.kp = cfg.kp_default;
  req.kd = cfg.kd_default;
  req.stop_on_fall = true;
  return req;
}

// Flight posture: a leg off the ground tracks the sagittal angles (hips keep q_ref).
void setFlightPosture(sim::EpisodeRequest& req, const std::optional<SagittalInput>& q,
                      bool until_touchdown, const sim::SimConfig& cfg) {
  req.use_flight_q_ref = q.has_value();
  req.flight_until_touchdown = until_touchdown;
  if (!q) return;
  req.flight_q_ref = flightPdReference(*q, req.kp, cfg.joints.spring_k_Nm_per_rad,
                                       cfg.joints.spring_rest_rad, req.q_ref);
}

}  // namespace

// ---------------------------------------------------------------- episodic

SimEpisodicPlant::SimEpisodicPlant(const sim::SimConfig& config)
    : sim_(std::make_unique<sim::Simulator>(config)) {}

PlantResult SimEpisodicPlant::run(const EpisodeSpec& spec) {
  sim::EpisodeRequest req = baseRequest(sim_->config());
  req.initial = spec.x0;
  req.feedforward = spec.profile;
  req.duration_s = spec.duration_s;
  req.output_times_s = spec.output_times_s;
  req.sample_rate_hz = spec.record_trajectory ? 500.0 : 0.0;
  req.stop_on_fall = spec.stop_on_fall;
  setFlightPosture(req, spec.flight_q_rad, spec.flight_until_touchdown, sim_->config());
  const sim::EpisodeResult r = sim_->run(req);
  rhs_evals_ += r.rhs_evals;
  PlantResult out;
  out.ok = r.status == sim::Status::kOk && r.outputs.size() == spec.output_times_s.size();
  out.status = r.status == sim::Status::kOk
                   ? std::string("ok")
                   : std::string(sim::toString(r.status)) + ": " + r.reason;
  out.outputs = r.outputs;
  out.energy_J = r.energy_J;
  out.cot = r.cot;
  out.distance_m = r.distance_m;
  out.duration_s = r.t_end_s;
  out.final_state = r.final_state;
  out.energy_audit = sim::energyAuditTerms(r.energy_audit);
  if (spec.record_trajectory) appendTrajectory(r, 0.0, &out);
  return out;
}

std::unique_ptr<EpisodicPlant> makeSimEpisodicPlant(const sim::SimConfig& config, int workers) {
  if (workers <= 0) workers = std::max(1u, std::thread::hardware_concurrency());
  if (workers == 1) return std::make_unique<SimEpisodicPlant>(config);
  return std::make_unique<ParallelEpisodicPlant>(
      [config] { return std::make_unique<SimEpisodicPlant>(config); }, workers);
}

// ---------------------------------------------------------------- continuous

SimContinuousPlant::SimContinuousPlant(const sim::SimConfig& config)
    : sim_(std::make_unique<sim::Simulator>(config)) {}

void SimContinuousPlant::resetTo(const SagittalState& x0) {
  x0_ = x0;
  full_.clear();
  t_ = 0.0;
}

bool SimContinuousPlant::resetToFullState(const std::vector<double>& full_state) {
  if (static_cast<int>(full_state.size()) != sim_->numStates()) return false;
  for (double v : full_state)
    if (!std::isfinite(v)) return false;
  // Validate by a zero-length step and take the sagittal state from it.
  sim::EpisodeRequest req = baseRequest(sim_->config());
  req.continue_from = full_state;
  req.duration_s = 1e-6;
  req.sample_rate_hz = 0.0;
  const sim::EpisodeResult r = sim_->run(req);
  if (r.status != sim::Status::kOk) return false;
  full_ = full_state;
  x0_ = r.final_state;
  t_ = 0.0;
  return true;
}

void SimContinuousPlant::resetStanding() {
  // Drop from just above standing height with zero torque and let it settle.
  sim::EpisodeRequest req = baseRequest(sim_->config());
  req.initial = {0.0, standing_drop_height_m, 0.0, 0.0, 0.0, 0.0};
  req.duration_s = settle_time_s;
  req.sample_rate_hz = 0.0;
  const sim::EpisodeResult r = sim_->run(req);
  if (r.status != sim::Status::kOk) {
    throw std::runtime_error(std::string("resetStanding: settling failed: ") +
                             sim::toString(r.status) + " " + r.reason);
  }
  full_ = r.final_full_state;
  x0_ = r.final_state;
  t_ = 0.0;
}

StrideResult SimContinuousPlant::runStride(const StrideSpec& spec) {
  const double g = sim_->config().gravity_mps2;
  const double grid = spec.profile.nominal_dt_s;
  auto onGrid = [&](double d) {
    if (grid <= 0.0) return d;
    return std::max(grid, std::ceil(d / grid - 1e-9) * grid);
  };
  StrideResult out;
  out.start_time_s = t_;
  out.start_state = x0_;  // replaced by the first trajectory sample below
  out.outputs.assign(spec.output_times_s.size(), SagittalState{});
  std::vector<bool> have(spec.output_times_s.size(), false);

  // Profile time = stride time - delta (delta > 0: the stance basis starts later).
  double delta = 0.0;
  // Flight part of the profile (sync_touchdown): Gaussian weights zero, and the nominal
  // torques from the planned touchdown on held at the last flight sample, so the flight
  // until the actual touchdown sees no stance torques whenever it lands.
  FeedforwardProfile flight = spec.profile;
  std::fill(flight.weights.begin(), flight.weights.end(), 0.0);
  if (spec.sync_touchdown && grid > 0.0) {
    const auto k_td =
        static_cast<std::size_t>(std::max(0L, std::lround(spec.planned_touchdown_s / grid)));
    for (std::size_t k = std::max<std::size_t>(k_td, 1); k < flight.nominal_Nm.size(); ++k)
      flight.nominal_Nm[k] = flight.nominal_Nm[k_td > 0 ? k_td - 1 : 0];
  }
  double elapsed = 0.0;
  bool first = true;
  // flight_until_touchdown: legs that touched down in an earlier segment of this stride.
  std::array<bool, kNumLegs> landed{};
  auto request = [&]() {
    sim::EpisodeRequest req = baseRequest(sim_->config());
    if (full_.empty()) {
      req.initial = x0_;
    } else {
      req.continue_from = full_;
    }
    setFlightPosture(req, spec.flight_q_rad, spec.flight_until_touchdown, sim_->config());
    for (int leg = 0; leg < kNumLegs; ++leg) req.flight_legs[leg] = !landed[leg];
    return req;
  };
  // One segment [elapsed, elapsed + dur] with `profile` (time origin = segment start).
  // Returns false when the stride must end (plant failure).
  sim::EpisodeResult last;
  sim::EnergyAudit audit;  // the stride's segments in sequence
  auto segment = [&](const FeedforwardProfile& profile, double dur) {
    sim::EpisodeRequest req = request();
    req.feedforward = profile;
    req.duration_s = dur;
    std::vector<std::size_t> idx;
    for (std::size_t i = 0; i < spec.output_times_s.size(); ++i) {
      const double tr = spec.output_times_s[i] + delta - elapsed;
      if (!have[i] && tr >= 0.0 && tr <= dur) {
        req.output_times_s.push_back(tr);
        idx.push_back(i);
      }
    }
    // A sparse trajectory is enough to know whether the feet are off the ground.
    req.sample_rate_hz = spec.record_trajectory ? 500.0 : 50.0;
    last = sim_->run(req);
    const sim::EpisodeResult& r = last;
    if (first) {
      out.start_state = r.trajectory.empty() ? out.start_state : r.trajectory.front().sagittal;
      first = false;
    }
    out.energy_J += r.energy_J;
    sim::appendEnergyAudit(audit, r.energy_audit);
    out.distance_m += r.distance_m;
    if (spec.record_trajectory) appendTrajectory(r, t_ + elapsed, &out);
    for (std::size_t k = 0; k < r.outputs.size() && k < idx.size(); ++k) {
      out.outputs[idx[k]] = r.outputs[k];
      have[idx[k]] = true;
    }
    elapsed += r.t_end_s;
    if (spec.flight_until_touchdown)
      for (const auto& ev : r.foot_events)
        if (ev[2] > 0.0) landed[static_cast<std::size_t>(ev[1])] = true;
    out.final_state = r.final_state;
    full_ = r.final_full_state;
    if (r.status != sim::Status::kOk) {
      out.ok = false;
      out.status = std::string(sim::toString(r.status)) + ": " + r.reason;
      return false;
    }
    return true;
  };
  auto profileAt = [&](double t) {  // spec.profile seen from stride time t >= delta
    const double shift = t - delta;
    return shift > 0.0 ? shiftProfile(spec.profile, shift) : spec.profile;
  };

  bool alive = true;
  if (spec.sync_touchdown) {
    // Probe the flight (deterministic: the same request as the real flight segment).
    sim::EpisodeRequest probe = request();
    probe.feedforward = flight;
    probe.duration_s = spec.max_end_s;
    probe.sample_rate_hz = 0.0;
    const sim::EpisodeResult pr = sim_->run(probe);
    if (!pr.touchdown_times_s.empty()) {
      const double t_c = onGrid(pr.touchdown_times_s.front());
      delta = t_c - spec.planned_touchdown_s;
      if (grid > 0.0) delta = std::round(delta / grid) * grid;
      // Fly to the touchdown with the flight torques; then the stance basis starts.
      if (t_c < spec.max_end_s) alive = segment(flight, t_c);
    }
  }

  double dur = onGrid(spec.min_end_s + delta) - elapsed;
  for (int segment_no = 0; alive && segment_no < 64; ++segment_no) {
    dur = std::min(dur, spec.max_end_s - elapsed);
    if (grid > 0.0) dur = std::max(grid, std::round(dur / grid) * grid);
    if (dur <= 0.0) break;
    if (!segment(profileAt(elapsed), dur)) break;
    if (elapsed >= spec.max_end_s - 1e-9) break;
    const sim::EpisodeResult& r = last;
    const double zd = r.final_state[4];
    bool airborne = true;
    if (!r.trajectory.empty()) {
      for (bool c : r.trajectory.back().contact) airborne = airborne && !c;
    }
    if (!spec.end_at_apex) {
      dur = spec.max_end_s - elapsed;
      continue;
    }
    if (elapsed + 1e-9 >= spec.min_end_s + delta && airborne && zd <= apex_tolerance_mps)
      break;  // apex reached (or just passed)
    dur =
        (airborne && zd > 0.0) ? onGrid(zd / g) : onGrid(0.05);  // ballistic apex prediction / wait
  }
  for (std::size_t i = 0; i < have.size(); ++i)
    if (!have[i]) out.outputs[i] = out.final_state;
  out.duration_s = elapsed;
  t_ += elapsed;
  x0_ = out.final_state;
  const double w = sim_->totalMass() * g * out.distance_m;
  out.cot = w > 0.0 ? out.energy_J / w : 0.0;
  out.energy_audit = sim::energyAuditTerms(audit);
  return out;
}

}  // namespace pronk::learner
