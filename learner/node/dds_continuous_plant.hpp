// DdsContinuousPlant: pronk::learner::ContinuousPlant over the streaming topics of a running plant
// (pronk-sim-node realtime or pronk-hw-bridge), so the library's runContinuous drives a robot
// that never pauses (docs/learner.md, "DDS process", continuous mode).
//
//   sub /pronk/base_state   (SensorData)  sagittal state, foot contacts: stride boundaries, outputs
//   sub /pronk/joint_states (SensorData)  enable status (bridge), actuator power for the CoT
//   pub /pronk/feedforward  (Latched)     one profile per stride, TIME_ORIGIN_STAMP = stride start
//   pub /pronk/joint_command (Default)    hold command (the sim config's default PD) at a fixed
//   rate
//
// The plant clock is the stamp of the plant's own messages (simulated time with /clock, or the
// wall time of the state): every time here is a stamp, never the learner's clock.
#pragma once

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "pronk/common/robot_layout.hpp"
#include "pronk/learner/plant.hpp"
#include "pronk/msgs/all.hpp"
#include "pronk/services/runtime.hpp"

namespace pronk::learner {

struct DdsContinuousOptions {
  /// Standstill (four contacts, |xd|, |zd| < 0.02 m/s, |pitch rate| < 0.1 rad/s, joints enabled;
  /// tight enough that a robot still rising in the bridge's startup ramp is not "standing")
  /// that must last this long in plant time before the first stride.
  double settle_s = 1.5;
  /// Wall-time limits: waiting for standstill, and the longest gap in the base-state stream.
  double stand_timeout_s = 60.0;
  double stream_timeout_s = 5.0;
  /// Hold command (MODE_PD) sent at this wall rate; 0 = none.
  double command_rate_hz = 100.0;
  std::array<double, kNumJoints> hold_kp{}, hold_kd{}, hold_q_ref{};
  /// The plant's parallel springs (the flight posture's PD reference holds against them).
  std::array<double, kNumJoints> spring_k{}, spring_rest{};
  double mass_kg = 12.013;
  double gravity_mps2 = 9.81;
  /// Fall limits (the sim's fall config) and the jump that reveals a plant reset after a fall.
  double fall_min_trunk_height_m = 0.08;
  double fall_max_abs_pitch_rad = 1.2;
  double fall_max_abs_roll_rad = 1.2;
  std::string base_state_topic = "/pronk/base_state";
  std::string joint_states_topic = "/pronk/joint_states";
  std::string feedforward_topic = "/pronk/feedforward";
  std::string joint_command_topic = "/pronk/joint_command";
};

/// What the plant saw in the last stride, beyond learner::StrideResult (for /pronk/stride_result).
struct StrideInfo {
  std::uint64_t profile_id = 0;
  double t_start_s = 0.0;  ///< plant clock (seconds since the first sample)
  double t_end_s = 0.0;
  double t_touchdown_s = -1.0;  ///< since the stride start, first touchdown; -1 none
  double t_takeoff_s = -1.0;    ///< since the stride start, last lift-off of all feet; -1 none
  bool ended_at_apex = false;   ///< false: ended at max_end_s (no apex) or failed
  std::string end_reason;
  int base_samples = 0;
  int joint_samples = 0;
  double max_gap_s = 0.0;  ///< largest base-state sample gap within the stride
  std::vector<double> weights;
  std::vector<double> outputs;  ///< 6 per instance, x relative to the stride start
};

class DdsContinuousPlant final : public learner::ContinuousPlant {
 public:
  DdsContinuousPlant(services::Node& node, const DdsContinuousOptions& options);
  ~DdsContinuousPlant() override;

  /// Waits (wall time <= stand_timeout_s) until the stream runs and the robot stands still for
  /// settle_s; throws std::runtime_error otherwise. The first stride starts at the last sample.
  void resetStanding() override;
  /// A streaming robot cannot be put at an apex state: throws std::logic_error.
  void resetTo(const SagittalState& x0) override;
  /// Publishes the profile (stamp = stride start in the plant clock), follows the stream until
  /// the stride's end (apex after min_end_s, or max_end_s), samples the outputs. A fall, a lost
  /// stream or SIGINT/SIGTERM end the stride with ok = false ("fell: ...", "stream lost ...",
  /// "interrupted").
  learner::StrideResult runStride(const learner::StrideSpec& spec) override;

  const StrideInfo& lastStride() const { return info_; }
  int falls() const { return falls_; }
  bool interrupted() const { return interrupted_; }
  /// Stops the hold command (the plant then keeps / times out the last one).
  void stopCommands();
  /// Plant time of the latest sample and the start of the next stride.
  double nextStrideStart() const { return next_t0_; }

 private:
  struct BaseSample {
    double t = 0.0;
    SagittalState x{};
    std::array<bool, kNumLegs> contact{};
    double roll = 0.0;
    double trunk_z = 0.0;  ///< trunk origin height (BaseState.position), for the fall check
  };
  struct JointSample {
    double t = 0.0;
    double power_W = 0.0;  ///< sum |tau qd|
    bool disabled = false;
  };
  void onBase(const pronk_msgs::msg::BaseState& m);
  void onJoints(const pronk_msgs::msg::JointState& m);
  double toPlant(const builtin_interfaces::msg::Time& t);
  std::int64_t toStampNs(double t) const;
  static BaseSample lerp(const BaseSample& a, const BaseSample& b, double t);
  /// Physically impossible jump between consecutive samples = the plant reset the robot.
  static bool isReset(const BaseSample& a, const BaseSample& b);
  std::string fallReason(const BaseSample& s) const;
  void commandLoop();
  /// Publishes the hold command (cmd_mu_ held): a leg off the ground gets the flight posture.
  void publishCommand();

  services::Node& node_;
  DdsContinuousOptions opt_;
  std::shared_ptr<services::Publisher<pronk_msgs::msg::FeedforwardProfile>> ff_pub_;
  std::shared_ptr<services::Publisher<pronk_msgs::msg::JointCommand>> cmd_pub_;
  std::shared_ptr<services::Subscription<pronk_msgs::msg::BaseState>> base_sub_;
  std::shared_ptr<services::Subscription<pronk_msgs::msg::JointState>> joint_sub_;

  std::mutex mu_;
  std::condition_variable cv_;
  std::optional<std::int64_t> base_ns_;  // stamp of the first sample = plant time 0
  std::deque<BaseSample> base_;          // guarded by mu_, time-ordered
  std::deque<JointSample> joints_;
  long dropped_out_of_order_ = 0;

  std::thread cmd_thread_;
  std::atomic<bool> cmd_stop_{false};
  // Hold command, guarded by cmd_mu_. With a flight posture (StrideSpec::flight_q_rad) a leg
  // whose foot is off the ground tracks it; the command is re-sent at every contact change.
  std::mutex cmd_mu_;
  pronk_msgs::msg::JointCommand cmd_;
  std::uint64_t cmd_seq_ = 0;
  std::optional<std::array<double, kNumJoints>> flight_q_;
  std::array<bool, kNumLegs> cmd_contact_{true, true, true, true};
  bool flight_until_touchdown_ = false;  // StrideSpec::flight_until_touchdown
  std::array<bool, kNumLegs> landed_{};  // legs that touched down since the stride start

  bool started_ = false;
  double next_t0_ = 0.0;
  BaseSample next_start_{};
  std::uint64_t profile_id_ = 0;
  int falls_ = 0;
  bool interrupted_ = false;
  StrideInfo info_;
};

}  // namespace pronk::learner
