// Energy audit of one episode (issue 13, docs/energy.md): where the plant's energy goes,
// computed from the plant's own forces at every evaluation of the fixed-step integrator and
// integrated with the integrator's steps (the trapezoid of its explicit energy quadratures,
// so the motor and passive sums equal EpisodeResult::motor_work_J / passive_work_J).
//
// Balance (test SimEnergyAudit.*):
//   E_end - E_start = sum_j W_motor_j + W_damping + W_friction + W_stop_dissipation
//                     + W_contact_damping + W_contact_friction + residual
// with E = kinetic + gravity + parallel springs + joint stops + contact (Hunt-Crossley
// elastic part 0.4 k d^2.5). The conservative exchanges (springs, stop elasticity, contact
// elasticity) are reported too: their work is minus the change of their potential.
// Stance / flight: an evaluation is "stance" when any foot penetrates the terrain.
#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "pronk/common/robot_layout.hpp"

namespace pronk::sim {

struct EnergyAudit {
  using Joints = std::array<double, kNumJoints>;
  bool available = false;  ///< false on the CVODE path (integrator.method cvode_bdf)
  // Motor work per joint (Unitree order), split by sign of tau qd and by phase.
  Joints motor_pos_stance_J{}, motor_neg_stance_J{}, motor_pos_flight_J{}, motor_neg_flight_J{};
  Joints feedforward_J{};  ///< net work of the feedforward part tau_ff (before the clamp)
  Joints pd_J{};           ///< net work of tau_motor - tau_ff (PD and saturation)
  Joints pd_abs_J{};       ///< integral |(tau_motor - tau_ff) qd|
  // Parallel springs: work done BY the spring on the joint (= -delta V_spring).
  Joints spring_J{};
  double spring_stored_J = 0.0;    ///< integral of max(-P_spring, 0): energy put into springs
  double spring_returned_J = 0.0;  ///< integral of max(P_spring, 0)
  // Losses (<= 0) and conservative exchanges.
  double damping_J = 0.0, friction_J = 0.0, stop_dissipation_J = 0.0;
  double damping_flight_J = 0.0;  ///< flight part of damping_J (leg oscillation after take-off)
  double stop_elastic_J = 0.0;    ///< work of the stop springs (= -delta V_stop)
  double contact_elastic_J = 0.0, contact_damping_J = 0.0, contact_friction_J = 0.0;
  // Motor |work| inside the request's planned stance window [t_touchdown_s, t_takeoff_s] of
  // the feedforward (the planner's definition integrates over this window only).
  double motor_abs_planned_stance_J = 0.0;
  // Mechanical energy at the episode start / end and its parts.
  double energy_start_J = 0.0, energy_end_J = 0.0;
  double kinetic_start_J = 0.0, kinetic_end_J = 0.0;
  double gravity_start_J = 0.0, gravity_end_J = 0.0;
  double spring_pe_start_J = 0.0, spring_pe_end_J = 0.0;
  double contact_pe_start_J = 0.0, contact_pe_end_J = 0.0;  ///< Hunt-Crossley elastic part
  // Kinetic energy of the legs' own motion (0.5 qd^T (M_jj - M_jb M_bb^-1 M_bj) qd: what
  // remains with the whole-body momentum removed; 0 in the planner's massless-leg model).
  double leg_ke_peak_flight_J = 0.0, leg_ke_takeoff_J = 0.0, leg_ke_touchdown_J = 0.0;
  double stance_time_s = 0.0, flight_time_s = 0.0;

  double motorAbs() const;        ///< sum over joints and phases of |work| (= energy_J)
  double motorNet() const;        ///< = motor_work_J
  double motorAbsStance() const;  ///< stance part of motorAbs()
  double dissipated() const;      ///< damping + friction + stops + contact damping + friction
  /// (E_end - E_start) - (motor + dissipated): the balance residual of the integration.
  double residual() const;
  /// Scale of the residual: sum of |motor work| and |losses|.
  double turnover() const;
};

/// Accumulates `next` (a later episode of the same stride) into `into`: works add, the
/// start energy stays, the end energy is next's, peaks take the maximum.
void appendEnergyAudit(EnergyAudit& into, const EnergyAudit& next);

/// Flat (name, value) list for summary.json / CSV writers: per-joint terms, per-phase sums,
/// losses, energies, residual. Names carry their unit (_J, _s).
std::vector<std::pair<std::string, double>> energyAuditTerms(const EnergyAudit& a);

}  // namespace pronk::sim
