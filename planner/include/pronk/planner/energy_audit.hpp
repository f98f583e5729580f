// Energy audit of a plan on the planner's own model (issue 13, docs/energy.md), split like
// the sim's (pronk/sim/energy_audit.hpp) so plan and robot compare term by term.
//
// The planner's energy (thesis, the NLP objective numerator): E = sum_{n in stance} h sum_i
// |u_n,i thetadot_i(x_n)|, the left-rectangle rule at the nodes. With zero-order-hold torques
// the exact work of interval n is u_n,i (theta_i(x_n+1) - theta_i(x_n)); both are reported.
// The model has massless legs (no leg kinetic energy, no impact), no damping, no friction:
// over stance, delta (trunk energy) + delta (spring energy) = motor work (residual = RK4).
#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "pronk/common/plan.hpp"

namespace pronk::planner {

struct PlanEnergyAudit {
  using Joints = std::array<double, 4>;  ///< hind_thigh, hind_calf, front_thigh, front_calf
  Joints motor_pos_J{}, motor_neg_J{};   ///< planner definition (left rectangle), by sign
  Joints motor_exact_pos_J{}, motor_exact_neg_J{};  ///< exact ZOH interval work, by sign
  Joints spring_J{};               ///< work of the springs on the joints (= -delta V)
  double spring_stored_J = 0.0;    ///< sum of intervals where the spring takes energy
  double spring_returned_J = 0.0;  ///< ... where it gives energy back
  double energy_planner_J = 0.0;   ///< planner definition (= plan.energy_J)
  double motor_exact_abs_J = 0.0, motor_exact_net_J = 0.0;
  /// integral |u thetadot| along the model's own motion on 32 RK4 sub-steps per interval
  /// (the planner's definition with h -> 0; the NLP's left rectangle underestimates it).
  double motor_fine_abs_J = 0.0;
  double trunk_energy_touchdown_J = 0.0, trunk_energy_takeoff_J = 0.0;
  double spring_pe_touchdown_J = 0.0, spring_pe_takeoff_J = 0.0;
  double stance_time_s = 0.0, flight_time_s = 0.0;
  double distance_m = 0.0, cot = 0.0;
  /// (delta trunk energy + delta spring energy over stance) - exact motor work.
  double residual_J = 0.0;
};

/// Recomputes the plan's stance kinematics with its own parameters (plan.params).
PlanEnergyAudit auditPlan(const Plan& plan);

/// Flat (name, value) list with the sim audit's names where the quantity is the same.
std::vector<std::pair<std::string, double>> planEnergyAuditTerms(const PlanEnergyAudit& a);

}  // namespace pronk::planner
