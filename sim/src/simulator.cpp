// CVODE driver for the Simbody plant (see docs/sim.md).
//
// ODE state: y = [Simbody Y = (q: 7 free + 12 pins, u: 6 + 12), E_abs, W_motor, W_passive].
// rhs: the recipe of Simbody's own integrators (set t and Y, realize to
// Acceleration, read YDot) plus three power quadratures reported by the force
// element. Root functions: the four foot clearances (touchdown/take-off).
#define EIGEN_NO_DEBUG
#include "simulator_impl.hpp"

namespace pronk::sim {

const char* toString(Status s) {
  switch (s) {
    case Status::kOk:
      return "ok";
    case Status::kFell:
      return "fell";
    case Status::kNonFinite:
      return "non_finite";
    case Status::kIntegratorFailure:
      return "integrator_failure";
    case Status::kInvalidRequest:
      return "invalid_request";
  }
  return "unknown";
}

Simulator::Simulator(const SimConfig& config) {
  validateSimConfig(config);
  impl_ = std::make_unique<Impl>(config);
}
Simulator::~Simulator() = default;

EpisodeResult Simulator::run(const EpisodeRequest& request) {
  try {
    return impl_->run(request);
  } catch (const std::exception& e) {  // never crash the caller on a physics failure
    impl_->closeSession();
    impl_->model.controls().feedforward = nullptr;
    EpisodeResult res;
    res.status = Status::kIntegratorFailure;
    res.reason = std::string("exception: ") + e.what();
    return res;
  }
}

void Simulator::reset(const SagittalState& initial) {
  for (double v : initial)
    if (!std::isfinite(v)) throw std::invalid_argument("initial: not finite");
  impl_->model.setSagittal(impl_->model.state(), initial);
  impl_->normalizeModelState();
  detail::Controls& c = impl_->model.controls();
  c = detail::Controls{};
  impl_->stream_has_ff = false;
  impl_->openSession(0.0);
  impl_->stream_open = true;
}

void Simulator::resetFull(const std::vector<double>& full) {
  if (static_cast<int>(full.size()) != impl_->ny_mb)
    throw std::invalid_argument("full_state: expected " + std::to_string(impl_->ny_mb) + " values");
  for (double v : full)
    if (!std::isfinite(v)) throw std::invalid_argument("full_state: not finite");
  Vector& Y = impl_->model.state().updY();
  for (int i = 0; i < impl_->ny_mb; ++i) Y[i] = full[static_cast<std::size_t>(i)];
  impl_->normalizeModelState();
  impl_->model.controls() = detail::Controls{};
  impl_->stream_has_ff = false;
  impl_->openSession(0.0);
  impl_->stream_open = true;
}

void Simulator::setFeedforward(const FeedforwardProfile& profile) {
  setFeedforward(profile, impl_->t);
}

void Simulator::setFeedforward(const FeedforwardProfile& profile, double start_s) {
  if (!std::isfinite(start_s)) throw std::invalid_argument("start_s: not finite");
  profile.validate();
  impl_->stream_ff = profile;
  impl_->stream_has_ff = true;
  impl_->model.controls().feedforward = &impl_->stream_ff;
  impl_->model.controls().ff_time_origin_s = start_s;
  if (impl_->fixed && impl_->stream_open) {
    impl_->stepper.refresh();
    // Breakpoints at or before the current time are skipped by the stepper.
    impl_->stepper.setBreakpoints(feedforwardBreakpoints(profile, start_s, impl_->t + 3600.0));
  }
}

bool Simulator::step(double dt_s, const JointCommand& cmd) {
  Impl& im = *impl_;
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) throw std::invalid_argument("dt_s: must be > 0");
  auto check = [](const JointArray& a, const char* name) {
    for (int i = 0; i < kNumJoints; ++i)
      if (!std::isfinite(a[i]))
        throw std::invalid_argument(std::string(name) + "[" + std::to_string(i) + "]: not finite");
  };
  check(cmd.q_ref, "q_ref");
  check(cmd.qd_ref, "qd_ref");
  check(cmd.kp, "kp");
  check(cmd.kd, "kd");
  check(cmd.tau_ff, "tau_ff");
  if (!im.stream_open) reset(SagittalState{0.0, 0.35, 0.0, 0.0, 0.0, 0.0});
  detail::Controls& c = im.model.controls();
  const JointConfig& jc = im.model.cfg().joints;
  bool clamped = false;
  auto clampTo = [&clamped](double v, double lo, double hi) {
    const double r = std::clamp(v, lo, hi);
    if (r != v) clamped = true;
    return r;
  };
  for (int i = 0; i < kNumJoints; ++i) {
    const int type = i % kJointsPerLeg;
    c.q_ref[i] = clampTo(cmd.q_ref[i], jc.q_min_rad[type], jc.q_max_rad[type]);
    c.qd_ref[i] = clampTo(cmd.qd_ref[i], -30.1, 30.1);
    c.kp[i] = clampTo(cmd.kp[i], 0.0, 500.0);
    c.kd[i] = clampTo(cmd.kd[i], 0.0, 50.0);
    c.tau_const[i] = clampTo(cmd.tau_ff[i], -jc.torque_limit_Nm[type], jc.torque_limit_Nm[type]);
  }
  if (clamped) ++im.clamped_commands;
  const double t_end = im.t + dt_s;
  if (im.fixed) im.stepper.refresh();  // new command from here on
  im.setStopTime(t_end);
  while (im.t < t_end) {
    double tret = im.t;
    const int flag = im.integrate(t_end, &tret);
    if (flag < 0) {
      im.stream_open = false;
      return false;
    }
    im.t = tret;
    if (flag == CV_ROOT_RETURN) {
      int found[kNumLegs] = {0, 0, 0, 0};
      im.rootInfo(found);
      for (int leg = 0; leg < kNumLegs; ++leg)
        if (found[leg] != 0) im.in_contact[leg] = found[leg] < 0;
    }
  }
  im.t = t_end;
  if (!im.checkFallNow(im.t).empty()) {
    im.stream_open = false;
    return false;
  }
  return true;
}

