// Replays every repro of the hardware-safety issue against the three streaming plants, each a
// child process, from an ordinary DDS participant (this process; generic publishers, so it can
// also send payloads that are not valid CDR), inside a private network namespace:
//   bridge_virtual  pronk-hw-bridge --backend virtual (emulated drives), vcan_4bus.yaml
//   bridge_sim      pronk-hw-bridge --backend sim (drives on the simulated robot), sim_4bus.yaml
//   sim_node        pronk-sim-node realtime --rtf 1
// and asserts the safe outcome:
//   * a profile (the 1000 s repro, or a valid one) never keeps a plant running without commands:
//     damping within the watchdog, no profile torque at any joint;
//   * oversized / non-finite / spiking / mis-shaped / future / undecodable profiles and mode-99
//     commands are rejected and counted by reason in /pronk/diagnostics;
//   * an e-stop switches a running plant to damping (time measured and printed) and holds it;
//   * a plant started into an engaged, latched e-stop moves nothing (bridge: activation
//     refused, every joint state DISABLED; sim: damping from the first step until released).
// Waits are for events with generous timeouts (loaded 2-core machine).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "pronk/msgs/all.hpp"
#include "pronk/msgs/cdr.hpp"
#include "pronk/services/runtime.hpp"
#include "pronk/testing/child_process.hpp"
#include "pronk/testing/wait_for.hpp"

using namespace std::chrono_literals;
using namespace pronk;
using FfMsg = pronk_msgs::msg::FeedforwardProfile;
using CmdMsg = pronk_msgs::msg::JointCommand;
using EStopMsg = pronk_msgs::msg::EStop;
namespace FfC = pronk_msgs::msg::FeedforwardProfile_Constants;

namespace {

struct Plant {
  std::string name;
  std::vector<std::string> argv;
  std::string component;  // Diagnostics::component_name
  bool bridge;
};

void PrintTo(const Plant& p, std::ostream* os) { *os << p.name; }

/// The shipped calibration with a longer e-stop wait: discovery of the latched e-stop writer can
/// take seconds on a loaded machine, and the wait ends as soon as every publisher's state is in.
std::string withLongEstopWait(const std::string& name) {
  const std::string src = std::string(PRONK_SOURCE_DIR) + "/hw_bridge/config/" + name;
  const std::string dst = std::string(PRONK_WORK_DIR) + "/" + name;
  std::ifstream in(src);
  std::ofstream out(dst);
  std::string line;
  while (std::getline(in, line)) {
    if (line.find("  estop_wait_s:") == 0) line = "  estop_wait_s: 10.0";
    out << line << "\n";
  }
  return dst;
}

std::vector<Plant> plants() {
  const std::string src = PRONK_SOURCE_DIR;
  const std::string sim_cfg = src + "/sim/config/default.yaml";
  return {
      {"bridge_virtual",
       {PRONK_HW_BRIDGE, "--config", withLongEstopWait("vcan_4bus.yaml"), "--backend", "virtual",
        "--autostart", "activate"},
       "hw_bridge",
       true},
      {"bridge_sim",
       {PRONK_HW_BRIDGE, "--config", withLongEstopWait("sim_4bus.yaml"), "--backend", "sim",
        "--sim-config", sim_cfg, "--autostart", "activate"},
       "hw_bridge",
       true},
      {"sim_node",
       {PRONK_SIM_NODE, "realtime", "--config", sim_cfg, "--rtf", "1", "--estop-wait-s", "10"},
       "sim",
       false},
  };
}

using pronk::testing::waitFor;

/// The hostile participant: generic writers on the plant's inputs, typed readers of its outputs.
class Harness {
 public:
  explicit Harness(const Plant& p)
      : plant_(p),
        node_("safety_replay"),
        cmd_(node_, "/pronk/joint_command", msgs::MsgTraits<CmdMsg>::kDdsName,
             services::Qos::Default()),
        ff_(node_, "/pronk/feedforward", msgs::MsgTraits<FfMsg>::kDdsName,
            services::Qos::Latched()),
        estop_(node_, "/pronk/estop", msgs::MsgTraits<EStopMsg>::kDdsName,
               services::Qos::Latched()) {
    js_sub_ = node_.createSubscription<pronk_msgs::msg::JointState>(
        "/pronk/joint_states", services::Qos::SensorData(),
        [this](const pronk_msgs::msg::JointState& m) {
          std::lock_guard<std::mutex> lk(mu_);
          ++js_count_;
          latest_stamp_ns_ = services::toNs(m.stamp());
          for (int j = 0; j < kNumJoints; ++j) {
            if (j % kJointsPerLeg != kHip)
              max_effort_ = std::max(max_effort_, std::abs(m.effort()[j]));
            if (!(m.status()[j] & pronk_msgs::msg::JointState_Constants::STATUS_DISABLED))
              ++not_disabled_;
          }
          thigh_q_ = m.position()[jointIndex(kFR, kThigh)];
        });
    diag_sub_ = node_.createSubscription<pronk_msgs::msg::Diagnostics>(
        "/pronk/diagnostics", services::Qos::Default(),
        [this](const pronk_msgs::msg::Diagnostics& m) {
          if (m.component_name() != plant_.component) return;
          std::lock_guard<std::mutex> lk(mu_);
          diag_.clear();
          for (const auto& v : m.values()) diag_[v.key()] = v.value();
          modes_seen_.insert(diag_["mode"]);
          ++diag_count_;
        });
    commander_ = std::thread([this] { commandLoop(); });
    publishEstop(false);  // an operator's pendant publishes its (latched) state from the start
  }
  ~Harness() {
    stop_ = true;
    commander_.join();
    if (pid_ > 0) stopPlant();
  }

