// A small pronk node graph for the ros_discovery_info and --ros-args tests (cyclone_discovery.c):
// three nodes in the process default namespace (/pronk, from pronk::services::init) with relative
// topic and service names. Runs until SIGTERM. With --params-file, prints each node's `rate_hz`.
//   /pronk/sim       pub joint_states, sub joint_command, service sim/episode
//   /pronk/learner   sub joint_states, client sim/episode
//   /pronk/hw_bridge lifecycle node (services hw_bridge/change_state, hw_bridge/get_state)
#include <cstdio>
#include <cstdlib>

#include "pronk/common/archive_yaml.hpp"
#include "pronk/common/cli.hpp"
#include "pronk/common/config.hpp"
#include "pronk/services/params.hpp"
#include "pronk/services/ros_args.hpp"
#include "pronk/services/runtime.hpp"

namespace {
struct PeerParams {
  double rate_hz = 0.0;
  template <class A>
  void serialize(A& a) {
    a.field("rate_hz", rate_hz, pronk::cfg::required());
  }
};

void printParams(const pronk::services::Node& n) {
  const char* f = std::getenv("PRONK_PARAMS_FILE");
  if (f == nullptr) return;
  PeerParams p;
  pronk::cfg::readYaml(pronk::services::loadNodeParameters(f, n.name()), p,
                       n.name() + ".ros__parameters");
  std::printf("dds_graph_peer: %s rate_hz %.1f\n", n.fullyQualifiedName().c_str(), p.rate_hz);
}
}  // namespace

int main(int argc, char** argv) {
  pronk::services::installSignalHandlers();
  try {
    pronk::services::init(argc, argv);
    CLI::App app{"Nodes /sim and /learner with endpoints, for graph and --ros-args tests.",
                 "dds_graph_peer"};
    if (auto rc = pronk::cli::parse(app, argc, argv)) return *rc;
    pronk::services::NodeOptions o;
    pronk::services::Node sim("sim", o);
    auto js = sim.createPublisher<pronk_msgs::msg::JointState>("joint_states",
                                                               pronk::services::Qos::SensorData());
    auto cmd = sim.createSubscription<pronk_msgs::msg::JointCommand>(
        "joint_command", pronk::services::Qos::Default(), nullptr);
    auto episode = sim.createService<pronk::srv::Episode>(
        "~/episode",
        [](const pronk_msgs::srv::Episode_Request& req, pronk_msgs::srv::Episode_Response& res) {
          res.episode_id(req.episode_id());
        });
    pronk::services::Node learner("learner", o);
    auto js_in = learner.createSubscription<pronk_msgs::msg::JointState>(
        "joint_states", pronk::services::Qos::SensorData(), nullptr);
    auto client = learner.createClient<pronk::srv::Episode>("sim/episode");
    pronk::services::LifecycleNode bridge("hw_bridge", o);
    printParams(sim);
    printParams(learner);
    std::printf("dds_graph_peer: ready\n");
    std::fflush(stdout);
    pronk::services::waitForShutdown();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dds_graph_peer: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
