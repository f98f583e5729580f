// pronk-hw-bridge as a lifecycle DDS node: the same topics and semantics as
// the sim's real-time mode, backed by SocketCAN actuators or (for tests) by
// emulated actuators on the in-process virtual bus.
//
//   sub /pronk/joint_command  (Default)    -> Bridge::setJointCommand
//   sub /pronk/feedforward    (Latched)    -> Bridge::setFeedforward (time origin handled here)
//   sub /pronk/estop          (Latched)    -> Bridge::setEstop
//   sub <base_state_input>    (SensorData) -> republished on /pronk/base_state; contacts and
//                                             sagittal zd give touchdown / apex for the profile
//   pub /pronk/joint_states   (SensorData) at the loop rate / joint_state_decimation
//   pub /pronk/diagnostics    (Default)    at diagnostics_rate_Hz
//   pub ROS 2's /joint_states, /tf (odom -> trunk from the base state), /tf_static,
//       /robot_description, /diagnostics (pronk/services/ros_topics.hpp)
// Lifecycle: configure = load calibration, open buses, start the loop
// (motors disabled); activate = enable (zero command, FC, ramp); deactivate =
// orderly disable (damping, zero command, FD); cleanup = stop loop, close buses.
#pragma once

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "pronk/common/plant.hpp"
#include "pronk/hw_bridge/bridge.hpp"
#include "pronk/hw_bridge/calibration.hpp"
#include "pronk/services/plant_node.hpp"

namespace pronk_msgs::msg {
class JointCommand;
class FeedforwardProfile;
class EStop;
class BaseState;
class JointState;
class Diagnostics;
}  // namespace pronk_msgs::msg

namespace pronk::services {
class RosTopics;
}

namespace pronk::hw_bridge {

class VirtualCanNetwork;
class ActuatorEmulator;
class SimPlantLink;
struct SimBackend;

struct HwBridgeNodeOptions {
  std::string calibration_file;
  /// Calibration key assignments "a.b=value" (ROS parameters, then --set), read through the
  /// calibration's field list.
  std::vector<std::string> calibration_overrides;
  std::string backend = "socketcan";  ///< "socketcan", "virtual" (emulated actuators) or
                                      ///< "sim" (emulated drives on the pronk::sim plant)
  std::string sim_config;             ///< sim backend: pronk::sim YAML, empty = defaults
  std::string base_state_input = "/pronk/estimator/base_state";
  int joint_state_decimation = 1;  ///< publish every n-th loop period
  double diagnostics_rate_Hz = 10.0;
  int fifo_priority = 0;  ///< SCHED_FIFO priority of the loop thread, 0 = none
  int cpu = -1;           ///< pin the loop thread, -1 = no
  /// URDF on /robot_description and for /tf_static; empty = sim/models/ego.urdf (the E-Go).
  std::string urdf_file;

  /// The options a parameters file of node `hw_bridge` may set (flat ROS names next to the
  /// calibration's key paths); the flags (--fifo, ...) take their ranges from here and win over
  /// the file (docs/hw_bridge.md).
  template <class A>
  void serialize(A& a) {
    a.choice("backend", backend,
             {{"socketcan", "socketcan"}, {"virtual", "virtual"}, {"sim", "sim"}});
    a.field("sim_config", sim_config);
    a.field("base_state_input", base_state_input);
    a.field("joint_state_decimation", joint_state_decimation, cfg::in(1, 1000));
    a.field("diagnostics_rate_Hz", diagnostics_rate_Hz, cfg::in(0.1, 100));
    a.field("fifo_priority", fifo_priority, cfg::in(0, 99));
    a.field("cpu", cpu, cfg::in(-1, 1023));
    a.field("urdf_file", urdf_file);
  }
};

class HwBridgeNode : public services::PlantNode {
 public:
  explicit HwBridgeNode(const HwBridgeNodeOptions& options, const std::string& name = "hw_bridge");
  ~HwBridgeNode() override;

