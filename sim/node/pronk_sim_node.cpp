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
//       Safety (docs/sim.md "Safety"): /pronk/estop (latched, any source engaged) -> damping;
//       commands with an unknown mode or NaN rejected; once commands have arrived, a command
//       older than --watchdog-s (plant time) -> damping, feedforward cleared; profiles checked
//       by pronk::checkFeedforward; /pronk/diagnostics at 10 Hz (wall clock).
// Exit codes: 0 ok, 2 bad arguments/config.
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "pronk/common/config.hpp"
#include "pronk/msgs/all.hpp"
#include "pronk/runtime/malformed.hpp"
#include "pronk/runtime/ros_args.hpp"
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
      "       pronk-sim-node realtime [--config FILE] [--rtf R] [--rate-hz HZ] [--duration S]\n"
      "                               [--watchdog-s S] [--damping-kd KD] [--estop-wait-s S]\n",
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
  // Short participant lease: a killed worker leaves the learner's graph within ~1 s.
  rt::NodeOptions node_opt;
  node_opt.context.lease_duration = std::chrono::milliseconds(1000);
  rt::Node node("sim_episode", node_opt);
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
    // Output instances are given since the episode start (Episode.srv): one simulation per
    // call; the touchdown the run detects comes back in t_touchdown_s.
    er.output_times_s = req.output_times_s();
    EpisodeResult r;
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
      times.push_back(er.output_times_s[i]);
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
  double origin_plant_s = 0.0;    ///< STAMP / EPISODE_START: the stamp in plant time
  double received_plant_s = 0.0;  ///< expires max_start_delay_s after this
  double window_end_s = 0.0;
  std::uint64_t id = 0;
};

/// Safety settings of the realtime plant (command line; defaults = the bridge's).
struct RealtimeSafety {
  double watchdog_s = 0.1;         ///< command age (plant time) -> damping (= sim_4bus.yaml)
  double damping_kd = 1.0;         ///< N m s / rad, joint side
  double max_start_delay_s = 1.0;  ///< a profile's time origin at most this far ahead
  double estop_wait_s = 1.0;       ///< before the first step: wait for the latched e-stop state
  FeedforwardLimits limits;        ///< max_abs_torque_Nm from the sim's joint torque limits
};

/// At most one line per key per second; the next line reports how many were suppressed.
class RateLimitedLog {
 public:
  explicit RateLimitedLog(const rt::Logger& log) : log_(log) {}
  void warn(const std::string& key, const std::string& msg) {
    const auto now = std::chrono::steady_clock::now();
    std::string line;
    {
      std::lock_guard<std::mutex> lock(mu_);
      Entry& e = entries_[key];
      if (e.logged && now - e.last < std::chrono::seconds(1)) {
        ++e.suppressed;
        return;
      }
      line = msg;
      if (e.suppressed > 0) line += " (" + std::to_string(e.suppressed) + " similar suppressed)";
      e = Entry{now, 0, true};
    }
    log_.warn(line);
  }

 private:
  struct Entry {
    std::chrono::steady_clock::time_point last{};
    std::uint64_t suppressed = 0;
    bool logged = false;
  };
  const rt::Logger& log_;
  std::mutex mu_;
  std::map<std::string, Entry> entries_;
};

pronk_msgs::msg::KeyValue kv(const std::string& k, const std::string& v) {
  pronk_msgs::msg::KeyValue x;
  x.key(k);
  x.value(v);
  return x;
}

