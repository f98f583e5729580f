// The planner's output: one periodic pronking stride, as written to plan.json
// (format "pronk.plan/1", documented in docs/planner.md) and carried on
// /pronk/reference. Consumed by sim (initial state, open-loop torques) and
// learner (reference outputs at the time instances).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "pronk/common/robot_layout.hpp"

namespace pronk {

using SagittalState = std::array<double, kNumSagittalStates>;  // x, z, pitch, xd, zd, pitch_rate
using SagittalInput =
    std::array<double, kNumSagittalInputs>;  // hind_thigh, hind_calf, front_thigh, front_calf

struct PlanParams {
  double m_kg = 12.013;
  double J_kgm2 = 0.103;
  double g_mps2 = 9.81;
  double l_thigh_m = 0.213;
  double l_calf_m = 0.213;
  double l_trunk_m = 0.1881;
  double l_virt_m = 0.301;
  double theta_virt_rad = 13.0 * M_PI / 180.0;
  SagittalInput k_Nm_per_rad{};  // per sagittal joint (2D model: twice the 3D value)
  SagittalInput theta0_rad{};    // spring rest angles, robot_layout convention
};

struct SolverInfo {
  std::string status;  // "converged", "infeasible", "max_iterations", ...
  int iterations = 0;
  double wall_s = 0.0;
  double constraint_violation = 0.0;
};

struct Plan {
  std::string format = "pronk.plan/1";
  std::string case_name;  // "elastic", "stiff", or user name
  PlanParams params;
  int N = 150;
  int n_td = 50;
  int n_to = 100;
  double h = 0.0;                                          // s
  std::vector<double> t;                                   // [N+1], s
  std::vector<SagittalState> x;                            // [N+1]
  std::vector<SagittalInput> u;                            // [N], N m
  std::vector<std::optional<SagittalInput>> joint_angles;  // [N+1], rad, set on stance nodes
  double foot_x_hind_m = 0.0;
  double foot_x_front_m = 0.0;
  double cot = 0.0;
  double energy_J = 0.0;
  double distance_m = 0.0;
  double avg_speed_mps = 0.0;
  SolverInfo solver;

  double touchdownTime() const { return t.at(static_cast<std::size_t>(n_td)); }
  double takeoffTime() const { return t.at(static_cast<std::size_t>(n_to)); }
  double strideTime() const { return t.at(static_cast<std::size_t>(N)); }

  /// Throws std::invalid_argument naming the field on inconsistent sizes or non-finite values.
  void validate() const;
};

std::string planToJson(const Plan& plan, int indent = 1);
Plan planFromJson(const std::string& text);
Plan readPlanFile(const std::string& path);
void writePlanFile(const Plan& plan, const std::string& path);

}  // namespace pronk
