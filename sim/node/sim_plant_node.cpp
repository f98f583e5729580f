#include "sim_plant_node.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "pronk/msgs/all.hpp"
#include "pronk/services/malformed.hpp"
#include "pronk/services/plant_msgs.hpp"
#include "pronk/services/ros_topics.hpp"
#include "pronk/services/runtime.hpp"
#include "pronk/services/topics.hpp"

namespace pronk::sim {

namespace {
const SagittalState kStanding{0.0, 0.321, 0.0, 0.0, 0.0, 0.0};
}  // namespace

struct SimPlantNode::Topics {
  std::shared_ptr<services::Publisher<pronk_msgs::msg::JointState>> joint_states;
  std::shared_ptr<services::Publisher<pronk_msgs::msg::BaseState>> base_state;
  std::shared_ptr<services::Publisher<pronk_msgs::msg::Diagnostics>> diagnostics;
  std::shared_ptr<services::Publisher<rosgraph_msgs::msg::Clock>> clock;
  std::shared_ptr<services::Subscription<pronk_msgs::msg::EStop>> estop;
  std::shared_ptr<services::Subscription<pronk_msgs::msg::JointCommand>> joint_command;
  std::shared_ptr<services::Subscription<pronk_msgs::msg::FeedforwardProfile>> feedforward;
};

SimPlantNode::SimPlantNode(const SimConfig& config, const SimPlantOptions& options,
                           const std::string& name)
    : services::PlantNode(name),
      config_(config),
      options_(options),
      sim_clock_(options.rtf != 1.0),
      scheduler_({options.max_start_delay_s, false}),
      topics_(std::make_unique<Topics>()) {
  validateSimConfig(config_);
  if (!(options_.rate_hz > 0.0)) throw std::invalid_argument("rate_hz: must be > 0");
  for (int i = 0; i < kNumJoints; ++i) {  // until the first command: the config's PD (standby)
    standby_cmd_.q_ref[i] = config_.joints.spring_rest_rad[i];
    standby_cmd_.kp[i] = config_.kp_default[i];
    standby_cmd_.kd[i] = config_.kd_default[i];
    damping_cmd_.kd[i] = options_.damping_kd;  // kd only: what the bridge sends in DAMPING
  }
  cmd_ = standby_cmd_;
  for (int j = 0; j < kNumJoints; ++j) {
    const int i = sagittalInputForJoint(j);
    if (i < 0) continue;
    ff_limits_.max_abs_torque_Nm[static_cast<std::size_t>(i)] =
        2.0 * config_.joints.torque_limit_Nm[static_cast<std::size_t>(j % kJointsPerLeg)] /
        kSagittalTorqueShare;
  }
}

SimPlantNode::~SimPlantNode() {
  stopLoop();
  topics_.reset();
  ros_.reset();
}

std::string SimPlantNode::mode() const {
  std::lock_guard<std::mutex> lock(mu_);
  return mode_;
}

void SimPlantNode::rejectFeedforward(FeedforwardReject r, const std::string& what) {
  ++ff_rejected_[static_cast<std::size_t>(r)];
  warnFeedforwardRejected(r, what);
}

services::CallbackReturn SimPlantNode::onConfigure() {
  try {
    sim_ = std::make_unique<Simulator>(config_);
    sim_->reset(kStanding);
    services::RosTopicsOptions ro;
    ro.urdf_file = !options_.urdf_file.empty() ? options_.urdf_file : config_.model_file;
    ros_ = std::make_unique<services::RosTopics>(*this, ro);
  } catch (const std::exception& e) {
    logger().error(std::string("configure: ") + e.what());
    sim_.reset();
    ros_.reset();
    return services::CallbackReturn::kFailure;
  }
  {
    std::lock_guard<std::mutex> lock(mu_);
    cmd_ = standby_cmd_;
    have_cmd_ = false;
    ff_active_ = false;
    scheduler_.clear();
    mode_ = "standby";
    plant_T_ = 0.0;
    estop_ = false;
  }
  clearEstopSources();
  // Plant clock (docs/sim.md "DDS process"): T = simulated seconds since configure, monotonic
  // across the reset after a fall. Stamps: rtf 1 -> wall time of the state (epoch + T); any
  // other rtf -> T itself, also on /clock.
  epoch_ns_ = sim_clock_ ? 0 : services::nowNs();
  Topics& t = *topics_;
  t.joint_states = createPublisher<pronk_msgs::msg::JointState>(services::topic::kJointStates,
                                                                services::topic::sensorData());
  t.base_state = createPublisher<pronk_msgs::msg::BaseState>(services::topic::kBaseState,
                                                             services::topic::sensorData());
  t.diagnostics = createPublisher<pronk_msgs::msg::Diagnostics>(services::topic::kDiagnostics,
                                                                services::topic::commands());
  if (sim_clock_)
    t.clock = createPublisher<rosgraph_msgs::msg::Clock>(services::topic::kClock,
                                                         services::topic::commands());
  t.estop = createSubscriptionWithInfo<pronk_msgs::msg::EStop>(
      services::topic::kEstop, services::topic::latched(),
      [this](const pronk_msgs::msg::EStop& m, const services::MessageInfo& info) {
        onEstop(m, info.source_timestamp_ns);
      });
  t.joint_command = createSubscription<pronk_msgs::msg::JointCommand>(
      services::topic::kJointCommand, services::topic::commands(),
      [this](const pronk_msgs::msg::JointCommand& m) { onJointCommand(m); });
  t.feedforward = createSubscription<pronk_msgs::msg::FeedforwardProfile>(
      services::topic::kFeedforward, services::topic::latched(),
      [this](const pronk_msgs::msg::FeedforwardProfile& m) { onFeedforward(m); });
  stop_ = false;
  finished_ = false;
  loop_thread_ = std::thread([this] { loop(); });
  logger().info("configured: real-time sim, rtf " + std::to_string(options_.rtf) + ", " +
                std::to_string(options_.rate_hz) + " Hz, stamps in " +
                (sim_clock_ ? "simulated time (/clock)" : "wall time") + ", watchdog " +
                std::to_string(options_.watchdog_s) + " s");
  return services::CallbackReturn::kSuccess;
}

services::CallbackReturn SimPlantNode::onActivate() {
  active_ = true;
  logger().info("active: executing fresh commands");
  return services::CallbackReturn::kSuccess;
}

services::CallbackReturn SimPlantNode::onDeactivate() {
  active_ = false;
  logger().info("inactive: commands no longer executed");
  return services::CallbackReturn::kSuccess;
}

void SimPlantNode::stopLoop() {
  stop_ = true;
  if (loop_thread_.joinable()) loop_thread_.join();
}

services::CallbackReturn SimPlantNode::onCleanup() {
  stopLoop();
  *topics_ = Topics{};
  ros_.reset();
  sim_.reset();
  return services::CallbackReturn::kSuccess;
}

services::CallbackReturn SimPlantNode::onShutdown() {
  active_ = false;
  stopLoop();
  return services::CallbackReturn::kSuccess;
}

services::CallbackReturn SimPlantNode::onError() {
  active_ = false;
  stopLoop();
  *topics_ = Topics{};
  sim_.reset();
  return services::CallbackReturn::kSuccess;
}

void SimPlantNode::onEstop(const pronk_msgs::msg::EStop& m, int64_t source_timestamp_ns) {
  std::lock_guard<std::mutex> lock(mu_);
  const EstopState s = recordEstop(m, " (damping until a command)");
  if (s.engaged && !s.was)
    estop_src_ns_ = source_timestamp_ns > 0 ? source_timestamp_ns : services::nowNs();
  estop_ = s.engaged;
}

void SimPlantNode::onJointCommand(const pronk_msgs::msg::JointCommand& m) {
  const pronk::JointCommand c = services::fromMsg(m);
  if (!isCommandMode(static_cast<std::uint8_t>(c.mode))) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      ++rejected_mode_;
    }
    warnLimited("cmd.mode",
                "rejected /pronk/joint_command with unknown mode " + std::to_string(int(m.mode())));
    return;
  }
  if (!nonFiniteField(c).empty()) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      ++rejected_nonfinite_;
    }
    warnLimited("cmd.nan",
                "rejected /pronk/joint_command with non-finite values (" + nonFiniteField(c) + ")");
    return;
  }
  const pronk::JointCommand f = foldMode(c);  // the sim's law has no mode
  JointCommand s;
  s.q_ref = f.q_rad;
  s.qd_ref = f.qd_rad_s;
  s.kp = f.kp_Nm_per_rad;
  s.kd = f.kd_Nms_per_rad;
  s.tau_ff = f.tau_Nm;
  std::lock_guard<std::mutex> lock(mu_);
  cmd_ = s;
  have_cmd_ = true;
  cmd_plant_s_ = plant_T_;
  ++accepted_;
}

