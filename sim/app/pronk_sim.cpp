// pronk-sim: run the full-order plant from the command line.
//   pronk-sim --config FILE.yaml --plan plan.json --duration S --out DIR [--nodes 75,100,150]
//   [--no-plot]
//       feeds the plan's torques open-loop (FeedforwardProfile nominal part, ZOH on the plan
//       grid) plus the config's default PD (hips held) into the 3D robot, starting from the
//       plan's apex state (thesis "without learning" case).
//   pronk-sim [--config FILE.yaml] --stand --duration S --out DIR [--no-plot]
//       passive standing from the rest posture (z = 0.321 m: feet just touching).
// Writes DIR/trajectory.csv, DIR/outputs.csv, DIR/summary.json, DIR/sim.png.
// Exit codes: 0 ok, 1 simulation failed (fall / integrator), 2 bad input.
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "pronk/common/archive_yaml.hpp"
#include "pronk/common/cli.hpp"
#include "pronk/common/config.hpp"
#include "pronk/common/data_dir.hpp"
#include "pronk/sim/episode.hpp"

using namespace pronk;
using namespace pronk::sim;

namespace {

void writeTrajectory(const std::string& path, const EpisodeResult& r) {
  std::ofstream f(path);
  f.precision(10);
  f << "t_s,x_m,z_m,pitch_rad,xd_mps,zd_mps,pitch_rate_radps,y_m,roll_rad,yaw_rad";
  for (const auto& n : jointNames()) f << ",q_" << n;
  for (const auto& n : jointNames()) f << ",qd_" << n;
  for (const auto& n : jointNames()) f << ",tau_" << n;
  for (const char* l : {"FR", "FL", "RR", "RL"}) f << ",contact_" << l;
  for (const char* l : {"FR", "FL", "RR", "RL"}) f << ",fz_" << l << "_N";
  f << "\n";
  for (const auto& s : r.trajectory) {
    f << s.t_s;
    for (double v : s.sagittal) f << "," << v;
    f << "," << s.y_m << "," << s.roll_rad << "," << s.yaw_rad;
    for (double v : s.q) f << "," << v;
    for (double v : s.qd) f << "," << v;
    for (double v : s.tau_motor) f << "," << v;
    for (bool c : s.contact) f << "," << (c ? 1 : 0);
    for (double v : s.foot_force_z_N) f << "," << v;
    f << "\n";
  }
}

struct Options {
  std::string config_file = pronk::dataPath("sim/config/default.yaml");
  std::string plan_file, out_dir, nodes_arg = "75,100,150";
  double duration = -1.0;
  bool stand = false, plot = true;
  std::vector<std::string> sets;  // --set key.path=value
};

int run(const Options& o, const CLI::App& app);

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Runs the full-order plant. --plan: the plan's torques open-loop (ZOH on the plan "
      "grid) plus the config's default PD (hips held) from the plan's apex state "
      "(thesis \"without learning\"). --stand: passive standing from the rest posture "
      "(z = 0.321 m, feet just touching). Writes DIR/trajectory.csv, outputs.csv, "
      "summary.json, sim.png. Exit 0 ok, 1 simulation failed (fall / integrator), 2 bad "
      "input.",
      "pronk-sim"};
  Options o;
  bool no_plot = false;
  app.add_option("--config", o.config_file, "plant FILE.yaml")->capture_default_str();
  auto* plan = app.add_option("--plan", o.plan_file, "plan.json to feed open-loop");
  app.add_flag("--stand", o.stand, "passive standing instead of a plan")->excludes(plan);
  app.add_option("--duration", o.duration, "simulated time [s]")
      ->required()
      ->check(cli::positiveUpTo(3600));
  app.add_option("--out", o.out_dir, "output folder")->required();
  app.add_option("--nodes", o.nodes_arg, "plan nodes whose states are output")
      ->capture_default_str();
  app.add_flag("--no-plot", no_plot, "skip sim.png");
  cli::addSetOption(app, o.sets, "the plant config (e.g. contact.friction_mu=0.5)");
  if (auto rc = cli::parse(app, argc, argv)) return *rc;
  o.plot = !no_plot;
  if (o.stand == !o.plan_file.empty())
    return cli::report(app, "give exactly one of --plan or --stand");
  return run(o, app);
}

