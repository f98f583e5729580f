// Size (~660 lines): the bridge's whole DDS face in one class (lifecycle transitions, command /
// feedforward / e-stop / base-state callbacks, the publisher thread, diagnostics); the control
// logic itself is DDS-free in bridge.cpp.
#include "hw_bridge_node.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "pronk/common/config.hpp"
#include "pronk/hw_bridge/emulator.hpp"
#include "pronk/hw_bridge/rt_loop.hpp"
#include "pronk/hw_bridge/socketcan.hpp"
#include "pronk/hw_bridge/virtual_bus.hpp"
#include "pronk/msgs/all.hpp"
#include "pronk/services/malformed.hpp"
#include "pronk/services/plant_msgs.hpp"
#include "pronk/services/ros_topics.hpp"
#include "pronk/services/runtime.hpp"
#include "pronk/services/topics.hpp"
#ifdef PRONK_HW_HAVE_SIM
#include "pronk/hw_bridge/sim_plant.hpp"
#endif

namespace pronk::hw_bridge {

#ifdef PRONK_HW_HAVE_SIM
struct SimBackend {
  sim::SimConfig config;
  std::atomic<int> ready{0};  // 1 plant built in the loop thread, -1 failed
  std::string error;
  std::unique_ptr<sim::Simulator> plant;  // built and used only by the loop thread
  std::unique_ptr<SimPlantLink> link;
  std::mutex mu;  // guards `state` (loop thread writes, publisher reads)
  sim::JointStateOut state;
  int64_t state_time_ns = 0;  // plant clock of `state` (see HwBridgeNode::bridgeNow)
  std::atomic<uint64_t> falls{0};
};
#else
struct SimBackend {};
#endif

using pronk_msgs::msg::BaseState;
using pronk_msgs::msg::EStop;
using pronk_msgs::msg::JointState;
using MsgDiagnostics = pronk_msgs::msg::Diagnostics;
using MsgJointCommand = pronk_msgs::msg::JointCommand;
using MsgFeedforward = pronk_msgs::msg::FeedforwardProfile;

struct HwBridgeNode::Topics {
  std::shared_ptr<services::Publisher<JointState>> joint_states;
  std::shared_ptr<services::Publisher<MsgDiagnostics>> diagnostics;
  std::shared_ptr<services::Publisher<BaseState>> base_state;
  std::shared_ptr<services::Subscription<MsgJointCommand>> joint_command;
  std::shared_ptr<services::Subscription<MsgFeedforward>> feedforward;
  std::shared_ptr<services::Subscription<EStop>> estop;
  std::shared_ptr<services::Subscription<BaseState>> base_state_in;
};

namespace {

int64_t realtimeToMonotonic(int64_t realtime_ns) {
  return monotonicNs() + (realtime_ns - services::nowNs());
}

}  // namespace

HwBridgeNode::HwBridgeNode(const HwBridgeNodeOptions& options, const std::string& name)
    : services::PlantNode(name), options_(options), topics_(std::make_unique<Topics>()) {
  if (options_.backend != "socketcan" && options_.backend != "virtual" &&
      options_.backend != "sim") {
    throw std::invalid_argument("hw_bridge: backend must be 'socketcan', 'virtual' or 'sim'");
  }
#ifndef PRONK_HW_HAVE_SIM
  if (options_.backend == "sim") {
    throw std::invalid_argument("hw_bridge: built without pronk::sim, backend 'sim' unavailable");
  }
#endif
  if (options_.joint_state_decimation < 1)
    throw std::invalid_argument("hw_bridge: joint_state_decimation < 1");
  if (!(options_.diagnostics_rate_Hz > 0))
    throw std::invalid_argument("hw_bridge: diagnostics_rate_Hz <= 0");
}

HwBridgeNode::~HwBridgeNode() {
  stopThreads();
  topics_.reset();
}

services::CallbackReturn HwBridgeNode::onConfigure() {
  try {
    setup_ = loadHardwareSetup(options_.calibration_file, options_.calibration_overrides);
  } catch (const std::exception& e) {
    logger().error(e.what());
    return services::CallbackReturn::kFailure;
  }
  CanTransport* transport = nullptr;
  try {
    if (options_.backend == "socketcan") {
      SocketCanTransport::Options o;
      o.interfaces = setup_.interfaces;
      o.filters.push_back({0u, kEffFlag | kRtrFlag | kSffMask});
      socketcan_ = std::make_unique<SocketCanTransport>(o);
      transport = socketcan_.get();
    } else {
      VirtualCanNetwork::Options o;
      o.num_buses = int(setup_.interfaces.size());
      vnet_ = std::make_unique<VirtualCanNetwork>(o);
      transport = vnet_->createEndpoint();
#ifdef PRONK_HW_HAVE_SIM
      if (options_.backend == "sim") {
        sim_ = std::make_unique<SimBackend>();
        sim_->config = options_.sim_config.empty() ? sim::SimConfig{}
                                                   : sim::loadSimConfig(options_.sim_config);
        sim::validateSimConfig(sim_->config);
        emulator_ =
            std::make_unique<ActuatorEmulator>(vnet_->createEndpoint(), plantMotors(setup_.bridge));
      }
#endif
      if (!sim_)
        emulator_ = std::make_unique<ActuatorEmulator>(vnet_->createEndpoint(),
                                                       emulatedMotors(setup_.bridge), 100000);
    }
    bridge_ = std::make_unique<Bridge>(setup_.bridge, transport);
    scheduler_ = std::make_unique<ProfileScheduler>(
        ProfileScheduler::Options{setup_.bridge.feedforward_max_start_delay_s, true});
    gait_.reset();
    services::RosTopicsOptions ro;
    ro.urdf_file = options_.urdf_file;
    ros_ = std::make_unique<services::RosTopics>(*this, ro);
  } catch (const std::exception& e) {
    logger().error(std::string("configure: ") + e.what());
    bridge_.reset();
    sim_.reset();
    emulator_.reset();
    vnet_.reset();
    socketcan_.reset();
    return services::CallbackReturn::kFailure;
  }
  // Sim backend: the plant clock advances exactly one loop period per executed tick (the bridge,
  // the drives and the simulated robot share it), stamps are epoch + plant time.
  sim_clock_ = sim_ != nullptr;
  sim_time_ns_ = 0;
  epoch_ns_ = services::nowNs();
  Topics& t = *topics_;
  t.joint_states =
      createPublisher<JointState>(services::topic::kJointStates, services::Qos::SensorData());
  t.diagnostics =
      createPublisher<MsgDiagnostics>(services::topic::kDiagnostics, services::Qos::Default());
  t.base_state =
      createPublisher<BaseState>(services::topic::kBaseState, services::Qos::SensorData());
  t.joint_command =
      createSubscription<MsgJointCommand>(services::topic::kJointCommand, services::Qos::Default(),
                                          [this](const MsgJointCommand& m) { onJointCommand(m); });
  t.feedforward =
      createSubscription<MsgFeedforward>(services::topic::kFeedforward, services::Qos::Latched(),
                                         [this](const MsgFeedforward& m) { onFeedforward(m); });
  clearEstopSources();
  estop_samples_ = 0;
  estop_sub_created_ns_ = monotonicNs();
  t.estop =
      createSubscriptionWithInfo<EStop>(services::topic::kEstop, services::Qos::Latched(),
                                        [this](const EStop& m, const services::MessageInfo& info) {
                                          onEstop(m, info.source_timestamp_ns);
                                        });
  if (!options_.base_state_input.empty() &&
      !sim_) {  // the sim backend publishes its own base state
    t.base_state_in =
        createSubscription<BaseState>(options_.base_state_input, services::Qos::SensorData(),
                                      [this](const BaseState& m) { onBaseState(m); });
  }
  stop_ = false;
  t0_ns_ = monotonicNs();
  loop_thread_ = std::thread([this] { loopThread(); });
#ifdef PRONK_HW_HAVE_SIM
  if (sim_) {  // the plant is built in the loop thread (one Simulator per thread)
    while (sim_->ready.load() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (sim_->ready.load() < 0) {
      logger().error("configure: sim plant: " + sim_->error);
      stopThreads();
      bridge_.reset();
      sim_.reset();
      emulator_.reset();
      vnet_.reset();
      t = Topics{};
      ros_.reset();
      return services::CallbackReturn::kFailure;
    }
  }
#endif
  pub_thread_ = std::thread([this] { publisherThread(); });
  logger().info("configured: " + std::to_string(setup_.interfaces.size()) + " bus(es), backend " +
                options_.backend + ", " + std::to_string(int(setup_.bridge.rate_Hz)) + " Hz");
  return services::CallbackReturn::kSuccess;
}

bool HwBridgeNode::waitForMode(BridgeMode wanted, double timeout_s) {
  const int64_t end = monotonicNs() + int64_t(timeout_s * 1e9);
  while (monotonicNs() < end) {
    pronk::hw_bridge::Diagnostics d;
    bridge_->snapshot(nullptr, &d);
    if (d.mode == wanted) return true;
    // Enabled = DAMPING, or already RUNNING when fresh commands were waiting (e.g. a learner's
    // hold command): the bridge may pass DAMPING within one tick, between two polls.
    if (wanted == BridgeMode::kDamping && d.mode == BridgeMode::kRunning) return true;
    if (wanted != BridgeMode::kDisabled && d.mode == BridgeMode::kFault) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return false;
}

services::CallbackReturn HwBridgeNode::onActivate() {
  // The latched /pronk/estop state first (bounded wait): every matched publisher's latest sample
  // must have arrived (one source per publisher assumed) or estop_wait_s must have passed.
  // Counted from the e-stop subscription's creation (configure): discovery starts there.
  const int64_t wait_end = estop_sub_created_ns_ + int64_t(setup_.bridge.estop_wait_s * 1e9);
  for (;;) {
    const size_t sources = estopSourceCount();
    const std::string engaged_by = estopEngagedBy();
    if (!engaged_by.empty()) {
      logger().error("activate refused: /pronk/estop engaged by " + engaged_by +
                     " (release it, then activate)");
      return services::CallbackReturn::kFailure;
    }
    const int writers = topics_->estop->matchedPublishers();
    if (writers > 0 && sources >= size_t(writers)) break;
    if (monotonicNs() >= wait_end) {
      if (writers == 0)
        logger().warn("activate: no /pronk/estop publisher within " +
                      std::to_string(setup_.bridge.estop_wait_s) + " s");
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  bridge_->requestEnable();
  if (!waitForMode(BridgeMode::kDamping, setup_.bridge.enable_timeout_s + 0.5)) {
    pronk::hw_bridge::Diagnostics d;
    bridge_->snapshot(nullptr, &d);
    logger().error(std::string("activate: enabling failed, mode ") + modeName(d.mode) +
                   ", faults 0x" + std::to_string(d.faults));
    bridge_->requestDisable();
    waitForMode(BridgeMode::kDisabled, setup_.bridge.disable_damping_s + 1.0);
    return services::CallbackReturn::kFailure;
  }
  logger().info("active: motors enabled (damping until the first command)");
  return services::CallbackReturn::kSuccess;
}

services::CallbackReturn HwBridgeNode::onDeactivate() {
  bridge_->requestDisable();
  if (!waitForMode(BridgeMode::kDisabled, setup_.bridge.disable_damping_s + 1.0)) {
    logger().error("deactivate: disable did not complete");
    return services::CallbackReturn::kError;
  }
  logger().info("inactive: motors disabled");
  return services::CallbackReturn::kSuccess;
}

void HwBridgeNode::stopThreads() {
  stop_ = true;
  if (loop_thread_.joinable()) loop_thread_.join();
  if (pub_thread_.joinable()) pub_thread_.join();
}

services::CallbackReturn HwBridgeNode::onCleanup() {
  stopThreads();
  Topics& t = *topics_;
  t = Topics{};
  ros_.reset();
  bridge_.reset();
  sim_.reset();
  emulator_.reset();
  vnet_.reset();
  socketcan_.reset();
  return services::CallbackReturn::kSuccess;
}

services::CallbackReturn HwBridgeNode::onShutdown() {
  if (bridge_) {
    bridge_->requestDisable();
    const bool ok = waitForMode(BridgeMode::kDisabled, setup_.bridge.disable_damping_s + 1.0);
    if (ok)
      logger().info("shutdown: motors disabled");
    else
      logger().error("shutdown: disable did not complete");
  }
  return onCleanup();
}

services::CallbackReturn HwBridgeNode::onError() {
  if (bridge_) {
    bridge_->requestDisable();
    waitForMode(BridgeMode::kDisabled, setup_.bridge.disable_damping_s + 1.0);
  }
  onCleanup();
  return services::CallbackReturn::kSuccess;
}

int64_t HwBridgeNode::bridgeNow() const {
  if (sim_clock_) return sim_time_ns_.load();
  return monotonicNs() - (vnet_ ? t0_ns_ : 0);
}

int64_t HwBridgeNode::bridgeTime(int64_t realtime_ns) const {
  if (sim_clock_) return realtime_ns - epoch_ns_;  // stamps are epoch + plant time
  return realtimeToMonotonic(realtime_ns) - (vnet_ ? t0_ns_ : 0);
}

int64_t HwBridgeNode::stampNs() const {
  return sim_clock_ ? epoch_ns_ + sim_time_ns_.load() : services::nowNs();
}

void HwBridgeNode::onJointCommand(const MsgJointCommand& m) {
  if (!bridge_) return;
  if (!bridge_->setJointCommand(services::fromMsg(m), bridgeNow())) {
    warnLimited("joint_command", "joint_command " + std::to_string(m.seq()) +
                                     " rejected (unknown mode, NaN or out of range)");
  }
}

void HwBridgeNode::rejectFeedforward(FeedforwardReject reason, const std::string& what) {
  bridge_->countFeedforwardRejection(reason);
  warnFeedforwardRejected(reason, what);
}

void HwBridgeNode::onEstop(const EStop& m, int64_t source_timestamp_ns) {
  if (!bridge_) return;
  const EstopState s = recordEstop(m);
  if (s.engaged && !s.was)
    estop_engaged_src_ns_.store(source_timestamp_ns > 0 ? source_timestamp_ns : services::nowNs());
  bridge_->setEstop(s.engaged);
  estop_samples_.fetch_add(1);
}

void HwBridgeNode::onFeedforward(const MsgFeedforward& m) {
  if (!bridge_) return;
  services::FeedforwardDecode d = services::decodeFeedforward(m, setup_.bridge.feedforwardLimits());
  if (!d.ok()) {
    rejectFeedforward(d.reason, d.detail);
    return;
  }
  // The hardware has no episode service: episode start = the message stamp.
  const double now_s = double(bridgeNow()) * 1e-9;
  const double origin_s = double(bridgeTime(d.stamp_ns)) * 1e-9;
  std::lock_guard<std::mutex> lk(ff_mu_);
  std::string why;
  const FeedforwardReject r =
      scheduler_->offer(std::move(d.profile), d.origin, origin_s, now_s, &why);
  if (r != FeedforwardReject::kNone) {
    rejectFeedforward(r, "profile " + std::to_string(m.profile_id()) + ": " + why);
    return;
  }
  ProfileStart p;
  if (scheduler_->poll(now_s, GaitEvents{}, true, &p) == ProfileScheduler::Outcome::kStart)
    startProfile(p);  // a stamp origin: the Bridge starts it at start_s itself
}

void HwBridgeNode::startProfile(const ProfileStart& p) {
  FeedforwardCheck c;
  if (!bridge_->setFeedforward(p.profile, std::llround(p.start_s * 1e9), &c)) {
    warnLimited(std::string("feedforward.") + feedforwardRejectName(c.reason),
                "feedforward rejected at its time origin (" +
                    std::string(feedforwardRejectName(c.reason)) + "): profile " +
                    std::to_string(p.id) + ": " + c.detail);
  }
}

void HwBridgeNode::onBaseState(const BaseState& m) {
  if (topics_->base_state) topics_->base_state->publish(m);  // passthrough
  std::int64_t stamp_ns = 0;
  const PlantBaseState b = services::fromMsg(m, &stamp_ns);
  if (ros_) ros_->publishBase(b, stamp_ns);  // /tf odom -> trunk
  std::lock_guard<std::mutex> lk(ff_mu_);
  const GaitEvents ev =
      gait_.update(double(bridgeTime(stamp_ns)) * 1e-9, b.anyContact(), b.sagittal[4]);
  ProfileStart p;
  switch (scheduler_->poll(double(bridgeNow()) * 1e-9, ev, true, &p)) {
    case ProfileScheduler::Outcome::kStart:
      startProfile(p);
      break;
    case ProfileScheduler::Outcome::kExpired:  // its touchdown / apex never came
      rejectFeedforward(
          FeedforwardReject::kExpired,
          "profile " + std::to_string(p.id) + ": no time origin event within max_start_delay_s");
      break;
    case ProfileScheduler::Outcome::kNone:
      break;
  }
}

void HwBridgeNode::loopThread() {
  const std::string rt_msg = setupRealtime(options_.fifo_priority, options_.cpu, false);
  if (options_.fifo_priority > 0 || options_.cpu >= 0) logger().info("loop thread: " + rt_msg);
#ifdef PRONK_HW_HAVE_SIM
  if (sim_) {
    try {
      sim_->plant = std::make_unique<sim::Simulator>(sim_->config);
      sim_->plant->reset({0.0, 0.33, 0.0, 0.0, 0.0, 0.0});  // standing, joints at rest
      sim_->link =
          std::make_unique<SimPlantLink>(emulator_.get(), setup_.bridge, sim_->plant.get());
      sim_->state = sim_->plant->currentState();
      sim_->ready = 1;
    } catch (const std::exception& e) {
      sim_->error = e.what();
      sim_->ready = -1;
      return;
    }
  }
#endif
  LoopStats stats;  // no recording (capacity 0)
  runFixedRate(
      setup_.bridge.periodNs(),
      [this](int64_t now, bool) {
        const int64_t c0 = threadCpuNs();
        if (vnet_) {
          // Virtual backend: bus time = monotonic - t0. Sim backend: plant time, one period per
          // executed tick, so a skipped period delays the plant instead of desynchronising the
          // feedforward clock from the simulated robot.
          const int64_t vt =
              sim_clock_ ? sim_time_ns_.load() + setup_.bridge.periodNs() : now - t0_ns_;
          vnet_->setTime(vt);
          emulator_->step(vt);
#ifdef PRONK_HW_HAVE_SIM
          if (sim_) {
            if (!sim_->link->advance(double(setup_.bridge.periodNs()) * 1e-9)) {
              ++sim_->falls;  // fall or integrator failure: stand the robot up again
              sim_->plant->reset({0.0, 0.33, 0.0, 0.0, 0.0, 0.0});
              sim_->link->syncFromPlant();
            }
            sim_time_ns_.store(vt);
            std::unique_lock<std::mutex> lk(sim_->mu, std::try_to_lock);
            if (lk.owns_lock()) {
              sim_->state = sim_->plant->currentState();
              sim_->state_time_ns = vt;
            }
          }
#endif
          bridge_->tick(vt);
        } else {
          bridge_->tick(now);
        }
        bridge_->setLastTickCpu(threadCpuNs() - c0);
        const int64_t src = estop_engaged_src_ns_.load();
        if (src != 0 && (bridge_->diagnostics().faults & kFaultEStop)) {
          // This tick sent the damping frames (FAULT = damping): publisher write -> frames out.
          const int64_t lat = services::nowNs() - src;
          estop_engaged_src_ns_.store(0);
          estop_latency_last_ns_.store(lat);
          if (lat > estop_latency_max_ns_.load()) estop_latency_max_ns_.store(lat);
          estop_events_.fetch_add(1);
        }
        return !stop_.load();
      },
      stop_, &stats);
#ifdef PRONK_HW_HAVE_SIM
  if (sim_) {
    sim_->link.reset();
    sim_->plant.reset();  // destroyed by the thread that used it
  }
#endif
}

void HwBridgeNode::publisherThread() {
  const int64_t period = setup_.bridge.periodNs() * options_.joint_state_decimation;
  const int64_t diag_period = int64_t(1e9 / options_.diagnostics_rate_Hz);
  int64_t next = monotonicNs(), next_diag = next;
  JointState js;
  pronk::hw_bridge::JointStates s;
  pronk::hw_bridge::Diagnostics d;
  uint64_t seq = 0, diag_seq = 0, logged_malformed = 0;
  while (!stop_.load()) {
    next += period;
    std::this_thread::sleep_for(
        std::chrono::nanoseconds(std::max<int64_t>(0, next - monotonicNs())));
    bridge_->snapshot(&s, &d);
    if (d.mode == BridgeMode::kDisabled && !s.valid[0]) {
      // nothing measured yet
    } else {
      PlantJointState ps;
      for (int j = 0; j < kNumJoints; ++j) {
        ps.q_rad[j] = s.q_rad[j];
        ps.qd_rad_s[j] = s.qd_rad_s[j];
        ps.tau_Nm[j] = s.tau_Nm[j];
        ps.spring_torque_Nm[j] = 0.0;  // not measured on hardware
        ps.temperature_C[j] = float(s.temperature_C[j]);
        uint32_t st = 0;
        const uint8_t ec = d.joints[j].error_code;
        if (ec == 1 || d.joints[j].temperature_C > setup_.bridge.max_temperature_C)
          st |= pronk_msgs::msg::JointState_Constants::STATUS_OVER_TEMPERATURE;
        if (ec == 2) st |= pronk_msgs::msg::JointState_Constants::STATUS_OVER_CURRENT;
        if (ec == 5) st |= pronk_msgs::msg::JointState_Constants::STATUS_ENCODER_FAULT;
        if ((d.faults & kFaultReplyTimeout) && (d.fault_joints & (1u << j)))
          st |= pronk_msgs::msg::JointState_Constants::STATUS_COMM_TIMEOUT;
        const JointCalibration& c = setup_.bridge.joints[j];
        if (s.q_rad[j] < c.q_min_rad || s.q_rad[j] > c.q_max_rad)
          st |= pronk_msgs::msg::JointState_Constants::STATUS_POSITION_LIMIT;
        if (d.mode == BridgeMode::kDisabled || d.mode == BridgeMode::kEnabling)
          st |= pronk_msgs::msg::JointState_Constants::STATUS_DISABLED;
        ps.status[j] = st;
      }
      const int64_t stamp = stampNs();
      services::toMsg(ps, stamp, ++seq, &js);
      topics_->joint_states->publish(js);
      ros_->publishJointState(ps, stamp);
    }
#ifdef PRONK_HW_HAVE_SIM
    if (sim_) {  // base state of the simulated robot (stands in for the estimator)
      BaseState bs;
      {
        std::lock_guard<std::mutex> lk(sim_->mu);
        const sim::JointStateOut& p = sim_->state;
        PlantBaseState b = baseStateFromPose(p.base_pose, p.base_twist);
        b.foot_contact = p.contact;
        b.foot_force_z_N = p.foot_force_z_N;
        b.sagittal = p.sagittal;
        services::toMsg(b, epoch_ns_ + sim_->state_time_ns, &bs);
      }
      onBaseState(bs);  // publishes /pronk/base_state and detects touchdown / apex
    }
#endif
    {
      // A waiting profile expires even when no base state comes (no estimator input).
      std::lock_guard<std::mutex> lk(ff_mu_);
      ProfileStart p;
      if (scheduler_->poll(double(bridgeNow()) * 1e-9, GaitEvents{}, true, &p) ==
          ProfileScheduler::Outcome::kExpired)
        rejectFeedforward(
            FeedforwardReject::kExpired,
            "profile " + std::to_string(p.id) + ": no time origin event within max_start_delay_s");
    }
    const int64_t now = monotonicNs();
    if (now >= next_diag) {
      next_diag += diag_period;
      MsgDiagnostics msg;
      msg.stamp(services::now());
      msg.component_name("hw_bridge");
      const bool fault = d.mode == BridgeMode::kFault;
      msg.level(fault ? pronk_msgs::msg::Diagnostics_Constants::LEVEL_ERROR
                : (d.watchdog_tripped || d.mode == BridgeMode::kDisabled)
                    ? pronk_msgs::msg::Diagnostics_Constants::LEVEL_WARN
                    : pronk_msgs::msg::Diagnostics_Constants::LEVEL_OK);
      msg.message(std::string("mode ") + modeName(d.mode) + (fault ? ", faults latched" : ""));
      auto& v = msg.values();
      v.push_back(services::keyValue("seq", std::to_string(++diag_seq)));
      v.push_back(services::keyValue("mode", modeName(d.mode)));
      v.push_back(services::keyValue("faults", std::to_string(d.faults)));
      v.push_back(services::keyValue("fault_joints", std::to_string(d.fault_joints)));
      v.push_back(services::keyValue("estop", d.estop ? "1" : "0"));
      v.push_back(services::keyValue("watchdog_trips", std::to_string(d.watchdog_trips)));
      v.push_back(services::keyValue("commands_accepted", std::to_string(d.commands_accepted)));
      v.push_back(services::keyValue("commands_rejected", std::to_string(d.commands_rejected)));
      v.push_back(
          services::keyValue("feedforward_accepted", std::to_string(d.feedforward_accepted)));
      const uint64_t malformed_ff = services::malformedSamples<MsgFeedforward>();
      v.push_back(services::keyValue("feedforward_rejected",
                                     std::to_string(d.feedforward_rejected + malformed_ff)));
      for (int r = 1; r < int(FeedforwardReject::kCount); ++r) {
        uint64_t n = d.feedforward_rejected_by[size_t(r)];
        if (FeedforwardReject(r) == FeedforwardReject::kMalformed) n += malformed_ff;
        v.push_back(services::keyValue(
            std::string("feedforward_rejected.") + feedforwardRejectName(FeedforwardReject(r)),
            std::to_string(n)));
      }
      const uint64_t mal_cmd = services::malformedSamples<MsgJointCommand>();
      const uint64_t mal_estop = services::malformedSamples<EStop>();
      v.push_back(services::keyValue("malformed.joint_command", std::to_string(mal_cmd)));
      v.push_back(services::keyValue("malformed.feedforward", std::to_string(malformed_ff)));
      v.push_back(services::keyValue("malformed.estop", std::to_string(mal_estop)));
      if (mal_cmd + malformed_ff + mal_estop > logged_malformed) {
        warnLimited("malformed", "malformed CDR payloads dropped: joint_command " +
                                     std::to_string(mal_cmd) + ", feedforward " +
                                     std::to_string(malformed_ff) + ", estop " +
                                     std::to_string(mal_estop));
        logged_malformed = mal_cmd + malformed_ff + mal_estop;
      }
      v.push_back(services::keyValue("motor_mode_requests", std::to_string(d.motor_mode_requests)));
      v.push_back(
          services::keyValue("enabled_command_frames", std::to_string(d.enabled_command_frames)));
      v.push_back(services::keyValue("estop_events", std::to_string(estop_events_.load())));
      v.push_back(services::keyValue("estop_to_damping_us",
                                     std::to_string(estop_latency_last_ns_.load() / 1000)));
      v.push_back(services::keyValue("estop_to_damping_max_us",
                                     std::to_string(estop_latency_max_ns_.load() / 1000)));
      v.push_back(services::keyValue("ticks", std::to_string(d.ticks)));
      v.push_back(services::keyValue("overruns", std::to_string(d.overruns)));
      v.push_back(services::keyValue("last_period_us", std::to_string(d.last_period_ns / 1000)));
      v.push_back(services::keyValue("max_period_us", std::to_string(d.max_period_ns / 1000)));
      v.push_back(
          services::keyValue("last_tick_cpu_us", std::to_string(d.last_tick_cpu_ns / 1000)));
      v.push_back(services::keyValue("unknown_frames", std::to_string(d.unknown_frames)));
      if (sim_clock_) {  // periods above are in plant time; how far the plant lags the wall clock
        v.push_back(services::keyValue("sim_plant_time_s",
                                       std::to_string(double(sim_time_ns_.load()) * 1e-9)));
        v.push_back(services::keyValue(
            "sim_plant_lag_ms",
            std::to_string(double(services::nowNs() - epoch_ns_ - sim_time_ns_.load()) * 1e-6)));
      }
      for (int j = 0; j < kNumJoints; ++j) {
        const std::string n = jointNames()[j] + ".";
        const auto& jd = d.joints[j];
        v.push_back(services::keyValue(n + "temperature_C", std::to_string(jd.temperature_C)));
        v.push_back(services::keyValue(n + "error_code", can::errorCodeName(jd.error_code)));
        v.push_back(services::keyValue(n + "replies", std::to_string(jd.replies)));
        v.push_back(services::keyValue(n + "missed_replies", std::to_string(jd.missed_replies)));
        v.push_back(services::keyValue(n + "torque_clamps", std::to_string(jd.torque_clamps)));
      }
      for (int b = 0; b < d.num_buses; ++b) {
        const std::string n = "bus" + std::to_string(b) + ".";
        const auto& bc = d.buses[b];
        v.push_back(services::keyValue(n + "tx_frames", std::to_string(bc.tx_frames)));
        v.push_back(services::keyValue(n + "tx_enobufs", std::to_string(bc.tx_no_buffer)));
        v.push_back(services::keyValue(n + "tx_errors", std::to_string(bc.tx_errors)));
        v.push_back(services::keyValue(n + "rx_frames", std::to_string(bc.rx_frames)));
        v.push_back(services::keyValue(n + "rx_error_frames", std::to_string(bc.rx_error_frames)));
        v.push_back(services::keyValue(n + "bus_off", bc.bus_off ? "1" : "0"));
      }
      topics_->diagnostics->publish(msg);
      ros_->publishDiagnostics(msg);
    }
  }
}

}  // namespace pronk::hw_bridge