  void startPlant(const std::string& test) {
    static int run = 0;  // one log per start, kept for post-mortems
    log_ = std::string(PRONK_WORK_DIR) + "/" + test + "_" + plant_.name + "_" +
           std::to_string(getpid()) + "_" + std::to_string(++run) + ".log";
    pid_ = pronk::testing::spawnProcess(plant_.argv, {log_, "", true});
    ASSERT_GT(pid_, 0);
  }
  int stopPlant() {
    kill(pid_, SIGTERM);
    const int rc = pronk::testing::waitExit(pid_, 30s);
    pid_ = -1;
    return rc;
  }
  int waitPlantExit(std::chrono::seconds timeout) {
    const int rc = pronk::testing::waitExit(pid_, timeout);
    pid_ = -1;
    return rc;
  }
  std::string log() const {
    std::ifstream f(log_);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
  }

  // ---- outputs
  std::string diag(const std::string& k) {
    std::lock_guard<std::mutex> lk(mu_);
    auto it = diag_.find(k);
    return it == diag_.end() ? "" : it->second;
  }
  uint64_t count(const std::string& k) {
    const std::string v = diag(k);
    return v.empty() ? 0 : std::stoull(v);
  }
  bool waitMode(const std::string& m, std::chrono::milliseconds timeout) {
    return waitFor([&] { return diag("mode") == m; }, timeout);
  }
  bool waitCount(const std::string& k, uint64_t at_least, std::chrono::milliseconds timeout) {
    return waitFor([&] { return count(k) >= at_least; }, timeout);
  }
  bool waitStreaming(std::chrono::milliseconds timeout) {
    return waitFor(
        [&] {
          std::lock_guard<std::mutex> lk(mu_);
          return js_count_ > 20 && diag_count_ > 0;
        },
        timeout);
  }
  /// Starts a new observation window: modes seen, largest leg effort, states not DISABLED.
  void mark() {
    std::lock_guard<std::mutex> lk(mu_);
    modes_seen_.clear();
    modes_seen_.insert(diag_["mode"]);
    max_effort_ = 0.0;
    not_disabled_ = 0;
  }
  std::set<std::string> modesSeen() {
    std::lock_guard<std::mutex> lk(mu_);
    return modes_seen_;
  }
  double maxLegEffort() {
    std::lock_guard<std::mutex> lk(mu_);
    return max_effort_;
  }
  uint64_t notDisabledStates() {
    std::lock_guard<std::mutex> lk(mu_);
    return not_disabled_;
  }
  uint64_t jointStates() {
    std::lock_guard<std::mutex> lk(mu_);
    return js_count_;
  }
  int64_t plantNowNs() {
    std::lock_guard<std::mutex> lk(mu_);
    return latest_stamp_ns_;
  }

