#include "pronk/hw_bridge/sim_plant.hpp"

#include <stdexcept>

namespace pronk::hw_bridge {

std::vector<EmulatedMotorParams> plantMotors(const BridgeConfig& calib) {
  std::vector<EmulatedMotorParams> motors = emulatedMotors(calib);
  for (EmulatedMotorParams& p : motors) p.external_dynamics = true;
  return motors;
}

SimPlantLink::SimPlantLink(ActuatorEmulator* emu, const BridgeConfig& calib, sim::Simulator* plant)
    : emu_(emu), calib_(calib), plant_(plant) {
  if (emu_->numMotors() != kNumJoints) throw std::invalid_argument("SimPlantLink: need 12 drives");
  for (int j = 0; j < kNumJoints; ++j) {
    if (emu_->find(calib_.joints[j].bus, uint8_t(calib_.joints[j].motor_id)) != j ||
        !emu_->params(j).external_dynamics) {
      throw std::invalid_argument("SimPlantLink: drive " + std::to_string(j) +
                                  " does not match the calibration (use plantMotors())");
    }
  }
  syncFromPlant();
}

void SimPlantLink::syncFromPlant() {
  const sim::JointStateOut s = plant_->currentState();
  for (int j = 0; j < kNumJoints; ++j) {
    const JointCalibration& c = calib_.joints[j];
    const double g = c.gear_ratio;
    emu_->setMeasured(j, c.zero_offset_rad + c.direction * g * s.q[j], c.direction * g * s.qd[j],
                      c.direction * s.tau_motor[j] / g);
  }
}

bool SimPlantLink::advance(double dt_s) {
  for (int j = 0; j < kNumJoints; ++j) {
    const JointCalibration& c = calib_.joints[j];
    const double g = c.gear_ratio;
    can::MitCommand m;
    emu_->effectiveCommand(j, &m);  // zero command when the drive produces no torque
    const double p_phys = m.p_rad + emu_->zeroOffset(j);
    cmd_.q_ref[j] = c.direction * (p_phys - c.zero_offset_rad) / g;
    cmd_.qd_ref[j] = c.direction * m.v_rad_s / g;
    cmd_.kp[j] = m.kp_Nm_per_rad * g * g;
    cmd_.kd[j] = m.kd_Nms_per_rad * g * g;
    cmd_.tau_ff[j] = c.direction * m.t_ff_Nm * g;
  }
  const bool ok = plant_->step(dt_s, cmd_);
  ++steps_;
  syncFromPlant();
  return ok;
}

}  // namespace pronk::hw_bridge
