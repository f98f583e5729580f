// Time-origin semantics of /pronk/feedforward (FeedforwardProfile.msg) on both streaming plants:
// `pronk-sim-node realtime` and `pronk-hw-bridge --backend sim` must execute a profile stamped
// TIME_ORIGIN_STAMP at t = now - stamp, i.e. honour a stamp in the past (the profile started
// before it arrived) and wait for a stamp in the future.
//
//   e2e_time_origin --bin DIR --src DIR --work DIR
//
// Per plant: hold command (the sim config's PD) at 100 Hz, then two profiles whose only torque is
// a nominal step of 8 N m on the front calves (4 N m per 3D joint; the calves have no PD, so the
// measured FR_calf effort is the profile) from 0.1 s to 0.2 s after the origin:
//   * stamp = latest plant stamp - 0.03 s (in the past): the step must start at stamp + 0.1 s, not
//     0.1 s after reception;
//   * stamp = latest plant stamp + 0.3 s (in the future): the step must start at stamp + 0.1 s.
// Onset and end times are read from /pronk/joint_states stamps (the plant clock). Exit 0 = pass.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "pronk/common/cli.hpp"
#include "pronk/msgs/all.hpp"
#include "pronk/services/runtime.hpp"
#include "pronk/testing/child_process.hpp"

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

pronk::testing::CheckLog check;

pid_t spawn(const std::vector<std::string>& argv, const std::string& log) {
  return pronk::testing::spawnProcess(argv, {log, "", true});
}

int stopAndWait(pid_t pid) {
  kill(pid, SIGTERM);
  return pronk::testing::waitExit(pid, 15s);
}

