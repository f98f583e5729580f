// DDS test of pronk-sim-node (runs inside its own network namespace via PRONK_NETNS_WRAPPER).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "pronk/msgs/all.hpp"
#include "pronk/services/runtime.hpp"
#include "pronk/testing/child_process.hpp"

using namespace std::chrono_literals;

namespace {

using pronk::testing::spawnProcess;

int stop(pid_t pid) {
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

TEST(SimNode, EpisodeServiceAnswers) {
  const pid_t pid =
      spawnProcess({PRONK_SIM_NODE, "episode", "--service", "/pronk/sim/episode_test"});
  ASSERT_GT(pid, 0);
  pronk::services::Node node("sim_node_test_client");
  auto client = node.createClient<pronk::srv::Episode>("/pronk/sim/episode_test");
  ASSERT_TRUE(client->waitForService(20s));
  pronk_msgs::srv::Episode_Request req;
  req.episode_id(42);
  req.initial_state({0.0, 0.36, 0.0, 0.3, 0.0, 0.0});
  std::array<double, 12> kp{}, kd{}, q{};
  for (int leg = 0; leg < 4; ++leg) {
    kp[leg * 3] = 60.0;
    kd[leg * 3] = 1.0;
    q[leg * 3 + 1] = M_PI / 4;
    q[leg * 3 + 2] = -M_PI / 2;
  }
  req.kp(kp);
  req.kd(kd);
  req.q_ref(q);
  req.duration_s(0.3);
  req.output_times_s({0.0, 0.05});
  req.sample_dt_s(0.01);
  req.feedforward().variance_s2(4e-4);
  auto res = client->call(req, 60s);
  ASSERT_TRUE(res.has_value());
  EXPECT_EQ(res->episode_id(), 42u);
  EXPECT_EQ(res->status(), pronk_msgs::srv::Episode_Response_Constants::STATUS_OK) << res->reason();
  EXPECT_EQ(res->outputs().size(), 12u);
  EXPECT_GT(res->t_touchdown_s(), 0.05);
  // Output times are since the episode start (Episode.srv): echoed exactly; the state at
  // t = 0 is the initial one, and z has fallen by 0.05 s.
  ASSERT_EQ(res->output_times_s().size(), 2u);
  EXPECT_EQ(res->output_times_s()[1], 0.05);
  EXPECT_NEAR(res->outputs()[1], 0.36, 0.03);
  EXPECT_LT(res->outputs()[6 + 1], res->outputs()[1]);
  // Sampling at the reported touchdown, in the same single run: feet just on the ground.
  const double t_td = res->t_touchdown_s();
  req.output_times_s({t_td});
  res = client->call(req, 60s);
  ASSERT_TRUE(res.has_value());
  ASSERT_EQ(res->outputs().size(), 6u);
  EXPECT_EQ(res->t_touchdown_s(), t_td);  // deterministic
  EXPECT_NEAR(res->outputs()[1], 0.321, 0.01);
  EXPECT_GE(res->sample_times_s().size(), 30u);
  EXPECT_EQ(res->sample_torques().size(), 4 * res->sample_times_s().size());

  req.kp()[0] = std::numeric_limits<double>::quiet_NaN();
  res = client->call(req, 60s);
  ASSERT_TRUE(res.has_value());
  EXPECT_EQ(res->status(), pronk_msgs::srv::Episode_Response_Constants::STATUS_INVALID_REQUEST);
  EXPECT_NE(res->reason().find("kp"), std::string::npos) << res->reason();
  stop(pid);
}

TEST(SimNode, RealtimeModePublishesStatesAndClock) {
  pronk::services::Node node("sim_node_test_listener");
  std::atomic<int> n_js{0}, n_clock{0};
  std::atomic<bool> finite{true};
  auto js = node.createSubscription<pronk_msgs::msg::JointState>(
      "/pronk/joint_states", pronk::services::Qos::SensorData(),
      [&](const pronk_msgs::msg::JointState& m) {
        for (double v : m.position()) finite = finite && std::isfinite(v);
        ++n_js;
      });
  auto ck = node.createSubscription<rosgraph_msgs::msg::Clock>(
      "/clock", pronk::services::Qos::Default(),
      [&](const rosgraph_msgs::msg::Clock&) { ++n_clock; });
  const pid_t pid = spawnProcess(
      {PRONK_SIM_NODE, "realtime", "--rtf", "0", "--rate-hz", "500", "--duration", "600"});
  ASSERT_GT(pid, 0);
  const auto t0 = std::chrono::steady_clock::now();
  while ((n_js < 50 || n_clock < 50) && std::chrono::steady_clock::now() - t0 < 30s)
    std::this_thread::sleep_for(50ms);
  stop(pid);
  EXPECT_GE(n_js.load(), 50);
  EXPECT_GE(n_clock.load(), 50);
  EXPECT_TRUE(finite.load());
}

}  // namespace
