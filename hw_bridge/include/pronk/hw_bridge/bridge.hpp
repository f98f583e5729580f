// Hardware bridge core: a fixed-rate loop between joint-level commands and
// MIT-protocol actuators on up to four CAN buses.
//
// tick(now) is the whole loop body, driven by virtual time in tests and by
// a real-time thread (rt_loop.hpp) in production. Per tick:
//   1. drain replies -> joint states in SI (zero offset, direction, gear),
//   2. fault checks (motor error codes, temperature, missing replies, bus-off,
//      persistent ENOBUFS, hard joint limits) -> latched faults,
//   3. take the latest inputs (joint command, feedforward profile, e-stop,
//      enable / disable / reset requests) without blocking,
//   4. the safety state machine (docs/hw_bridge.md),
//   5. one frame per motor: impedance + feedforward + soft-spring
//      compensation (thesis Eq. 30), soft joint limits, torque clamp.
// No allocation and no exceptions inside tick(); it returns a status code.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "pronk/common/feedforward.hpp"
#include "pronk/common/plant.hpp"
#include "pronk/common/robot_layout.hpp"
#include "pronk/hw_bridge/can_codec.hpp"
#include "pronk/hw_bridge/transport.hpp"

namespace pronk::hw_bridge {

/// One joint's actuator and its calibration. Joint <-> motor maps:
///   q = direction (p_motor - zero_offset_rad) / gear_ratio
///   qd = direction v_motor / gear_ratio,  tau = direction gear_ratio tau_motor
struct JointCalibration {
  int bus = 0;
  int motor_id = 1;
  std::string model = "AK80-9";
  double zero_offset_rad = 0.0;              ///< motor position at joint angle 0
  double direction = 1.0;                    ///< +1 or -1
  double gear_ratio = 1.0;                   ///< joint-side reduction after the actuator output
  double q_min_rad = -3.0, q_max_rad = 3.0;  ///< soft joint limits
  double tau_max_Nm = 18.0;                  ///< joint torque clamp
};

struct SpringCompensation {
  bool enabled = true;
  double kp_Nm_per_rad = 60.0;  ///< thesis Eq. 30
  double kd_Nms_per_rad = 1.0;
  bool include_hips = false;  ///< hips are held by the joint command's PD
};

struct BridgeConfig {
  double rate_Hz = 1000.0;              ///< 500..1000
  double watchdog_timeout_s = 0.05;     ///< input age -> damping
  double reply_timeout_s = 0.02;        ///< motor silent this long -> fault
  double enable_timeout_s = 0.5;        ///< every motor must answer FC within this
  double ramp_s = 1.0;                  ///< startup ramp of gains and torques
  double damping_kd_Nms_per_rad = 1.0;  ///< joint-side damping in damping mode
  double disable_damping_s = 0.3;       ///< damping before exit motor mode
  double disabled_poll_Hz =
      50.0;  ///< DISABLED: all-zero command frames (zero torque) to read states, 0 = silent
  double max_temperature_C = 80.0;
  int enobufs_fault_ticks = 50;            ///< consecutive ticks with a dropped frame -> fault
  double soft_stop_kp_Nm_per_rad = 100.0;  ///< SPIne-style soft stop beyond q limits
  double soft_stop_kd_Nms_per_rad = 0.4;
  double hard_limit_margin_rad = 0.3;        ///< beyond soft limit + margin -> fault
  double max_command_kp_Nm_per_rad = 200.0;  ///< joint-side gains above: command rejected
  double max_command_kd_Nms_per_rad = 10.0;
  double max_command_qd_rad_s = 30.0;
  SpringCompensation spring;
  /// Feedforward profile limits (YAML section `feedforward`); max_abs_torque_Nm is derived from
  /// the joint clamps: torque_limit_factor x tau_max_Nm per 3D joint.
  FeedforwardLimits feedforward;
  double feedforward_torque_limit_factor = 2.0;
  double feedforward_max_start_delay_s = 1.0;  ///< time origin at most this far ahead
  double estop_wait_s =
      1.0;  ///< activate: wait up to this long (from configure) for the latched e-stop
  std::array<JointCalibration, kNumJoints> joints;
  std::vector<can::ActuatorModel> models;  ///< models referenced by joints (built-ins + file)