JointStateOut Simulator::currentState() const {
  Impl& im = *impl_;
  JointStateOut out;
  if (!im.stream_open) return out;
  im.loadState(N_VGetArrayPointer(im.y), im.t, Stage::Dynamics);
  const State& s = im.model.state();
  out.t_s = im.t;
  im.model.jointStates(s, out.q, out.qd);
  out.tau_motor = im.model.report().tau_motor;
  const Transform& X = im.model.trunk().getBodyTransform(s);
  const Quaternion qt = X.R().convertRotationToQuaternion();
  out.base_pose = {X.p()[0], X.p()[1], X.p()[2], qt[0], qt[1], qt[2], qt[3]};
  const SpatialVec& V = im.model.trunk().getBodyVelocity(s);
  out.base_twist = {V[1][0], V[1][1], V[1][2], V[0][0], V[0][1], V[0][2]};
  out.sagittal = im.model.sagittal(s);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    out.contact[leg] = im.model.report().gap_m[leg] < 0.0;
    out.foot_force_z_N[leg] = im.model.report().force_z_N[leg];
  }
  const JointConfig& jc = im.model.cfg().joints;
  for (int i = 0; i < kNumJoints; ++i)
    out.spring_torque_Nm[i] = -jc.spring_k_Nm_per_rad[i] * (out.q[i] - jc.spring_rest_rad[i]);
  return out;
}

std::vector<double> Simulator::fullState() const {
  if (!impl_->stream_open) {
    const Vector& Y = impl_->model.state().getY();
    return std::vector<double>(&Y[0], &Y[0] + impl_->ny_mb);
  }
  const double* yp = N_VGetArrayPointer(impl_->y);
  return std::vector<double>(yp, yp + impl_->ny_mb);
}

long Simulator::clampedCommandCount() const { return impl_->clamped_commands; }
double Simulator::totalMass() const { return impl_->model.totalMass(); }
int Simulator::numStates() const { return impl_->ny_mb; }
const SimConfig& Simulator::config() const { return impl_->model.cfg(); }
double Simulator::terrainHeight(double x, double y) const {
  return impl_->model.terrain().height(x, y);
}

