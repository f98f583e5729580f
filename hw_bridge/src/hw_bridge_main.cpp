// pronk-hw-bridge: the lifecycle DDS node of the hardware bridge.
#include <cstdio>
#include <exception>

#include "cli_util.hpp"
#include "pronk/hw_bridge/calibration.hpp"
#include "pronk/hw_bridge/hw_bridge_node.hpp"
#include "pronk/runtime/ros_args.hpp"
#include "pronk/runtime/runtime.hpp"

int main(int argc, char** argv) {
  if (!pronk::rt::initCommandLine(argc, argv, "pronk-hw-bridge")) return 2;  // --ros-args
  const char* usage =
      "usage: pronk-hw-bridge --config CALIB.yaml [--backend socketcan|virtual|sim] [--sim-config "
      "SIM.yaml]\n"
      "         [--base-state-input TOPIC] [--autostart none|configure|activate] [--fifo PRIO]\n"
      "         [--cpu N] [--joint-state-decimation N] [--diagnostics-rate-Hz R] [--urdf FILE]\n"
      "  --autostart configure (default): buses up, states published, zero torque; the operator\n"
      "  activates through hw_bridge/change_state. activate: also enables the motors.\n"
      "  SIGINT/SIGTERM: orderly disable (damping, zero command, exit motor mode), then exit.";
  auto args = pronk::hw::cli::parse(argc, argv,
                                    {{"config", ""},
                                     {"backend", "socketcan"},
                                     {"sim-config", ""},
                                     {"base-state-input", "/pronk/estimator/base_state"},
                                     {"autostart", "configure"},
                                     {"fifo", "0"},
                                     {"cpu", "-1"},
                                     {"joint-state-decimation", "1"},
                                     {"diagnostics-rate-Hz", "10"},
                                     {"urdf", ""}},
                                    usage);
  if (args["config"].empty()) {
    std::fprintf(stderr, "error: --config is required\n%s\n", usage);
    return 2;
  }
  pronk::hw::HwBridgeNodeOptions o;
  o.calibration_file = args["config"];
  o.backend = args["backend"];
  o.sim_config = args["sim-config"];
  o.base_state_input = args["base-state-input"];
  o.urdf_file = args["urdf"];
  o.fifo_priority = int(pronk::hw::cli::number(args, "fifo", 0, 99));
  o.cpu = int(pronk::hw::cli::number(args, "cpu", -1, 1023));
  o.joint_state_decimation = int(pronk::hw::cli::number(args, "joint-state-decimation", 1, 1000));
  o.diagnostics_rate_Hz = pronk::hw::cli::number(args, "diagnostics-rate-Hz", 0.1, 100);
  const std::string autostart = args["autostart"];
  if (autostart != "none" && autostart != "configure" && autostart != "activate") {
    std::fprintf(stderr, "error: --autostart must be none, configure or activate\n");
    return 2;
  }
  if (o.backend != "socketcan" && o.backend != "virtual" && o.backend != "sim") {
    std::fprintf(stderr, "error: --backend must be socketcan, virtual or sim\n");
    return 2;
  }
  try {  // bad calibration = bad input: exit 2 before touching DDS or the buses
    pronk::hw::loadHardwareSetup(o.calibration_file);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  pronk::rt::installSignalHandlers();
  try {
    pronk::hw::HwBridgeNode node(o);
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
    pronk::rt::waitForShutdown();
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
