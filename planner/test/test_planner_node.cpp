// DDS test of pronk-planner (runs inside its own network namespace via PRONK_NETNS_WRAPPER):
// a real Ipopt solve through /pronk/plan, the latched /pronk/reference for a late joiner, the
// cache, a warm start, and error replies to invalid requests with the server staying alive.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "pronk/msgs/all.hpp"
#include "pronk/services/runtime.hpp"
#include "pronk/testing/child_process.hpp"

using namespace std::chrono_literals;
using Request = pronk_msgs::srv::PlanRequest_Request;
using Response = pronk_msgs::srv::PlanRequest_Response;

namespace {

using pronk::testing::spawnProcess;

bool alive(pid_t pid) {
  int status = 0;
  return waitpid(pid, &status, WNOHANG) == 0;
}

/// Runs a command, returns (exit code, combined output).
std::pair<int, std::string> runCapture(const std::string& cmd) {
  std::string out;
  FILE* f = popen((cmd + " 2>&1").c_str(), "r");
  if (!f) return {-1, ""};
  char buf[512];
  while (fgets(buf, sizeof buf, f)) out += buf;
  const int st = pclose(f);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

TEST(PlannerNode, BadCommandLineAndParametersExit2) {
  auto [rc, out] = runCapture(std::string(PRONK_PLANNER_NODE) + " --bogus 1");
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("--bogus"), std::string::npos) << out;

  const std::string file = "/tmp/pronk_planner_node_test_" + std::to_string(getpid()) + ".yaml";
  {
    std::ofstream f(file);
    f << "planner:\n  ros__parameters:\n    solve_timeout_s: 30.0\n    bogus_key: 1\n";
  }
  std::tie(rc, out) = runCapture(std::string(PRONK_PLANNER_NODE) + " --params " + file);
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("bogus_key"), std::string::npos) << out;
  {
    std::ofstream f(file);
    f << "planner:\n  ros__parameters:\n    solve_timeout_s: -1.0\n";
  }
  std::tie(rc, out) = runCapture(std::string(PRONK_PLANNER_NODE) + " --params " + file);
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("solve_timeout_s"), std::string::npos) << out;
  std::remove(file.c_str());

  std::tie(rc, out) = runCapture(std::string(PRONK_PLANNER_NODE) + " --preload elastic,nosuch");
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("nosuch"), std::string::npos) << out;

  std::tie(rc, out) = runCapture(std::string(PRONK_PLANNER_NODE) + " --timeout-s 0.01");
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("pronk-planner: error: --timeout-s: expected a number in [0.1, 3600]"),
            std::string::npos)
      << out;
  std::tie(rc, out) = runCapture(std::string(PRONK_PLANNER_NODE) + " stray");
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("stray"), std::string::npos) << out;
}

