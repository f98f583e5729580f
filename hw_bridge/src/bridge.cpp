// Size (~640 lines): one state machine (disabled, enabling, running, damping, fault, disabling)
// and its control loop; the states share the per-joint buffers, so they stay together.
#include "pronk/hw_bridge/bridge.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pronk::hw_bridge {
namespace {

bool finiteAll(const std::array<double, kNumJoints>& a) {
  for (double x : a) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

double restAngle(int j) {
  switch (j % kJointsPerLeg) {
    case kThigh:
      return kRestThighRad;
    case kCalf:
      return kRestCalfRad;
    default:
      return kRestHipRad;
  }
}

}  // namespace

const char* modeName(BridgeMode m) {
  switch (m) {
    case BridgeMode::kDisabled:
      return "disabled";
    case BridgeMode::kEnabling:
      return "enabling";
    case BridgeMode::kDamping:
      return "damping";
    case BridgeMode::kRunning:
      return "running";
    case BridgeMode::kFault:
      return "fault";
    case BridgeMode::kDisabling:
      return "disabling";
  }
  return "?";
}

void BridgeConfig::validate() const {
  auto req = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("bridge config: " + what);
  };
  req(rate_Hz >= 500.0 && rate_Hz <= 1000.0, "rate_Hz must be in [500, 1000]");
  req(watchdog_timeout_s > 0 && watchdog_timeout_s <= 1.0, "watchdog_timeout_s must be in (0, 1]");
  req(reply_timeout_s > 0 && reply_timeout_s <= 1.0, "reply_timeout_s must be in (0, 1]");
  req(enable_timeout_s > 0, "enable_timeout_s must be > 0");
  req(ramp_s >= 0, "ramp_s must be >= 0");
  req(damping_kd_Nms_per_rad >= 0, "damping_kd_Nms_per_rad must be >= 0");
  req(disable_damping_s >= 0, "disable_damping_s must be >= 0");
  req(disabled_poll_Hz >= 0 && disabled_poll_Hz <= rate_Hz,
      "disabled_poll_Hz must be in [0, rate_Hz]");
  req(enobufs_fault_ticks >= 1, "enobufs_fault_ticks must be >= 1");
  req(spring.kp_Nm_per_rad >= 0 && spring.kd_Nms_per_rad >= 0, "spring gains must be >= 0");
  const FeedforwardLimits& f = feedforward;
  req(f.max_columns >= 1 && f.max_columns <= 1024, "feedforward.max_columns must be in [1, 1024]");
  req(f.max_samples >= 1 && f.max_samples <= 100000,
      "feedforward.max_samples must be in [1, 100000]");
  req(f.dt_min_s >= FeedforwardProfile::kMinNominalDt_s && f.dt_min_s <= f.dt_max_s &&
          f.dt_max_s <= 1.0,
      "feedforward.dt_min_s / dt_max_s must satisfy 1e-6 <= dt_min_s <= dt_max_s <= 1");
  req(f.max_window_s > 0 && f.max_window_s <= 10.0, "feedforward.max_window_s must be in (0, 10]");
  req(feedforward_torque_limit_factor > 0 && feedforward_torque_limit_factor <= 10.0,
      "feedforward.torque_limit_factor must be in (0, 10]");
  req(feedforward_max_start_delay_s >= 0 && feedforward_max_start_delay_s <= 10.0,
      "feedforward.max_start_delay_s must be in [0, 10]");
  req(estop_wait_s >= 0 && estop_wait_s <= 10.0, "estop_wait_s must be in [0, 10]");
  for (int j = 0; j < kNumJoints; ++j) {
    const JointCalibration& c = joints[j];
    const std::string n = "joints." + jointNames()[j] + ".";
    req(c.bus >= 0 && c.bus < kMaxBuses, n + "bus must be in [0, 3]");
    req(c.motor_id >= 1 && c.motor_id <= 255, n + "motor_id must be in [1, 255]");
    req(c.direction == 1.0 || c.direction == -1.0, n + "direction must be +1 or -1");
    req(c.gear_ratio > 0, n + "gear_ratio must be > 0");
    req(c.q_min_rad < c.q_max_rad, n + "q_min_rad must be < q_max_rad");
    req(c.tau_max_Nm > 0, n + "tau_max_Nm must be > 0");
    bool found = false;
    for (const auto& m : models) found = found || m.name == c.model;
    req(found, n + "model '" + c.model + "' is not defined");
    for (int k = 0; k < j; ++k) {
      req(!(joints[k].bus == c.bus && joints[k].motor_id == c.motor_id),
          n + "motor_id duplicates " + jointNames()[k] + " on the same bus");
    }
  }
}

