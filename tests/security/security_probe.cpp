// security_probe: one participant of the DDS-Security test (security_test.sh). Its identity
// comes from the environment (ROS_SECURITY_* with ROS_SECURITY_ENCLAVE_OVERRIDE, or none).
//   security_probe learner READY_FILE GO_FILE  drives pronk-hw-bridge (virtual backend) through
//       its lifecycle and 300 PD commands, runs one pronk-sim-node episode, writes READY_FILE,
//       waits for GO_FILE (the attackers have run), then checks that the bridge accepted nothing
//       else and is still active, and deactivates it.
//   security_probe intruder  must neither discover nor reach the command topics and lifecycle
//       services; publishes 600 commands, an e-stop and a feedforward anyway, calls change_state.
//   security_probe unpermitted  (valid identity without those permissions): creating a writer on
//       /pronk/joint_command, /pronk/estop or a change_state client must be refused.
//   security_probe start  creates a participant and exits 0 (start-up checks).
// Exit 0 = the expectation held, 1 = it did not (reason on stderr).
#include <unistd.h>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <thread>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <sstream>

#include "pronk/common/cli.hpp"
#include "pronk/msgs/all.hpp"
#include "pronk/services/runtime.hpp"
#include "pronk/testing/wait_for.hpp"

using namespace std::chrono_literals;
namespace services = pronk::services;
namespace cli = pronk::cli;
namespace TC = lifecycle_msgs::msg::Transition_Constants;

