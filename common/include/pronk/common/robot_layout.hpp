// Joint layout and the one place where sagittal (2D) quantities map onto the
// 12 joints of the 3D robot. Shared by planner output, sim, learner and
// hardware bridge.
//
// Frames: world x forward, y left, z up. Pitch and every sagittal joint angle
// are rotations about +y (right hand), so positive pitch is nose down and a
// positive thigh angle swings the foot backward (-x), as in the Go1 URDF.
// Knee (calf) angles are negative with the knee behind the hip.
#pragma once

#include <array>
#include <cmath>
#include <string>

namespace pronk {

constexpr int kNumLegs = 4;
constexpr int kJointsPerLeg = 3;
constexpr int kNumJoints = kNumLegs * kJointsPerLeg;
/// Sagittal inputs of the reduced model: [hind_thigh, hind_calf, front_thigh, front_calf].
constexpr int kNumSagittalInputs = 4;
/// Sagittal outputs/state: [x, z, pitch, xd, zd, pitch_rate] in m, m, rad, m/s, m/s, rad/s.
constexpr int kNumSagittalStates = 6;

/// Unitree ordering: legs FR, FL, RR, RL; per leg hip (abduction), thigh, calf.
enum Leg : int { kFR = 0, kFL = 1, kRR = 2, kRL = 3 };
enum LegJoint : int { kHip = 0, kThigh = 1, kCalf = 2 };
enum SagittalInputIndex : int { kHindThigh = 0, kHindCalf = 1, kFrontThigh = 2, kFrontCalf = 3 };

constexpr int jointIndex(int leg, int joint) { return leg * kJointsPerLeg + joint; }
constexpr bool isFrontLeg(int leg) { return leg == kFR || leg == kFL; }

inline const std::array<std::string, kNumJoints>& jointNames() {
  static const std::array<std::string, kNumJoints> names = {
      "FR_hip", "FR_thigh", "FR_calf", "FL_hip", "FL_thigh", "FL_calf",
      "RR_hip", "RR_thigh", "RR_calf", "RL_hip", "RL_thigh", "RL_calf"};
  return names;
}

inline const std::array<std::string, kNumSagittalInputs>& sagittalInputNames() {
  static const std::array<std::string, kNumSagittalInputs> names = {"hind_thigh", "hind_calf",
                                                                    "front_thigh", "front_calf"};
  return names;
}

/// Spring rest posture shared by planner and sim: foot directly below the
/// hip, knee bent 90 degrees pointing backward (thigh +45 deg, calf -90 deg).
constexpr double kRestThighRad = M_PI / 4.0;
constexpr double kRestCalfRad = -M_PI / 2.0;
constexpr double kRestHipRad = 0.0;

/// Sagittal index (0..3) driving 3D joint `joint_index`, or -1 for hip abduction.
constexpr int sagittalInputForJoint(int joint_index) {
  const int leg = joint_index / kJointsPerLeg;
  const int j = joint_index % kJointsPerLeg;
  if (j == kHip) return -1;
  const int base = isFrontLeg(leg) ? kFrontThigh : kHindThigh;
  return base + (j == kCalf ? 1 : 0);
}

/// The sagittal model lumps the left and right leg of a pair into one leg
/// with twice the stiffness and torque limits; each 3D joint therefore carries
/// half of the sagittal torque. Hip abduction gets no sagittal torque (held by PD).
constexpr double kSagittalTorqueShare = 0.5;

inline std::array<double, kNumJoints> sagittalToJointTorques(
    const std::array<double, kNumSagittalInputs>& tau_sagittal) {
  std::array<double, kNumJoints> tau{};
  for (int i = 0; i < kNumJoints; ++i) {
    const int s = sagittalInputForJoint(i);
    tau[i] = s < 0 ? 0.0 : kSagittalTorqueShare * tau_sagittal[s];
  }
  return tau;
}

/// Inverse of the mapping above: sums each left/right pair.
inline std::array<double, kNumSagittalInputs> jointToSagittalTorques(
    const std::array<double, kNumJoints>& tau) {
  std::array<double, kNumSagittalInputs> s{};
  for (int i = 0; i < kNumJoints; ++i) {
    const int k = sagittalInputForJoint(i);
    if (k >= 0) s[k] += tau[i];
  }
  return s;
}

/// Sagittal joint angle of a pair = mean of its left and right 3D joint angles.
inline std::array<double, kNumSagittalInputs> jointToSagittalAngles(
    const std::array<double, kNumJoints>& q) {
  std::array<double, kNumSagittalInputs> s{};
  for (int i = 0; i < kNumJoints; ++i) {
    const int k = sagittalInputForJoint(i);
    if (k >= 0) s[k] += 0.5 * q[i];
  }
  return s;
}

}  // namespace pronk