  /// Throws std::invalid_argument naming the field on inconsistent values.
  void validate() const;
  /// feedforward with max_abs_torque_Nm filled from the joint clamps (sagittal input i limit =
  /// min over its joints of factor x tau_max / kSagittalTorqueShare).
  FeedforwardLimits feedforwardLimits() const;
  /// Period in ns.
  int64_t periodNs() const { return int64_t(1e9 / rate_Hz + 0.5); }
};

/// Joint command (joint frame, SI): the plant contract's (pronk/common/plant.hpp), shared with
/// the sim node.
using pronk::CommandMode;
using pronk::JointCommand;

struct JointStates {
  int64_t stamp_ns = 0;
  std::array<double, kNumJoints> q_rad{};
  std::array<double, kNumJoints> qd_rad_s{};
  std::array<double, kNumJoints> tau_Nm{};
  std::array<double, kNumJoints> temperature_C{};
  std::array<bool, kNumJoints> valid{};  ///< a reply has been received
};

enum class BridgeMode : uint8_t { kDisabled, kEnabling, kDamping, kRunning, kFault, kDisabling };
const char* modeName(BridgeMode m);

/// Latched fault bits (Diagnostics::faults); cleared only by resetFaults().
enum FaultBits : uint32_t {
  kFaultMotorError = 1u << 0,  ///< a motor reported a non-zero error code
  kFaultOverTemperature = 1u << 1,
  kFaultReplyTimeout = 1u << 2,
  kFaultBusOff = 1u << 3,
  kFaultTxQueue = 1u << 4,     ///< persistent ENOBUFS
  kFaultJointLimit = 1u << 5,  ///< beyond soft limit + hard margin
  kFaultEStop = 1u << 6,
  kFaultEnableTimeout = 1u << 7,
  kFaultTransport = 1u << 8,
};

enum class TickStatus { kOk, kFaulted, kTransportError };

struct JointDiagnostics {
  double temperature_C = 0.0;
  uint8_t error_code = 0;
  uint64_t replies = 0;
  uint64_t missed_replies = 0;  ///< ticks where no reply arrived while enabled
  uint64_t clamped_fields = 0;  ///< codec clamps (motor range)
  uint64_t torque_clamps = 0;   ///< joint torque clamp applied
  uint64_t soft_limit_ticks = 0;
  int64_t last_reply_ns = 0;
};

struct Diagnostics {
  BridgeMode mode = BridgeMode::kDisabled;
  uint32_t faults = 0;
  uint32_t fault_joints = 0;  ///< bit i: joint i caused a fault
  bool estop = false;
  bool watchdog_tripped = false;  ///< damping because inputs went stale
  double ramp = 0.0;              ///< 0..1
  std::array<JointDiagnostics, kNumJoints> joints{};
  std::array<BusCounters, kMaxBuses> buses{};
  int num_buses = 0;
  uint64_t ticks = 0;
  uint64_t overruns = 0;  ///< period > 1.5 x nominal (or reported by the runner)
  uint64_t commands_accepted = 0;
  uint64_t commands_rejected = 0;  ///< NaN / out of range
  uint64_t feedforward_accepted = 0;
  uint64_t feedforward_rejected = 0;  ///< sum of feedforward_rejected_by
  std::array<uint64_t, size_t(FeedforwardReject::kCount)> feedforward_rejected_by{};
  uint64_t motor_mode_requests = 0;     ///< enter-motor-mode (FC) frames sent
  uint64_t enabled_command_frames = 0;  ///< command frames sent outside DISABLED
  uint64_t watchdog_trips = 0;
  uint64_t unknown_frames = 0;  ///< replies with an unknown motor id / bad DLC
  int64_t last_period_ns = 0;
  int64_t max_period_ns = 0;
  int64_t min_period_ns = 0;
  int64_t last_tick_cpu_ns = 0;  ///< set by the runner
};

class Bridge {
 public:
  /// Throws std::invalid_argument on an invalid config or a transport with too few buses.
  Bridge(const BridgeConfig& config, CanTransport* transport);