  // ---- inputs
  void streamCommands(bool on, uint8_t mode = pronk_msgs::msg::JointCommand_Constants::MODE_PD) {
    cmd_mode_ = mode;
    streaming_ = on;
  }
  void publishProfile(const FfMsg& m) { ASSERT_TRUE(ff_.publish(msgs::toCdr(m))); }
  void publishRaw(bool on_feedforward, const std::vector<uint8_t>& bytes) {
    (on_feedforward ? ff_ : cmd_).publish(bytes);
  }
  void publishEstop(bool engaged) {
    EStopMsg e;
    e.stamp(services::now());
    e.engaged(engaged);
    e.source("safety_replay");
    e.reason("test");
    ASSERT_TRUE(estop_.publish(msgs::toCdr(e)));
  }
  bool waitMatched(std::chrono::seconds timeout) {
    return cmd_.waitForSubscriptions(1, timeout) && ff_.waitForSubscriptions(1, timeout) &&
           estop_.waitForSubscriptions(1, timeout);
  }

 private:
  void commandLoop() {
    // Hips held (Kp 60, Kd 1), legs passive: the legs stand on their parallel springs
    // (sim/config/default.yaml; the bridge adds Eq. 30 on thighs and calves).
    CmdMsg c;
    for (int j = 0; j < kNumJoints; ++j) {
      if (j % kJointsPerLeg == kHip) {
        c.kp()[j] = 60.0;
        c.kd()[j] = 1.0;
      }
      const int k = j % kJointsPerLeg;
      c.q_ref()[j] = k == kThigh ? kRestThighRad : k == kCalf ? kRestCalfRad : 0.0;
    }
    uint64_t seq = 0;
    while (!stop_) {
      if (streaming_) {
        c.mode(cmd_mode_.load());
        c.seq(++seq);
        c.stamp(services::now());
        cmd_.publish(msgs::toCdr(c));
      }
      std::this_thread::sleep_for(10ms);
    }
  }

