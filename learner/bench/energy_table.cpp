// energy_table: the energy audit of one plan's three strides, term by term (docs/energy.md):
// the plan on the planner's model, the plan torques open loop on the learner's plant, and the
// learned feedforward (a weights.json of pronk-learn) on the same plant.
//
//   energy_table --plan PLAN.json --config LEARNER.yaml --weights WEIGHTS.json [--json OUT]
//
// Prints a markdown table (J unless noted) and the check of the two energy definitions.
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "energy_cases.hpp"

using namespace pronk;

int main(int argc, char** argv) {
  std::string plan_file, cfg_file, weights_file, json_out;
  for (int i = 1; i < argc; ++i) {
    const std::string f = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(f + ": missing value");
      return argv[++i];
    };
    try {
      if (f == "--plan")
        plan_file = value();
      else if (f == "--config")
        cfg_file = value();
      else if (f == "--weights")
        weights_file = value();
      else if (f == "--json")
        json_out = value();
      else
        throw std::invalid_argument("unknown argument " + f);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "energy_table: %s\n", e.what());
      return 2;
    }
  }
  if (plan_file.empty() || cfg_file.empty() || weights_file.empty()) {
    std::fprintf(stderr,
                 "usage: energy_table --plan PLAN.json --config LEARNER.yaml --weights W.json "
                 "[--json OUT]\n");
    return 2;
  }
  const Plan plan = readPlanFile(plan_file);
  const learner::FilcConfig cfg = learner::loadFilcConfig(cfg_file);
  const sim::SimConfig plant = learner::energy::learnerPlant(PRONK_SOURCE_DIR, cfg);
  const learner::FilcProblem problem(plan, cfg);
  const learner::WeightsFile w = learner::loadWeights(weights_file);
  const FeedforwardProfile ol_profile = problem.openLoopProfile();
  const learner::energy::Stride ol =
      learner::energy::runStride(plant, problem, ol_profile, 1.0 / plan.h);
  const learner::energy::Stride le =
      learner::energy::runStride(plant, problem, problem.profile(w.alpha), 0.0);
  const planner::PlanEnergyAudit pa = planner::auditPlan(plan);

  std::map<std::string, double> P, O, L;
  for (const auto& [k, v] : planner::planEnergyAuditTerms(pa)) P[k] = v;
  for (const auto& [k, v] : sim::energyAuditTerms(ol.result.energy_audit)) O[k] = v;
  for (const auto& [k, v] : sim::energyAuditTerms(le.result.energy_audit)) L[k] = v;
  O["cot"] = ol.result.cot;
  L["cot"] = le.result.cot;
  O["distance_m"] = ol.result.distance_m;
  L["distance_m"] = le.result.distance_m;
  for (auto* m : {&O, &L}) {
    (*m)["delta_energy_J"] = (*m)["energy_end_J"] - (*m)["energy_start_J"];
    (*m)["hip_motor_abs_J"] = (*m)["hip_motor_pos_stance_J"] - (*m)["hip_motor_neg_stance_J"] +
                              (*m)["hip_motor_pos_flight_J"] - (*m)["hip_motor_neg_flight_J"];
  }
  P["delta_energy_J"] = 0.0;  // periodic plan: apex to apex
  P["damping_J"] = P["contact_damping_J"] = P["contact_friction_J"] = 0.0;
  P["damping_flight_J"] = P["hip_motor_abs_J"] = 0.0;
  // The plan file's CoT is the planner's objective: with a loss model (planner losses:) it
  // includes the priced losses, which the thesis-definition "CoT" row above leaves out.
  P["plan_cot"] = plan.cot;
  P["plan_model_losses_J"] = plan.energy_J - pa.energy_planner_J;

  std::printf("plan %s (%s), plant %s, learner %s\n", plan.case_name.c_str(), plan_file.c_str(),
              cfg.sim_config.c_str(), cfg_file.c_str());
  std::printf("open loop MAE %.4g, learned MAE %.4g\n\n", ol.mae, le.mae);
  std::printf("| term | plan | open loop | learned |\n|---|---|---|---|\n");
  const std::pair<const char*, const char*> rows[] = {
      {"CoT", "cot"},
      {"  plan file CoT (planner objective, incl. a loss model's terms)", "plan_cot"},
      {"  plan: energy the loss model adds (springs, damping)", "plan_model_losses_J"},
      {"distance (m)", "distance_m"},
      {"motor sum |tau qd| (= energy_J)", "motor_abs_J"},
      {"  plan: same along the model's motion, 32 sub-steps", "motor_fine_abs_J"},
      {"  in stance", "motor_abs_stance_J"},
      {"  in flight", "motor_abs_flight_J"},
      {"  in the planned stance window", "motor_abs_planned_stance_J"},
      {"motor positive work, stance", "motor_pos_stance_J"},
      {"motor negative work, stance", "motor_neg_stance_J"},
      {"  thigh +", "thigh_motor_pos_stance_J"},
      {"  thigh -", "thigh_motor_neg_stance_J"},
      {"  calf +", "calf_motor_pos_stance_J"},
      {"  calf -", "calf_motor_neg_stance_J"},
      {"hips |work| (PD, not in the plan)", "hip_motor_abs_J"},
      {"motor net work", "motor_net_J"},
      {"spring energy stored", "spring_stored_J"},
      {"spring energy returned", "spring_returned_J"},
      {"joint damping", "damping_J"},
      {"  of which in flight", "damping_flight_J"},
      {"contact damping", "contact_damping_J"},
      {"contact friction", "contact_friction_J"},
      {"losses, total", "dissipated_J"},
      {"mechanical energy change (end - start)", "delta_energy_J"},
      {"leg kinetic energy, peak in flight", "leg_ke_peak_flight_J"},
      {"plan: spring energy at touchdown (free: massless legs)", "spring_pe_touchdown_J"},
      {"plan: spring energy left at take-off (vanishes in flight)", "spring_pe_takeoff_J"},
      {"balance residual", "balance_residual_J"},
      {"stance time (s)", "stance_time_s"},
  };
  nlohmann::json j;
  for (const auto& [label, key] : rows) {
    auto get = [&](std::map<std::string, double>& m) {
      const auto it = m.find(key);
      return it == m.end() ? std::nan("") : it->second;
    };
    const double p = get(P), o = get(O), l = get(L);
    std::printf("| %s | %.3f | %.3f | %.3f |\n", label, p, o, l);
    j[key] = {{"plan", p}, {"open_loop", o}, {"learned", l}};
  }
  const double def_on_sim = learner::energy::plannerDefinitionOnSim(plan, ol_profile, ol.result);
  std::printf(
      "\ndefinitions (open loop, same motion): planner formula on the sim's joint rates %.3f J, "
      "sim integral over the planned stance window %.3f J (hips %.3f J of it); planner formula on "
      "the plan %.3f J\n",
      def_on_sim, ol.result.energy_audit.motor_abs_planned_stance_J, O["hip_motor_abs_J"],
      pa.energy_planner_J);
  j["definition_check"] = {{"planner_formula_on_sim_J", def_on_sim},
                           {"sim_planned_window_J", O["motor_abs_planned_stance_J"]},
                           {"planner_formula_on_plan_J", pa.energy_planner_J}};
  j["open_loop_mae"] = ol.mae;
  j["learned_mae"] = le.mae;
  if (!json_out.empty()) std::ofstream(json_out) << j.dump(1) << "\n";
  return 0;
}