TEST(PlannerNode, ServesCachesLatchesAndRejectsBadRequests) {
  const pid_t pid = spawnProcess(
      {PRONK_PLANNER_NODE, "--config-dir", PRONK_PLANNER_CONFIG_DIR, "--timeout-s", "150"});
  ASSERT_GT(pid, 0);
  pronk::services::Node node("planner_node_test_client");
  auto client = node.createClient<pronk::srv::PlanRequest>("/pronk/plan");
  ASSERT_TRUE(client->waitForService(30s));

  // 1. Cold solve of the elastic case (case default theta_virt = 13 deg).
  Request req;
  req.case_name("elastic");
  auto t0 = std::chrono::steady_clock::now();
  auto res = client->call(req, 170s);
  const double t_cold = seconds(t0);
  ASSERT_TRUE(res.has_value()) << "no reply within 170 s";
  ASSERT_TRUE(res->ok()) << res->status() << ": " << res->message();
  EXPECT_EQ(res->status(), "converged");
  EXPECT_NE(res->message().find("cold start"), std::string::npos) << res->message();
  const auto& plan = res->plan();
  EXPECT_EQ(plan.case_name(), "elastic");
  EXPECT_EQ(plan.n_nodes(), 150);
  EXPECT_EQ(plan.x().size(), 151u * 6u);
  EXPECT_EQ(plan.u().size(), 150u * 4u);
  EXPECT_NEAR(plan.params().theta_virt_rad(), 13.0 * M_PI / 180.0, 1e-9);
  EXPECT_LE(plan.solver().constraint_violation(), 1e-6);
  EXPECT_GT(plan.cot(), 0.0);
  EXPECT_GT(plan.distance_m(), 0.0);
  EXPECT_DOUBLE_EQ(plan.params().k_nm_per_rad()[0], 100.0);
  std::printf("cold solve through /pronk/plan: %.2f s, cot %.6f, %d iterations\n", t_cold,
              plan.cot(), plan.solver().iterations());

  // 2. Late-joining subscriber gets the same plan from the latched /pronk/reference.
  auto ref = node.createSubscription<pronk_msgs::msg::Plan>(
      "/pronk/reference", pronk::services::Qos::Latched(), nullptr);
  ASSERT_TRUE(ref->waitForData(15s)) << "nothing latched on /pronk/reference";
  pronk_msgs::msg::Plan latched;
  ASSERT_TRUE(ref->take(latched));
  EXPECT_EQ(latched.case_name(), "elastic");
  EXPECT_DOUBLE_EQ(latched.cot(), plan.cot());
  EXPECT_EQ(latched.x(), plan.x());

  // 3. Identical request: served from the cache, fast.
  t0 = std::chrono::steady_clock::now();
  auto cached = client->call(req, 30s);
  const double t_cache = seconds(t0);
  ASSERT_TRUE(cached.has_value());
  ASSERT_TRUE(cached->ok()) << cached->message();
  EXPECT_NE(cached->message().find("cache"), std::string::npos) << cached->message();
  EXPECT_DOUBLE_EQ(cached->plan().cot(), plan.cot());
  EXPECT_EQ(cached->plan().x(), plan.x());  // the same plan, not a new solve
  // Wall time on a shared machine is a figure, not an assertion (the message says "cache").
  std::printf("cached reply: %.3f s (cold %.2f s)\n", t_cache, t_cold);

  // 4. Invalid requests: error replies naming the field, no solve.
  auto expectInvalid = [&](const Request& bad, const std::string& field) {
    const auto t = std::chrono::steady_clock::now();
    auto r = client->call(bad, 30s);
    ASSERT_TRUE(r.has_value()) << "no reply for invalid request (" << field << ")";
    EXPECT_FALSE(r->ok());
    EXPECT_EQ(r->status(), "invalid_request") << r->message();
    EXPECT_NE(r->message().find(field), std::string::npos) << r->message();
    std::printf("invalid request (%s) answered in %.3f s\n", field.c_str(), seconds(t));
  };
  Request nan_theta = req;
  nan_theta.set_theta_virt(true);
  nan_theta.theta_virt_rad(std::numeric_limits<double>::quiet_NaN());
  expectInvalid(nan_theta, "theta_virt_rad");
  Request big_theta = req;
  big_theta.set_theta_virt(true);
  big_theta.theta_virt_rad(2.0);
  expectInvalid(big_theta, "theta_virt_rad");
  // The one range of theta_virt (pronk::planner::kThetaVirtMinDeg..MaxDeg, as the YAML key and
  // pronk-plan --theta-virt): 0 rad was accepted by the node before, 1..45 deg is the range.
  Request zero_theta = req;
  zero_theta.set_theta_virt(true);
  zero_theta.theta_virt_rad(0.0);
  expectInvalid(zero_theta, "(1 to 45 deg)");
  Request unknown_case;
  unknown_case.case_name("no_such_case");
  expectInvalid(unknown_case, "no_such_case");
  Request traversal;
  traversal.case_name("../config/elastic");
  expectInvalid(traversal, "case_name");
  Request negative_k = req;
  negative_k.override_names({"k_nm_per_rad[0]"});
  negative_k.override_values({-5.0});
  expectInvalid(negative_k, "k_Nm_per_rad[0]");
  Request unknown_key = req;
  unknown_key.override_names({"model.spring_color"});
  unknown_key.override_values({1.0});
  expectInvalid(unknown_key, "spring_color");
  Request nan_override = req;
  nan_override.override_names({"model.m_kg"});
  nan_override.override_values({std::numeric_limits<double>::infinity()});
  expectInvalid(nan_override, "m_kg");
  Request mismatched = req;
  mismatched.override_names({"model.m_kg"});
  expectInvalid(mismatched, "override_values");

  // 5. Still alive; a new theta warm-starts from the cached 13 deg plan.
  ASSERT_TRUE(alive(pid));
  Request warm = req;
  warm.set_theta_virt(true);
  warm.theta_virt_rad(14.0 * M_PI / 180.0);
  t0 = std::chrono::steady_clock::now();
  auto wres = client->call(warm, 170s);
  const double t_warm = seconds(t0);
  ASSERT_TRUE(wres.has_value());
  ASSERT_TRUE(wres->ok()) << wres->status() << ": " << wres->message();
  EXPECT_NE(wres->message().find("warm start from theta_virt 13"), std::string::npos)
      << wres->message();
  // The kept worker still holds the 13 deg solver state: a primal-dual warm start, and far
  // fewer iterations than the cold solve.
  EXPECT_NE(wres->message().find("[primal-dual]"), std::string::npos) << wres->message();
  EXPECT_LT(wres->plan().solver().iterations(), plan.solver().iterations());
  // theta_virt arrives exactly (no degree text round trip): the touchdown height matches it.
  EXPECT_EQ(wres->plan().params().theta_virt_rad(), 14.0 * M_PI / 180.0);
  EXPECT_LE(wres->plan().solver().constraint_violation(), 1e-6);
  EXPECT_NE(wres->plan().cot(), plan.cot());
  std::printf("warm-started solve (14 deg from 13 deg): %.2f s, %d iterations (cold: %d)\n", t_warm,
              wres->plan().solver().iterations(), plan.solver().iterations());

  // 6. Clean shutdown on SIGTERM.
  ASSERT_TRUE(alive(pid));
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status)) << "status " << status;
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

