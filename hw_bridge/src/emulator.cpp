#include "pronk/hw_bridge/emulator.hpp"

#include "pronk/hw_bridge/bridge.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pronk::hw_bridge {

ActuatorEmulator::ActuatorEmulator(CanTransport* transport, std::vector<EmulatedMotorParams> motors,
                                   int64_t substep_ns, uint64_t seed)
    : transport_(transport),
      params_(std::move(motors)),
      states_(params_.size()),
      faults_(params_.size()),
      external_(params_.size(), 0.0),
      p_true_(params_.size()),
      zero_offset_(params_.size(), 0.0),
      t_ff_filt_(params_.size(), 0.0),
      silent_until_ns_(params_.size(), 0),
      pending_(4096),
      substep_ns_(substep_ns),
      rng_(seed ? seed : 1) {
  if (substep_ns_ <= 0) throw std::invalid_argument("ActuatorEmulator: substep_ns must be > 0");
  cached_dt_ = double(substep_ns_) * 1e-9;
  cached_alpha_ = std::pow(0.9, cached_dt_ / 25e-6);
  for (std::size_t i = 0; i < params_.size(); ++i) {
    const auto& p = params_[i];
    if (p.bus < 0 || p.bus >= transport_->numBuses()) {
      throw std::invalid_argument("ActuatorEmulator: motor bus out of range");
    }
    if (find(p.bus, p.motor_id) != int(i)) {
      throw std::invalid_argument("ActuatorEmulator: duplicate motor id on a bus");
    }
    if (!(p.inertia_kgm2 > 0)) throw std::invalid_argument("ActuatorEmulator: inertia must be > 0");
    p_true_[i] = p.initial_p_rad;
    states_[i].p_rad = p.initial_p_rad;
  }
}

int ActuatorEmulator::find(int bus, uint8_t id) const {
  for (std::size_t i = 0; i < params_.size(); ++i) {
    if (params_[i].bus == bus && params_[i].motor_id == id) return int(i);
  }
  return -1;
}

double ActuatorEmulator::uniform() {
  // xorshift64*: deterministic for a given seed.
  rng_ ^= rng_ >> 12;
  rng_ ^= rng_ << 25;
  rng_ ^= rng_ >> 27;
  return double((rng_ * 2685821657736338717ULL) >> 11) * (1.0 / 9007199254740992.0);
}

void ActuatorEmulator::setMeasured(int i, double p_rad, double v_rad_s, double tau_Nm) {
  p_true_[i] = p_rad;
  states_[i].p_rad = p_rad - zero_offset_[i];
  states_[i].v_rad_s = v_rad_s;
  states_[i].tau_Nm = tau_Nm;
}

bool ActuatorEmulator::effectiveCommand(int i, can::MitCommand* cmd) const {
  const EmulatedMotorState& S = states_[i];
  const MotorFaults& F = faults_[i];
  const bool active = S.motor_mode && !S.timed_out && !F.silent && F.error_code == 0;
  *cmd = active ? S.command : can::MitCommand{};
  return active;
}

void ActuatorEmulator::integrate(int i, double dt) {
  const EmulatedMotorParams& P = params_[i];
  EmulatedMotorState& S = states_[i];
  const MotorFaults& F = faults_[i];
  const double p = p_true_[i] - zero_offset_[i];
  double tau = 0.0;
  const bool active = S.motor_mode && !S.timed_out && !F.silent && F.error_code == 0;
  // Firmware low-pass on t_ff (0.9 / 0.1 per 25 us cycle) -> exact for dt = 25 us.
  const double a = std::abs(dt - cached_dt_) < 1e-12 ? cached_alpha_ : std::pow(0.9, dt / 25e-6);
  t_ff_filt_[i] = a * t_ff_filt_[i] + (1.0 - a) * (active ? S.command.t_ff_Nm : 0.0);
  if (active) {
    const can::MitCommand& c = S.command;
    tau = c.kp_Nm_per_rad * (c.p_rad - p) + c.kd_Nms_per_rad * (c.v_rad_s - S.v_rad_s) +
          t_ff_filt_[i];
    tau = std::clamp(tau, -P.model.t_max_Nm, P.model.t_max_Nm);
  }
  const double acc =
      (tau - P.damping_Nms_per_rad * S.v_rad_s -
       P.spring_Nm_per_rad * (p_true_[i] - P.spring_rest_rad) + P.load_torque_Nm + external_[i]) /
      P.inertia_kgm2;
  S.v_rad_s += acc * dt;
  p_true_[i] += S.v_rad_s * dt;
  S.p_rad = p_true_[i] - zero_offset_[i];
  S.tau_Nm = tau;
}

