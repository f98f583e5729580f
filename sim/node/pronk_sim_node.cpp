// pronk-sim-node: the full-order plant as a DDS process (docs/sim.md).
//   pronk-sim-node episode  [--config FILE] [--service /pronk/sim/episode]
//       serves pronk_msgs/srv/Episode, one episode at a time per process; start
//       several processes (e.g. --service /pronk/sim/episode_1) for parallel workers.
//   pronk-sim-node realtime [--config FILE] [--rtf 1.0 | --rtf 0] [--rate-hz 500] [--duration S]
//       steps the robot in (scaled) real time, or as fast as possible with --rtf 0, publishes
//       /pronk/joint_states and /pronk/base_state at --rate-hz, accepts /pronk/joint_command and
//       /pronk/feedforward. Stamps: wall time of the state with --rtf 1, else the simulated time
//       (also on /clock). Feedforward time origins as FeedforwardProfile.msg defines them
//       (STAMP: t = now - stamp, past stamps honoured; docs/sim.md "DDS process").
// Exit codes: 0 ok, 2 bad arguments/config.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "pronk/common/config.hpp"
#include "pronk/msgs/all.hpp"
#include "pronk/runtime/runtime.hpp"
#include "pronk/sim/episode.hpp"

#ifndef PRONK_SIM_SOURCE_DIR
#define PRONK_SIM_SOURCE_DIR "sim"
#endif

using namespace pronk;
using namespace pronk::sim;
using namespace std::chrono_literals;