std::array<std::array<double, 3>, kNumLegs> Simulator::hipPositions(const SagittalState& x) const {
  Impl& im = *impl_;
  im.stream_open = false;
  State& s = im.model.state();
  im.model.setSagittal(s, x);
  im.model.system().realize(s, Stage::Position);
  std::array<std::array<double, 3>, kNumLegs> out{};
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const Vec3 p = im.model.jointBody(jointIndex(leg, kHip)).getBodyOriginLocation(s);
    out[leg] = {p[0], p[1], p[2]};
  }
  return out;
}

std::array<std::array<double, 3>, kNumLegs> Simulator::footPositions(const SagittalState& x,
                                                                     const JointArray& q) const {
  Impl& im = *impl_;
  im.stream_open = false;
  State& s = im.model.state();
  im.model.setSagittal(s, x);
  for (int i = 0; i < kNumJoints; ++i) s.updQ()[im.model.qIndex(i)] = q[i];
  im.model.system().realize(s, Stage::Position);
  std::array<std::array<double, 3>, kNumLegs> out{};
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const Vec3 p = im.model.footBody(leg).findStationLocationInGround(s, im.model.footStation(leg));
    out[leg] = {p[0], p[1], p[2]};
  }
  return out;
}

double Simulator::mechanicalEnergy(const std::vector<double>& full) const {
  Impl& im = *impl_;
  if (static_cast<int>(full.size()) != im.ny_mb)
    throw std::invalid_argument("full_state: wrong size");
  im.stream_open = false;
  State& s = im.model.state();
  Vector& Y = s.updY();
  for (int i = 0; i < im.ny_mb; ++i) Y[i] = full[static_cast<std::size_t>(i)];
  im.model.system().realize(s, Stage::Dynamics);
  return im.model.system().calcEnergy(s);
}

EpisodeRequest Simulator::requestFromPlan(const Plan& plan, const std::vector<int>& output_nodes,
                                          double duration_s) {
  plan.validate();
  EpisodeRequest r;
  r.initial = plan.x.at(0);
  r.duration_s = duration_s;
  FeedforwardProfile& ff = r.feedforward;
  ff.t_touchdown_s = plan.touchdownTime() - plan.t[0];
  ff.t_takeoff_s = plan.takeoffTime() - plan.t[0];
  bool uniform = true;
  for (std::size_t k = 0; k + 1 < plan.t.size(); ++k)
    uniform = uniform && std::abs((plan.t[k + 1] - plan.t[k]) - plan.h) < 1e-9;
  if (uniform && plan.h > 0.0) {
    ff.nominal_dt_s = plan.h;
    ff.nominal_Nm = plan.u;
  } else {
    // Non-uniform grid: resample the ZOH torques on a 0.25 ms grid.
    const double dt = 2.5e-4;
    ff.nominal_dt_s = dt;
    const double T = plan.t.back() - plan.t[0];
    std::size_t k = 0;
    for (double tt = 0.5 * dt; tt < T; tt += dt) {
      while (k + 1 < plan.u.size() && plan.t[k + 1] - plan.t[0] <= tt) ++k;
      ff.nominal_Nm.push_back(plan.u[k]);
    }
  }
  for (int node : output_nodes) {
    if (node < 0 || node >= static_cast<int>(plan.t.size()))
      throw std::invalid_argument("output node " + std::to_string(node) + " outside the plan");
    const double tt = plan.t[static_cast<std::size_t>(node)] - plan.t[0];
    if (tt <= duration_s + 1e-12) r.output_times_s.push_back(std::min(tt, duration_s));
  }
  return r;
}

double meanAbsoluteError(const std::vector<SagittalState>& reference,
                         const std::vector<SagittalState>& actual) {
  if (reference.size() != actual.size() || reference.empty())
    throw std::invalid_argument("meanAbsoluteError: sizes differ or are zero");
  double sum = 0.0;
  for (std::size_t i = 0; i < reference.size(); ++i)
    for (int k = 0; k < kNumSagittalStates; ++k) sum += std::abs(reference[i][k] - actual[i][k]);
  return sum / static_cast<double>(reference.size() * kNumSagittalStates);
}

}  // namespace pronk::sim
