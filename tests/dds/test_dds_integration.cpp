// Two-process DDS tests: this process talks to dds_peer (forked) over Fast DDS in a private
// network namespace (ctest runs it through tests/netns_run.sh).
#include <gtest/gtest.h>

#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>

#include "peer_process.hpp"
#include "pronk/msgs/cdr.hpp"
#include "pronk/msgs/type_registry.hpp"
#include "pronk/services/runtime.hpp"

using namespace std::chrono_literals;
using pronk::services::Node;
using pronk::services::Qos;

namespace {

class PeerEnv : public ::testing::Environment {
 public:
  void SetUp() override {
    peer = std::make_unique<pronk::test::ChildProcess>(std::vector<std::string>{PRONK_DDS_PEER});
  }
  void TearDown() override {
    const int status = peer->stop();
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "peer status " << status;
  }
  std::unique_ptr<pronk::test::ChildProcess> peer;
};

struct CaseBase {
  virtual ~CaseBase() = default;
  virtual bool matched(std::chrono::nanoseconds t) = 0;
  virtual void publish() = 0;
  virtual bool received() = 0;
  virtual bool equal() = 0;
  virtual bool nonTrivial() = 0;
  std::string name;
};

template <typename T>
struct Case : CaseBase {
  explicit Case(const Node& node) {
    name = pronk::msgs::MsgTraits<T>::kRosName;
    const pronk::msgs::TypeInfo* info = pronk::msgs::findType(pronk::msgs::MsgTraits<T>::kDdsName);
    sample = pronk::msgs::fromCdr<T>(info->make_sample(8));
    pub = node.createPublisher<T>("/dds_test/in/" + name, Qos::Default());
    sub = node.createSubscription<T>("/dds_test/out/" + name, Qos::Default(), [this](const T& m) {
      std::lock_guard<std::mutex> lock(mutex);
      got = m;
    });
  }
  bool matched(std::chrono::nanoseconds t) override {
    return pub->waitForSubscriptions(1, t) && sub->waitForPublishers(1, t);
  }
  void publish() override { pub->publish(sample); }
  bool received() override {
    std::lock_guard<std::mutex> lock(mutex);
    return got.has_value();
  }
  bool equal() override {
    std::lock_guard<std::mutex> lock(mutex);
    return got.has_value() && *got == sample;
  }
  bool nonTrivial() override { return !(sample == T{}); }
  T sample;
  std::mutex mutex;
  std::optional<T> got;
  std::shared_ptr<pronk::services::Publisher<T>> pub;
  std::shared_ptr<pronk::services::Subscription<T>> sub;
};

}  // namespace

TEST(TypedRoundTrip, EveryMessageTypeCrossesTwoProcesses) {
  Node node("dds_test");
  std::vector<std::unique_ptr<CaseBase>> cases;
// rmw_dds_common/ParticipantEntitiesInfo is the runtime's own ros_discovery_info type, registered
// generic (run-time Gid size): it cannot also be used typed in a pronk process.
#define PRONK_CASE(T)                                                   \
  if (!std::is_same_v<T, rmw_dds_common::msg::ParticipantEntitiesInfo>) \
    cases.push_back(std::make_unique<Case<T>>(node));
  PRONK_MSGS_FOR_EACH_TYPE(PRONK_CASE)
#undef PRONK_CASE
  ASSERT_GE(cases.size(), 25u);
  for (auto& c : cases) ASSERT_TRUE(c->matched(20s)) << c->name << " not matched";
  // The peer's "out" writer may match our reader slightly after its "in" reader matched our
  // writer: republish until every echo arrived.
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  std::set<std::string> missing;
  do {
    missing.clear();
    for (auto& c : cases) {
      if (!c->received()) {
        c->publish();
        missing.insert(c->name);
      }
    }
    if (missing.empty()) break;
    std::this_thread::sleep_for(100ms);
  } while (std::chrono::steady_clock::now() < deadline);
  for (auto& c : cases) {
    EXPECT_TRUE(c->received()) << c->name << " never echoed";
    EXPECT_TRUE(c->equal()) << c->name << " echoed with different content";
    // Field-less types (only the implicit structure_needs_at_least_one_member) stay default.
    if (c->name != "lifecycle_msgs/srv/GetState_Request" && c->name != "std_msgs/msg/Empty") {
      EXPECT_TRUE(c->nonTrivial()) << c->name << " test sample equals a default message";
    }
  }
}