  // ---- inputs (any thread; copied into mailboxes, never blocks tick()) ----
  /// Rejected (false, counted) when a field is NaN or out of range.
  bool setJointCommand(const JointCommand& cmd, int64_t stamp_ns);
  /// Profile starts at start_ns (plant clock). Rejected (false, counted by reason, *check says
  /// why) when checkFeedforward() refuses it or its start lies more than
  /// feedforward_max_start_delay_s ahead of the last tick (or its window already ended).
  /// O(size); call it off the loop thread.
  bool setFeedforward(const FeedforwardProfile& profile, int64_t start_ns,
                      FeedforwardCheck* check = nullptr);
  /// Counts a rejection found before the profile reached the bridge (node: shape, time origin,
  /// malformed payload, expired).
  void countFeedforwardRejection(FeedforwardReject reason);
  void clearFeedforward();
  void setEstop(bool engaged);
  void requestEnable();
  void requestDisable();
  /// Clears latched faults if their cause is gone; returns to damping.
  void resetFaults();

  // ---- loop ----
  TickStatus tick(int64_t now_ns);

  // ---- outputs ----
  BridgeMode mode() const { return mode_; }
  const JointStates& states() const { return states_; }
  const Diagnostics& diagnostics() const { return diag_; }
  /// Thread-safe copies for other threads (updated at the end of each tick).
  void snapshot(JointStates* states, Diagnostics* diag) const;
  /// Last motor-side command sent per joint (tests, logging).
  const can::MitCommand& lastMotorCommand(int joint) const { return last_motor_cmd_[joint]; }
  const BridgeConfig& config() const { return config_; }
  void reportOverrun() { ++diag_.overruns; }
  void setLastTickCpu(int64_t ns) { diag_.last_tick_cpu_ns = ns; }

 private:
  struct Inputs {
    bool has_command = false;
    JointCommand command;
    int64_t command_stamp_ns = 0;
    bool has_ff = false;
    bool ff_changed = false;
    FeedforwardProfile ff;
    int64_t ff_start_ns = 0;
    double ff_end_s = 0.0;
  };
  void readReplies(int64_t now);
  void checkFaults(int64_t now);
  void takeInputs();
  void runStateMachine(int64_t now);
  void sendCommands(int64_t now);
  void sendSpecial(can::Special which);
  void sendZero();
  void latch(uint32_t bits, int joint);
  bool inputsFresh(int64_t now) const;
  void jointToMotor(int j, double q, double qd, double kp, double kd, double tau,
                    can::MitCommand* out) const;

  BridgeConfig config_;
  CanTransport* transport_;
  std::array<const can::ActuatorModel*, kNumJoints> model_{};
  // Demultiplexing: joint index by [bus][motor id], -1 if none.
  std::array<std::array<int8_t, 256>, kMaxBuses> joint_of_{};

  // Mailbox (writers lock; tick try-locks and swaps).
  mutable std::mutex mailbox_mu_;
  Inputs mailbox_;
  std::atomic<bool> estop_{false};
  std::atomic<bool> enable_req_{false}, disable_req_{false}, reset_req_{false};
  std::atomic<uint64_t> rejected_commands_{0};
  std::array<std::atomic<uint64_t>, size_t(FeedforwardReject::kCount)> rejected_ff_{};
  FeedforwardLimits ff_limits_;
  std::atomic<int64_t> last_tick_ns_{0};

  // Loop-owned state.
  Inputs active_;
  BridgeMode mode_ = BridgeMode::kDisabled;
  int64_t mode_since_ns_ = 0;
  int64_t running_since_ns_ = 0;
  int64_t prev_tick_ns_ = -1;
  JointStates states_;
  Diagnostics diag_;
  std::array<int, kNumJoints> tx_fail_streak_{};
  std::array<bool, kNumJoints> replied_this_tick_{};
  std::array<can::MitCommand, kNumJoints> last_motor_cmd_{};
  std::array<double, kNumJoints> hold_q_{};  // damping / ramp reference
  int64_t last_poll_ns_ = -1;

  mutable std::mutex snapshot_mu_;
  JointStates snap_states_;
  Diagnostics snap_diag_;
};

/// Default 12-joint calibration: 4 buses x 3 motors (ids 1 hip, 2 thigh, 3 calf),
/// Go1-like models, direction +1, no offsets; limits around the Go1 ranges.
BridgeConfig defaultBridgeConfig(int num_buses = 4);

}  // namespace pronk::hw_bridge
