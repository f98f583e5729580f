#include "dds_continuous_plant.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "pronk/common/plant.hpp"
#include "pronk/services/convert.hpp"

namespace pronk::learner {
namespace {

using namespace std::chrono_literals;
using WallClock = std::chrono::steady_clock;
namespace FfC = pronk_msgs::msg::FeedforwardProfile_Constants;
namespace JsC = pronk_msgs::msg::JointState_Constants;

double wallSince(WallClock::time_point t0) {
  return std::chrono::duration<double>(WallClock::now() - t0).count();
}

bool airborne(const std::array<bool, 4>& c) { return !(c[0] || c[1] || c[2] || c[3]); }

}  // namespace

DdsContinuousPlant::DdsContinuousPlant(services::Node& node, const DdsContinuousOptions& options)
    : node_(node), opt_(options) {
  ff_pub_ = node_.createPublisher<pronk_msgs::msg::FeedforwardProfile>(opt_.feedforward_topic,
                                                                       services::Qos::Latched());
  cmd_pub_ = node_.createPublisher<pronk_msgs::msg::JointCommand>(opt_.joint_command_topic,
                                                                  services::Qos::Default());
  base_sub_ = node_.createSubscription<pronk_msgs::msg::BaseState>(
      opt_.base_state_topic, services::Qos::SensorData(),
      [this](const pronk_msgs::msg::BaseState& m) { onBase(m); });
  joint_sub_ = node_.createSubscription<pronk_msgs::msg::JointState>(
      opt_.joint_states_topic, services::Qos::SensorData(),
      [this](const pronk_msgs::msg::JointState& m) { onJoints(m); });
  if (opt_.command_rate_hz > 0.0) cmd_thread_ = std::thread([this] { commandLoop(); });
}

DdsContinuousPlant::~DdsContinuousPlant() { stopCommands(); }

void DdsContinuousPlant::stopCommands() {
  cmd_stop_ = true;
  if (cmd_thread_.joinable()) cmd_thread_.join();
}

void DdsContinuousPlant::publishCommand() {
  pronk_msgs::msg::JointCommand& c = cmd_;
  c.mode(pronk_msgs::msg::JointCommand_Constants::MODE_PD);
  for (int j = 0; j < kNumJoints; ++j) {
    const auto leg = static_cast<std::size_t>(j / kJointsPerLeg);
    const bool flight =
        flight_q_ && !cmd_contact_[leg] && !(flight_until_touchdown_ && landed_[leg]);
    c.q_ref()[j] = flight ? (*flight_q_)[j] : opt_.hold_q_ref[j];
    c.qd_ref()[j] = 0.0;
    c.kp()[j] = opt_.hold_kp[j];
    c.kd()[j] = opt_.hold_kd[j];
    c.tau_ff()[j] = 0.0;
  }
  c.stamp(services::now());
  c.seq(++cmd_seq_);
  cmd_pub_->publish(c);
}

void DdsContinuousPlant::commandLoop() {
  const auto period = std::chrono::duration_cast<WallClock::duration>(
      std::chrono::duration<double>(1.0 / opt_.command_rate_hz));
  auto next = WallClock::now();
  while (!cmd_stop_.load()) {
    {
      std::lock_guard<std::mutex> lock(cmd_mu_);
      publishCommand();
    }
    next += period;
    if (next < WallClock::now()) next = WallClock::now();  // overloaded: no burst
    std::this_thread::sleep_until(next);
  }
}

double DdsContinuousPlant::toPlant(const builtin_interfaces::msg::Time& t) {
  const std::int64_t ns = services::toNs(t);
  if (!base_ns_) base_ns_ = ns;
  return static_cast<double>(ns - *base_ns_) * 1e-9;
}

std::int64_t DdsContinuousPlant::toStampNs(double t) const {
  return (base_ns_ ? *base_ns_ : 0) + static_cast<std::int64_t>(std::llround(t * 1e9));
}

void DdsContinuousPlant::onBase(const pronk_msgs::msg::BaseState& m) {
  BaseSample s;
  for (int k = 0; k < kNumSagittalStates; ++k) s.x[k] = m.sagittal_state()[k];
  for (int k = 0; k < 4; ++k) s.contact[k] = m.foot_contact()[k];
  s.trunk_z = m.position()[2];
  const auto& q = m.orientation();  // x, y, z, w
  s.roll = std::atan2(2.0 * (q[3] * q[0] + q[1] * q[2]), 1.0 - 2.0 * (q[0] * q[0] + q[1] * q[1]));
  for (double v : s.x)
    if (!std::isfinite(v)) return;  // boundary check: a non-finite sample is never used
  if (!std::isfinite(s.roll) || !std::isfinite(s.trunk_z)) return;
  if (opt_.command_rate_hz > 0.0) {  // flight posture: switch the reference at the event
    std::lock_guard<std::mutex> lock(cmd_mu_);
    if (s.contact != cmd_contact_) {
      cmd_contact_ = s.contact;
      for (std::size_t leg = 0; leg < landed_.size(); ++leg)
        landed_[leg] = landed_[leg] || s.contact[leg];
      if (flight_q_) publishCommand();
    }
  }
  {
    std::lock_guard<std::mutex> lock(mu_);
    s.t = toPlant(m.stamp());
    if (!base_.empty() && s.t <= base_.back().t) {
      ++dropped_out_of_order_;  // duplicate or reordered sample
      return;
    }
    base_.push_back(s);
  }
  cv_.notify_all();
}

void DdsContinuousPlant::onJoints(const pronk_msgs::msg::JointState& m) {
  JointSample s;
  for (int j = 0; j < kNumJoints; ++j) {
    const double p = std::abs(m.effort()[j] * m.velocity()[j]);
    if (!std::isfinite(p)) return;
    s.power_W += p;
    if (m.status()[j] & JsC::STATUS_DISABLED) s.disabled = true;
  }
  std::lock_guard<std::mutex> lock(mu_);
  s.t = toPlant(m.stamp());
  if (!joints_.empty() && s.t <= joints_.back().t) return;
  joints_.push_back(s);
}

DdsContinuousPlant::BaseSample DdsContinuousPlant::lerp(const BaseSample& a, const BaseSample& b,
                                                        double t) {
  if (b.t <= a.t) return b;
  const double w = std::clamp((t - a.t) / (b.t - a.t), 0.0, 1.0);
  BaseSample s = w < 0.5 ? a : b;  // contacts: nearest sample
  s.t = t;
  for (int k = 0; k < kNumSagittalStates; ++k) s.x[k] = a.x[k] + w * (b.x[k] - a.x[k]);
  s.roll = a.roll + w * (b.roll - a.roll);
  return s;
}

bool DdsContinuousPlant::isReset(const BaseSample& a, const BaseSample& b) {
  // 5 m/s and 20 rad/s bound anything the robot does; a reset to standing jumps far more.
  const double dt = b.t - a.t;
  return std::abs(b.x[0] - a.x[0]) > 0.05 + 5.0 * dt ||
         std::abs(b.x[1] - a.x[1]) > 0.05 + 5.0 * dt || std::abs(b.x[2] - a.x[2]) > 0.3 + 20.0 * dt;
}

std::string DdsContinuousPlant::fallReason(const BaseSample& s) const {
  // The sagittal state may be the CoM's (outputs.point com): the sim's fall checks use the trunk.
  if (s.trunk_z < opt_.fall_min_trunk_height_m) return "trunk height below the fall limit";
  if (std::abs(s.x[2]) > opt_.fall_max_abs_pitch_rad) return "|pitch| above the fall limit";
  if (std::abs(s.roll) > opt_.fall_max_abs_roll_rad) return "|roll| above the fall limit";
  return "";
}

void DdsContinuousPlant::resetTo(const SagittalState&) {
  throw std::logic_error(
      "DdsContinuousPlant: a streaming plant cannot be reset to an apex state (start standing)");
}

void DdsContinuousPlant::resetStanding() {
  const auto w0 = WallClock::now();
  double still_since = -1.0;
  std::size_t seen = 0;
  node_.logger().info("waiting for " + opt_.base_state_topic + " and a standing robot");
  std::unique_lock<std::mutex> lock(mu_);
  for (;;) {
    if (services::shutdownRequested()) {
      interrupted_ = true;
      throw std::runtime_error("interrupted while waiting for the robot to stand");
    }
    if (wallSince(w0) > opt_.stand_timeout_s) {
      throw std::runtime_error(base_.empty()
                                   ? "no " + opt_.base_state_topic + " within the stand timeout"
                                   : "robot not standing still within the stand timeout");
    }
    cv_.wait_for(lock, 50ms);
    // The latest joint status (the bridge marks joints DISABLED until it is activated).
    const bool disabled = !joints_.empty() && joints_.back().disabled;
    for (; seen < base_.size(); ++seen) {
      const BaseSample& s = base_[seen];
      const bool still = s.contact[0] && s.contact[1] && s.contact[2] && s.contact[3] &&
                         std::abs(s.x[3]) < 0.02 && std::abs(s.x[4]) < 0.02 &&
                         std::abs(s.x[5]) < 0.1 && fallReason(s).empty() && !disabled &&
                         !joints_.empty();
      if (!still) {
        still_since = -1.0;
      } else if (still_since < 0.0) {
        still_since = s.t;
      }
    }
    if (still_since >= 0.0 && !base_.empty() && base_.back().t - still_since >= opt_.settle_s) {
      next_start_ = base_.back();
      next_t0_ = next_start_.t;
      started_ = true;
      // Keep only what the first stride needs.
      while (base_.size() > 1 && base_.front().t < next_t0_ - 0.05) base_.pop_front();
      while (joints_.size() > 1 && joints_.front().t < next_t0_ - 0.05) joints_.pop_front();
      node_.logger().info("robot standing (z " + std::to_string(next_start_.x[1]) +
                          " m); first stride starts at plant time " + std::to_string(next_t0_) +
                          " s");
      return;
    }
  }
}

learner::StrideResult DdsContinuousPlant::runStride(const learner::StrideSpec& spec) {
  if (!started_) throw std::logic_error("DdsContinuousPlant::runStride before resetStanding");
  const double t0 = next_t0_;
  const BaseSample start = next_start_;
  info_ = StrideInfo{};
  info_.profile_id = ++profile_id_;
  info_.t_start_s = t0;
  info_.weights = spec.profile.weights;
  if (spec.flight_q_rad && opt_.command_rate_hz <= 0.0)
    throw std::invalid_argument("flight posture: needs the hold command (command_rate_hz > 0)");
  {
    std::lock_guard<std::mutex> lock(cmd_mu_);
    if (spec.flight_q_rad) {
      flight_q_ = flightPdReference(*spec.flight_q_rad, opt_.hold_kp, opt_.spring_k,
                                    opt_.spring_rest, opt_.hold_q_ref);
    } else {
      flight_q_.reset();
    }
    flight_until_touchdown_ = spec.flight_until_touchdown;
    landed_ = cmd_contact_;  // a leg on the ground at the stride start has landed
    if (flight_q_ && opt_.command_rate_hz > 0.0) publishCommand();  // from the stride start on
  }

  // The profile applies from the stride start (the apex just detected, in the plant's clock),
  // although it arrives a little later: the plants honour a stamp in the past (t = now - stamp).
  {
    pronk_msgs::msg::FeedforwardProfile m = services::toMsg(spec.profile);
    std::int64_t stamp_ns;
    {
      std::lock_guard<std::mutex> lock(mu_);
      stamp_ns = toStampNs(t0);
    }
    m.stamp(services::toTimeMsg(stamp_ns));
    m.profile_id(info_.profile_id);
    m.time_origin(FfC::TIME_ORIGIN_STAMP);
    ff_pub_->publish(m);
  }

  learner::StrideResult out;
  out.start_state = start.x;
  out.start_time_s = t0;
  std::vector<BaseSample> seg{start};  // this stride's samples, from the start state on
  BaseSample end = start;
  bool done = false;
  // Touchdown / take-off / apex edges: the detector every plant uses (pronk/common/plant.hpp),
  // primed with the stride's start sample.
  GaitEventDetector gait;
  gait.update(start.t, !airborne(start.contact), start.x[4]);
  auto wall_last = WallClock::now();
  std::size_t cursor = 0;
  {
    std::unique_lock<std::mutex> lock(mu_);
    // Samples after the stride start only.
    while (cursor < base_.size() && base_[cursor].t <= t0) ++cursor;
    while (!done) {
      if (services::shutdownRequested()) {
        out.ok = false;
        out.status = "interrupted";
        interrupted_ = true;
        break;
      }
      if (cursor >= base_.size()) {
        if (wallSince(wall_last) > opt_.stream_timeout_s) {
          out.ok = false;
          out.status = "stream lost: no " + opt_.base_state_topic + " for " +
                       std::to_string(opt_.stream_timeout_s) + " s";
          break;
        }
        cv_.wait_for(lock, 50ms);
        continue;
      }
      wall_last = WallClock::now();
      const BaseSample b = base_[cursor++];
      const BaseSample& a = seg.back();
      info_.max_gap_s = std::max(info_.max_gap_s, b.t - a.t);
      const std::string fall = fallReason(b);
      if (!fall.empty() || isReset(a, b)) {
        out.ok = false;
        out.status = "fell: " + (fall.empty() ? std::string("plant reset the robot (state jump at "
                                                            "plant time ") +
                                                    std::to_string(b.t) + " s)"
                                              : fall);
        ++falls_;
        end = a;
        break;
      }
      seg.push_back(b);
      const GaitEvents ev = gait.update(b.t, !airborne(b.contact), b.x[4]);
      if (ev.touchdown && info_.t_touchdown_s < 0.0) info_.t_touchdown_s = b.t - t0;
      if (ev.takeoff) info_.t_takeoff_s = b.t - t0;
      const double tau = b.t - t0;
      const bool past_apex_in_flight =
          info_.t_takeoff_s >= 0.0 && airborne(b.contact) && b.x[4] <= 0.0;
      if (spec.end_at_apex && tau >= spec.min_end_s && (ev.apex || past_apex_in_flight)) {
        // Apex: zd crosses zero from above in flight (crossing time by interpolation), or the
        // robot is already past it, in flight after a take-off, when min_end_s is reached: the
        // in-process plant's rule, so a low hop whose apex comes before min_end_s does not run
        // on to the next apex.
        const double tc = ev.apex ? a.t + (b.t - a.t) * a.x[4] / (a.x[4] - b.x[4]) : b.t;
        end = lerp(a, b, std::max(tc, std::min(b.t, t0 + spec.min_end_s)));
        end.contact = b.contact;
        info_.ended_at_apex = true;
        info_.end_reason = ev.apex ? "apex" : "past apex at min_end_s";
        done = true;
      } else if (tau >= spec.max_end_s) {
        end = lerp(a, b, t0 + spec.max_end_s);
        info_.end_reason = "max_end_s (no apex)";
        done = true;
      }
    }
    if (!done && out.status.rfind("fell", 0) != 0) end = seg.back();  // interrupted / lost
  }
  if (!out.ok) info_.end_reason = out.status;

  // Outputs at the instance times (relative to the stride start), linear interpolation;
  // instances after the end are the end state (the library takes the final apex as the end).
  out.outputs.assign(spec.output_times_s.size(), end.x);
  for (std::size_t i = 0; i < spec.output_times_s.size(); ++i) {
    const double t = t0 + spec.output_times_s[i];
    if (t >= end.t) continue;
    for (std::size_t k = 1; k < seg.size(); ++k) {
      if (seg[k].t >= t) {
        out.outputs[i] = lerp(seg[k - 1], seg[k], t).x;
        break;
      }
    }
  }
  for (const SagittalState& o : out.outputs) {
    for (int k = 0; k < kNumSagittalStates; ++k)
      info_.outputs.push_back(k == 0 ? o[0] - start.x[0] : o[k]);
  }
  out.final_state = end.x;
  out.duration_s = end.t - t0;
  out.distance_m = end.x[0] - start.x[0];
  // Actuator energy: trapezoid over the joint-state stream within [t0, t_end].
  {
    std::lock_guard<std::mutex> lock(mu_);
    const JointSample* prev = nullptr;
    for (const JointSample& j : joints_) {
      if (j.t < t0 || j.t > end.t) continue;
      if (prev) out.energy_J += 0.5 * (prev->power_W + j.power_W) * (j.t - prev->t);
      prev = &j;
      ++info_.joint_samples;
    }
    // Drop what the next stride does not need.
    while (base_.size() > 1 && base_.front().t < end.t - 0.05) base_.pop_front();
    while (joints_.size() > 1 && joints_.front().t < end.t - 0.05) joints_.pop_front();
  }
  const double w = opt_.mass_kg * opt_.gravity_mps2 * out.distance_m;
  out.cot = w > 0.0 ? out.energy_J / w : 0.0;
  info_.base_samples = static_cast<int>(seg.size());
  info_.t_end_s = end.t;
  if (spec.record_trajectory) {
    for (const BaseSample& s : seg) {  // CoM path, >= 2 ms apart, ending at the stride end
      if (s.t >= end.t) break;
      if (&s == &seg.front() && info_.profile_id > 1) continue;  // = the previous stride's end
      if (!out.t_s.empty() && s.t < out.t_s.back() + 0.002 - 1e-9) continue;
      out.t_s.push_back(s.t);
      out.x.push_back(s.x);
    }
    out.t_s.push_back(end.t);
    out.x.push_back(end.x);
  }
  // The next stride starts where this one ended (after a failure the run ends anyway).
  next_t0_ = end.t;
  next_start_ = end;
  return out;
}

}  // namespace pronk::learner
