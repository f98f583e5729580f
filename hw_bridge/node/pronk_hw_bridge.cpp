// pronk-hw-bridge: the lifecycle DDS node of the hardware bridge.
#include <cstdio>
#include <exception>
#include <string>

#include "hw_bridge_node.hpp"
#include "pronk/common/archive_yaml.hpp"
#include "pronk/common/cli.hpp"
#include "pronk/hw_bridge/calibration.hpp"
#include "pronk/services/params.hpp"
#include "pronk/services/ros_args.hpp"
#include "pronk/services/runtime.hpp"

int main(int argc, char** argv) {
  if (!pronk::services::initCommandLine(argc, argv, "pronk-hw-bridge")) return 2;  // --ros-args
  namespace cli = pronk::cli;
  CLI::App app{
      "The lifecycle DDS node of the hardware bridge. --autostart configure (default): "
      "buses up, states published, zero torque; the operator activates through "
      "hw_bridge/change_state. activate: also enables the motors. SIGINT/SIGTERM: "
      "orderly disable (damping, zero command, exit motor mode), then exit.",
      "pronk-hw-bridge"};
  pronk::hw_bridge::HwBridgeNodeOptions o;  // its defaults are the flags' defaults
  std::string autostart = "configure";
  app.add_option("--config", o.calibration_file, "calibration CALIB.yaml")->required();
  // Each option flag also a parameter of node hw_bridge (HwBridgeNodeOptions::serialize: key
  // and range).
  app.add_option("--backend", o.backend, "drives (backend)")
      ->check(CLI::IsMember({"socketcan", "virtual", "sim"}))
      ->capture_default_str();
  app.add_option("--sim-config", o.sim_config, "plant SIM.yaml of the sim backend (sim_config)");
  app.add_option("--base-state-input", o.base_state_input,
                 "base state topic (profile origins) (base_state_input)")
      ->capture_default_str();
  app.add_option("--autostart", autostart, "lifecycle transitions at start")
      ->check(CLI::IsMember({"none", "configure", "activate"}))
      ->capture_default_str();
  app.add_option("--fifo", o.fifo_priority,
                 "SCHED_FIFO priority of the loop (0 = none) (fifo_priority)")
      ->check(cli::fieldRange(o, "fifo_priority"))
      ->capture_default_str();
  app.add_option("--cpu", o.cpu, "CPU to pin the loop to (-1 = none) (cpu)")
      ->check(cli::fieldRange(o, "cpu"))
      ->capture_default_str();
  app.add_option("--joint-state-decimation", o.joint_state_decimation,
                 "publish every N-th joint state (joint_state_decimation)")
      ->check(cli::fieldRange(o, "joint_state_decimation"))
      ->capture_default_str();
  app.add_option("--diagnostics-rate-Hz", o.diagnostics_rate_Hz,
                 "diagnostics rate [Hz] (diagnostics_rate_Hz)")
      ->check(cli::fieldRange(o, "diagnostics_rate_Hz"))
      ->capture_default_str();
  app.add_option("--urdf", o.urdf_file,
                 "robot description (default: the installed URDF) (urdf_file)");
  std::vector<std::string> sets;
  cli::addSetOption(app, sets, "the calibration (e.g. buses.bus0=vcan1)");
  bool print_config = false;
  cli::addPrintConfigFlag(app, print_config, "calibration");
  if (auto rc = cli::parse(app, argc, argv)) return *rc;
  try {  // bad calibration = bad input: exit 2 before touching DDS or the buses
    // ROS parameters of the node (name hw_bridge): the calibration's key paths, before --set.
    namespace services = pronk::services;
    // The node's options among them set `o`, then the flags win (parsed again).
    std::vector<std::string> params = services::nodeParameterAssignments(
        services::paramsFileFromEnvironment(),
        services::remappedNodeName(services::globalRosArgs(), "hw_bridge"));
    params = services::applyNodeOptions(o, pronk::hw_bridge::HardwareSetup{}, params);
    cli::reparse(app, argc, argv);
    o.calibration_overrides = params;
    o.calibration_overrides.insert(o.calibration_overrides.end(), sets.begin(), sets.end());
    const pronk::hw_bridge::HardwareSetup setup =
        pronk::hw_bridge::loadHardwareSetup(o.calibration_file, o.calibration_overrides);
    if (print_config) {
      pronk::cfg::printResolved(
          setup, pronk::cfg::provenance(o.calibration_file, o.calibration_overrides) +
                     "\nnode options (parameters, then flags): " + pronk::cfg::flowText(o));
      return 0;
    }
  } catch (const std::exception& e) {
    return cli::report(app, e.what());
  }
  pronk::services::installSignalHandlers();
  try {
    pronk::hw_bridge::HwBridgeNode node(o);
    if (autostart != "none") {
      if (!node.configure()) {
        std::fprintf(stderr, "error: configure failed (see log)\n");
        return 1;
      }
      if (autostart == "activate" && !node.activate()) {
        std::fprintf(stderr, "error: activate failed (see log)\n");
        node.shutdown();
        return 1;
      }
    }
    pronk::services::waitForShutdown();
    node.shutdown();  // orderly disable: damping, zero command, exit motor mode
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