struct Sample {
  std::int64_t t_ns;
  double effort;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"End to end: the feedforward time origins on both plants.", "e2e_time_origin"};
  std::string bin, src, work;
  app.add_option("--bin", bin, "folder of the pronk executables")->required();
  app.add_option("--src", src, "source tree (configs)")->required();
  app.add_option("--work", work, "work folder")->required();
  if (auto rc = pronk::cli::parse(app, argc, argv)) return *rc;
  std::system(("mkdir -p '" + work + "'").c_str());
  const std::string sim_cfg = src + "/sim/config/default.yaml";
  struct PlantCase {
    std::string name;
    std::vector<std::string> argv;
  };
  const std::vector<PlantCase> plants{
      {"sim-node", {bin + "/pronk-sim-node", "realtime", "--config", sim_cfg, "--rtf", "1"}},
      {"hw-bridge",
       {bin + "/pronk-hw-bridge", "--config", src + "/hw_bridge/config/sim_4bus.yaml", "--backend",
        "sim", "--sim-config", sim_cfg, "--autostart", "activate"}}};
  for (const PlantCase& pc : plants) {
    pronk::services::Node node("e2e_time_origin");
    std::mutex mu;
    std::vector<Sample> js;
    auto js_sub = node.createSubscription<pronk_msgs::msg::JointState>(
        "/pronk/joint_states", pronk::services::Qos::SensorData(),
        [&](const pronk_msgs::msg::JointState& m) {
          // The bridge publishes states while DISABLED (before the e-stop wait and enabling).
          if (m.status()[2] & pronk_msgs::msg::JointState_Constants::STATUS_DISABLED) return;
          std::lock_guard<std::mutex> lock(mu);
          js.push_back({pronk::services::toNs(m.stamp()), m.effort()[2]});  // FR_calf
        });
    auto ff_pub = node.createPublisher<pronk_msgs::msg::FeedforwardProfile>(
        "/pronk/feedforward", pronk::services::Qos::Latched());
    auto cmd_pub = node.createPublisher<pronk_msgs::msg::JointCommand>(
        "/pronk/joint_command", pronk::services::Qos::Default());
    std::atomic<bool> stop_cmd{false};
    std::thread cmd([&] {  // hips held (Kp 60 / Kd 1), legs passive: sim/config/default.yaml
      pronk_msgs::msg::JointCommand c;
      c.mode(pronk_msgs::msg::JointCommand_Constants::MODE_PD);
      for (int j = 0; j < 12; ++j) {
        const int k = j % 3;
        c.q_ref()[j] = k == 0 ? 0.0 : k == 1 ? M_PI / 4 : -M_PI / 2;
        c.kp()[j] = k == 0 ? 60.0 : 0.0;
        c.kd()[j] = k == 0 ? 1.0 : 0.0;
      }
      while (!stop_cmd) {
        c.stamp(pronk::services::now());
        cmd_pub->publish(c);
        std::this_thread::sleep_for(10ms);
      }
    });
    const pid_t pid = spawn(pc.argv, work + "/" + pc.name + ".log");
    auto latest = [&]() -> std::int64_t {
      std::lock_guard<std::mutex> lock(mu);
      return js.empty() ? -1 : js.back().t_ns;
    };
    // Wait until the plant streams and (bridge) has ramped up: 2 s of plant time.
    const auto w0 = Clock::now();
    std::int64_t first = -1;
    while (Clock::now() - w0 < 30s) {
      {
        std::lock_guard<std::mutex> lock(mu);
        if (!js.empty() && first < 0) first = js.front().t_ns;
      }
      if (first >= 0 && latest() - first > 2'000'000'000) break;
      std::this_thread::sleep_for(20ms);
    }
    check(first >= 0, pc.name + ": joint states stream");
    auto profile = [&](std::int64_t stamp_ns, std::uint64_t id) {
      pronk_msgs::msg::FeedforwardProfile m;
      m.stamp(pronk::services::toTimeMsg(stamp_ns));
      m.profile_id(id);
      m.time_origin(pronk_msgs::msg::FeedforwardProfile_Constants::TIME_ORIGIN_STAMP);
      m.variance_s2(1e-3);
      m.nominal_dt_s(0.01);
      std::vector<double> nom;
      for (int k = 0; k < 20; ++k) {
        const double u = k >= 10 ? 8.0 : 0.0;  // sagittal front calf: 4 N m per 3D joint
        for (double v : {0.0, 0.0, 0.0, u}) nom.push_back(v);
      }
      m.nominal_torque(nom);
      ff_pub->publish(m);
    };
    // The step in the plant clock after `from_ns`: the last low sample before it and the first
    // high one bracket the onset, the last high and the next low one the end (robust to the
    // best-effort stream dropping samples).
    struct Step {
      double low_before = std::nan(""), on = std::nan(""), last_on = std::nan(""),
             off = std::nan("");
    };
    auto measure = [&](std::int64_t from_ns) {
      std::lock_guard<std::mutex> lock(mu);
      Step st;
      double last_low = std::nan("");
      for (const Sample& s : js) {
        if (s.t_ns < from_ns) continue;
        const double t = double(s.t_ns - from_ns) * 1e-9;
        const bool high = std::abs(s.effort - 4.0) < 0.5;
        if (high && std::isnan(st.on)) {
          st.on = t;
          st.low_before = last_low;
        }
        if (high && std::isnan(st.off)) st.last_on = t;
        if (!high && !std::isnan(st.on) && std::isnan(st.off)) st.off = t;
        if (!high) last_low = t;
      }
      return st;
    };
    struct Case {
      const char* what;
      double offset_s;  // stamp = latest plant stamp + offset
    };
    std::uint64_t id = 0;
    for (const Case c : {Case{"stamp 30 ms in the past", -0.03}, Case{"stamp 0.3 s ahead", 0.3}}) {
      const std::int64_t stamp = latest() + std::int64_t(c.offset_s * 1e9);
      profile(stamp, ++id);
      std::this_thread::sleep_for(std::chrono::duration<double>(0.6 + std::max(0.0, c.offset_s)));
      // Plant time may lag the wall clock under load: wait for 0.3 s of samples after the stamp.
      const auto w1 = Clock::now();
      while (latest() < stamp + 300'000'000 && Clock::now() - w1 < 10s)
        std::this_thread::sleep_for(20ms);
      const Step st = measure(stamp);
      char buf[240];
      std::snprintf(buf, sizeof buf,
                    "%s: %s: step on in [%.4f, %.4f] s, off in [%.4f, %.4f] s (expected 0.1, 0.2)",
                    pc.name.c_str(), c.what, st.low_before, st.on, st.last_on, st.off);
      const double tol = 0.006;
      const bool lowok = std::isnan(st.low_before) ? false : st.low_before <= 0.1 + tol;
      check(lowok && st.on >= 0.1 - tol && st.on <= 0.1 + 0.05 && st.last_on <= 0.2 + tol &&
                st.off >= 0.2 - tol && st.off <= 0.2 + 0.05,
            buf);
    }
    stop_cmd = true;
    cmd.join();
    const int rc = stopAndWait(pid);
    check(rc == 0, pc.name + ": exits 0 on SIGTERM (" + std::to_string(rc) + ")");
  }
  std::printf("e2e_time_origin: %d failure(s)\n", check.failures());
  return check.failures() == 0 ? 0 : 1;
}
