// Emulated MIT-protocol actuators on a CanTransport (virtual bus or SocketCAN).
//
// Each motor: rotor + load inertia J with viscous damping b, an optional
// parallel spring k (q - q_rest) and constant load torque, driven by the
// firmware impedance law  tau = kp (p_des - p) + kd (v_des - v) + t_ff_filt
// (t_ff low-passed 0.9/0.1 per 25 us firmware cycle), saturated at the
// model's torque range. Integrated with semi-implicit Euler at 25 us.
// Firmware behaviours: a reply to every received frame (state before the
// command is applied, ID CAN_MASTER, motor id in data[0], DLC 6/7/8),
// enter/exit motor mode, set-zero (then silent for zero_silence_s), the
// bgkatz 25 ms command timeout (commands zeroed -> limp), truncating
// quantisation. Fault injection per motor: dropped replies (deterministic
// pseudo-random), late replies, error codes (over temperature, over current,
// ...) with the motor's torque cut, a temperature value, a silent motor.
#pragma once

#include <cstdint>
#include <vector>

#include "pronk/hw_bridge/can_codec.hpp"
#include "pronk/hw_bridge/transport.hpp"
#include "pronk/hw_bridge/virtual_bus.hpp"

namespace pronk::hw_bridge {

struct BridgeConfig;

struct EmulatedMotorParams {
  uint8_t motor_id = 1;
  int bus = 0;
  can::ActuatorModel model;
  double inertia_kgm2 = 0.005;
  double damping_Nms_per_rad = 0.02;
  double spring_Nm_per_rad = 0.0;
  double spring_rest_rad = 0.0;
  double load_torque_Nm = 0.0;
  double initial_p_rad = 0.0;
  int reply_dlc = 8;            ///< 6, 7 (bgkatz) or 8 (T-Motor)
  double timeout_s = 0.025;     ///< firmware CAN timeout, 0 = none
  double zero_silence_s = 1.0;  ///< silence after set-zero
  double temperature_C = 30.0;
  double v_bus_V = 24.0;
  /// true: no internal dynamics; an external plant (e.g. pronk::sim) applies
  /// effectiveCommand() and feeds back the state with setMeasured().
  bool external_dynamics = false;
};

struct MotorFaults {
  double drop_probability = 0.0;   ///< reply dropped with this probability
  int64_t reply_delay_ns = 0;      ///< late replies
  bool silent = false;             ///< no replies, no torque (dead drive)
  uint8_t error_code = 0;          ///< reported in DLC-8 replies; non-zero cuts torque
  double temperature_C = -1000.0;  ///< > -1000 overrides the reported temperature
};

struct EmulatedMotorState {
  double p_rad = 0.0;  ///< as reported (after set-zero offset)
  double v_rad_s = 0.0;
  double tau_Nm = 0.0;  ///< motor torque currently applied
  bool motor_mode = false;
  bool timed_out = false;   ///< limp after the firmware timeout
  can::MitCommand command;  ///< last decoded command ("remembers last command")
  uint64_t commands = 0, enters = 0, exits = 0, zeros = 0, replies = 0, dropped = 0;
  int64_t last_command_ns = 0;
};

class ActuatorEmulator {
 public:
  ActuatorEmulator(CanTransport* transport, std::vector<EmulatedMotorParams> motors,
                   int64_t substep_ns = 25000, uint64_t seed = 1);

  /// Advances the dynamics to now_ns, handles received frames and sends due replies.
  void step(int64_t now_ns);

  int numMotors() const { return int(params_.size()); }
  const EmulatedMotorParams& params(int i) const { return params_[i]; }
  const EmulatedMotorState& state(int i) const { return states_[i]; }
  MotorFaults& faults(int i) { return faults_[i]; }
  /// External torque on motor i's load (e.g. from a plant), N m.
  void setExternalTorque(int i, double tau_Nm) { external_[i] = tau_Nm; }
  /// External-dynamics mode: physical motor-side state for the replies
  /// (the drive reports p_rad - zeroOffset(i)).
  void setMeasured(int i, double p_rad, double v_rad_s, double tau_Nm);
  double zeroOffset(int i) const { return zero_offset_[i]; }
  /// The command the drive currently applies (positions in the drive's zeroed
  /// frame: add zeroOffset(i) for the physical frame); false when it produces
  /// no torque (not in motor mode, timed out, silent, error code set).
  bool effectiveCommand(int i, can::MitCommand* cmd) const;
  /// Index of the motor with this bus and id, or -1.
  int find(int bus, uint8_t id) const;
  uint64_t unknownFrames() const { return unknown_frames_; }

 private:
  struct PendingReply {
    int64_t due_ns;
    int bus;
    CanFrame frame;
  };
  void integrate(int i, double dt_s);
  void handle(int i, const RxFrame& rx, int64_t now_ns);
  double uniform();

  CanTransport* transport_;
  std::vector<EmulatedMotorParams> params_;
  std::vector<EmulatedMotorState> states_;
  std::vector<MotorFaults> faults_;
  std::vector<double> external_;
  std::vector<double> p_true_;  // physical position (without zero offset)
  std::vector<double> zero_offset_;
  std::vector<double> t_ff_filt_;
  std::vector<int64_t> silent_until_ns_;
  FixedRing<PendingReply> pending_;
  int64_t substep_ns_;
  double cached_dt_ = 0.0, cached_alpha_ = 0.0;  // t_ff filter factor for a full substep
  int64_t time_ns_ = -1;
  uint64_t rng_;
  uint64_t unknown_frames_ = 0;
};

/// One emulated drive per joint of `calib`, in joint order (motor i = joint i): its bus, id and
/// actuator model, at the robot's rest posture in motor coordinates (zero offset, direction,
/// gear). Internal dynamics; the sim-backed plant sets external_dynamics itself.
std::vector<EmulatedMotorParams> emulatedMotors(const BridgeConfig& calib);

}  // namespace pronk::hw_bridge
