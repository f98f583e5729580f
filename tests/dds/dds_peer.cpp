// Peer process of the DDS integration tests: echoes every pronk message type from
// /dds_test/in/<pkg>/<msg|srv>/<Type> to /dds_test/out/..., serves /dds_test/episode and
// /dds_test/plan, and runs a lifecycle node "dds_peer_lc". Exits on SIGTERM/SIGINT.
// Exit code 2 on bad setup (e.g. invalid ROS_DOMAIN_ID).
#include <cstdio>
#include <memory>
#include <type_traits>
#include <vector>

#include "pronk/services/runtime.hpp"

namespace {
using pronk::services::Node;
using pronk::services::Qos;

struct EchoBase {
  virtual ~EchoBase() = default;
};

template <typename T>
struct Echo : EchoBase {
  explicit Echo(const Node& node) {
    const std::string suffix = pronk::msgs::MsgTraits<T>::kRosName;
    pub = node.createPublisher<T>("/dds_test/out/" + suffix, Qos::Default());
    sub = node.createSubscription<T>("/dds_test/in/" + suffix, Qos::Default(),
                                     [this](const T& m) { pub->publish(m); });
  }
  std::shared_ptr<pronk::services::Publisher<T>> pub;
  std::shared_ptr<pronk::services::Subscription<T>> sub;
};
}  // namespace

int main() {
  pronk::services::installSignalHandlers();
  try {
    Node node("dds_peer");
    std::vector<std::unique_ptr<EchoBase>> echoes;
// rmw_dds_common/ParticipantEntitiesInfo is the runtime's own ros_discovery_info type, registered
// generic (run-time Gid size): it cannot also be used typed in a pronk process.
#define PRONK_ECHO(T)                                                   \
  if (!std::is_same_v<T, rmw_dds_common::msg::ParticipantEntitiesInfo>) \
    echoes.push_back(std::make_unique<Echo<T>>(node));
    PRONK_MSGS_FOR_EACH_TYPE(PRONK_ECHO)
#undef PRONK_ECHO
    auto episode = node.createService<pronk::srv::Episode>(
        "/dds_test/episode",
        [](const pronk_msgs::srv::Episode_Request& req, pronk_msgs::srv::Episode_Response& res) {
          res.episode_id(req.episode_id());
          res.status(pronk_msgs::srv::Episode_Response_Constants::STATUS_OK);
          res.reason("echo " + std::to_string(req.episode_id()));
          res.outputs().assign(req.initial_state().begin(), req.initial_state().end());
          res.output_times_s() = req.output_times_s();
          res.energy_j(2.0 * req.duration_s());
        });
    auto plan = node.createService<pronk::srv::PlanRequest>(
        "/dds_test/plan", [](const pronk_msgs::srv::PlanRequest_Request& req,
                             pronk_msgs::srv::PlanRequest_Response& res) {
          res.ok(true);
          res.status("converged");
          res.plan().case_name(req.case_name());
          res.plan().n_nodes(150);
          res.plan().t_s().assign(151, 0.01);
          res.plan().x().assign(151 * 6, 0.5);  // > 64 KB? no: 7 KB; exercises sequences > 100
        });
    pronk::services::LifecycleNode lc("dds_peer_lc");
    node.logger().info("ready");
    pronk::services::waitForShutdown();
    node.logger().info("shutting down");
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "dds_peer: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dds_peer: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
