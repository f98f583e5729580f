// The real-time sim plant as a managed lifecycle node (pronk-sim-node realtime; docs/sim.md
// "DDS process", docs/architecture.md "Plant contract"). Same topics and safety semantics as
// pronk-hw-bridge, through the same plant contract (pronk/common/plant.hpp) and conversion
// layer (pronk/services/plant_msgs.hpp):
//   sub /pronk/joint_command (Default), /pronk/feedforward (Latched), /pronk/estop (Latched)
//   pub /pronk/joint_states, /pronk/base_state (SensorData), /pronk/diagnostics (Default, 10 Hz
//       wall clock), /clock (rtf != 1); ROS 2's /joint_states, /tf, /tf_static,
//       /robot_description, /diagnostics (pronk/services/ros_topics.hpp)
// Lifecycle (as the bridge's): configure = build the plant standing, create the topics, start
// the stepping loop in standby (the config's PD; states published, commands received but not
// executed); activate = execute fresh commands and feedforward; deactivate = damping (kd only)
// if it was running, standby otherwise; cleanup = stop the loop, drop the plant and topics.
// pronk-sim-node realtime configures and activates at start (--autostart activate, default).
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "pronk/common/archive.hpp"
#include "pronk/common/feedforward.hpp"
#include "pronk/common/plant.hpp"
#include "pronk/services/plant_node.hpp"
#include "pronk/sim/episode.hpp"

namespace pronk_msgs::msg {
class JointCommand;
class FeedforwardProfile;
class EStop;
}  // namespace pronk_msgs::msg

namespace pronk::services {
class RosTopics;
}

namespace pronk::sim {

/// Settings of the realtime plant (command line; safety defaults = the bridge's).
struct SimPlantOptions {
  double rtf = 1.0;                ///< real-time factor, 0 = as fast as possible
  double rate_hz = 500.0;          ///< plant step and publication rate
  double duration_s = 0.0;         ///< stop after this plant time, 0 = run until shutdown
  double watchdog_s = 0.1;         ///< command age (plant time) -> damping (= sim_4bus.yaml)
  double damping_kd = 1.0;         ///< N m s / rad, joint side
  double max_start_delay_s = 1.0;  ///< a profile's time origin at most this far ahead
  double estop_wait_s = 1.0;       ///< before the first step: wait for the latched e-stop state
  /// URDF on /robot_description and for /tf_static; empty = the config's model_file (the robot
  /// simulated), else sim/models/ego.urdf.
  std::string urdf_file;

  /// The options a parameters file of node `sim` may set (flat ROS names next to the plant
  /// config's key paths); the realtime flags (--rate-hz, ...) take their ranges from here and
  /// win over the file (docs/sim.md "Config").
  template <class A>
  void serialize(A& a) {
    a.field("rtf", rtf, cfg::in(0, 1000));
    a.field("rate_hz", rate_hz, cfg::in(100, 5000));
    a.field("duration_s", duration_s, cfg::in(0, 1e9));
    a.field("watchdog_s", watchdog_s, cfg::in(1e-3, 1));
    a.field("damping_kd", damping_kd, cfg::in(0, 10));
    a.field("estop_wait_s", estop_wait_s, cfg::in(0, 10));
    a.field("urdf_file", urdf_file);
  }
};

class SimPlantNode : public services::PlantNode {
 public:
  /// Throws pronk::ConfigError (config) or std::invalid_argument (options).
  SimPlantNode(const SimConfig& config, const SimPlantOptions& options,
               const std::string& name = "sim");
  ~SimPlantNode() override;

  /// True once the loop stopped by itself (duration reached).
  bool finished() const { return finished_.load(); }
  /// "standby", "running", "damping" or "estop".
  std::string mode() const;

 protected:
  services::CallbackReturn onConfigure() override;
  services::CallbackReturn onActivate() override;
  services::CallbackReturn onDeactivate() override;
  services::CallbackReturn onCleanup() override;
  services::CallbackReturn onShutdown() override;
  services::CallbackReturn onError() override;

 private:
  void onJointCommand(const pronk_msgs::msg::JointCommand& m);
  void onFeedforward(const pronk_msgs::msg::FeedforwardProfile& m);
  void onEstop(const pronk_msgs::msg::EStop& m, int64_t source_timestamp_ns);
  void rejectFeedforward(FeedforwardReject r, const std::string& what);  // caller holds mu_
  void loop();
  void stopLoop();
  void publishDiagnostics(double T, double wall_s);  // wall_s since the loop started

  const SimConfig config_;
  const SimPlantOptions options_;
  const bool sim_clock_;  // stamps in plant time (rtf != 1), else wall time of the state
  FeedforwardLimits ff_limits_;
  JointCommand standby_cmd_, damping_cmd_;  // sim::JointCommand
  std::unique_ptr<Simulator> sim_;          // built at configure, stepped by the loop thread
  std::thread loop_thread_;
  std::atomic<bool> stop_{false}, finished_{false}, active_{false};
  std::int64_t epoch_ns_ = 0;

  mutable std::mutex mu_;  // everything below
  JointCommand cmd_;       // latest accepted command, mode folded in
  bool have_cmd_ = false;  // a command was received since start / the last trip
  double cmd_plant_s_ = 0.0;
  double plant_T_ = 0.0;  // latest plant time, for command / profile ages
  ProfileScheduler scheduler_;
  bool ff_active_ = false;
  double ff_end_plant_s_ = 0.0;
  bool estop_ = false;
  std::int64_t estop_src_ns_ = 0;  // source stamp of an engage not yet applied
  std::uint64_t accepted_ = 0, rejected_mode_ = 0, rejected_nonfinite_ = 0, ff_started_ = 0,
                watchdog_trips_ = 0, estop_events_ = 0, steps_ = 0, falls_ = 0;
  std::array<std::uint64_t, static_cast<std::size_t>(FeedforwardReject::kCount)> ff_rejected_{};
  std::int64_t estop_lat_last_ns_ = 0, estop_lat_max_ns_ = 0;
  const char* mode_ = "standby";
  std::uint64_t diag_seq_ = 0, logged_malformed_ = 0;

  struct Topics;
  std::unique_ptr<Topics> topics_;
  std::unique_ptr<services::RosTopics> ros_;  // ROS 2's standard topics
};

}  // namespace pronk::sim