void SimPlantNode::onFeedforward(const pronk_msgs::msg::FeedforwardProfile& m) {
  // Decoding and the O(size) check on the executor, not the loop.
  services::FeedforwardDecode d = services::decodeFeedforward(m, ff_limits_);
  std::lock_guard<std::mutex> lock(mu_);
  if (!d.ok()) {
    rejectFeedforward(d.reason, d.detail);
    return;
  }
  // EPISODE_START: a streaming plant has no episode; its start is the stamp.
  const double origin_s = static_cast<double>(d.stamp_ns - epoch_ns_) * 1e-9;
  std::string why;
  const FeedforwardReject r =
      scheduler_.offer(std::move(d.profile), d.origin, origin_s, plant_T_, &why);
  if (r != FeedforwardReject::kNone)
    rejectFeedforward(r, "profile " + std::to_string(m.profile_id()) + ": " + why);
}

void SimPlantNode::loop() {
  // The latched /pronk/estop state before the first step (bounded wait), as the bridge does
  // before enabling: every matched publisher's sample (one source each) or estop_wait_s.
  const auto estop_wait_end = std::chrono::steady_clock::now() +
                              std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                  std::chrono::duration<double>(options_.estop_wait_s));
  while (!stop_.load() && std::chrono::steady_clock::now() < estop_wait_end) {
    const int writers = topics_->estop->matchedPublishers();
    const std::size_t sources = estopSourceCount();
    if (writers > 0 && sources >= static_cast<std::size_t>(writers)) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  const double dt = 1.0 / options_.rate_hz;
  const auto wall0 = std::chrono::steady_clock::now();
  auto next_diag = wall0;
  pronk_msgs::msg::JointState js;
  pronk_msgs::msg::BaseState bs;
  std::uint64_t seq = 0;
  GaitEventDetector gait;
  GaitEvents events;            // of the last published sample
  double t_sim = 0.0;           // Simulator time of the last sample
  double clock_offset_s = 0.0;  // plant time of the Simulator's t = 0 (it restarts after a fall)
  while (!stop_.load()) {
    JointCommand c;
    std::int64_t applied_estop_src = 0;
    {
      std::lock_guard<std::mutex> lock(mu_);
      const double t_now = clock_offset_s + t_sim;
      plant_T_ = t_now;
      // Watchdog: a command older than watchdog_s (plant time) ends its lifetime.
      if (have_cmd_ && t_now - cmd_plant_s_ > options_.watchdog_s) {
        have_cmd_ = false;
        ++watchdog_trips_;
        warnLimited("watchdog", "no /pronk/joint_command for " +
                                    std::to_string(options_.watchdog_s) + " s: damping");
      }
      const bool fresh = have_cmd_ && !estop_ && active_.load();
      if (estop_) {
        mode_ = "estop";
        have_cmd_ = false;  // a release waits for a new command
      } else if (fresh) {
        mode_ = "running";
      } else if (std::string(mode_) != "standby") {
        mode_ = "damping";
      }
      const bool standby = std::string(mode_) == "standby";
      // Standby (nothing executed yet, or inactive before the first run): the config's PD; a
      // command received while inactive is held, executed once active and still fresh.
      c = fresh ? cmd_ : standby ? standby_cmd_ : damping_cmd_;
      // The profile runs only with fresh commands and inside its window (as on the bridge):
      // standby, damping and e-stop clear it.
      if (!fresh || (ff_active_ && t_now > ff_end_plant_s_)) {
        if (ff_active_) sim_->setFeedforward(FeedforwardProfile{});
        ff_active_ = false;
      }
      ProfileStart p;
      switch (scheduler_.poll(t_now, events, fresh, &p)) {
        case ProfileScheduler::Outcome::kExpired:
          rejectFeedforward(FeedforwardReject::kExpired,
                            "profile " + std::to_string(p.id) + ": time origin never came");
          break;
        case ProfileScheduler::Outcome::kStart:
          // A past stamp is honoured exactly (t = now - stamp); NEXT_TOUCHDOWN / NEXT_APEX
          // start at the sample where the event was detected.
          try {
            sim_->setFeedforward(p.profile, p.start_s - clock_offset_s);
            ++ff_started_;
            ff_active_ = true;
            ff_end_plant_s_ = p.start_s + p.window_end_s;
          } catch (const std::exception& e) {
            rejectFeedforward(FeedforwardReject::kNonFinite,
                              std::string("not started: ") + e.what());
          }
          break;
        case ProfileScheduler::Outcome::kNone:
          break;
      }
      if (estop_ && estop_src_ns_ != 0) {
        applied_estop_src = estop_src_ns_;
        estop_src_ns_ = 0;
      }
    }
    bool stepped = false;
    {
      std::lock_guard<std::mutex> lock(mu_);
      ++steps_;
    }
    try {
      stepped = sim_->step(dt, c);
    } catch (const std::exception& e) {
      warnLimited("step", std::string("step failed: ") + e.what());
    }
    if (!stepped) {
      warnLimited("fell", "robot fell / integrator failure: resetting to standing");
      clock_offset_s += t_sim + dt;  // the reset restarts the Simulator's time at 0
      sim_->reset(kStanding);
      std::lock_guard<std::mutex> lock(mu_);
      ++falls_;
      if (ff_active_) sim_->setFeedforward(FeedforwardProfile{});
      ff_active_ = false;
    }
    if (applied_estop_src != 0) {  // this step ran with the damping command
      const std::int64_t lat = services::nowNs() - applied_estop_src;
      std::lock_guard<std::mutex> lock(mu_);
      estop_lat_last_ns_ = lat;
      estop_lat_max_ns_ = std::max(estop_lat_max_ns_, lat);
      ++estop_events_;
    }
    const JointStateOut s = sim_->currentState();
    t_sim = s.t_s;
    const double T = clock_offset_s + s.t_s;
    PlantBaseState b = baseStateFromPose(s.base_pose, s.base_twist);
    b.foot_contact = s.contact;
    b.foot_force_z_N = s.foot_force_z_N;
    b.sagittal = s.sagittal;
    events = gait.update(T, b.anyContact(), b.sagittal[4]);
    PlantJointState j;
    j.q_rad = s.q;
    j.qd_rad_s = s.qd;
    j.tau_Nm = s.tau_motor;
    j.spring_torque_Nm = s.spring_torque_Nm;
    const std::int64_t stamp_ns = epoch_ns_ + static_cast<std::int64_t>(std::llround(T * 1e9));
    services::toMsg(j, stamp_ns, ++seq, &js);
    topics_->joint_states->publish(js);
    services::toMsg(b, stamp_ns, &bs);
    topics_->base_state->publish(bs);
    ros_->publishJointState(j, stamp_ns);
    ros_->publishBase(b, stamp_ns);
    if (topics_->clock) {
      rosgraph_msgs::msg::Clock ck;
      ck.clock(services::toTimeMsg(stamp_ns));
      topics_->clock->publish(ck);
    }
    const auto wall_now = std::chrono::steady_clock::now();
    if (wall_now >= next_diag) {
      next_diag = wall_now + std::chrono::milliseconds(100);
      publishDiagnostics(T, std::chrono::duration<double>(wall_now - wall0).count());
    }
    if (options_.duration_s > 0.0 && T >= options_.duration_s) {
      finished_ = true;
      break;
    }
    if (options_.rtf > 0.0) {
      const auto target = wall0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                      std::chrono::duration<double>(T / options_.rtf));
      std::this_thread::sleep_until(target);
    }
  }
  std::uint64_t ff_rej = 0;
  std::lock_guard<std::mutex> lock(mu_);
  for (auto n : ff_rejected_) ff_rej += n;
  logger().info("stopped; clamped commands " + std::to_string(sim_->clampedCommandCount()) +
                ", rejected commands " + std::to_string(rejected_mode_ + rejected_nonfinite_) +
                ", feedforward started " + std::to_string(ff_started_) + ", rejected " +
                std::to_string(ff_rej) + ", watchdog trips " + std::to_string(watchdog_trips_));
}