namespace {

[[noreturn]] void usage(const std::string& msg) {
  std::fprintf(
      stderr,
      "pronk-sim-node: %s\nusage: pronk-sim-node episode [--config FILE] [--service NAME]\n"
      "       pronk-sim-node realtime [--config FILE] [--rtf R] [--rate-hz HZ] [--duration S]\n",
      msg.c_str());
  std::exit(2);
}

double number(const std::string& key, const char* v) {
  char* end = nullptr;
  const double d = std::strtod(v, &end);
  if (!end || *end != '\0' || !std::isfinite(d)) usage(key + ": not a number: '" + v + "'");
  return d;
}

/// The profile as seen from `shift_s` seconds after its time origin (t' = t - shift_s), so a
/// profile whose origin lies in the past can be started now. Gaussian means and the stance window
/// move exactly; the ZOH nominal samples are dropped when the shift is a multiple of the grid,
/// else resampled on a grid of at most 0.25 ms (each new sample takes the old value at its
/// midpoint, so a torque step moves by at most 0.125 ms).
FeedforwardProfile shiftedProfile(const FeedforwardProfile& p, double shift_s) {
  FeedforwardProfile q = p;
  if (shift_s <= 0.0) return q;
  for (double& m : q.means_s) m -= shift_s;
  q.t_touchdown_s -= shift_s;
  q.t_takeoff_s -= shift_s;
  if (q.nominal_dt_s > 0.0 && !q.nominal_Nm.empty()) {
    const double h = q.nominal_dt_s;
    const double k_real = shift_s / h;
    const double k_round = std::round(k_real);
    const double t_end = h * static_cast<double>(p.nominal_Nm.size());
    q.nominal_Nm.clear();
    if (std::abs(k_real - k_round) < 1e-9) {
      for (std::size_t i = static_cast<std::size_t>(k_round); i < p.nominal_Nm.size(); ++i)
        q.nominal_Nm.push_back(p.nominal_Nm[i]);
    } else {
      const int m = std::max(1, static_cast<int>(std::ceil(h / 0.25e-3 - 1e-9)));
      const double hn = h / m;
      q.nominal_dt_s = hn;
      for (double t_old = shift_s + 0.5 * hn; t_old < t_end; t_old += hn) {
        const auto i = static_cast<std::size_t>(std::floor(t_old / h));
        if (i >= p.nominal_Nm.size()) break;
        q.nominal_Nm.push_back(p.nominal_Nm[i]);
      }
    }
  }
  return q;
}

int runEpisodeServer(const SimConfig& cfg, const std::string& service) {
  Simulator sim(cfg);
  std::mutex mu;
  rt::Node node("sim_episode");
  using Req = pronk_msgs::srv::Episode_Request;
  using Res = pronk_msgs::srv::Episode_Response;
  namespace C = pronk_msgs::srv::Episode_Response_Constants;
  // Simulators per terrain (seed, amplitude): cached, rebuilt when the request changes them.
  std::unique_ptr<Simulator> rough;
  std::uint32_t rough_seed = 0;
  double rough_amp = -1.0;
  auto srv = node.createService<pronk::srv::Episode>(service, [&](const Req& req, Res& res) {
    std::lock_guard<std::mutex> lock(mu);
    const auto t0 = std::chrono::steady_clock::now();
    res.episode_id(req.episode_id());
    res.t_touchdown_s(-1.0);
    res.t_takeoff_s(-1.0);
    EpisodeRequest er;
    Simulator* plant = &sim;
    try {
      for (int k = 0; k < kNumSagittalStates; ++k) er.initial[k] = req.initial_state()[k];
      er.feedforward = rt::fromMsg(req.feedforward());
      for (int i = 0; i < kNumJoints; ++i) {
        er.kp[i] = req.kp()[i];
        er.kd[i] = req.kd()[i];
        er.q_ref[i] = req.q_ref()[i];
      }
      er.duration_s = req.duration_s();
      er.sample_rate_hz = req.sample_dt_s() > 0.0 ? 1.0 / req.sample_dt_s() : 0.0;
      if (req.terrain_type() == pronk_msgs::srv::Episode_Request_Constants::TERRAIN_ROUGH) {
        if (!rough || rough_seed != req.terrain_seed() || rough_amp != req.terrain_amplitude_m()) {
          SimConfig rc = cfg;
          rc.terrain.type = TerrainConfig::Type::kRough;
          rc.terrain.seed = req.terrain_seed();
          rc.terrain.amplitude_m = req.terrain_amplitude_m();
          rough = std::make_unique<Simulator>(rc);  // validates: ConfigError names the field
          rough_seed = req.terrain_seed();
          rough_amp = req.terrain_amplitude_m();
        }
        plant = rough.get();
      } else if (req.terrain_type() != pronk_msgs::srv::Episode_Request_Constants::TERRAIN_FLAT) {
        throw std::invalid_argument("terrain_type: must be TERRAIN_FLAT or TERRAIN_ROUGH");
      }
    } catch (const std::exception& e) {
      res.status(C::STATUS_INVALID_REQUEST);
      res.reason(e.what());
      return;
    }
    // Output instances are given since touchdown (Episode.srv): a probe run without
    // outputs finds the touchdown (deterministic), the second run samples t_td + tau.
    EpisodeResult r;
    if (!req.output_times_s().empty()) {
      EpisodeRequest probe = er;
      probe.sample_rate_hz = 0.0;
      const EpisodeResult pr = plant->run(probe);
      if (pr.status == Status::kInvalidRequest) {
        res.status(C::STATUS_INVALID_REQUEST);
        res.reason(pr.reason);
        return;
      }
      if (pr.touchdown_times_s.empty()) {
        res.status(C::STATUS_NO_TOUCHDOWN);
        res.reason("no touchdown within duration_s");
        return;
      }
      const double t_td = pr.touchdown_times_s.front();
      for (double tau : req.output_times_s()) {
        const double t = t_td + tau;
        if (t <= er.duration_s) er.output_times_s.push_back(t);
      }
    }
    r = plant->run(er);
    switch (r.status) {
      case Status::kOk:
        res.status(C::STATUS_OK);
        break;
      case Status::kFell:
        res.status(C::STATUS_FELL);
        break;
      case Status::kInvalidRequest:
        res.status(C::STATUS_INVALID_REQUEST);
        break;
      default:
        res.status(C::STATUS_SIM_FAILURE);
        break;
    }
    res.reason(r.reason);
    const double t_td = r.touchdown_times_s.empty() ? -1.0 : r.touchdown_times_s.front();
    res.t_touchdown_s(t_td);
    res.t_takeoff_s(r.takeoff_times_s.empty() ? -1.0 : r.takeoff_times_s.front());
    std::vector<double> times, outs;
    for (std::size_t i = 0; i < r.outputs.size(); ++i) {
      times.push_back(er.output_times_s[i] - t_td);
      outs.insert(outs.end(), r.outputs[i].begin(), r.outputs[i].end());
    }
    res.output_times_s(times);
    res.outputs(outs);
    std::vector<double> st, ss, tq;
    for (const auto& s : r.trajectory) {
      st.push_back(s.t_s);
      ss.insert(ss.end(), s.sagittal.begin(), s.sagittal.end());
      const auto u = jointToSagittalTorques(s.tau_motor);
      tq.insert(tq.end(), u.begin(), u.end());
    }
    res.sample_times_s(st);
    res.sample_states(ss);
    res.sample_torques(tq);
    res.energy_j(r.energy_J);
    res.cot(r.cot);
    res.distance_m(r.distance_m);
    res.wall_s(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  });
  node.logger().info("episode service ready on " + service);
  rt::waitForShutdown();
  return 0;
}

/// A feedforward profile waiting for its time origin (FeedforwardProfile.msg).
struct PendingProfile {
  FeedforwardProfile profile;
  std::uint8_t origin = 0;
  double origin_plant_s = 0.0;  ///< STAMP / EPISODE_START: the stamp in plant time
  std::uint64_t id = 0;
};

int runRealtime(const SimConfig& cfg, double rtf, double rate_hz, double duration) {
  namespace FfC = pronk_msgs::msg::FeedforwardProfile_Constants;
  const SagittalState standing{0.0, 0.321, 0.0, 0.0, 0.0, 0.0};
  Simulator sim(cfg);
  sim.reset(standing);
  rt::Node node("sim");
  std::mutex mu;
  JointCommand cmd;
  for (int i = 0; i < kNumJoints; ++i) {
    cmd.q_ref[i] = cfg.joints.spring_rest_rad[i];
    cmd.kp[i] = cfg.kp_default[i];
    cmd.kd[i] = cfg.kd_default[i];
  }
  // Plant clock (docs/sim.md "DDS process"): T = simulated seconds since start, monotonic across
  // the reset after a fall (the Simulator restarts its own time at 0). Stamps: --rtf 1 -> wall
  // (ROS) time of the state, epoch + T; any other rtf -> T itself, also published on /clock.
  const bool sim_clock = rtf != 1.0;
  const std::int64_t epoch_ns = sim_clock ? 0 : rt::nowNs();
  double clock_offset_s = 0.0;
  auto plantTimeOfStamp = [&](const builtin_interfaces::msg::Time& st) {
    return static_cast<double>(rt::toNs(st) - epoch_ns) * 1e-9;
  };
  std::optional<PendingProfile> pending_ff;
  long rejected = 0, ff_rejected = 0, ff_started = 0;
  auto js_pub = node.createPublisher<pronk_msgs::msg::JointState>("/pronk/joint_states",
                                                                  rt::Qos::SensorData());
  auto bs_pub =
      node.createPublisher<pronk_msgs::msg::BaseState>("/pronk/base_state", rt::Qos::SensorData());
  std::shared_ptr<rt::Publisher<rosgraph_msgs::msg::Clock>> clock_pub;
  if (sim_clock)
    clock_pub = node.createPublisher<rosgraph_msgs::msg::Clock>("/clock", rt::Qos::Default());
  auto cmd_sub = node.createSubscription<pronk_msgs::msg::JointCommand>(
      "/pronk/joint_command", rt::Qos::Default(), [&](const pronk_msgs::msg::JointCommand& m) {
        JointCommand c;
        for (int i = 0; i < kNumJoints; ++i) {
          c.q_ref[i] = m.q_ref()[i];
          c.qd_ref[i] = m.qd_ref()[i];
          c.kp[i] = m.kp()[i];
          c.kd[i] = m.kd()[i];
          c.tau_ff[i] = m.tau_ff()[i];
          if (m.mode() == pronk_msgs::msg::JointCommand_Constants::MODE_PASSIVE)
            c.kp[i] = c.kd[i] = c.tau_ff[i] = 0;
          if (m.mode() == pronk_msgs::msg::JointCommand_Constants::MODE_DAMPING)
            c.kp[i] = c.tau_ff[i] = 0;
        }
        for (int i = 0; i < kNumJoints; ++i) {
          for (double v : {c.q_ref[i], c.qd_ref[i], c.kp[i], c.kd[i], c.tau_ff[i]}) {
            if (!std::isfinite(v)) {
              std::lock_guard<std::mutex> lock(mu);
              ++rejected;
              node.logger().warn("rejected /pronk/joint_command with non-finite values");
              return;
            }
          }
        }
        std::lock_guard<std::mutex> lock(mu);
        cmd = c;
      });
  auto ff_sub = node.createSubscription<pronk_msgs::msg::FeedforwardProfile>(
      "/pronk/feedforward", rt::Qos::Latched(), [&](const pronk_msgs::msg::FeedforwardProfile& m) {
        try {
          PendingProfile p;
          p.profile = rt::fromMsg(m);
          p.origin = m.time_origin();
          p.id = m.profile_id();
          if (p.origin != FfC::TIME_ORIGIN_STAMP && p.origin != FfC::TIME_ORIGIN_EPISODE_START &&
              p.origin != FfC::TIME_ORIGIN_NEXT_TOUCHDOWN && p.origin != FfC::TIME_ORIGIN_NEXT_APEX)
            throw std::invalid_argument("time_origin: unknown value " +
                                        std::to_string(int(p.origin)));
          // EPISODE_START: a streaming plant has no episode; its start is the stamp.
          p.origin_plant_s = plantTimeOfStamp(m.stamp());
          if (!std::isfinite(p.origin_plant_s)) throw std::invalid_argument("stamp: not finite");
          std::lock_guard<std::mutex> lock(mu);
          pending_ff = std::move(p);
        } catch (const std::exception& e) {
          std::lock_guard<std::mutex> lock(mu);
          ++ff_rejected;
          node.logger().warn(std::string("rejected /pronk/feedforward: ") + e.what());
        }
      });
  const double dt = 1.0 / rate_hz;
  const auto wall0 = std::chrono::steady_clock::now();
  pronk_msgs::msg::JointState js;
  pronk_msgs::msg::BaseState bs;
  std::uint64_t seq = 0;
  bool prev_contact = true;
  double prev_zd = 0.0;
  bool touchdown_edge = false, apex_edge = false;  // detected on the last published sample
  double t_sim = 0.0;                              // Simulator time of the last sample
  node.logger().info("real-time sim running, rtf " + std::to_string(rtf) + ", " +
                     std::to_string(rate_hz) + " Hz, stamps in " +
                     (sim_clock ? "simulated time (/clock)" : "wall time"));
  while (!rt::shutdownRequested()) {
    JointCommand c;
    {
      std::lock_guard<std::mutex> lock(mu);
      c = cmd;
      if (pending_ff) {
        const double t_now = clock_offset_s + t_sim;
        const std::uint8_t o = pending_ff->origin;
        // Start at the time origin: a stamp in the past is honoured (t = now - stamp, the
        // profile is shifted); a future stamp waits for the first step boundary at or after it.
        // NEXT_TOUCHDOWN / NEXT_APEX start at the sample where the event was detected.
        std::optional<double> shift;
        if (o == FfC::TIME_ORIGIN_STAMP || o == FfC::TIME_ORIGIN_EPISODE_START) {
          if (t_now >= pending_ff->origin_plant_s - 1e-9)
            shift = t_now - pending_ff->origin_plant_s;
        } else if ((o == FfC::TIME_ORIGIN_NEXT_TOUCHDOWN && touchdown_edge) ||
                   (o == FfC::TIME_ORIGIN_NEXT_APEX && apex_edge)) {
          shift = 0.0;
        }
        if (shift) {
          try {
            sim.setFeedforward(shiftedProfile(pending_ff->profile, *shift));
            ++ff_started;
          } catch (const std::exception& e) {
            ++ff_rejected;
            node.logger().warn(std::string("feedforward not started: ") + e.what());
          }
          pending_ff.reset();
        }
      }
    }
    if (!sim.step(dt, c)) {
      node.logger().warn("robot fell / integrator failure: resetting to standing");
      clock_offset_s += t_sim + dt;  // the reset restarts the Simulator's time at 0
      sim.reset(standing);
    }
    const JointStateOut s = sim.currentState();
    t_sim = s.t_s;
    const double T = clock_offset_s + s.t_s;
    const bool contact = s.contact[0] || s.contact[1] || s.contact[2] || s.contact[3];
    touchdown_edge = contact && !prev_contact;
    apex_edge = !contact && prev_zd > 0.0 && s.sagittal[4] <= 0.0;
    prev_contact = contact;
    prev_zd = s.sagittal[4];
    const auto stamp = rt::toTimeMsg(epoch_ns + static_cast<std::int64_t>(std::llround(T * 1e9)));
    js.stamp(stamp);
    js.seq(++seq);
    js.position(s.q);
    js.velocity(s.qd);
    js.effort(s.tau_motor);
    js.spring_torque(s.spring_torque_Nm);
    js_pub->publish(js);
    bs.stamp(stamp);
    bs.position({s.base_pose[0], s.base_pose[1], s.base_pose[2]});
    bs.orientation({s.base_pose[4], s.base_pose[5], s.base_pose[6], s.base_pose[3]});
    bs.linear_velocity({s.base_twist[0], s.base_twist[1], s.base_twist[2]});
    // angular velocity in the trunk frame: R^T w (R from the quaternion)
    const double w = s.base_pose[3], x = s.base_pose[4], y = s.base_pose[5], z = s.base_pose[6];
    const double R[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                            {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                            {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
    std::array<double, 3> wb{};
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) wb[a] += R[b][a] * s.base_twist[3 + b];
    bs.angular_velocity(wb);
    bs.foot_contact(s.contact);
    bs.foot_force_z(s.foot_force_z_N);
    bs.sagittal_state(s.sagittal);
    bs_pub->publish(bs);
    if (clock_pub) {
      rosgraph_msgs::msg::Clock ck;
      ck.clock(stamp);
      clock_pub->publish(ck);
    }
    if (duration > 0.0 && T >= duration) break;
    if (rtf > 0.0) {
      const auto target = wall0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                      std::chrono::duration<double>(T / rtf));
      std::this_thread::sleep_until(target);
    }
  }
  node.logger().info("stopped; clamped commands " + std::to_string(sim.clampedCommandCount()) +
                     ", rejected commands " + std::to_string(rejected) + ", feedforward started " +
                     std::to_string(ff_started) + ", rejected " + std::to_string(ff_rejected));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) usage("missing mode (episode | realtime)");
  const std::string mode = argv[1];
  std::string config_file = std::string(PRONK_SIM_SOURCE_DIR) + "/config/default.yaml";
  std::string service = "/pronk/sim/episode";
  double rtf = 1.0, rate = 500.0, duration = 0.0;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) usage(a + ": missing value");
    if (a == "--config")
      config_file = argv[++i];
    else if (a == "--service")
      service = argv[++i];
    else if (a == "--rtf")
      rtf = number(a, argv[++i]);
    else if (a == "--rate-hz")
      rate = number(a, argv[++i]);
    else if (a == "--duration")
      duration = number(a, argv[++i]);
    else
      usage("unknown argument '" + a + "'");
  }
  if (rtf < 0.0 || rtf > 1000.0) usage("--rtf: must be in [0, 1000] (0 = as fast as possible)");
  if (rate < 100.0 || rate > 5000.0) usage("--rate-hz: must be in [100, 5000]");
  if (duration < 0.0) usage("--duration: must be >= 0");
  rt::installSignalHandlers();
  try {
    const SimConfig cfg = loadSimConfig(config_file);
    if (mode == "episode") return runEpisodeServer(cfg, service);
    if (mode == "realtime") return runRealtime(cfg, rtf, rate, duration);
    usage("unknown mode '" + mode + "'");
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "pronk-sim-node: %s\n", e.what());
    return 2;
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "pronk-sim-node: %s\n", e.what());
    return 2;
  }
}
