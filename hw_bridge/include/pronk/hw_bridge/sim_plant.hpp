// Hardware-in-the-loop: emulated drives (ActuatorEmulator with
// external_dynamics) backed by the pronk::sim plant. Each advance() takes the
// command every drive currently applies (decoded from its CAN frames, with
// the firmware's quantisation, timeout and faults), maps it to the joint
// frame with the calibration, advances the simulated robot by dt holding it,
// and feeds the joint state back to the drives (motor frame) for their
// replies. The bridge on the other side of the bus cannot tell it from the
// real robot, so the whole stack (bridge, DDS node, learner) can run against
// the simulated quadruped.
#pragma once

#include <cstdint>

#include "pronk/hw_bridge/bridge.hpp"
#include "pronk/hw_bridge/emulator.hpp"
#include "pronk/sim/episode.hpp"

namespace pronk::hw_bridge {

/// Emulated drives for `calib`, in joint order, external dynamics, at the plant's rest posture.
std::vector<EmulatedMotorParams> plantMotors(const BridgeConfig& calib);

class SimPlantLink {
 public:
  /// `emu` must hold plantMotors(calib) (motor i = joint i). Throws std::invalid_argument
  /// otherwise.
  SimPlantLink(ActuatorEmulator* emu, const BridgeConfig& calib, sim::Simulator* plant);

  /// Drives' commands -> plant step of dt_s -> drives' measured state.
  /// Returns false when the plant reports a fall or integrator failure.
  bool advance(double dt_s);
  /// Pushes the plant's current joint state into the drives (after a reset).
  void syncFromPlant();
  const sim::JointCommand& lastPlantCommand() const { return cmd_; }
  uint64_t steps() const { return steps_; }

 private:
  ActuatorEmulator* emu_;
  BridgeConfig calib_;
  sim::Simulator* plant_;
  sim::JointCommand cmd_{};
  uint64_t steps_ = 0;
};

}  // namespace pronk::hw_bridge