TEST(Service, EpisodeRoundTripMatchesRequestIds) {
  Node node("dds_client");
  auto client = node.createClient<pronk::srv::Episode>("/dds_test/episode");
  ASSERT_TRUE(client->waitForService(20s));
  // Several concurrent calls must each get their own reply (request id matching).
  std::vector<std::thread> threads;
  std::mutex m;
  std::map<uint64_t, pronk_msgs::srv::Episode_Response> replies;
  for (uint64_t id = 1; id <= 4; ++id) {
    threads.emplace_back([&, id] {
      pronk_msgs::srv::Episode_Request req;
      req.episode_id(id);
      req.initial_state({0.0, 0.3, 0.01 * static_cast<double>(id), 1.0, 0.0, 0.0});
      req.duration_s(static_cast<double>(id));
      req.output_times_s({0.1, 0.2});
      auto res = client->call(req, 10s);
      ASSERT_TRUE(res.has_value()) << "call " << id << " timed out";
      std::lock_guard<std::mutex> lock(m);
      replies[id] = *res;
    });
  }
  for (auto& t : threads) t.join();
  ASSERT_EQ(replies.size(), 4u);
  for (const auto& [id, res] : replies) {
    EXPECT_EQ(res.episode_id(), id);
    EXPECT_EQ(res.reason(), "echo " + std::to_string(id));
    ASSERT_EQ(res.outputs().size(), 6u);
    EXPECT_DOUBLE_EQ(res.outputs()[2], 0.01 * static_cast<double>(id));
    EXPECT_DOUBLE_EQ(res.energy_j(), 2.0 * static_cast<double>(id));
  }
}

TEST(Service, PlanReplyWithLargeSequences) {
  Node node("dds_plan_client");
  auto client = node.createClient<pronk::srv::PlanRequest>("/dds_test/plan");
  pronk_msgs::srv::PlanRequest_Request req;
  req.case_name("elastic");
  auto res = client->call(req, 20s);
  ASSERT_TRUE(res.has_value());
  EXPECT_TRUE(res->ok());
  EXPECT_EQ(res->plan().case_name(), "elastic");
  EXPECT_EQ(res->plan().x().size(), 151u * 6u);
}

TEST(Service, CallToMissingServiceTimesOut) {
  Node node("dds_nobody");
  auto client = node.createClient<pronk::srv::Episode>("/dds_test/no_such_service");
  const auto t0 = std::chrono::steady_clock::now();
  auto res = client->call(pronk_msgs::srv::Episode_Request{}, 300ms);
  EXPECT_FALSE(res.has_value());
  // It waited its timeout (never returns early); the upper bound only catches a hang.
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 300ms);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 60s);
}

TEST(Lifecycle, RemoteTransitionsFollowTheStateMachine) {
  Node node("dds_lc_client");
  auto change = node.createClient<pronk::srv::ChangeState>("/dds_peer_lc/change_state");
  auto get = node.createClient<pronk::srv::GetState>("/dds_peer_lc/get_state");
  auto state = [&] {
    auto r = get->call(lifecycle_msgs::srv::GetState_Request{}, 10s);
    EXPECT_TRUE(r.has_value());
    return r ? r->current_state().label() : std::string("timeout");
  };
  auto transition = [&](uint8_t id) {
    lifecycle_msgs::srv::ChangeState_Request req;
    req.transition().id(id);
    auto r = change->call(req, 10s);
    EXPECT_TRUE(r.has_value());
    return r && r->success();
  };
  namespace TC = lifecycle_msgs::msg::Transition_Constants;
  EXPECT_EQ(state(), "unconfigured");
  EXPECT_FALSE(transition(TC::TRANSITION_ACTIVATE));  // not valid from unconfigured
  EXPECT_EQ(state(), "unconfigured");
  EXPECT_TRUE(transition(TC::TRANSITION_CONFIGURE));
  EXPECT_EQ(state(), "inactive");
  EXPECT_TRUE(transition(TC::TRANSITION_ACTIVATE));
  EXPECT_EQ(state(), "active");
  EXPECT_TRUE(transition(TC::TRANSITION_DEACTIVATE));
  EXPECT_TRUE(transition(TC::TRANSITION_CLEANUP));
  EXPECT_EQ(state(), "unconfigured");
}

namespace {
class FlakyNode : public pronk::services::LifecycleNode {
 public:
  FlakyNode() : LifecycleNode("flaky") {}
  int configure_calls = 0;
  bool activate_throws = true;

 protected:
  pronk::services::CallbackReturn onConfigure() override {
    return ++configure_calls == 1 ? pronk::services::CallbackReturn::kFailure
                                  : pronk::services::CallbackReturn::kSuccess;
  }
  pronk::services::CallbackReturn onActivate() override {
    if (activate_throws) throw std::runtime_error("motor driver not responding");
    return pronk::services::CallbackReturn::kSuccess;
  }
};
}  // namespace