namespace {

int failures = 0;
void expect(bool ok, const std::string& what) {
  std::fprintf(stderr, "[security_probe] %s: %s\n", ok ? "ok" : "FAILED", what.c_str());
  if (!ok) ++failures;
}

// 10 ms polls: the probe's conditions are discovery-bound (seconds).
template <typename F>
bool waitFor(F pred, std::chrono::milliseconds timeout) {
  return pronk::testing::waitFor(pred, timeout, 10ms);
}

struct Observer {
  std::mutex mu;
  std::map<std::string, std::string> diag;
  std::array<double, 12> q{};
  uint64_t js = 0, diag_count = 0;
  std::shared_ptr<services::Subscription<pronk_msgs::msg::JointState>> js_sub;
  std::shared_ptr<services::Subscription<pronk_msgs::msg::Diagnostics>> diag_sub;
  explicit Observer(services::Node& node) {
    js_sub = node.createSubscription<pronk_msgs::msg::JointState>(
        "/pronk/joint_states", services::Qos::SensorData(),
        [this](const pronk_msgs::msg::JointState& m) {
          std::lock_guard<std::mutex> lk(mu);
          for (size_t j = 0; j < 12; ++j) q[j] = m.position()[j];
          ++js;
        });
    diag_sub = node.createSubscription<pronk_msgs::msg::Diagnostics>(
        "/pronk/diagnostics", services::Qos::Default(),
        [this](const pronk_msgs::msg::Diagnostics& m) {
          std::lock_guard<std::mutex> lk(mu);
          for (const auto& v : m.values()) diag[v.key()] = v.value();
          ++diag_count;
        });
  }
  std::string get(const std::string& k) {
    std::lock_guard<std::mutex> lk(mu);
    auto it = diag.find(k);
    return it == diag.end() ? "" : it->second;
  }
  double thighMean() {
    std::lock_guard<std::mutex> lk(mu);
    return (q[1] + q[4] + q[7] + q[10]) / 4.0;
  }
};

pronk_msgs::msg::JointCommand pdCommand(double thigh_q_rad) {
  pronk_msgs::msg::JointCommand cmd;
  cmd.mode(pronk_msgs::msg::JointCommand_Constants::MODE_PD);
  for (int j = 0; j < 12; ++j) {
    cmd.q_ref()[j] = j % 3 == 1 ? thigh_q_rad : (j % 3 == 2 ? -1.6 : 0.0);
    cmd.kp()[j] = j % 3 == 1 ? 20.0 : 0.0;
    cmd.kd()[j] = 0.5;
  }
  return cmd;
}

int learner(const std::string& ready_file, const std::string& go_file) {
  services::Node node("learner");
  Observer obs(node);
  auto change = node.createClient<pronk::srv::ChangeState>("/pronk/hw_bridge/change_state");
  auto get = node.createClient<pronk::srv::GetState>("/pronk/hw_bridge/get_state");
  auto episode = node.createClient<pronk::srv::Episode>("/pronk/sim/episode");
  auto cmd_pub = node.createPublisher<pronk_msgs::msg::JointCommand>("/pronk/joint_command",
                                                                     services::Qos::Default());
  auto state = [&] {
    auto r = get->call(lifecycle_msgs::srv::GetState_Request{}, 10s);
    return r ? r->current_state().label() : std::string("(no reply)");
  };
  auto transition = [&](uint8_t id) {
    lifecycle_msgs::srv::ChangeState_Request req;
    req.transition().id(id);
    auto r = change->call(req, 10s);
    return r && r->success();
  };
  expect(change->waitForService(30s) && get->waitForService(30s),
         "bridge lifecycle services discovered (secure)");
  const std::string s0 = state();
  expect(s0 == "unconfigured", "bridge starts unconfigured (got " + s0 + ")");
  expect(transition(TC::TRANSITION_CONFIGURE), "configure accepted");
  expect(transition(TC::TRANSITION_ACTIVATE), "activate accepted");
  expect(cmd_pub->waitForSubscriptions(1, 20s), "bridge subscribed to /pronk/joint_command");
  expect(waitFor([&] { return obs.js > 10 && obs.get("mode") == "damping"; }, 10000ms),
         "bridge active, states readable (mode " + obs.get("mode") + ")");
  const double thigh0 = obs.thighMean();
  const uint64_t accepted0 = std::stoull("0" + obs.get("commands_accepted"));
  // PD toward rest + 0.1 rad with kp 20 against the emulator's 80 N m/rad: +0.025 rad.
  const int n = 300;
  for (int i = 0; i < n; ++i) {
    auto cmd = pdCommand(thigh0 + 0.1);
    cmd.seq(uint64_t(i));
    cmd.stamp(services::now());
    cmd_pub->publish(cmd);
    std::this_thread::sleep_for(5ms);
  }
  const double moved = obs.thighMean() - thigh0;
  expect(obs.get("mode") == "running", "bridge runs the learner's commands");
  expect(moved > 0.015 && moved < 0.035,
         "thighs moved toward the command, +" + std::to_string(moved) + " rad (expect +0.025)");
  // The 500 Hz loop takes the newest command of a burst, so a loaded machine may skip a few.
  auto taken = [&] { return std::stoull("0" + obs.get("commands_accepted")) - accepted0; };
  waitFor([&] { return taken() >= uint64_t(n); }, 2000ms);
  expect(taken() >= uint64_t(n) * 9 / 10 && taken() <= uint64_t(n),
         "bridge took " + std::to_string(taken()) + " of the learner's " + std::to_string(n) +
             " commands");
  expect(episode->waitForService(30s), "sim episode service discovered (secure)");
  pronk_msgs::srv::Episode_Request req;
  req.episode_id(7);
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
  auto res = episode->call(req, 60s);
  expect(res.has_value() && res->status() == pronk_msgs::srv::Episode_Response_Constants::STATUS_OK,
         "sim episode answered OK over the encrypted service");

  const std::string accepted = obs.get("commands_accepted");
  const std::string ff = obs.get("feedforward_accepted");
  { std::ofstream(ready_file) << accepted << "\n"; }
  std::fprintf(stderr, "[security_probe] ready: commands_accepted=%s; waiting for %s\n",
               accepted.c_str(), go_file.c_str());
  expect(waitFor([&] { return ::access(go_file.c_str(), F_OK) == 0; }, 300000ms),
         "attackers finished");
  std::this_thread::sleep_for(500ms);  // two more diagnostics periods
  const uint64_t diag_before = obs.diag_count;
  expect(waitFor([&] { return obs.diag_count > diag_before + 2; }, 3000ms), "diagnostics flowing");
  expect(obs.get("commands_accepted") == accepted, "no command from the attackers accepted (" +
                                                       obs.get("commands_accepted") +
                                                       " == " + accepted + ")");
  expect(obs.get("feedforward_accepted") == ff, "no feedforward from the attackers accepted");
  expect(obs.get("estop") == "0" && obs.get("mode") != "fault", "no e-stop from the attackers");
  const std::string s1 = state();
  expect(s1 == "active", "bridge still active: no attacker lifecycle call (got " + s1 + ")");
  expect(transition(TC::TRANSITION_DEACTIVATE), "learner deactivates the bridge");
  return failures == 0 ? 0 : 1;
}

int intruder() {
  services::Node node("intruder");
  Observer obs(node);
  auto cmd_pub = node.createPublisher<pronk_msgs::msg::JointCommand>("/pronk/joint_command",
                                                                     services::Qos::Default());
  auto ff_pub = node.createPublisher<pronk_msgs::msg::FeedforwardProfile>("/pronk/feedforward",
                                                                          services::Qos::Latched());
  auto estop_pub =
      node.createPublisher<pronk_msgs::msg::EStop>("/pronk/estop", services::Qos::Latched());
  auto change = node.createClient<pronk::srv::ChangeState>("/pronk/hw_bridge/change_state");
  auto episode = node.createClient<pronk::srv::Episode>("/pronk/sim/episode");
  // Fast DDS 2.9.1 ignores allow_unauthenticated_participants (honoured from 2.11 and 2.6.10):
  // a participant without credentials sees nothing of the secured participants, states included.
  std::this_thread::sleep_for(5s);
  expect(obs.js == 0 && obs.diag_count == 0,
         "no state sample reaches a participant without credentials (" + std::to_string(obs.js) +
             " joint states)");
  expect(!cmd_pub->waitForSubscriptions(1, 1s), "no reader of /pronk/joint_command matched");
  std::ostringstream own;
  own << services::Context::global()->participant()->guid().guidPrefix;
  int remote = 0;
  bool discovered = false;
  for (const auto& e : services::Context::global()->graph().endpoints()) {
    if (e.guid.rfind(own.str(), 0) == 0) continue;  // this participant's own endpoints
    ++remote;
    const std::string& t = e.dds_topic;
    if (t == "rt/pronk/joint_command" || t == "rt/pronk/feedforward" || t == "rt/pronk/estop" ||
        t.rfind("rq/", 0) == 0 || t.rfind("rr/", 0) == 0) {
      discovered = true;
      std::fprintf(stderr, "[security_probe] discovered protected %s %s %s\n",
                   e.is_writer ? "writer" : "reader", t.c_str(), e.guid.c_str());
    }
  }
  expect(!discovered, "no protected endpoint discovered (" + std::to_string(remote) +
                          " remote endpoints in the graph)");
  for (int i = 0; i < 600; ++i) {
    auto cmd = pdCommand(1.2);
    cmd.seq(uint64_t(100000 + i));
    cmd.stamp(services::now());
    cmd_pub->publish(cmd);
    std::this_thread::sleep_for(1ms);
  }
  pronk_msgs::msg::EStop e;
  e.engaged(true);
  e.source("intruder");
  estop_pub->publish(e);
  pronk_msgs::msg::FeedforwardProfile ff;
  ff.stamp(services::now());
  ff.profile_id(666);
  ff.variance_s2(4e-4);
  ff.nominal_dt_s(0.01);
  ff.nominal_torque(std::vector<double>(4 * 30, 5.0));
  ff_pub->publish(ff);
  expect(!change->waitForService(3s), "bridge change_state not discovered");
  lifecycle_msgs::srv::ChangeState_Request req;
  req.transition().id(TC::TRANSITION_DEACTIVATE);
  expect(!change->call(req, 3s).has_value(), "change_state deactivate got no reply");
  req.transition().id(TC::TRANSITION_ACTIVE_SHUTDOWN);
  expect(!change->call(req, 2s).has_value(), "change_state shutdown got no reply");
  expect(!episode->waitForService(2s), "sim episode service not discovered");
  return failures == 0 ? 0 : 1;
}

template <typename F>
void expectRefused(const std::string& what, F create) {
  try {
    create();
    expect(false, what + " refused (it was created)");
  } catch (const std::exception& ex) {
    expect(true, what + " refused: " + ex.what());
  }
}

int unpermitted() {
  services::Node node("monitor");
  Observer obs(node);
  expect(waitFor([&] { return obs.js > 10; }, 15000ms),
         "joint states readable with the monitor identity");
  expectRefused("writer on /pronk/joint_command", [&] {
    return node.createPublisher<pronk_msgs::msg::JointCommand>("/pronk/joint_command",
                                                               services::Qos::Default());
  });
  expectRefused("writer on /pronk/feedforward", [&] {
    return node.createPublisher<pronk_msgs::msg::FeedforwardProfile>("/pronk/feedforward",
                                                                     services::Qos::Latched());
  });
  expectRefused("writer on /pronk/estop", [&] {
    return node.createPublisher<pronk_msgs::msg::EStop>("/pronk/estop", services::Qos::Latched());
  });
  expectRefused("client of /pronk/hw_bridge/change_state", [&] {
    return node.createClient<pronk::srv::ChangeState>("/pronk/hw_bridge/change_state");
  });
  // Its permitted read-only call works: the identity itself is valid.
  auto get = node.createClient<pronk::srv::GetState>("/pronk/hw_bridge/get_state");
  auto r = get->call(lifecycle_msgs::srv::GetState_Request{}, 15s);
  expect(r.has_value(), "permitted get_state answered (" +
                            (r ? r->current_state().label() : std::string("no reply")) + ")");
  return failures == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"DDS-Security roles of tests/security/security_test.sh.", "security_probe"};
  app.require_subcommand(1);
  std::string ready, go;
  auto* learner_cmd =
      app.add_subcommand("learner", "secure learner: READY file, then waits for GO");
  learner_cmd->add_option("ready", ready, "file created once the learner is up")->required();
  learner_cmd->add_option("go", go, "file that ends the run")->required();
  auto* intruder_cmd = app.add_subcommand("intruder", "unsecured participant, must see nothing");
  auto* unpermitted_cmd = app.add_subcommand("unpermitted", "secure node outside its permissions");
  auto* start_cmd = app.add_subcommand("start", "creates one secure node and exits");
  if (auto rc = cli::parse(app, argc, argv)) return *rc;
  try {
    if (*learner_cmd) return learner(ready, go);
    if (*intruder_cmd) return intruder();
    if (*unpermitted_cmd) return unpermitted();
    if (*start_cmd) services::Node node("start_probe");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