FeedforwardLimits BridgeConfig::feedforwardLimits() const {
  FeedforwardLimits l = feedforward;
  l.max_abs_torque_Nm.fill(1e300);
  for (int j = 0; j < kNumJoints; ++j) {
    const int i = sagittalInputForJoint(j);
    if (i < 0) continue;
    l.max_abs_torque_Nm[size_t(i)] =
        std::min(l.max_abs_torque_Nm[size_t(i)],
                 feedforward_torque_limit_factor * joints[j].tau_max_Nm / kSagittalTorqueShare);
  }
  return l;
}

BridgeConfig defaultBridgeConfig(int num_buses) {
  BridgeConfig c;
  c.models = can::builtinModels();
  const int per_bus = (kNumJoints + num_buses - 1) / num_buses;
  for (int j = 0; j < kNumJoints; ++j) {
    JointCalibration& jc = c.joints[j];
    jc.bus = j / per_bus;
    jc.motor_id = 1 + j % per_bus;
    const int kind = j % kJointsPerLeg;
    jc.model = kind == kCalf ? "Go1-calf" : "Go1-hip-thigh";
    jc.tau_max_Nm = kind == kCalf ? 35.55 : 23.7;
    if (kind == kHip) {
      jc.q_min_rad = -0.863;
      jc.q_max_rad = 0.863;
    }
    if (kind == kThigh) {
      jc.q_min_rad = -0.686;
      jc.q_max_rad = 4.501;
    }
    if (kind == kCalf) {
      jc.q_min_rad = -2.818;
      jc.q_max_rad = -0.888;
    }
  }
  return c;
}

Bridge::Bridge(const BridgeConfig& config, CanTransport* transport)
    : config_(config), transport_(transport) {
  config_.validate();
  for (auto& row : joint_of_) row.fill(-1);
  for (int j = 0; j < kNumJoints; ++j) {
    const JointCalibration& c = config_.joints[j];
    if (c.bus >= transport_->numBuses()) {
      throw std::invalid_argument("bridge: joint " + jointNames()[j] + " uses bus " +
                                  std::to_string(c.bus) + " but the transport has " +
                                  std::to_string(transport_->numBuses()));
    }
    for (const auto& m : config_.models) {
      if (m.name == c.model) model_[j] = &m;
    }
    joint_of_[c.bus][c.motor_id] = int8_t(j);
  }
  diag_.num_buses = transport_->numBuses();
  ff_limits_ = config_.feedforwardLimits();
  // Reserve feedforward storage so swapping never has to grow in the loop.
}