  /// Bridge access for tests (nullptr unless configured).
  Bridge* bridge() { return bridge_.get(); }
  /// Last / largest e-stop-to-damping time seen (ns, 0 = none): from the e-stop sample's source
  /// timestamp (publisher's CLOCK_REALTIME) to the end of the loop tick that sent damping frames.
  int64_t lastEstopToDampingNs() const { return estop_latency_last_ns_.load(); }
  int64_t maxEstopToDampingNs() const { return estop_latency_max_ns_.load(); }

 protected:
  services::CallbackReturn onConfigure() override;
  services::CallbackReturn onActivate() override;
  services::CallbackReturn onDeactivate() override;
  services::CallbackReturn onCleanup() override;
  services::CallbackReturn onShutdown() override;
  services::CallbackReturn onError() override;

 private:
  void onJointCommand(const pronk_msgs::msg::JointCommand& msg);
  void onFeedforward(const pronk_msgs::msg::FeedforwardProfile& msg);
  void onBaseState(const pronk_msgs::msg::BaseState& msg);
  /// Hands a profile the scheduler released to the Bridge (caller holds ff_mu_).
  void startProfile(const ProfileStart& p);
  void onEstop(const pronk_msgs::msg::EStop& msg, int64_t source_timestamp_ns);
  /// Counts a rejection and logs it at most once per second per reason (suppressed count shown).
  void rejectFeedforward(FeedforwardReject reason, const std::string& what);
  /// The bridge's clock: CLOCK_MONOTONIC, minus t0 with the virtual backend.
  int64_t bridgeNow() const;
  /// A message stamp in the bridge's clock: CLOCK_REALTIME -> monotonic; with the sim backend
  /// stamps are epoch + plant time, so this is stamp - epoch.
  int64_t bridgeTime(int64_t realtime_ns) const;
  /// Stamp of the states published now: the wall clock, or epoch + plant time (sim backend).
  int64_t stampNs() const;
  void loopThread();
  void publisherThread();
  void stopThreads();
  bool waitForMode(BridgeMode wanted, double timeout_s);

  HwBridgeNodeOptions options_;
  HardwareSetup setup_;
  std::unique_ptr<CanTransport> socketcan_;
  std::unique_ptr<VirtualCanNetwork> vnet_;
  std::unique_ptr<ActuatorEmulator> emulator_;
  std::unique_ptr<Bridge> bridge_;
  std::unique_ptr<SimBackend> sim_;  // sim backend only
  std::thread loop_thread_, pub_thread_;
  std::atomic<bool> stop_{false};
  int64_t t0_ns_ = 0;  // virtual backend: monotonic time of virtual t = 0
  // Sim backend plant clock: advanced by one period per executed loop tick; stamps = epoch + it.
  bool sim_clock_ = false;
  std::atomic<int64_t> sim_time_ns_{0};
  int64_t epoch_ns_ = 0;

  // The plant contract (pronk/common/plant.hpp) on the bridge clock in seconds: stamp origins
  // go to the Bridge at once (it holds a future start), touchdown / apex wait for the detector.
  std::mutex ff_mu_;
  std::unique_ptr<ProfileScheduler> scheduler_;
  GaitEventDetector gait_;

  // E-stop: the latest state per source is kept by services::PlantNode.
  std::atomic<uint64_t> estop_samples_{0};
  int64_t estop_sub_created_ns_ = 0;              // monotonic; the activation wait counts from here
  std::atomic<int64_t> estop_engaged_src_ns_{0};  // source stamp of the engage awaiting damping
  std::atomic<int64_t> estop_latency_last_ns_{0}, estop_latency_max_ns_{0};
  std::atomic<uint64_t> estop_events_{0};

  struct Topics;
  std::unique_ptr<Topics> topics_;
  std::unique_ptr<services::RosTopics> ros_;  // ROS 2's standard topics
};

}  // namespace pronk::hw_bridge