void ActuatorEmulator::handle(int i, const RxFrame& rx, int64_t now_ns) {
  const EmulatedMotorParams& P = params_[i];
  EmulatedMotorState& S = states_[i];
  MotorFaults& F = faults_[i];
  if (F.silent) return;
  if (now_ns < silent_until_ns_[i]) return;  // busy after set-zero: frames ignored
  // Reply packed before the frame is parsed (state before the command).
  can::MitReply r;
  r.motor_id = P.motor_id;
  r.p_rad = S.p_rad;
  r.v_rad_s = S.v_rad_s;
  r.t_Nm = S.tau_Nm;
  r.v_bus_V = P.v_bus_V;
  r.temperature_C = F.temperature_C > -1000.0 ? F.temperature_C : P.temperature_C;
  r.error_code = F.error_code;
  PendingReply pr;
  pr.due_ns = now_ns + F.reply_delay_ns;
  pr.bus = P.bus;
  pr.frame.id = can::kMasterId;
  pr.frame.dlc = uint8_t(can::packReply(r, P.model, P.reply_dlc, pr.frame.data));

  can::Special sp;
  if (can::isSpecialFrame(rx.frame.data, rx.frame.dlc, &sp)) {
    switch (sp) {
      case can::Special::kEnterMotorMode:
        S.motor_mode = true;
        S.timed_out = false;
        S.last_command_ns = now_ns;
        ++S.enters;
        break;
      case can::Special::kExitMotorMode:
        S.motor_mode = false;
        ++S.exits;
        break;
      case can::Special::kSetZero:
        zero_offset_[i] = p_true_[i];
        S.p_rad = 0.0;
        silent_until_ns_[i] = now_ns + int64_t(P.zero_silence_s * 1e9);
        ++S.zeros;
        break;
    }
  } else if (rx.frame.dlc == 8) {
    S.command = can::unpackCommand(rx.frame.data, P.model);
    S.last_command_ns = now_ns;
    S.timed_out = false;
    ++S.commands;
  } else {
    ++unknown_frames_;
    return;  // malformed: firmware ignores (no reply for DLC != 8 in this model)
  }
  if (F.drop_probability > 0.0 && uniform() < F.drop_probability) {
    ++S.dropped;
    return;
  }
  if (!pending_.push(pr)) ++S.dropped;
}

void ActuatorEmulator::step(int64_t now_ns) {
  if (time_ns_ < 0) time_ns_ = now_ns;
  // Dynamics up to now, in firmware-sized substeps; timeout checked per substep.
  while (time_ns_ < now_ns) {
    const int64_t h = std::min(substep_ns_, now_ns - time_ns_);
    time_ns_ += h;
    for (int i = 0; i < numMotors(); ++i) {
      EmulatedMotorState& S = states_[i];
      const double to = params_[i].timeout_s;
      if (S.motor_mode && !S.timed_out && to > 0 &&
          time_ns_ - S.last_command_ns > int64_t(to * 1e9)) {
        S.timed_out = true;
        S.command = can::MitCommand{};  // zero_commands(): limp
      }
      if (!params_[i].external_dynamics) integrate(i, double(h) * 1e-9);
    }
  }
  RxFrame rx[64];
  for (;;) {
    const int n = transport_->receive(rx, 64, 0);
    if (n <= 0) break;
    for (int k = 0; k < n; ++k) {
      if (rx[k].frame.id & kErrFlag) continue;
      const int i = find(rx[k].bus, uint8_t(rx[k].frame.id & kSffMask));
      if (i < 0 || (rx[k].frame.id & ~kSffMask) != 0 || (rx[k].frame.id & kSffMask) > 0xFF) {
        ++unknown_frames_;
        continue;
      }
      handle(i, rx[k], now_ns);
    }
  }
  // Send due replies in order (late ones wait in the queue).
  std::size_t n = pending_.size();
  for (std::size_t k = 0; k < n; ++k) {
    PendingReply pr = pending_.front();
    pending_.pop();
    if (pr.due_ns <= now_ns) {
      const TxStatus st = transport_->send(pr.bus, pr.frame);
      const int i = find(pr.bus, pr.frame.data[0]);
      if (i >= 0) {
        if (st == TxStatus::kOk)
          ++states_[i].replies;
        else
          ++states_[i].dropped;
      }
    } else {
      pending_.push(pr);
    }
  }
}

std::vector<EmulatedMotorParams> emulatedMotors(const BridgeConfig& calib) {
  std::vector<EmulatedMotorParams> motors;
  for (int j = 0; j < kNumJoints; ++j) {
    const JointCalibration& c = calib.joints[j];
    EmulatedMotorParams p;
    p.motor_id = uint8_t(c.motor_id);
    p.bus = c.bus;
    for (const auto& m : calib.models) {
      if (m.name == c.model) p.model = m;
    }
    const int k = j % kJointsPerLeg;
    const double rest = k == kThigh ? kRestThighRad : k == kCalf ? kRestCalfRad : kRestHipRad;
    p.initial_p_rad = c.zero_offset_rad + c.direction * c.gear_ratio * rest;
    motors.push_back(p);
  }
  return motors;
}

}  // namespace pronk::hw_bridge