namespace {

int run(const Options& o, const CLI::App& app) {
  const std::string& config_file = o.config_file;
  const std::string& plan_file = o.plan_file;
  const std::string& out_dir = o.out_dir;
  const double duration = o.duration;
  const bool stand = o.stand, plot = o.plot;
  SimConfig cfg;
  Plan plan;
  try {
    cfg = loadSimConfig(config_file, o.sets);
  } catch (const pronk::ConfigError& e) {
    return cli::report(app, e.what());
  } catch (const std::exception& e) {
    std::cerr << "pronk-sim: --config " << config_file << ": " << e.what() << "\n";
    return 2;
  }
  std::vector<int> nodes;
  EpisodeRequest req;
  try {
    if (stand) {
      req.initial = {0.0, 0.321, 0.0, 0.0, 0.0, 0.0};
      req.duration_s = duration;
    } else {
      plan = readPlanFile(plan_file);
      std::stringstream ss(o.nodes_arg);
      std::string tok;
      while (std::getline(ss, tok, ',')) {
        char* end = nullptr;
        const long v = std::strtol(tok.c_str(), &end, 10);
        if (tok.empty() || *end != '\0' || v < 0 || v > plan.N)
          return cli::report(app, "--nodes: expected integers in [0, " + std::to_string(plan.N) +
                                      "] (the plan's N), got '" + tok + "'");
        nodes.push_back(static_cast<int>(v));
      }
      req = Simulator::requestFromPlan(plan, nodes, duration);
    }
  } catch (const std::exception& e) {
    std::cerr << "pronk-sim: --plan " << plan_file << ": " << e.what() << "\n";
    return 2;
  }
  req.kp = cfg.kp_default;
  req.kd = cfg.kd_default;

  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) {
    std::cerr << "pronk-sim: --out " << out_dir << ": " << ec.message() << "\n";
    return 2;
  }
  try {  // the resolved plant config beside the outputs (docs/sim.md)
    pronk::cfg::writeResolved(out_dir + "/config.resolved.yaml", cfg,
                              pronk::cfg::provenance(config_file, o.sets));
  } catch (const std::exception& e) {
    std::cerr << "pronk-sim: " << e.what() << "\n";
    return 2;
  }
  EpisodeResult res;
  double wall = 0.0, mass = 0.0;
  try {
    Simulator sim(cfg);
    mass = sim.totalMass();
    const auto t0 = std::chrono::steady_clock::now();
    res = sim.run(req);
    wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  } catch (const std::exception& e) {
    std::cerr << "pronk-sim: " << e.what() << "\n";
    return 2;
  }
  if (res.status == Status::kInvalidRequest) {
    std::cerr << "pronk-sim: invalid request: " << res.reason << "\n";
    return 2;
  }
  writeTrajectory(out_dir + "/trajectory.csv", res);

  nlohmann::json summary;
  summary["status"] = toString(res.status);
  summary["reason"] = res.reason;
  summary["mode"] = stand ? "stand" : "plan";
  summary["config"] = config_file;
  summary["mass_kg"] = mass;
  summary["t_end_s"] = res.t_end_s;
  summary["energy_J"] = res.energy_J;
  summary["motor_work_J"] = res.motor_work_J;
  summary["passive_work_J"] = res.passive_work_J;
  summary["distance_m"] = res.distance_m;
  summary["cot"] = res.cot;
  {  // issue 13: where the energy went (docs/energy.md)
    nlohmann::json audit = nlohmann::json::object();
    for (const auto& [name, value] : energyAuditTerms(res.energy_audit)) audit[name] = value;
    summary["energy_audit"] = audit;
  }
  summary["touchdown_times_s"] = res.touchdown_times_s;
  summary["takeoff_times_s"] = res.takeoff_times_s;
  summary["rhs_evals"] = res.rhs_evals;
  summary["jacobian_evals"] = res.jacobian_evals;
  summary["steps"] = res.steps;
  summary["clamped_torque_evals"] = res.clamped_torque_evals;
  summary["wall_s"] = wall;
  summary["real_time_factor"] = wall > 0 ? res.t_end_s / wall : 0.0;
  {
    std::ofstream f(out_dir + "/outputs.csv");
    f.precision(10);
    f << "node,t_s,x_m,z_m,pitch_rad,xd_mps,zd_mps,pitch_rate_radps,"
         "plan_x_m,plan_z_m,plan_pitch_rad,plan_xd_mps,plan_zd_mps,plan_pitch_rate_radps\n";
    std::vector<SagittalState> ref;
    for (std::size_t i = 0; i < res.outputs.size() && !stand; ++i) {
      const int node = nodes[i];
      SagittalState planned = plan.x[static_cast<std::size_t>(node)];
      ref.push_back(planned);
      f << node << "," << req.output_times_s[i];
      for (double v : res.outputs[i]) f << "," << v;
      for (double v : planned) f << "," << v;
      f << "\n";
    }
    if (!stand) {
      summary["plan_cot"] = plan.cot;
      summary["output_nodes"] = nodes;
      if (!ref.empty() && ref.size() == nodes.size())
        summary["mae"] = meanAbsoluteError(ref, res.outputs);
      else
        summary["mae"] = nullptr;  // episode ended before all instances
    }
  }
  std::ofstream(out_dir + "/summary.json") << summary.dump(2) << "\n";
  std::cout << summary.dump(2) << "\n";

  if (plot) {
    const std::string script = pronk::dataPath("sim/scripts/plot_sim.py");
    const std::string cmd = "/usr/bin/python3 '" + script + "' '" + out_dir + "'" +
                            (stand ? std::string() : " '" + plan_file + "'");
    if (std::system(cmd.c_str()) != 0)
      std::cerr << "pronk-sim: warning: plotting failed (" << cmd << ")\n";
  }
  return res.status == Status::kOk ? 0 : 1;
}

}  // namespace
