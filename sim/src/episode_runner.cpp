// Simulator::run: one episode (request checks, initial state, the fixed-step or CVODE loop with
// touchdown / take-off roots, outputs at the requested times, the fall checks).
#define EIGEN_NO_DEBUG
#include "simulator_impl.hpp"

namespace pronk::sim {

namespace {

std::string validateRequest(const EpisodeRequest& r, int n_states) {
  auto finite = [](const auto& arr) {
    for (double v : arr)
      if (!std::isfinite(v)) return false;
    return true;
  };
  if (!(r.duration_s > 0.0) || !std::isfinite(r.duration_s) || r.duration_s > 1e4)
    return "duration_s: must be in (0, 1e4]";
  if (r.continue_from.empty()) {
    if (!finite(r.initial)) return "initial: not finite";
  } else {
    if (static_cast<int>(r.continue_from.size()) != n_states)
      return "continue_from: expected " + std::to_string(n_states) + " values, got " +
             std::to_string(r.continue_from.size());
    if (!finite(r.continue_from)) return "continue_from: not finite";
  }
  if (!finite(r.kp)) return "kp: not finite";
  if (!finite(r.kd)) return "kd: not finite";
  if (!finite(r.q_ref)) return "q_ref: not finite";
  if (!finite(r.qd_ref)) return "qd_ref: not finite";
  if (!finite(r.flight_q_ref)) return "flight_q_ref: not finite";
  for (int i = 0; i < kNumJoints; ++i) {
    if (r.kp[i] < 0.0 || r.kp[i] > 1e4) return "kp[" + std::to_string(i) + "]: must be in [0, 1e4]";
    if (r.kd[i] < 0.0 || r.kd[i] > 1e3) return "kd[" + std::to_string(i) + "]: must be in [0, 1e3]";
  }
  double prev = 0.0;
  for (std::size_t i = 0; i < r.output_times_s.size(); ++i) {
    const double v = r.output_times_s[i];
    if (!std::isfinite(v) || v < prev || v > r.duration_s + 1e-12)
      return "output_times_s[" + std::to_string(i) + "]: must be ascending in [0, duration_s]";
    prev = v;
  }
  if (!(r.sample_rate_hz >= 0.0) || r.sample_rate_hz > 1e5)
    return "sample_rate_hz: must be in [0, 1e5]";
  try {
    r.feedforward.validate();
  } catch (const std::exception& e) {
    return e.what();
  }
  return {};
}

}  // namespace

EpisodeResult Simulator::Impl::run(const EpisodeRequest& req) {
  EpisodeResult res;
  const std::string bad = validateRequest(req, ny_mb);
  if (!bad.empty()) {
    res.status = Status::kInvalidRequest;
    res.reason = bad;
    return res;
  }
  stream_open = false;
  State& s = model.state();
  if (req.continue_from.empty()) {
    model.setSagittal(s, req.initial);
  } else {
    Vector& Y = s.updY();
    for (int i = 0; i < ny_mb; ++i) Y[i] = req.continue_from[static_cast<std::size_t>(i)];
  }
  normalizeModelState();
  detail::Controls& c = model.controls();
  c = detail::Controls{};
  c.kp = req.kp;
  c.kd = req.kd;
  c.q_ref = req.q_ref;
  c.qd_ref = req.qd_ref;
  c.use_flight_q_ref = req.use_flight_q_ref;
  c.q_ref_flight = req.flight_q_ref;
  c.flight_legs = req.flight_legs;
  c.feedforward = &req.feedforward;
  c.ff_time_origin_s = 0.0;
  const double rate = model.cfg().control.rate_hz;
  openSession(0.0);
  // The flight reference switches at the contact events (below), from the contacts at t = 0.
  for (int leg = 0; leg < kNumLegs; ++leg) {
    c.airborne[leg] = !in_contact[leg];
    if (in_contact[leg] && req.flight_until_touchdown) c.flight_legs[leg] = false;  // landed
  }
  if (c.use_flight_q_ref && fixed) stepper.refresh();
  if (fixed) {
    stepper.setBreakpoints(feedforwardBreakpoints(req.feedforward, 0.0, req.duration_s));
    const IntegratorConfig& ic = model.cfg().integrator;
    const FeedforwardProfile& ff = req.feedforward;
    if (ff.t_takeoff_s > ff.t_touchdown_s && ic.stance_step_s < ic.fixed_step_s)
      stepper.setFineWindow(std::max(0.0, ff.t_touchdown_s - ic.stance_margin_s),
                            ff.t_takeoff_s + ic.stance_margin_s, ic.stance_step_s);
    audit.begin(stepper.current(), ff.t_touchdown_s, ff.t_takeoff_s);
    stepper.setObserver(&audit);
  }
  if (rate > 0.0) {
    c.zoh = true;
    updateHold(0.0);
  }

  const double T = req.duration_s;
  const double dt_sample = req.sample_rate_hz > 0.0 ? 1.0 / req.sample_rate_hz : 0.0;
  const double dt_check = dt_sample > 0.0 ? std::min(dt_sample, 2e-3) : 2e-3;
  const double dt_tick = rate > 0.0 ? 1.0 / rate : 0.0;
  long k_sample = 0, k_check = 0, k_tick = 0;
  std::size_t k_out = 0;
  int n_contact = 0;
  for (bool b : in_contact) n_contact += b ? 1 : 0;

  const double x0 = sagittalNow(0.0)[0];
  if (dt_sample > 0.0) {
    res.trajectory.reserve(static_cast<std::size_t>(T / dt_sample) + 3);
    res.trajectory.push_back(sample(0.0));
    k_sample = 1;
  }
  std::string fall_reason;
  double fall_time = -1.0;

  auto nextOf = [&](double dt, long k) {
    return dt > 0.0 ? std::min(T, dt * static_cast<double>(k)) : T;
  };
  setStopTime(rate > 0.0 ? std::min(T, dt_tick) : T);
  if (rate > 0.0) k_tick = 1;
  k_check = 1;

  // Outputs exactly at t = 0.
  while (k_out < req.output_times_s.size() && req.output_times_s[k_out] <= 0.0) {
    res.outputs.push_back(sagittalNow(0.0));
    ++k_out;
  }

  int flag = CV_SUCCESS;
  while (t < T) {
    double tout = T;
    if (dt_sample > 0.0) tout = std::min(tout, nextOf(dt_sample, k_sample));
    tout = std::min(tout, nextOf(dt_check, k_check));
    if (k_out < req.output_times_s.size()) tout = std::min(tout, req.output_times_s[k_out]);
    if (rate > 0.0) tout = std::min(tout, nextOf(dt_tick, k_tick));
    double tret = t;
    if (tout > t) {
      flag = integrate(tout, &tret);
      if (flag < 0) break;
    } else {
      flag = CV_SUCCESS;  // several targets at the same instant
      tret = tout;
    }
    t = tret;
    if (flag == CV_ROOT_RETURN) {
      int found[kNumLegs] = {0, 0, 0, 0};
      rootInfo(found);
      bool switched = false;
      for (int leg = 0; leg < kNumLegs; ++leg) {
        if (found[leg] == 0) continue;
        const bool touch = found[leg] < 0;
        if (touch == in_contact[leg]) continue;
        in_contact[leg] = touch;
        c.airborne[leg] = !touch;
        if (touch && req.flight_until_touchdown) c.flight_legs[leg] = false;
        switched = true;
        res.foot_events.push_back({t, static_cast<double>(leg), touch ? 1.0 : -1.0});
        const int before = n_contact;
        n_contact += touch ? 1 : -1;
        if (before == 0 && n_contact > 0) res.touchdown_times_s.push_back(t);
        if (before > 0 && n_contact == 0) res.takeoff_times_s.push_back(t);
      }
      if (switched && c.use_flight_q_ref && fixed) stepper.refresh();  // PD reference changed
      continue;                                                        // same tout again
    }
    // Reached tout (CV_SUCCESS or CV_TSTOP_RETURN).
    if (t >= tout) t = tout;
    if (rate > 0.0 && t >= nextOf(dt_tick, k_tick)) {
      ++k_tick;
      updateHold(t);
      setStopTime(nextOf(dt_tick, k_tick));
    }
    while (k_out < req.output_times_s.size() && req.output_times_s[k_out] <= t) {
      res.outputs.push_back(sagittalNow(t));
      ++k_out;
    }
    if (dt_sample > 0.0 && t >= nextOf(dt_sample, k_sample)) {
      res.trajectory.push_back(sample(t));
      ++k_sample;
    }
    if (t >= nextOf(dt_check, k_check)) ++k_check;
    if (fall_time < 0.0) {
      fall_reason = checkFallNow(t);
      if (!fall_reason.empty()) {
        fall_time = t;
        if (req.stop_on_fall) break;
      }
    }
  }

  // Finalise.
  const double* yp = N_VGetArrayPointer(y);
  res.t_end_s = t;
  if (flag < 0) {
    res.status = saw_nonfinite ? Status::kNonFinite : Status::kIntegratorFailure;
    res.reason = std::string("CVODE flag ") + std::to_string(flag) + " at t = " + fmt(t) + " s" +
                 (last_error.empty() ? "" : ": " + last_error);
  } else if (fall_time >= 0.0) {
    res.status = Status::kFell;
    res.reason = fall_reason;
  }
  bool finite = true;
  for (int i = 0; i < n; ++i) finite = finite && std::isfinite(yp[i]);
  if (!finite) {
    res.status = Status::kNonFinite;
    if (res.reason.empty()) res.reason = "non-finite state at t = " + fmt(t) + " s";
  }
  if (finite) {
    res.final_state = sagittalNow(t);
    res.final_full_state.assign(yp, yp + ny_mb);
    if (dt_sample > 0.0 && (res.trajectory.empty() || res.trajectory.back().t_s < t - 1e-9))
      res.trajectory.push_back(sample(t));
  }
  res.energy_J = yp[ny_mb];
  res.motor_work_J = yp[ny_mb + 1];
  res.passive_work_J = yp[ny_mb + 2];
  res.distance_m = res.final_state[0] - x0;
  const double mgd = model.totalMass() * model.cfg().gravity_mps2 * res.distance_m;
  res.cot = (res.distance_m > 0.0 && mgd > 0.0) ? res.energy_J / mgd : 0.0;
  if (fixed) {
    res.energy_audit = audit.result();
    stepper.setObserver(nullptr);
    // One analytic stiff-part Jacobian per step (part of each end-of-step evaluation).
    res.rhs_evals = stepper.evaluations();
    res.jacobian_evals = stepper.steps();
    res.steps = stepper.steps();
  } else {
    long nfe = 0, nje = 0, nfe_ls = 0, nst = 0;
    CVodeGetNumRhsEvals(cv, &nfe);
    CVodeGetNumLinRhsEvals(cv, &nfe_ls);
    CVodeGetNumJacEvals(cv, &nje);
    CVodeGetNumSteps(cv, &nst);
    res.rhs_evals = nfe + nfe_ls + jac_rhs;
    res.jacobian_evals = nje;
    res.steps = nst;
  }
  res.clamped_torque_evals = clamped_evals;
  c.feedforward = nullptr;
  closeSession();
  return res;
}

}  // namespace pronk::sim