TEST(PlannerNode, TimeoutKillsTheSolveAndShutdownAbortsIt) {
  // A 0.5 s timeout cannot fit an Ipopt solve: the child is killed, the reply says so and the
  // server keeps serving.
  const pid_t pid = spawnProcess({PRONK_PLANNER_NODE, "--config-dir", PRONK_PLANNER_CONFIG_DIR,
                                  "--timeout-s", "0.5", "--service", "/pronk/plan_timeout_test",
                                  "--reference", "/pronk/reference_timeout_test"});
  ASSERT_GT(pid, 0);
  pronk::services::Node node("planner_node_timeout_client");
  auto client = node.createClient<pronk::srv::PlanRequest>("/pronk/plan_timeout_test");
  ASSERT_TRUE(client->waitForService(30s));
  Request req;
  req.case_name("stiff");
  const auto t0 = std::chrono::steady_clock::now();
  auto res = client->call(req, 60s);
  ASSERT_TRUE(res.has_value());
  EXPECT_FALSE(res->ok());
  EXPECT_EQ(res->status(), "timeout") << res->message();
  // The solve was stopped by its 0.5 s timeout, not before (a late reply is only load).
  EXPECT_GE(seconds(t0), 0.5);
  std::printf("timeout reply after %.2f s (timeout 0.5 s)\n", seconds(t0));
  Request bad;
  bad.case_name("no_such_case");
  res = client->call(bad, 30s);
  ASSERT_TRUE(res.has_value());
  EXPECT_EQ(res->status(), "invalid_request");
  ASSERT_TRUE(alive(pid));
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "status " << status;

  // SIGTERM during a (preload) solve: the child is killed and the server exits 0 promptly.
  const pid_t pid2 = spawnProcess({PRONK_PLANNER_NODE, "--config-dir", PRONK_PLANNER_CONFIG_DIR,
                                   "--preload", "elastic", "--service", "/pronk/plan_preload_test",
                                   "--reference", "/pronk/reference_preload_test"});
  ASSERT_GT(pid2, 0);
  auto client2 = node.createClient<pronk::srv::PlanRequest>("/pronk/plan_preload_test");
  ASSERT_TRUE(client2->waitForService(30s));
  std::this_thread::sleep_for(500ms);
  const auto t1 = std::chrono::steady_clock::now();
  kill(pid2, SIGTERM);
  waitpid(pid2, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "status " << status;
  // A solve runs for tens of seconds: an exit well inside that shows it was aborted.
  EXPECT_LT(seconds(t1), 60.0);
  std::printf("exit %.2f s after SIGTERM during the preload solve\n", seconds(t1));
}

}  // namespace