void SimPlantNode::publishDiagnostics(double T, double wall_s) {
  namespace D = pronk_msgs::msg::Diagnostics_Constants;
  pronk_msgs::msg::Diagnostics d;
  d.stamp(services::now());
  d.component_name("sim");
  const std::uint64_t mal_cmd = services::malformedSamples<pronk_msgs::msg::JointCommand>();
  const std::uint64_t mal_ff = services::malformedSamples<pronk_msgs::msg::FeedforwardProfile>();
  const std::uint64_t mal_estop = services::malformedSamples<pronk_msgs::msg::EStop>();
  bool log_malformed = false;
  {
    std::lock_guard<std::mutex> lock(mu_);
    const std::string m = mode_;
    d.level(m == "estop" ? D::LEVEL_ERROR : m == "damping" ? D::LEVEL_WARN : D::LEVEL_OK);
    d.message("mode " + m);
    auto& v = d.values();
    std::uint64_t ff_rej = mal_ff;
    for (auto n : ff_rejected_) ff_rej += n;
    v.push_back(services::keyValue("seq", std::to_string(++diag_seq_)));
    v.push_back(services::keyValue("mode", m));
    v.push_back(services::keyValue("lifecycle", active_.load() ? "active" : "inactive"));
    v.push_back(services::keyValue("estop", estop_ ? "1" : "0"));
    v.push_back(services::keyValue("watchdog_trips", std::to_string(watchdog_trips_)));
    v.push_back(services::keyValue("commands_accepted", std::to_string(accepted_)));
    v.push_back(services::keyValue("commands_rejected",
                                   std::to_string(rejected_mode_ + rejected_nonfinite_)));
    v.push_back(services::keyValue("commands_rejected.mode", std::to_string(rejected_mode_)));
    v.push_back(
        services::keyValue("commands_rejected.non_finite", std::to_string(rejected_nonfinite_)));
    v.push_back(services::keyValue("feedforward_accepted", std::to_string(ff_started_)));
    v.push_back(services::keyValue("feedforward_rejected", std::to_string(ff_rej)));
    for (int r = 1; r < static_cast<int>(FeedforwardReject::kCount); ++r) {
      std::uint64_t n = ff_rejected_[static_cast<std::size_t>(r)];
      if (FeedforwardReject(r) == FeedforwardReject::kMalformed) n += mal_ff;
      v.push_back(services::keyValue(
          std::string("feedforward_rejected.") + feedforwardRejectName(FeedforwardReject(r)),
          std::to_string(n)));
    }
    v.push_back(services::keyValue("malformed.joint_command", std::to_string(mal_cmd)));
    v.push_back(services::keyValue("malformed.feedforward", std::to_string(mal_ff)));
    v.push_back(services::keyValue("malformed.estop", std::to_string(mal_estop)));
    if (mal_cmd + mal_ff + mal_estop > logged_malformed_) {
      logged_malformed_ = mal_cmd + mal_ff + mal_estop;
      log_malformed = true;
    }
    v.push_back(services::keyValue("estop_events", std::to_string(estop_events_)));
    v.push_back(
        services::keyValue("estop_to_damping_us", std::to_string(estop_lat_last_ns_ / 1000)));
    v.push_back(
        services::keyValue("estop_to_damping_max_us", std::to_string(estop_lat_max_ns_ / 1000)));
    v.push_back(services::keyValue("steps", std::to_string(steps_)));
    v.push_back(services::keyValue("falls", std::to_string(falls_)));
    v.push_back(
        services::keyValue("clamped_commands", std::to_string(sim_->clampedCommandCount())));
    v.push_back(services::keyValue("sim_plant_time_s", std::to_string(T)));
    if (options_.rtf > 0.0) {
      v.push_back(services::keyValue("sim_plant_lag_ms",
                                     std::to_string((wall_s - T / options_.rtf) * 1e3)));
    }
  }
  if (log_malformed)
    warnLimited("malformed", "malformed CDR payloads dropped: joint_command " +
                                 std::to_string(mal_cmd) + ", feedforward " +
                                 std::to_string(mal_ff) + ", estop " + std::to_string(mal_estop));
  topics_->diagnostics->publish(d);
  ros_->publishDiagnostics(d);
}

}  // namespace pronk::sim