int runRealtime(const SimConfig& cfg, double rtf, double rate_hz, double duration,
                const RealtimeSafety& safety) {
  namespace FfC = pronk_msgs::msg::FeedforwardProfile_Constants;
  namespace JcC = pronk_msgs::msg::JointCommand_Constants;
  const SagittalState standing{0.0, 0.321, 0.0, 0.0, 0.0, 0.0};
  Simulator sim(cfg);
  sim.reset(standing);
  rt::Node node("sim");
  RateLimitedLog limited(node.logger());
  std::mutex mu;
  JointCommand cmd;  // until the first command: the config's default PD (standby)
  for (int i = 0; i < kNumJoints; ++i) {
    cmd.q_ref[i] = cfg.joints.spring_rest_rad[i];
    cmd.kp[i] = cfg.kp_default[i];
    cmd.kd[i] = cfg.kd_default[i];
  }
  JointCommand damping;  // kd only: what the bridge sends in DAMPING / FAULT
  for (int i = 0; i < kNumJoints; ++i) damping.kd[i] = safety.damping_kd;
  // Plant clock (docs/sim.md "DDS process"): T = simulated seconds since start, monotonic across
  // the reset after a fall (the Simulator restarts its own time at 0). Stamps: --rtf 1 -> wall
  // (ROS) time of the state, epoch + T; any other rtf -> T itself, also published on /clock.
  const bool sim_clock = rtf != 1.0;
  const std::int64_t epoch_ns = sim_clock ? 0 : rt::nowNs();
  double clock_offset_s = 0.0;
  double plant_T = 0.0;  // latest plant time (guarded by mu), for command / profile ages
  auto plantTimeOfStamp = [&](const builtin_interfaces::msg::Time& st) {
    return static_cast<double>(rt::toNs(st) - epoch_ns) * 1e-9;
  };
  FeedforwardLimits ff_limits = safety.limits;
  for (int j = 0; j < kNumJoints; ++j) {
    const int i = sagittalInputForJoint(j);
    if (i < 0) continue;
    ff_limits.max_abs_torque_Nm[static_cast<std::size_t>(i)] =
        2.0 * cfg.joints.torque_limit_Nm[static_cast<std::size_t>(j % kJointsPerLeg)] /
        kSagittalTorqueShare;
  }
  std::optional<PendingProfile> pending_ff;
  bool have_cmd = false;        // a command was received since start / the last trip
  double cmd_plant_s = 0.0;     // plant time the latest command was received
  bool ff_active = false;       // a profile was started and not cleared
  double ff_end_plant_s = 0.0;  // plant time its window ends
  std::map<std::string, bool> estop_sources;
  bool estop = false;
  std::int64_t estop_src_ns = 0;  // source stamp of an engage not yet applied
  std::uint64_t accepted = 0, rejected_mode = 0, rejected_nonfinite = 0, ff_started = 0,
                watchdog_trips = 0, estop_events = 0, steps = 0, falls = 0;
  std::array<std::uint64_t, static_cast<std::size_t>(FeedforwardReject::kCount)> ff_rejected{};
  std::int64_t estop_lat_last_ns = 0, estop_lat_max_ns = 0;
  const char* mode = "standby";  // standby (config PD) | running | damping | estop
  auto rejectFf = [&](FeedforwardReject r, const std::string& what) {  // caller holds mu
    ++ff_rejected[static_cast<std::size_t>(r)];
    limited.warn(
        std::string("ff.") + feedforwardRejectName(r),
        std::string("rejected /pronk/feedforward (") + feedforwardRejectName(r) + "): " + what);
  };
  auto js_pub = node.createPublisher<pronk_msgs::msg::JointState>("/pronk/joint_states",
                                                                  rt::Qos::SensorData());
  auto bs_pub =
      node.createPublisher<pronk_msgs::msg::BaseState>("/pronk/base_state", rt::Qos::SensorData());
  auto diag_pub =
      node.createPublisher<pronk_msgs::msg::Diagnostics>("/pronk/diagnostics", rt::Qos::Default());
  std::shared_ptr<rt::Publisher<rosgraph_msgs::msg::Clock>> clock_pub;
  if (sim_clock)
    clock_pub = node.createPublisher<rosgraph_msgs::msg::Clock>("/clock", rt::Qos::Default());
  auto estop_sub = node.createSubscriptionWithInfo<pronk_msgs::msg::EStop>(
      "/pronk/estop", rt::Qos::Latched(),
      [&](const pronk_msgs::msg::EStop& m, const rt::MessageInfo& info) {
        std::lock_guard<std::mutex> lock(mu);
        const bool was = estop;
        estop_sources[m.source()] = m.engaged();
        estop = false;
        for (const auto& e : estop_sources) estop = estop || e.second;
        if (estop && !was) {
          estop_src_ns = info.source_timestamp_ns > 0 ? info.source_timestamp_ns : rt::nowNs();
          node.logger().warn("e-stop engaged by '" + m.source() + "': " + m.reason());
        } else if (!estop && was) {
          node.logger().info("e-stop released by '" + m.source() + "' (damping until a command)");
        }
      });
  auto cmd_sub = node.createSubscription<pronk_msgs::msg::JointCommand>(
      "/pronk/joint_command", rt::Qos::Default(), [&](const pronk_msgs::msg::JointCommand& m) {
        if (m.mode() != JcC::MODE_PD && m.mode() != JcC::MODE_PASSIVE &&
            m.mode() != JcC::MODE_DAMPING) {
          std::lock_guard<std::mutex> lock(mu);
          ++rejected_mode;
          limited.warn("cmd.mode", "rejected /pronk/joint_command with unknown mode " +
                                       std::to_string(int(m.mode())));
          return;
        }
        JointCommand c;
        for (int i = 0; i < kNumJoints; ++i) {
          c.q_ref[i] = m.q_ref()[i];
          c.qd_ref[i] = m.qd_ref()[i];
          c.kp[i] = m.kp()[i];
          c.kd[i] = m.kd()[i];
          c.tau_ff[i] = m.tau_ff()[i];
          if (m.mode() == JcC::MODE_PASSIVE) c.kp[i] = c.kd[i] = c.tau_ff[i] = 0;
          if (m.mode() == JcC::MODE_DAMPING) c.kp[i] = c.tau_ff[i] = 0;
        }
        for (int i = 0; i < kNumJoints; ++i) {
          for (double v : {c.q_ref[i], c.qd_ref[i], c.kp[i], c.kd[i], c.tau_ff[i]}) {
            if (!std::isfinite(v)) {
              std::lock_guard<std::mutex> lock(mu);
              ++rejected_nonfinite;
              limited.warn("cmd.nan", "rejected /pronk/joint_command with non-finite values");
              return;
            }
          }
        }
        std::lock_guard<std::mutex> lock(mu);
        cmd = c;
        have_cmd = true;
        cmd_plant_s = plant_T;
        ++accepted;
      });
  auto ff_sub = node.createSubscription<pronk_msgs::msg::FeedforwardProfile>(
      "/pronk/feedforward", rt::Qos::Latched(), [&](const pronk_msgs::msg::FeedforwardProfile& m) {
        const std::string id = "profile " + std::to_string(m.profile_id());
        // Sizes before any copy, then the O(size) check: all on the executor, not the loop.
        FeedforwardReject r = FeedforwardReject::kNone;
        std::string what;
        if (m.nominal_torque().size() % kNumSagittalInputs != 0 ||
            m.means_s().size() != m.weights().size()) {
          r = FeedforwardReject::kShape;
          what = "nominal_torque length not a multiple of 4 or means/weights differ";
        } else if (m.weights().size() > static_cast<std::size_t>(ff_limits.max_columns)) {
          r = FeedforwardReject::kColumns;
          what = std::to_string(m.weights().size()) + " columns";
        } else if (m.nominal_torque().size() / kNumSagittalInputs >
                   static_cast<std::size_t>(ff_limits.max_samples)) {
          r = FeedforwardReject::kSamples;
          what = std::to_string(m.nominal_torque().size() / kNumSagittalInputs) + " samples";
        } else if (m.time_origin() != FfC::TIME_ORIGIN_STAMP &&
                   m.time_origin() != FfC::TIME_ORIGIN_EPISODE_START &&
                   m.time_origin() != FfC::TIME_ORIGIN_NEXT_TOUCHDOWN &&
                   m.time_origin() != FfC::TIME_ORIGIN_NEXT_APEX) {
          r = FeedforwardReject::kTimeOrigin;
          what = "unknown value " + std::to_string(int(m.time_origin()));
        }
        PendingProfile p;
        if (r == FeedforwardReject::kNone) {
          // Copied field by field (not rt::fromMsg, which throws on the first bad field): the
          // check below names the reason of every rejection.
          p.profile.t_touchdown_s = m.t_touchdown_s();
          p.profile.t_takeoff_s = m.t_takeoff_s();
          p.profile.variance_s2 = m.variance_s2();
          p.profile.means_s = m.means_s();
          p.profile.weights = m.weights();
          p.profile.nominal_dt_s = m.nominal_dt_s();
          const auto& nom = m.nominal_torque();
          p.profile.nominal_Nm.resize(nom.size() / kNumSagittalInputs);
          for (std::size_t k = 0; k < p.profile.nominal_Nm.size(); ++k)
            for (std::size_t i = 0; i < kNumSagittalInputs; ++i)
              p.profile.nominal_Nm[k][i] = nom[k * kNumSagittalInputs + i];
          const FeedforwardCheck c = checkFeedforward(p.profile, ff_limits);
          r = c.reason;
          what = c.detail;
          p.window_end_s = c.window_end_s;
          p.origin = m.time_origin();
          p.id = m.profile_id();
          // EPISODE_START: a streaming plant has no episode; its start is the stamp.
          p.origin_plant_s = plantTimeOfStamp(m.stamp());
        }
        std::lock_guard<std::mutex> lock(mu);
        if (r == FeedforwardReject::kNone &&
            (p.origin == FfC::TIME_ORIGIN_STAMP || p.origin == FfC::TIME_ORIGIN_EPISODE_START)) {
          const double ahead = p.origin_plant_s - plant_T;
          if (!(ahead <= safety.max_start_delay_s)) {
            r = FeedforwardReject::kStartTime;
            what = "time origin " + std::to_string(ahead) + " s ahead";
          } else if (ahead + p.window_end_s < 0.0) {
            r = FeedforwardReject::kStartTime;
            what = "window already over";
          }
        }
        if (r != FeedforwardReject::kNone) {
          rejectFf(r, id + ": " + what);
          return;
        }
        p.received_plant_s = plant_T;
        pending_ff = std::move(p);
      });
  // The latched /pronk/estop state before the first step (bounded wait), as the bridge does before
  // enabling: every matched publisher's sample (one source each) or estop_wait_s.
  const auto estop_wait_end = std::chrono::steady_clock::now() +
                              std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                  std::chrono::duration<double>(safety.estop_wait_s));
  while (!rt::shutdownRequested() && std::chrono::steady_clock::now() < estop_wait_end) {
    const int writers = estop_sub->matchedPublishers();
    std::size_t sources = 0;
    {
      std::lock_guard<std::mutex> lock(mu);
      sources = estop_sources.size();
    }
    if (writers > 0 && sources >= static_cast<std::size_t>(writers)) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  const double dt = 1.0 / rate_hz;
  const auto wall0 = std::chrono::steady_clock::now();
  auto next_diag = wall0;
  std::uint64_t diag_seq = 0, logged_malformed = 0;
  pronk_msgs::msg::JointState js;
  pronk_msgs::msg::BaseState bs;
  std::uint64_t seq = 0;
  bool prev_contact = true;
  double prev_zd = 0.0;
  bool touchdown_edge = false, apex_edge = false;  // detected on the last published sample
  double t_sim = 0.0;                              // Simulator time of the last sample
  node.logger().info("real-time sim running, rtf " + std::to_string(rtf) + ", " +
                     std::to_string(rate_hz) + " Hz, stamps in " +
                     (sim_clock ? "simulated time (/clock)" : "wall time") + ", watchdog " +
                     std::to_string(safety.watchdog_s) + " s");
  while (!rt::shutdownRequested()) {
    JointCommand c;
    std::int64_t applied_estop_src = 0;
    {
      std::lock_guard<std::mutex> lock(mu);
      const double t_now = clock_offset_s + t_sim;
      plant_T = t_now;
      // Watchdog: a command older than watchdog_s (plant time) ends its lifetime.
      if (have_cmd && t_now - cmd_plant_s > safety.watchdog_s) {
        have_cmd = false;
        ++watchdog_trips;
        limited.warn("watchdog", "no /pronk/joint_command for " +
                                     std::to_string(safety.watchdog_s) + " s: damping");
      }
      const bool fresh = have_cmd && !estop;
      if (estop) {
        mode = "estop";
        have_cmd = false;  // a release waits for a new command
      } else if (fresh) {
        mode = "running";
      } else if (std::string(mode) != "standby") {
        mode = "damping";
      }
      const bool standby = std::string(mode) == "standby";
      c = fresh || standby ? cmd : damping;
      // The profile runs only with fresh commands and inside its window (as on the bridge):
      // standby, damping and e-stop clear it.
      if (!fresh || (ff_active && t_now > ff_end_plant_s)) {
        if (ff_active) sim.setFeedforward(FeedforwardProfile{});
        ff_active = false;
      }
      if (pending_ff && t_now - pending_ff->received_plant_s > safety.max_start_delay_s) {
        rejectFf(FeedforwardReject::kExpired,
                 "profile " + std::to_string(pending_ff->id) + ": time origin never came");
        pending_ff.reset();
      }
      if (pending_ff && fresh) {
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
            ff_active = true;
            ff_end_plant_s = t_now - *shift + pending_ff->window_end_s;
          } catch (const std::exception& e) {
            rejectFf(FeedforwardReject::kNonFinite, std::string("not started: ") + e.what());
          }
          pending_ff.reset();
        }
      }
      if (estop && estop_src_ns != 0) {
        applied_estop_src = estop_src_ns;
        estop_src_ns = 0;
      }
    }
    ++steps;
    if (!sim.step(dt, c)) {
      limited.warn("fell", "robot fell / integrator failure: resetting to standing");
      ++falls;
      clock_offset_s += t_sim + dt;  // the reset restarts the Simulator's time at 0
      sim.reset(standing);
      std::lock_guard<std::mutex> lock(mu);
      if (ff_active) sim.setFeedforward(FeedforwardProfile{});
      ff_active = false;
    }
    if (applied_estop_src != 0) {  // this step ran with the damping command
      const std::int64_t lat = rt::nowNs() - applied_estop_src;
      std::lock_guard<std::mutex> lock(mu);
      estop_lat_last_ns = lat;
      estop_lat_max_ns = std::max(estop_lat_max_ns, lat);
      ++estop_events;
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
    const auto wall_now = std::chrono::steady_clock::now();
    if (wall_now >= next_diag) {
      next_diag = wall_now + std::chrono::milliseconds(100);
      pronk_msgs::msg::Diagnostics d;
      d.stamp(rt::now());
      d.component_name("sim");
      const std::uint64_t mal_cmd = rt::malformedSamples<pronk_msgs::msg::JointCommand>();
      const std::uint64_t mal_ff = rt::malformedSamples<pronk_msgs::msg::FeedforwardProfile>();
      const std::uint64_t mal_estop = rt::malformedSamples<pronk_msgs::msg::EStop>();
      std::lock_guard<std::mutex> lock(mu);
      const std::string m = mode;
      d.level(m == "estop"     ? pronk_msgs::msg::Diagnostics_Constants::LEVEL_ERROR
              : m == "damping" ? pronk_msgs::msg::Diagnostics_Constants::LEVEL_WARN
                               : pronk_msgs::msg::Diagnostics_Constants::LEVEL_OK);
      d.message("mode " + m);
      auto& v = d.values();
      std::uint64_t ff_rej = mal_ff;
      for (auto n : ff_rejected) ff_rej += n;
      v.push_back(kv("seq", std::to_string(++diag_seq)));
      v.push_back(kv("mode", m));
      v.push_back(kv("estop", estop ? "1" : "0"));
      v.push_back(kv("watchdog_trips", std::to_string(watchdog_trips)));
      v.push_back(kv("commands_accepted", std::to_string(accepted)));
      v.push_back(kv("commands_rejected", std::to_string(rejected_mode + rejected_nonfinite)));
      v.push_back(kv("commands_rejected.mode", std::to_string(rejected_mode)));
      v.push_back(kv("commands_rejected.non_finite", std::to_string(rejected_nonfinite)));
      v.push_back(kv("feedforward_accepted", std::to_string(ff_started)));
      v.push_back(kv("feedforward_rejected", std::to_string(ff_rej)));
      for (int r = 1; r < static_cast<int>(FeedforwardReject::kCount); ++r) {
        std::uint64_t n = ff_rejected[static_cast<std::size_t>(r)];
        if (FeedforwardReject(r) == FeedforwardReject::kMalformed) n += mal_ff;
        v.push_back(
            kv(std::string("feedforward_rejected.") + feedforwardRejectName(FeedforwardReject(r)),
               std::to_string(n)));
      }
      v.push_back(kv("malformed.joint_command", std::to_string(mal_cmd)));
      v.push_back(kv("malformed.feedforward", std::to_string(mal_ff)));
      v.push_back(kv("malformed.estop", std::to_string(mal_estop)));
      if (mal_cmd + mal_ff + mal_estop > logged_malformed) {
        logged_malformed = mal_cmd + mal_ff + mal_estop;
        limited.warn("malformed", "malformed CDR payloads dropped: joint_command " +
                                      std::to_string(mal_cmd) + ", feedforward " +
                                      std::to_string(mal_ff) + ", estop " +
                                      std::to_string(mal_estop));
      }
      v.push_back(kv("estop_events", std::to_string(estop_events)));
      v.push_back(kv("estop_to_damping_us", std::to_string(estop_lat_last_ns / 1000)));
      v.push_back(kv("estop_to_damping_max_us", std::to_string(estop_lat_max_ns / 1000)));
      v.push_back(kv("steps", std::to_string(steps)));
      v.push_back(kv("falls", std::to_string(falls)));
      v.push_back(kv("clamped_commands", std::to_string(sim.clampedCommandCount())));
      v.push_back(kv("sim_plant_time_s", std::to_string(T)));
      if (rtf > 0.0) {
        const double wall_s = std::chrono::duration<double>(wall_now - wall0).count();
        v.push_back(kv("sim_plant_lag_ms", std::to_string((wall_s - T / rtf) * 1e3)));
      }
      diag_pub->publish(d);
    }
    if (duration > 0.0 && T >= duration) break;
    if (rtf > 0.0) {
      const auto target = wall0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                      std::chrono::duration<double>(T / rtf));
      std::this_thread::sleep_until(target);
    }
  }
  std::uint64_t ff_rej = 0;
  for (auto n : ff_rejected) ff_rej += n;
  node.logger().info("stopped; clamped commands " + std::to_string(sim.clampedCommandCount()) +
                     ", rejected commands " + std::to_string(rejected_mode + rejected_nonfinite) +
                     ", feedforward started " + std::to_string(ff_started) + ", rejected " +
                     std::to_string(ff_rej) + ", watchdog trips " + std::to_string(watchdog_trips));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (!pronk::rt::initCommandLine(argc, argv, "pronk-sim-node")) return 2;  // --ros-args
  if (argc < 2) usage("missing mode (episode | realtime)");
  const std::string mode = argv[1];
  std::string config_file = std::string(PRONK_SIM_SOURCE_DIR) + "/config/default.yaml";
  std::string service = "/pronk/sim/episode";
  double rtf = 1.0, rate = 500.0, duration = 0.0;
  RealtimeSafety safety;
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
    else if (a == "--watchdog-s")
      safety.watchdog_s = number(a, argv[++i]);
    else if (a == "--damping-kd")
      safety.damping_kd = number(a, argv[++i]);
    else if (a == "--estop-wait-s")
      safety.estop_wait_s = number(a, argv[++i]);
    else
      usage("unknown argument '" + a + "'");
  }
  if (rtf < 0.0 || rtf > 1000.0) usage("--rtf: must be in [0, 1000] (0 = as fast as possible)");
  if (rate < 100.0 || rate > 5000.0) usage("--rate-hz: must be in [100, 5000]");
  if (duration < 0.0) usage("--duration: must be >= 0");
  if (safety.watchdog_s < 1e-3 || safety.watchdog_s > 1.0)
    usage("--watchdog-s: must be in [0.001, 1]");
  if (safety.damping_kd < 0.0 || safety.damping_kd > 10.0)
    usage("--damping-kd: must be in [0, 10]");
  if (safety.estop_wait_s < 0.0 || safety.estop_wait_s > 10.0)
    usage("--estop-wait-s: must be in [0, 10]");
  rt::installSignalHandlers();
  try {
    const SimConfig cfg = loadSimConfig(config_file);
    if (mode == "episode") return runEpisodeServer(cfg, service);
    if (mode == "realtime") return runRealtime(cfg, rtf, rate, duration, safety);
    usage("unknown mode '" + mode + "'");
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "pronk-sim-node: %s\n", e.what());
    return 2;
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "pronk-sim-node: %s\n", e.what());
    return 2;
  }
}