  Plant plant_;
  services::Node node_;
  services::GenericPublisher cmd_, ff_, estop_;
  std::shared_ptr<services::Subscription<pronk_msgs::msg::JointState>> js_sub_;
  std::shared_ptr<services::Subscription<pronk_msgs::msg::Diagnostics>> diag_sub_;
  std::mutex mu_;
  std::map<std::string, std::string> diag_;
  std::set<std::string> modes_seen_;
  uint64_t diag_count_ = 0, js_count_ = 0, not_disabled_ = 0;
  double max_effort_ = 0.0, thigh_q_ = 0.0;
  int64_t latest_stamp_ns_ = 0;
  std::atomic<bool> stop_{false}, streaming_{false};
  std::atomic<uint8_t> cmd_mode_{pronk_msgs::msg::JointCommand_Constants::MODE_PD};
  std::thread commander_;
  pid_t pid_ = -1;
  std::string log_;
};

FfMsg nominalProfile(int64_t stamp_ns, double dt, const std::vector<double>& torques) {
  FfMsg m;
  m.stamp(services::toTimeMsg(stamp_ns));
  m.profile_id(1);
  m.time_origin(FfC::TIME_ORIGIN_STAMP);
  m.variance_s2(4e-4);
  m.nominal_dt_s(dt);
  m.nominal_torque(torques);
  return m;
}

class SafetyReplay : public ::testing::TestWithParam<Plant> {
 protected:
  void startRunning(Harness& h, const char* test) {
    h.startPlant(test);
    ASSERT_TRUE(h.waitMatched(60s)) << "plant did not subscribe; log:\n" << h.log();
    ASSERT_TRUE(h.waitStreaming(60s)) << h.log();
    h.streamCommands(true);
    ASSERT_TRUE(h.waitMode("running", 30s)) << "mode " << h.diag("mode") << "\n" << h.log();
  }
};

// Repro 1: after the watchdog tripped, a profile with nominal_dt_s = 1000 and 40 N m (and then a
// valid 0.5 s profile of 40 N m) must neither restart the plant nor reach a motor.
TEST_P(SafetyReplay, ProfilesNeverOutliveTheWatchdog) {
  Harness h(GetParam());
  startRunning(h, "watchdog");
  h.streamCommands(false);
  ASSERT_TRUE(waitFor([&] { return h.diag("mode") == "damping"; }, 10000ms)) << h.diag("mode");
  EXPECT_GE(h.count("watchdog_trips"), 1u);
  h.mark();
  const uint64_t accepted0 = h.count("feedforward_accepted");
  h.publishProfile(nominalProfile(h.plantNowNs(), 1000.0, {40.0, 40.0, 40.0, 40.0}));
  EXPECT_TRUE(h.waitCount("feedforward_rejected.time_step", 1, 15000ms))
      << h.diag("feedforward_rejected");
  // A valid profile: 0.5 s of 40 N m per sagittal input (20 N m per joint).
  h.publishProfile(nominalProfile(h.plantNowNs(), 0.01, std::vector<double>(4 * 50, 40.0)));
  if (GetParam().bridge) {
    // Accepted into the bridge, executed only while RUNNING, which it is not.
    EXPECT_TRUE(h.waitCount("feedforward_accepted", accepted0 + 1, 15000ms));
  } else {
    // The sim starts a profile only with fresh commands: it waits, then expires (1 s).
    EXPECT_TRUE(h.waitCount("feedforward_rejected.expired", 1, 15000ms));
  }
  // Observe past the valid profile's window (0.5 s from its stamp).
  std::this_thread::sleep_for(1000ms);
  const auto modes = h.modesSeen();
  EXPECT_EQ(modes.count("running"), 0u) << "mode running without commands";
  EXPECT_LT(h.maxLegEffort(), 8.0) << "profile torque reached a joint (20 N m)";
  std::printf("[ MEASURE ] %s: largest leg effort without commands %.3f N m\n",
              GetParam().name.c_str(), h.maxLegEffort());
  EXPECT_EQ(h.count("feedforward_accepted"), accepted0 + (GetParam().bridge ? 1u : 0u));
}

// Repros 3 and 5: unbounded / non-finite / spiking / mis-shaped / future / undecodable profiles
// and mode-99 commands, each rejected and counted by reason, none executed.
TEST_P(SafetyReplay, HostileMessagesRejectedByReason) {
  Harness h(GetParam());
  startRunning(h, "hostile");
  const uint64_t accepted0 = h.count("feedforward_accepted");
  auto expectRejected = [&](const FfMsg& m, const std::string& reason) {
    const uint64_t before = h.count("feedforward_rejected." + reason);
    h.publishProfile(m);
    EXPECT_TRUE(h.waitCount("feedforward_rejected." + reason, before + 1, 20000ms))
        << reason << ": " << h.diag("feedforward_rejected." + reason);
  };
  {
    FfMsg m = nominalProfile(h.plantNowNs(), 0.0, {});
    m.t_touchdown_s(0.0);
    m.t_takeoff_s(0.3);
    std::vector<double> means(100000), weights(100000, 0.01);
    for (size_t i = 0; i < means.size(); ++i) means[i] = 0.3 * double(i) / double(means.size());
    m.means_s(means);
    m.weights(weights);
    expectRejected(m, "columns");
  }
  expectRejected(nominalProfile(h.plantNowNs(), 0.0001, std::vector<double>(4 * 5000, 0.0)),
                 "samples");
  expectRejected(nominalProfile(h.plantNowNs(), 1e-300, {40.0, 40.0, 40.0, 40.0}), "time_step");
  {
    std::vector<double> nom(4 * 100, 1.0);
    nom[4 * 37 + 1] = 1000.0;  // one 1000 N m sample between the old check's 201 points
    expectRejected(nominalProfile(h.plantNowNs(), 0.002, nom), "torque");
  }
  {
    FfMsg m = nominalProfile(h.plantNowNs(), 0.0, {});
    m.t_touchdown_s(0.0);
    m.t_takeoff_s(0.3);
    m.means_s({0.15});
    m.weights({100.0});  // one Gaussian, peak 100 / (0.02 sqrt(2 pi)) = 1995 N m
    expectRejected(m, "torque");
  }
  {
    FfMsg m = nominalProfile(h.plantNowNs(), 0.01, {1.0, 1.0, 1.0, 1.0, 1.0});  // length 5
    expectRejected(m, "shape");
  }
  {
    FfMsg m = nominalProfile(h.plantNowNs(), 0.01, std::vector<double>(4 * 10, 1.0));
    m.time_origin(7);
    expectRejected(m, "time_origin");
  }
  expectRejected(
      nominalProfile(h.plantNowNs() + 100'000'000'000, 0.01, std::vector<double>(4 * 10, 1.0)),
      "start_time");
  // Undecodable CDR: an encapsulation header and three bytes.
  const std::vector<uint8_t> garbage{0x00, 0x01, 0x00, 0x00, 0xde, 0xad, 0xbe};
  h.publishRaw(true, garbage);
  EXPECT_TRUE(h.waitCount("malformed.feedforward", 1, 20000ms)) << h.diag("malformed.feedforward");
  EXPECT_TRUE(h.waitCount("feedforward_rejected.malformed", 1, 20000ms));
  h.publishRaw(false, garbage);
  EXPECT_TRUE(h.waitCount("malformed.joint_command", 1, 20000ms));
  EXPECT_EQ(h.count("feedforward_accepted"), accepted0);
  // Mode 99 is no command: rejected, so the watchdog trips although messages keep coming.
  const uint64_t rejected0 = h.count("commands_rejected");
  h.streamCommands(true, 99);
  EXPECT_TRUE(h.waitCount("commands_rejected", rejected0 + 10, 20000ms));
  EXPECT_TRUE(h.waitMode("damping", 10000ms)) << h.diag("mode");
  h.mark();
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(h.modesSeen().count("running"), 0u);
  h.streamCommands(true);
  EXPECT_TRUE(h.waitMode("running", 20000ms)) << h.diag("mode");
}

// E-stop while running: damping (FAULT on the bridge, ESTOP on the sim), held against streamed
// commands; the time from the e-stop sample's write to the damping output is measured.
TEST_P(SafetyReplay, EstopSwitchesToDampingAndHolds) {
  Harness h(GetParam());
  startRunning(h, "estop");
  const std::string stopped = GetParam().bridge ? "fault" : "estop";
  h.publishEstop(true);
  ASSERT_TRUE(h.waitMode(stopped, 10000ms)) << h.diag("mode");
  ASSERT_TRUE(h.waitCount("estop_events", 1, 10000ms));
  const double us = double(h.count("estop_to_damping_us"));
  std::printf("[ MEASURE ] %s: e-stop write -> damping output %.0f us\n", GetParam().name.c_str(),
              us);
  EXPECT_GT(us, 0.0);
  EXPECT_LT(us, 1e6);
  h.mark();
  std::this_thread::sleep_for(500ms);  // commands keep streaming: the stop must hold
  EXPECT_EQ(h.modesSeen(), std::set<std::string>{stopped});
  h.publishEstop(false);
  if (GetParam().bridge) {
    // The fault stays latched until reset; released e-stop alone does not restart the motors.
    std::this_thread::sleep_for(300ms);
    EXPECT_EQ(h.diag("mode"), "fault");
  } else {
    EXPECT_TRUE(h.waitMode("running", 20000ms)) << h.diag("mode");
  }
}

// Repro 2: the plant is started into an e-stop that is already engaged and latched, with a
// controller streaming commands (learner/launch/continuous_hw.yaml).
TEST_P(SafetyReplay, StartedIntoLatchedEstopMovesNothing) {
  Harness h(GetParam());
  h.publishEstop(true);
  h.streamCommands(true);
  h.mark();
  h.startPlant("latched_estop");
  if (GetParam().bridge) {
    const int rc = h.waitPlantExit(90s);
    EXPECT_EQ(rc, 1) << h.log();
    const std::string log = h.log();
    EXPECT_NE(log.find("activate refused"), std::string::npos) << log;
    EXPECT_EQ(h.notDisabledStates(), 0u) << "a joint state left DISABLED";
    EXPECT_EQ(h.modesSeen().count("running") + h.modesSeen().count("damping") +
                  h.modesSeen().count("enabling"),
              0u);
  } else {
    ASSERT_TRUE(h.waitMatched(60s)) << h.log();
    ASSERT_TRUE(h.waitStreaming(60s)) << h.log();
    ASSERT_TRUE(h.waitMode("estop", 10000ms)) << h.diag("mode");
    std::this_thread::sleep_for(1000ms);
    EXPECT_EQ(h.modesSeen().count("running"), 0u);
    EXPECT_EQ(h.modesSeen().count("standby"), 0u);
    h.publishEstop(false);
    EXPECT_TRUE(h.waitMode("running", 20000ms)) << h.diag("mode");
  }
}

INSTANTIATE_TEST_SUITE_P(Plants, SafetyReplay, ::testing::ValuesIn(plants()),
                         [](const ::testing::TestParamInfo<Plant>& i) { return i.param.name; });

}  // namespace
