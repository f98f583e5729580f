// pronk-sim-node: the full-order plant as a DDS process (docs/sim.md).
//   pronk-sim-node episode  [--config FILE] [--service /pronk/sim/episode]
//       serves pronk_msgs/srv/Episode, one episode at a time per process; start
//       several processes (e.g. --service /pronk/sim/episode_1) for parallel workers.
//   pronk-sim-node realtime [--config FILE] [--rtf 1.0 | --rtf 0] [--rate-hz 500] [--duration S]
//       steps the robot in (scaled) real time, or as fast as possible with --rtf 0, publishes
//       /pronk/joint_states and /pronk/base_state at --rate-hz, accepts /pronk/joint_command and
//       /pronk/feedforward. Stamps: wall time of the state with --rtf 1, else the simulated time
//       (also on /clock). Feedforward time origins as FeedforwardProfile.msg defines them
//       (STAMP: t = now - stamp, past stamps honoured; docs/sim.md "DDS process").
//       Safety (docs/sim.md "Safety"): /pronk/estop (latched, any source engaged) -> damping;
//       commands with an unknown mode or NaN rejected; once commands have arrived, a command
//       older than --watchdog-s (plant time) -> damping, feedforward cleared; profiles checked
//       by pronk::checkFeedforward; /pronk/diagnostics at 10 Hz (wall clock).
//       A managed lifecycle node (sim_plant_node.hpp, /pronk/sim/change_state): --autostart
//       activate (default, today's behaviour: runs at once), configure (steps in standby until an
//       operator activates it) or none.
// Exit codes: 0 ok, 2 bad arguments/config.
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "pronk/common/archive_yaml.hpp"
#include "pronk/common/cli.hpp"
#include "pronk/common/config.hpp"
#include "pronk/common/data_dir.hpp"
#include "pronk/msgs/all.hpp"
#include "pronk/services/malformed.hpp"
#include "pronk/services/params.hpp"
#include "pronk/services/ros_args.hpp"
#include "pronk/services/runtime.hpp"
#include "pronk/sim/episode.hpp"
#include "sim_plant_node.hpp"

using namespace pronk;
using namespace pronk::sim;
using namespace std::chrono_literals;