bool Bridge::setJointCommand(const JointCommand& cmd, int64_t stamp_ns) {
  bool ok = (cmd.mode == CommandMode::kPd || cmd.mode == CommandMode::kDamping ||
             cmd.mode == CommandMode::kPassive) &&
            finiteAll(cmd.q_rad) && finiteAll(cmd.qd_rad_s) && finiteAll(cmd.kp_Nm_per_rad) &&
            finiteAll(cmd.kd_Nms_per_rad) && finiteAll(cmd.tau_Nm);
  for (int j = 0; ok && j < kNumJoints; ++j) {
    const JointCalibration& c = config_.joints[j];
    const double m = config_.hard_limit_margin_rad;
    ok = cmd.q_rad[j] >= c.q_min_rad - m && cmd.q_rad[j] <= c.q_max_rad + m &&
         std::abs(cmd.qd_rad_s[j]) <= config_.max_command_qd_rad_s && cmd.kp_Nm_per_rad[j] >= 0 &&
         cmd.kp_Nm_per_rad[j] <= config_.max_command_kp_Nm_per_rad && cmd.kd_Nms_per_rad[j] >= 0 &&
         cmd.kd_Nms_per_rad[j] <= config_.max_command_kd_Nms_per_rad &&
         std::abs(cmd.tau_Nm[j]) <= c.tau_max_Nm;
  }
  if (!ok) {
    rejected_commands_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  std::lock_guard<std::mutex> lk(mailbox_mu_);
  mailbox_.has_command = true;
  mailbox_.command = cmd;
  mailbox_.command_stamp_ns = stamp_ns;
  return true;
}

bool Bridge::setFeedforward(const FeedforwardProfile& profile, int64_t start_ns,
                            FeedforwardCheck* check) {
  FeedforwardCheck c = checkFeedforward(profile, ff_limits_);
  if (c.ok()) {
    // Lifetime: the profile must start within the start-delay limit and not be over already.
    const int64_t now = last_tick_ns_.load(std::memory_order_relaxed);
    const double ahead_s = double(start_ns - now) * 1e-9;
    if (ahead_s > config_.feedforward_max_start_delay_s) {
      c.reason = FeedforwardReject::kStartTime;
      c.detail = "time origin " + std::to_string(ahead_s) + " s ahead > " +
                 std::to_string(config_.feedforward_max_start_delay_s) + " s";
    } else if (ahead_s + c.window_end_s < 0.0) {
      c.reason = FeedforwardReject::kStartTime;
      c.detail = "window ended " + std::to_string(-(ahead_s + c.window_end_s)) + " s ago";
    }
  }
  if (check) *check = c;
  if (!c.ok()) {
    countFeedforwardRejection(c.reason);
    return false;
  }
  std::lock_guard<std::mutex> lk(mailbox_mu_);
  mailbox_.ff = profile;  // allocation happens here, in the caller's thread
  mailbox_.ff_start_ns = start_ns;
  mailbox_.ff_end_s = c.window_end_s;  // <= feedforward.max_window_s
  mailbox_.has_ff = true;
  mailbox_.ff_changed = true;
  return true;
}

void Bridge::countFeedforwardRejection(FeedforwardReject reason) {
  const int i = int(reason);
  if (i <= 0 || i >= int(FeedforwardReject::kCount)) return;
  rejected_ff_[size_t(i)].fetch_add(1, std::memory_order_relaxed);
}

void Bridge::clearFeedforward() {
  std::lock_guard<std::mutex> lk(mailbox_mu_);
  mailbox_.has_ff = false;
  mailbox_.ff_changed = true;
}

void Bridge::setEstop(bool engaged) { estop_.store(engaged); }
void Bridge::requestEnable() { enable_req_.store(true); }
void Bridge::requestDisable() { disable_req_.store(true); }
void Bridge::resetFaults() { reset_req_.store(true); }

void Bridge::snapshot(JointStates* states, Diagnostics* diag) const {
  std::lock_guard<std::mutex> lk(snapshot_mu_);
  if (states) *states = snap_states_;
  if (diag) *diag = snap_diag_;
}

void Bridge::latch(uint32_t bits, int joint) {
  diag_.faults |= bits;
  if (joint >= 0) diag_.fault_joints |= 1u << joint;
}

void Bridge::readReplies(int64_t now) {
  replied_this_tick_.fill(false);
  RxFrame rx[64];
  for (int guard = 0; guard < 64; ++guard) {
    const int n = transport_->receive(rx, 64, 0);
    if (n < 0) {
      latch(kFaultTransport, -1);
      return;
    }
    if (n == 0) break;
    for (int k = 0; k < n; ++k) {
      const CanFrame& f = rx[k].frame;
      if (f.id & kErrFlag) continue;  // counted by the transport
      if (f.id != can::kMasterId || f.dlc < 1) {
        ++diag_.unknown_frames;
        continue;
      }
      const int j = joint_of_[rx[k].bus][f.data[0]];
      if (j < 0) {
        ++diag_.unknown_frames;
        continue;
      }
      can::MitReply r;
      if (can::unpackReply(f.data, f.dlc, *model_[j], &r) != can::UnpackStatus::kOk) {
        ++diag_.unknown_frames;
        continue;
      }
      const JointCalibration& c = config_.joints[j];
      states_.q_rad[j] = c.direction * (r.p_rad - c.zero_offset_rad) / c.gear_ratio;
      states_.qd_rad_s[j] = c.direction * r.v_rad_s / c.gear_ratio;
      states_.tau_Nm[j] = c.direction * r.t_Nm * c.gear_ratio;
      if (r.has_temperature) states_.temperature_C[j] = r.temperature_C;
      states_.valid[j] = true;
      JointDiagnostics& d = diag_.joints[j];
      d.temperature_C = states_.temperature_C[j];
      d.error_code = r.has_error_code ? r.error_code : 0;
      ++d.replies;
      d.last_reply_ns = now;
      replied_this_tick_[j] = true;
    }
  }
  states_.stamp_ns = now;
}

void Bridge::checkFaults(int64_t now) {
  const bool motors_on = mode_ == BridgeMode::kDamping || mode_ == BridgeMode::kRunning ||
                         mode_ == BridgeMode::kFault || mode_ == BridgeMode::kDisabling;
  for (int b = 0; b < transport_->numBuses(); ++b) {
    diag_.buses[b] = transport_->counters(b);
  }
  if (mode_ == BridgeMode::kDisabled) return;
  const int64_t reply_to = int64_t(config_.reply_timeout_s * 1e9);
  for (int j = 0; j < kNumJoints; ++j) {
    const JointDiagnostics& d = diag_.joints[j];
    const JointCalibration& c = config_.joints[j];
    if (d.error_code != 0)
      latch(d.error_code == 1 ? kFaultOverTemperature | kFaultMotorError : kFaultMotorError, j);
    if (d.temperature_C > config_.max_temperature_C) latch(kFaultOverTemperature, j);
    if (transport_->counters(c.bus).bus_off) latch(kFaultBusOff, j);
    if (tx_fail_streak_[j] >= config_.enobufs_fault_ticks) latch(kFaultTxQueue, j);
    if (motors_on) {
      if (!replied_this_tick_[j]) ++diag_.joints[j].missed_replies;
      if (now - d.last_reply_ns > reply_to) latch(kFaultReplyTimeout, j);
      const double q = states_.q_rad[j];
      const double m = config_.hard_limit_margin_rad;
      if (states_.valid[j] && (q < c.q_min_rad - m || q > c.q_max_rad + m)) {
        latch(kFaultJointLimit, j);
      }
    }
  }
  if (estop_.load()) latch(kFaultEStop, -1);
}

void Bridge::takeInputs() {
  diag_.commands_rejected = rejected_commands_.load(std::memory_order_relaxed);
  diag_.feedforward_rejected = 0;
  for (size_t i = 0; i < rejected_ff_.size(); ++i) {
    diag_.feedforward_rejected_by[i] = rejected_ff_[i].load(std::memory_order_relaxed);
    diag_.feedforward_rejected += diag_.feedforward_rejected_by[i];
  }
  std::unique_lock<std::mutex> lk(mailbox_mu_, std::try_to_lock);
  if (!lk.owns_lock()) return;  // writer busy: use last inputs, retry next tick
  if (mailbox_.has_command &&
      (!active_.has_command || mailbox_.command_stamp_ns != active_.command_stamp_ns)) {
    active_.has_command = true;
    active_.command = mailbox_.command;
    active_.command_stamp_ns = mailbox_.command_stamp_ns;
    ++diag_.commands_accepted;
  }
  if (mailbox_.ff_changed) {
    mailbox_.ff_changed = false;
    active_.has_ff = mailbox_.has_ff;
    if (mailbox_.has_ff) {
      // Swap (no allocation): the mailbox keeps the old buffers for reuse.
      std::swap(active_.ff, mailbox_.ff);
      active_.ff_start_ns = mailbox_.ff_start_ns;
      active_.ff_end_s = mailbox_.ff_end_s;
      ++diag_.feedforward_accepted;
    }
  }
}

// Only a joint command younger than the watchdog keeps the bridge RUNNING: a feedforward profile
// is executed while RUNNING (inside its bounded window) but never counts as input by itself, so
// without fresh commands the bridge is in damping within watchdog_timeout_s whatever is loaded.
bool Bridge::inputsFresh(int64_t now) const {
  const int64_t wd = int64_t(config_.watchdog_timeout_s * 1e9);
  return active_.has_command && now - active_.command_stamp_ns <= wd;
}

void Bridge::jointToMotor(int j, double q, double qd, double kp, double kd, double tau,
                          can::MitCommand* out) const {
  const JointCalibration& c = config_.joints[j];
  const double g = c.gear_ratio;
  out->p_rad = c.zero_offset_rad + c.direction * g * q;
  out->v_rad_s = c.direction * g * qd;
  out->kp_Nm_per_rad = kp / (g * g);
  out->kd_Nms_per_rad = kd / (g * g);
  out->t_ff_Nm = c.direction * tau / g;
}

void Bridge::sendSpecial(can::Special which) {
  if (which == can::Special::kEnterMotorMode) diag_.motor_mode_requests += kNumJoints;
  for (int j = 0; j < kNumJoints; ++j) {
    CanFrame f;
    f.id = uint32_t(config_.joints[j].motor_id);
    f.dlc = 8;
    can::specialFrame(which, f.data);
    transport_->send(config_.joints[j].bus, f);
  }
}

void Bridge::sendZero() {
  for (int j = 0; j < kNumJoints; ++j) {
    CanFrame f;
    f.id = uint32_t(config_.joints[j].motor_id);
    f.dlc = 8;
    can::zeroCommandFrame(*model_[j], f.data);
    transport_->send(config_.joints[j].bus, f);
    last_motor_cmd_[j] = can::MitCommand{};
  }
}

void Bridge::runStateMachine(int64_t now) {
  const bool disable = disable_req_.exchange(false);
  const bool enable = enable_req_.exchange(false);
  const bool reset = reset_req_.exchange(false);
  diag_.estop = estop_.load();
  auto enter = [&](BridgeMode m) {
    mode_ = m;
    mode_since_ns_ = now;
  };
  switch (mode_) {
    case BridgeMode::kDisabled:
      if (reset && !diag_.estop) {
        diag_.faults = 0;
        diag_.fault_joints = 0;
      }
      if (enable && !diag_.estop) {
        diag_.faults = 0;
        diag_.fault_joints = 0;
        tx_fail_streak_.fill(0);
        for (auto& d : diag_.joints) d.last_reply_ns = -1;
        sendZero();  // "initial kick": zero first
        sendSpecial(can::Special::kEnterMotorMode);
        enter(BridgeMode::kEnabling);
      }
      return;
    case BridgeMode::kEnabling: {
      if (disable) {
        enter(BridgeMode::kDisabling);
        return;
      }
      if (diag_.faults != 0) {
        enter(BridgeMode::kFault);
        return;
      }
      bool all = true;
      for (int j = 0; j < kNumJoints; ++j)
        all = all && diag_.joints[j].last_reply_ns >= mode_since_ns_;
      if (all) {
        hold_q_ = states_.q_rad;
        enter(BridgeMode::kDamping);
        running_since_ns_ = -1;  // ramp pending
        return;
      }
      if (now - mode_since_ns_ > int64_t(config_.enable_timeout_s * 1e9)) {
        latch(kFaultEnableTimeout, -1);
        for (int j = 0; j < kNumJoints; ++j) {
          if (diag_.joints[j].last_reply_ns < mode_since_ns_) diag_.fault_joints |= 1u << j;
        }
        enter(BridgeMode::kFault);
      }
      return;
    }
    case BridgeMode::kDamping:
    case BridgeMode::kRunning:
      if (disable) {
        enter(BridgeMode::kDisabling);
        return;
      }
      if (diag_.faults != 0) {
        enter(BridgeMode::kFault);
        return;
      }
      if (mode_ == BridgeMode::kDamping && inputsFresh(now)) {
        diag_.watchdog_tripped = false;
        if (running_since_ns_ < 0) running_since_ns_ = now;  // full ramp after enable / reset
        enter(BridgeMode::kRunning);
      } else if (mode_ == BridgeMode::kRunning && !inputsFresh(now)) {
        diag_.watchdog_tripped = true;
        ++diag_.watchdog_trips;
        hold_q_ = states_.q_rad;
        enter(BridgeMode::kDamping);
      }
      return;
    case BridgeMode::kFault:
      if (disable) {
        enter(BridgeMode::kDisabling);
        return;
      }
      if (reset && !diag_.estop) {
        diag_.faults = 0;
        diag_.fault_joints = 0;
        tx_fail_streak_.fill(0);
        running_since_ns_ = -1;
        hold_q_ = states_.q_rad;
        enter(BridgeMode::kDamping);  // causes still present re-latch next tick
      }
      return;
    case BridgeMode::kDisabling:
      if (now - mode_since_ns_ >= int64_t(config_.disable_damping_s * 1e9)) {
        sendZero();
        sendSpecial(can::Special::kExitMotorMode);
        enter(BridgeMode::kDisabled);
      }
      return;
  }
}

void Bridge::sendCommands(int64_t now) {
  if (mode_ == BridgeMode::kDisabled) {
    // Motors not in motor mode: an all-zero command makes every drive reply
    // (states stay observable, zero torque even if a drive were in motor mode).
    if (config_.disabled_poll_Hz > 0 && mode_since_ns_ != now &&
        (last_poll_ns_ < 0 || now - last_poll_ns_ >= int64_t(1e9 / config_.disabled_poll_Hz))) {
      last_poll_ns_ = now;
      sendZero();
    }
    return;
  }
  std::array<double, kNumJoints> tau_ff{};
  bool ff_on = false;
  if (mode_ == BridgeMode::kRunning && active_.has_ff) {
    const double t = double(now - active_.ff_start_ns) * 1e-9;
    if (t >= 0.0 && t <= active_.ff_end_s) {
      tau_ff = sagittalToJointTorques(active_.ff.evaluate(t));
      ff_on = true;
    }
  }
  const bool cmd_fresh = active_.has_command && now - active_.command_stamp_ns <=
                                                    int64_t(config_.watchdog_timeout_s * 1e9);
  double ramp = 1.0;
  if (mode_ == BridgeMode::kRunning && config_.ramp_s > 0 && running_since_ns_ >= 0) {
    ramp = std::min(1.0, double(now - running_since_ns_) * 1e-9 / config_.ramp_s);
  }
  diag_.ramp = mode_ == BridgeMode::kRunning ? ramp : 0.0;

  for (int j = 0; j < kNumJoints; ++j) {
    const JointCalibration& c = config_.joints[j];
    const double q_meas = states_.q_rad[j];
    const double qd_meas = states_.qd_rad_s[j];
    CanFrame f;
    f.id = uint32_t(c.motor_id);
    f.dlc = 8;
    if (mode_ == BridgeMode::kEnabling) {
      if (diag_.joints[j].last_reply_ns >= mode_since_ns_) {
        // enabled: damping
      } else {
        if (now > mode_since_ns_ && (now - mode_since_ns_) % 10000000 < config_.periodNs()) {
          can::specialFrame(can::Special::kEnterMotorMode, f.data);  // retry FC every 10 ms
          transport_->send(c.bus, f);
          ++diag_.motor_mode_requests;
        }
        continue;
      }
    }
    double q = q_meas, qd = 0.0, kp = 0.0, kd = config_.damping_kd_Nms_per_rad, tau = 0.0;
    const CommandMode cmode = cmd_fresh ? active_.command.mode : CommandMode::kPd;
    if (mode_ == BridgeMode::kRunning && cmode == CommandMode::kPassive) {
      kd = 0.0;  // zero torque requested
    } else if (mode_ == BridgeMode::kRunning && cmode == CommandMode::kDamping) {
      // damping requested by the caller: same frame as damping mode
    } else if (mode_ == BridgeMode::kRunning) {
      if (cmd_fresh) {
        q = active_.command.q_rad[j];
        qd = active_.command.qd_rad_s[j];
        kp = active_.command.kp_Nm_per_rad[j];
        kd = active_.command.kd_Nms_per_rad[j];
        tau = active_.command.tau_Nm[j];
      } else {
        kd = 0.0;
      }
      if (ff_on) tau += tau_ff[j];
      const bool is_hip = j % kJointsPerLeg == kHip;
      if (config_.spring.enabled && (!is_hip || config_.spring.include_hips)) {
        // Eq. 30 in parallel: ks (q_rest - q) - kds qd, merged into one impedance.
        const double ks = config_.spring.kp_Nm_per_rad, kds = config_.spring.kd_Nms_per_rad;
        const double kp_tot = kp + ks, kd_tot = kd + kds;
        if (kp_tot > 0) q = (kp * q + ks * restAngle(j)) / kp_tot;
        if (kd_tot > 0) qd = kd * qd / kd_tot;
        kp = kp_tot;
        kd = kd_tot;
      }
      if (!cmd_fresh && kp == 0.0 && kd == 0.0) kd = config_.damping_kd_Nms_per_rad;
      // Startup ramp: gains and torque from damping to the full command.
      kp *= ramp;
      kd = ramp * kd + (1.0 - ramp) * config_.damping_kd_Nms_per_rad;
      tau *= ramp;
      // Soft joint limits (SPIne style): no stiffness, soft-stop spring + damping.
      if (states_.valid[j] && (q_meas > c.q_max_rad || q_meas < c.q_min_rad)) {
        const double lim = q_meas > c.q_max_rad ? c.q_max_rad : c.q_min_rad;
        kp = 0.0;
        qd = 0.0;
        kd = config_.soft_stop_kd_Nms_per_rad;
        tau = config_.soft_stop_kp_Nm_per_rad * (lim - q_meas);
        q = q_meas;
        ++diag_.joints[j].soft_limit_ticks;
      }
      // Torque clamp: feedforward, position error and predicted total.
      bool clamped = false;
      if (std::abs(tau) > c.tau_max_Nm) {
        tau = std::copysign(c.tau_max_Nm, tau);
        clamped = true;
      }
      if (kp > 0) {
        const double max_err = c.tau_max_Nm / kp;
        const double err = q - q_meas;
        if (std::abs(err) > max_err) {
          q = q_meas + std::copysign(max_err, err);
          clamped = true;
        }
      }
      const double pred = kp * (q - q_meas) + kd * (qd - qd_meas) + tau;
      if (std::abs(pred) > c.tau_max_Nm) {
        const double excess = pred - std::copysign(c.tau_max_Nm, pred);
        tau = std::clamp(tau - excess, -c.tau_max_Nm, c.tau_max_Nm);
        clamped = true;
      }
      if (clamped) ++diag_.joints[j].torque_clamps;
    }
    can::MitCommand mc;
    jointToMotor(j, q, qd, kp, kd, tau, &mc);
    uint8_t mask = 0;
    if (can::packCommand(mc, *model_[j], f.data, &mask) != can::PackStatus::kOk) {
      // Non-finite state (should not happen): pure damping around nothing.
      jointToMotor(j, 0.0, 0.0, 0.0, config_.damping_kd_Nms_per_rad, 0.0, &mc);
      can::packCommand(mc, *model_[j], f.data, &mask);
    }
    if (mask) ++diag_.joints[j].clamped_fields;
    last_motor_cmd_[j] = mc;
    ++diag_.enabled_command_frames;
    const TxStatus st = transport_->send(c.bus, f);
    if (st == TxStatus::kOk) {
      tx_fail_streak_[j] = 0;
    } else {
      ++tx_fail_streak_[j];  // latest command wins: retried next tick
    }
  }
}

TickStatus Bridge::tick(int64_t now_ns) {
  if (prev_tick_ns_ >= 0) {
    const int64_t period = now_ns - prev_tick_ns_;
    diag_.last_period_ns = period;
    diag_.max_period_ns = std::max(diag_.max_period_ns, period);
    diag_.min_period_ns = diag_.ticks > 1 ? std::min(diag_.min_period_ns, period) : period;
    if (period * 2 > config_.periodNs() * 3) ++diag_.overruns;
  }
  prev_tick_ns_ = now_ns;
  last_tick_ns_.store(now_ns, std::memory_order_relaxed);
  ++diag_.ticks;
  readReplies(now_ns);
  takeInputs();
  checkFaults(now_ns);
  runStateMachine(now_ns);
  sendCommands(now_ns);
  diag_.mode = mode_;
  {
    std::unique_lock<std::mutex> lk(snapshot_mu_, std::try_to_lock);
    if (lk.owns_lock()) {
      snap_states_ = states_;
      snap_diag_ = diag_;
    }
  }
  if (diag_.faults & kFaultTransport) return TickStatus::kTransportError;
  return diag_.faults ? TickStatus::kFaulted : TickStatus::kOk;
}

}  // namespace pronk::hw_bridge