TEST(Lifecycle, LocalFailureAndErrorPaths) {
  using S = pronk::services::LifecycleState;
  FlakyNode n;
  EXPECT_EQ(n.state(), S::kUnconfigured);
  EXPECT_FALSE(n.activate());   // invalid from unconfigured, no callback
  EXPECT_FALSE(n.configure());  // kFailure: stays unconfigured
  EXPECT_EQ(n.state(), S::kUnconfigured);
  EXPECT_TRUE(n.configure());
  EXPECT_EQ(n.state(), S::kInactive);
  EXPECT_FALSE(n.activate());  // throws -> onError (success) -> unconfigured
  EXPECT_EQ(n.state(), S::kUnconfigured);
  n.activate_throws = false;
  EXPECT_TRUE(n.configure());
  EXPECT_TRUE(n.activate());
  EXPECT_EQ(n.state(), S::kActive);
  EXPECT_TRUE(n.shutdown());
  EXPECT_EQ(n.state(), S::kFinalized);
  EXPECT_FALSE(n.configure());  // finalized is terminal
}

TEST(Generic, SerializedBytesRoundTripThroughTypedPeer) {
  // Generic endpoints only in this test binary run (ctest filter), typed in the peer.
  Node node("dds_generic");
  const auto* info = pronk::msgs::findType("pronk_msgs/msg/JointState");
  ASSERT_NE(info, nullptr);
  const std::vector<uint8_t> bytes = info->make_sample(11);
  ASSERT_GE(bytes.size(), 4u);
  EXPECT_EQ(bytes[0], 0x00);
  EXPECT_EQ(bytes[1], 0x01);  // CDR_LE encapsulation
  pronk::services::GenericPublisher pub(node, "/dds_test/in/pronk_msgs/msg/JointState",
                                        info->dds_name, Qos::Default());
  std::mutex m;
  std::optional<pronk::services::SerializedMessage> got;
  pronk::services::GenericSubscription sub(node, "/dds_test/out/pronk_msgs/msg/JointState",
                                           info->dds_name, Qos::Default(),
                                           [&](const pronk::services::SerializedMessage& s) {
                                             std::lock_guard<std::mutex> lock(m);
                                             got = s;
                                           });
  ASSERT_TRUE(pub.waitForSubscriptions(1, 20s));
  ASSERT_TRUE(sub.waitForPublishers(1, 20s));
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (std::chrono::steady_clock::now() < deadline) {
    {
      std::lock_guard<std::mutex> lock(m);
      if (got) break;
    }
    pub.publish(bytes);
    std::this_thread::sleep_for(100ms);
  }
  std::lock_guard<std::mutex> lock(m);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->data, bytes);
  EXPECT_GT(got->info.source_timestamp_ns, 0);
  std::ostringstream yaml;
  info->print_yaml(got->data.data(), got->data.size(), yaml);
  EXPECT_NE(yaml.str().find("position: ["), std::string::npos) << yaml.str();
}

TEST(Graph, DiscoversPeerTopicsWithRosNamesAndTypes) {
  Node node("dds_graph");
  pronk::services::EndpointInfo e;
  ASSERT_TRUE(
      node.context().graph().waitForWriter("rt/dds_test/out/pronk_msgs/msg/JointState", 20s, &e));
  EXPECT_EQ(e.ros_name, "/dds_test/out/pronk_msgs/msg/JointState");
  EXPECT_EQ(e.dds_type, "pronk_msgs::msg::dds_::JointState_");
  EXPECT_EQ(e.ros_type, "pronk_msgs/msg/JointState");
  EXPECT_EQ(e.qos.reliability, pronk::services::Reliability::kReliable);
  EXPECT_EQ(e.qos.durability, pronk::services::Durability::kVolatile);
  // Endpoints are discovered one by one: poll until the service request reader shows up.
  bool saw_service = false;
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (!saw_service && std::chrono::steady_clock::now() < deadline) {
    for (const auto& t : node.context().graph().topics()) {
      if (t.dds_topic == "rq/dds_test/episodeRequest" && t.readers >= 1) {
        saw_service = true;
        EXPECT_EQ(t.dds_type, "pronk_msgs::srv::dds_::Episode_Request_");
        EXPECT_EQ(t.ros_name, "/dds_test/episode");
      }
    }
    if (!saw_service) std::this_thread::sleep_for(20ms);
  }
  EXPECT_TRUE(saw_service);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ::testing::AddGlobalTestEnvironment(new PeerEnv);
  return RUN_ALL_TESTS();
}
