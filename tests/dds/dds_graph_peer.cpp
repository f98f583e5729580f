// A small pronk node graph for the ros_discovery_info test (cyclone_discovery.c): three nodes in
// namespace /pronk in one process, with relative topic and service names. Runs until SIGTERM.
//   /pronk/sim       pub joint_states, sub joint_command, service sim/episode
//   /pronk/learner   sub joint_states, client sim/episode
//   /pronk/hw_bridge lifecycle node (services hw_bridge/change_state, hw_bridge/get_state)
#include <cstdio>

#include "pronk/runtime/runtime.hpp"

int main() {
  pronk::rt::installSignalHandlers();
  try {
    pronk::rt::NodeOptions o;
    o.namespace_ = "/pronk";
    pronk::rt::Node sim("sim", o);
    auto js = sim.createPublisher<pronk_msgs::msg::JointState>("joint_states",
                                                               pronk::rt::Qos::SensorData());
    auto cmd = sim.createSubscription<pronk_msgs::msg::JointCommand>(
        "joint_command", pronk::rt::Qos::Default(), nullptr);
    auto episode = sim.createService<pronk::srv::Episode>(
        "~/episode",
        [](const pronk_msgs::srv::Episode_Request& req, pronk_msgs::srv::Episode_Response& res) {
          res.episode_id(req.episode_id());
        });
    pronk::rt::Node learner("learner", o);
    auto js_in = learner.createSubscription<pronk_msgs::msg::JointState>(
        "joint_states", pronk::rt::Qos::SensorData(), nullptr);
    auto client = learner.createClient<pronk::srv::Episode>("sim/episode");
    pronk::rt::LifecycleNode bridge("hw_bridge", o);
    std::printf("dds_graph_peer: ready\n");
    std::fflush(stdout);
    pronk::rt::waitForShutdown();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dds_graph_peer: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