namespace {

int runEpisodeServer(const SimConfig& cfg, const std::string& service) {
  Simulator sim(cfg);
  std::mutex mu;
  // Short participant lease: a killed worker leaves the learner's graph within ~1 s.
  services::NodeOptions node_opt;
  node_opt.context.lease_duration = std::chrono::milliseconds(1000);
  services::Node node("sim_episode", node_opt);
  using Req = pronk_msgs::srv::Episode_Request;
  using Res = pronk_msgs::srv::Episode_Response;
  namespace C = pronk_msgs::srv::Episode_Response_Constants;
  // Simulators per terrain (seed, amplitude): cached, rebuilt when the request changes them.
  std::unique_ptr<Simulator> rough;
  std::uint32_t rough_seed = 0;
  double rough_amp = -1.0;
  auto srv = node.createService<pronk::srv::Episode>(service, [&](const Req& req, Res& res) {
    std::lock_guard<std::mutex> lock(mu);
    const auto t0 = std::chrono::steady_clock::now();
    res.episode_id(req.episode_id());
    res.t_touchdown_s(-1.0);
    res.t_takeoff_s(-1.0);
    EpisodeRequest er;
    Simulator* plant = &sim;
    try {
      for (int k = 0; k < kNumSagittalStates; ++k) er.initial[k] = req.initial_state()[k];
      er.feedforward = services::fromMsg(req.feedforward());
      for (int i = 0; i < kNumJoints; ++i) {
        er.kp[i] = req.kp()[i];
        er.kd[i] = req.kd()[i];
        er.q_ref[i] = req.q_ref()[i];
      }
      er.duration_s = req.duration_s();
      er.sample_rate_hz = req.sample_dt_s() > 0.0 ? 1.0 / req.sample_dt_s() : 0.0;
      if (req.terrain_type() == pronk_msgs::srv::Episode_Request_Constants::TERRAIN_ROUGH) {
        if (!rough || rough_seed != req.terrain_seed() || rough_amp != req.terrain_amplitude_m()) {
          SimConfig rc = cfg;
          rc.terrain.type = TerrainConfig::Type::kRough;
          rc.terrain.seed = req.terrain_seed();
          rc.terrain.amplitude_m = req.terrain_amplitude_m();
          rough = std::make_unique<Simulator>(rc);  // validates: ConfigError names the field
          rough_seed = req.terrain_seed();
          rough_amp = req.terrain_amplitude_m();
        }
        plant = rough.get();
      } else if (req.terrain_type() != pronk_msgs::srv::Episode_Request_Constants::TERRAIN_FLAT) {
        throw std::invalid_argument("terrain_type: must be TERRAIN_FLAT or TERRAIN_ROUGH");
      }
    } catch (const std::exception& e) {
      res.status(C::STATUS_INVALID_REQUEST);
      res.reason(e.what());
      return;
    }
    // Output instances are given since the episode start (Episode.srv): one simulation per
    // call; the touchdown the run detects comes back in t_touchdown_s.
    er.output_times_s = req.output_times_s();
    EpisodeResult r;
    r = plant->run(er);
    switch (r.status) {
      case Status::kOk:
        res.status(C::STATUS_OK);
        break;
      case Status::kFell:
        res.status(C::STATUS_FELL);
        break;
      case Status::kInvalidRequest:
        res.status(C::STATUS_INVALID_REQUEST);
        break;
      default:
        res.status(C::STATUS_SIM_FAILURE);
        break;
    }
    res.reason(r.reason);
    const double t_td = r.touchdown_times_s.empty() ? -1.0 : r.touchdown_times_s.front();
    res.t_touchdown_s(t_td);
    res.t_takeoff_s(r.takeoff_times_s.empty() ? -1.0 : r.takeoff_times_s.front());
    std::vector<double> times, outs;
    for (std::size_t i = 0; i < r.outputs.size(); ++i) {
      times.push_back(er.output_times_s[i]);
      outs.insert(outs.end(), r.outputs[i].begin(), r.outputs[i].end());
    }
    res.output_times_s(times);
    res.outputs(outs);
    std::vector<double> st, ss, tq;
    for (const auto& s : r.trajectory) {
      st.push_back(s.t_s);
      ss.insert(ss.end(), s.sagittal.begin(), s.sagittal.end());
      const auto u = jointToSagittalTorques(s.tau_motor);
      tq.insert(tq.end(), u.begin(), u.end());
    }
    res.sample_times_s(st);
    res.sample_states(ss);
    res.sample_torques(tq);
    res.energy_j(r.energy_J);
    res.cot(r.cot);
    res.distance_m(r.distance_m);
    {  // energy audit (docs/energy.md): the learner's PlantResult::energy_audit, summary.json
      std::vector<std::string> names;
      std::vector<double> values;
      for (const auto& [name, value] : sim::energyAuditTerms(r.energy_audit)) {
        names.push_back(name);
        values.push_back(value);
      }
      res.energy_audit_names(names);
      res.energy_audit_values(values);
    }
    res.wall_s(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  });
  node.logger().info("episode service ready on " + service);
  services::waitForShutdown();
  return 0;
}

/// The realtime plant: a lifecycle node (sim_plant_node.hpp), brought up as --autostart says.
int runRealtime(const SimConfig& cfg, const SimPlantOptions& o, const std::string& autostart) {
  SimPlantNode node(cfg, o);
  if (autostart != "none") {
    if (!node.configure()) {
      std::fprintf(stderr, "pronk-sim-node: configure failed (see log)\n");
      return 1;
    }
    if (autostart == "activate" && !node.activate()) {
      std::fprintf(stderr, "pronk-sim-node: activate failed (see log)\n");
      node.shutdown();
      return 1;
    }
  }
  while (!services::waitForShutdown(std::chrono::milliseconds(20)) && !node.finished()) {
  }
  node.shutdown();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (!pronk::services::initCommandLine(argc, argv, "pronk-sim-node")) return 2;  // --ros-args
  CLI::App app{"The full-order plant as a DDS process (docs/sim.md).", "pronk-sim-node"};
  app.require_subcommand(1);
  std::string config_file = pronk::dataPath("sim/config/default.yaml");
  std::string service = "/pronk/sim/episode";
  std::string autostart = "activate";
  SimPlantOptions o;
  auto* episode = app.add_subcommand(
      "episode",
      "serves pronk_msgs/srv/Episode, one episode at a time per process (start several with "
      "--service /pronk/sim/episode_N for parallel workers)");
  episode->add_option("--service", service, "service name")->capture_default_str();
  auto* realtime = app.add_subcommand(
      "realtime",
      "steps the robot in (scaled) real time, or as fast as possible with --rtf 0; publishes "
      "the plant's states, accepts commands and feedforward profiles; e-stop, watchdog and "
      "diagnostics as the bridge (docs/sim.md \"Safety\")");
  // Each flag also a parameter of node sim (SimPlantOptions::serialize: key and range).
  realtime->add_option("--rtf", o.rtf, "real-time factor, 0 = as fast as possible (rtf)")
      ->check(cli::fieldRange(o, "rtf"))
      ->capture_default_str();
  realtime->add_option("--rate-hz", o.rate_hz, "state publishing rate [Hz] (rate_hz)")
      ->check(cli::fieldRange(o, "rate_hz"))
      ->capture_default_str();
  realtime
      ->add_option("--duration", o.duration_s,
                   "simulated time, 0 = until a signal [s] (duration_s)")
      ->check(cli::fieldRange(o, "duration_s"))
      ->capture_default_str();
  realtime
      ->add_option("--watchdog-s", o.watchdog_s,
                   "command age -> damping (plant time) [s] (watchdog_s)")
      ->check(cli::fieldRange(o, "watchdog_s"))
      ->capture_default_str();
  realtime->add_option("--damping-kd", o.damping_kd, "damping gain [N m s/rad] (damping_kd)")
      ->check(cli::fieldRange(o, "damping_kd"))
      ->capture_default_str();
  realtime
      ->add_option("--estop-wait-s", o.estop_wait_s,
                   "wait for a latched e-stop at start [s] (estop_wait_s)")
      ->check(cli::fieldRange(o, "estop_wait_s"))
      ->capture_default_str();
  realtime->add_option("--autostart", autostart, "lifecycle transitions at start")
      ->check(CLI::IsMember({"none", "configure", "activate"}))
      ->capture_default_str();
  realtime->add_option("--urdf", o.urdf_file,
                       "robot description (default: the E-Go URDF) (urdf_file)");
  std::vector<std::string> sets;
  bool print_config = false;
  for (auto* sub : {episode, realtime}) {
    sub->add_option("--config", config_file, "plant FILE.yaml")->capture_default_str();
    cli::addSetOption(*sub, sets, "the plant config (e.g. contact.friction_mu=0.5)");
    cli::addPrintConfigFlag(*sub, print_config, "plant config");
  }
  if (auto rc = cli::parse(app, argc, argv)) return *rc;
  services::installSignalHandlers();
  try {
    // ROS parameters of the node (name sim, or sim_episode): the plant config's key paths,
    // applied before --set (docs/sim.md "Config").
    const std::string node_name = services::remappedNodeName(
        services::globalRosArgs(), app.got_subcommand(episode) ? "sim_episode" : "sim");
    std::vector<std::string> all =
        services::nodeParameterAssignments(services::paramsFileFromEnvironment(), node_name);
    if (app.got_subcommand(realtime)) {  // the node's options from the file, then the flags
      all = services::applyNodeOptions(o, SimConfig{}, all);
      cli::reparse(app, argc, argv);
    }
    all.insert(all.end(), sets.begin(), sets.end());
    const SimConfig cfg = loadSimConfig(config_file, all);
    if (print_config) {
      std::string comment = pronk::cfg::provenance(config_file, all);
      if (app.got_subcommand(realtime))
        comment += "\nnode options (parameters, then flags): " + pronk::cfg::flowText(o);
      pronk::cfg::printResolved(cfg, comment);
      return 0;
    }
    if (app.got_subcommand(episode)) return runEpisodeServer(cfg, service);
    return runRealtime(cfg, o, autostart);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "pronk-sim-node: %s\n", e.what());
    return 2;
  } catch (const ConfigError& e) {
    return cli::report(app, e.what());
  }
}
