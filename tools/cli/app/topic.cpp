// pronk-topic list | echo NAME | hz NAME | pub NAME TYPE [YAML]  -- like `ros2 topic`, over the
// same DDS graph.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <iostream>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include "pronk/cli/msg_yaml.hpp"
#include "pronk/common/cli.hpp"
#include "pronk/msgs/type_registry.hpp"
#include "pronk/services/params.hpp"
#include "pronk/services/ros_args.hpp"
#include "pronk/services/runtime.hpp"

namespace {

using namespace std::chrono_literals;

struct Args {
  std::string cmd, name;
  bool types = false;
  double wait_s = 1.5, timeout_s = 5.0, duration_s = 0.0;
  long count = 0;
  // pub
  std::string type, yaml;
  double rate_hz = 1.0;
  long times = 0;           //!< 0 = until Ctrl-C
  long wait_matching = -1;  //!< -1 = default (1 when --times, else 0)
  pronk::services::Qos qos = pronk::services::Qos::Latched();
};

int cmdList(pronk::services::Node& node, const Args& a) {
  pronk::services::waitForShutdown(std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(a.wait_s)));
  for (const auto& t : node.context().graph().topics()) {
    if (pronk::services::ddsTopicKind(t.dds_topic) != 't')
      continue;  // services and raw DDS: hidden
    if (!a.types) {
      std::printf("%s\n", t.ros_name.c_str());
      continue;
    }
    std::string qos;
    for (const auto& q : t.writer_qos) {
      qos +=
          std::string(qos.empty() ? "" : "; ") +
          (q.reliability == pronk::services::Reliability::kReliable ? "reliable" : "best_effort") +
          "/" +
          (q.durability == pronk::services::Durability::kTransientLocal ? "transient_local"
                                                                        : "volatile");
    }
    std::printf("%s [%s] publishers: %d subscribers: %d%s%s\n", t.ros_name.c_str(),
                t.ros_type.c_str(), t.writers, t.readers, qos.empty() ? "" : " qos: ", qos.c_str());
  }
  std::fflush(stdout);
  return 0;
}

/// Finds the publishers of `name`; exits 2 with a message if none / unknown type.
struct Target {
  std::string dds_type;
  const pronk::msgs::TypeInfo* info = nullptr;
  pronk::services::Qos qos;
};

Target discover(pronk::services::Node& node, const std::string& fq, double timeout_s) {
  pronk::services::EndpointInfo e;
  const std::string dds_topic = pronk::services::topicToDds(fq);
  const auto timeout = std::chrono::milliseconds(static_cast<long>(timeout_s * 1000));
  if (!node.context().graph().waitForWriter(dds_topic, timeout, &e)) {
    char secs[32];
    std::snprintf(secs, sizeof(secs), "%g", timeout_s);
    throw std::invalid_argument("topic '" + fq + "' not found: no publisher discovered within " +
                                std::string(secs) + " s (see `pronk topic list`)");
  }
  std::this_thread::sleep_for(200ms);  // let the other publishers of the topic be discovered
  Target t;
  t.dds_type = e.dds_type;
  t.info = pronk::msgs::findType(e.dds_type);
  if (t.info == nullptr) {
    throw std::invalid_argument("topic '" + fq + "' has type '" + e.dds_type +
                                "', which is not a pronk message type");
  }
  // Subscribe so that every publisher matches: best effort if any publisher is, transient
  // local only if all are.
  bool any_best_effort = false, all_tl = true;
  for (const auto& ep : node.context().graph().endpoints()) {
    if (!ep.is_writer || ep.dds_topic != dds_topic) continue;
    any_best_effort =
        any_best_effort || ep.qos.reliability == pronk::services::Reliability::kBestEffort;
    all_tl = all_tl && ep.qos.durability == pronk::services::Durability::kTransientLocal;
  }
  t.qos = pronk::services::Qos::Default();
  if (any_best_effort) t.qos.reliability = pronk::services::Reliability::kBestEffort;
  if (all_tl) t.qos.durability = pronk::services::Durability::kTransientLocal;
  return t;
}

int cmdEcho(pronk::services::Node& node, const Args& a) {
  const std::string fq = pronk::services::resolveName(a.name);
  const Target t = discover(node, fq, a.timeout_s);
  std::mutex m;
  long printed = 0;
  int rc = 0;
  pronk::services::GenericSubscription sub(
      node, fq, t.dds_type, t.qos, [&](const pronk::services::SerializedMessage& msg) {
        std::lock_guard<std::mutex> lock(m);
        if (a.count > 0 && printed >= a.count) return;
        std::ostringstream os;
        try {
          t.info->print_yaml(msg.data.data(), msg.data.size(), os);
        } catch (const std::exception& e) {
          os << "# undecodable sample (" << msg.data.size() << " bytes): " << e.what() << "\n";
        }
        os << "---\n";
        std::fwrite(os.str().data(), 1, os.str().size(), stdout);
        std::fflush(stdout);
        if (a.count > 0 && ++printed >= a.count) pronk::services::requestShutdown();
      });
  pronk::services::waitForShutdown();
  return rc;
}

int cmdHz(pronk::services::Node& node, const Args& a) {
  const std::string fq = pronk::services::resolveName(a.name);
  const Target t = discover(node, fq, a.timeout_s);
  std::mutex m;
  std::deque<int64_t> stamps;  // reception times in the last window
  long total = 0;
  pronk::services::GenericSubscription sub(node, fq, t.dds_type, t.qos,
                                           [&](const pronk::services::SerializedMessage&) {
                                             std::lock_guard<std::mutex> lock(m);
                                             stamps.push_back(pronk::services::nowNs());
                                             if (stamps.size() > 10000) stamps.pop_front();
                                             ++total;
                                           });
  const auto t0 = std::chrono::steady_clock::now();
  while (!pronk::services::waitForShutdown(1s)) {
    std::lock_guard<std::mutex> lock(m);
    if (stamps.size() < 2) {
      std::printf("no new messages\n");
    } else {
      std::vector<double> dt;
      for (std::size_t i = 1; i < stamps.size(); ++i)
        dt.push_back(1e-9 * static_cast<double>(stamps[i] - stamps[i - 1]));
      double mean = 0, mn = 1e300, mx = 0;
      for (double d : dt) {
        mean += d;
        mn = std::min(mn, d);
        mx = std::max(mx, d);
      }
      mean /= static_cast<double>(dt.size());
      double var = 0;
      for (double d : dt) var += (d - mean) * (d - mean);
      const double sd = std::sqrt(var / static_cast<double>(dt.size()));
      std::printf("average rate: %.3f\n\tmin: %.6fs max: %.6fs std dev: %.6fs window: %zu\n",
                  1.0 / mean, mn, mx, sd, stamps.size());
    }
    std::fflush(stdout);
    if (a.duration_s > 0 &&
        std::chrono::steady_clock::now() - t0 >= std::chrono::duration<double>(a.duration_s))
      break;
  }
  return total > 0 || a.duration_s == 0 ? 0 : 1;
}

int cmdPub(pronk::services::Node& node, const Args& a) {
  const std::string fq = pronk::services::resolveName(a.name);
  const pronk::msgs::TypeInfo& info = pronk::cli::findTypeOrThrow(a.type);
  std::vector<uint8_t> cdr = pronk::cli::yamlToCdr(info, a.yaml);  // bad YAML: exit 2 here
  pronk::services::GenericPublisher pub(node, fq, info.dds_name, a.qos);
  const long wait_n = a.wait_matching >= 0 ? a.wait_matching : (a.times > 0 ? 1 : 0);
  const auto timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(a.timeout_s));
  if (wait_n > 0 && !pub.waitForSubscriptions(static_cast<int>(wait_n), timeout)) {
    std::fprintf(stderr,
                 "pronk topic: error: %ld matching subscription(s) of %s not found within %g s "
                 "(-w 0 publishes anyway)\n",
                 wait_n, fq.c_str(), a.timeout_s);
    return 1;
  }
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(1.0 / a.rate_hz));
  auto next = std::chrono::steady_clock::now();
  for (long k = 1; a.times == 0 || k <= a.times; ++k) {
    if (k > 1) cdr = pronk::cli::yamlToCdr(info, a.yaml);  // fresh `now` stamps
    if (!pub.publish(cdr)) {
      std::fprintf(stderr, "pronk topic: error: publish #%ld on %s rejected\n", k, fq.c_str());
      return 1;
    }
    std::printf("publishing #%ld: %s on %s (%zu bytes)\n", k, info.ros_name.c_str(), fq.c_str(),
                cdr.size());
    std::fflush(stdout);
    if (a.times > 0 && k == a.times) break;
    next += period;
    if (pronk::services::waitForShutdown(std::chrono::duration_cast<std::chrono::nanoseconds>(
            next - std::chrono::steady_clock::now())))
      return 0;
  }
  if (!pub.waitForAcknowledgments(timeout)) {
    std::fprintf(stderr, "pronk topic: error: not acknowledged by every subscription within %g s\n",
                 a.timeout_s);
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (!pronk::services::initCommandLine(argc, argv, "pronk-topic")) return 2;  // --ros-args
  // No ROS parameters (the node is named per process): a -p, or a parameters file section that
  // applies to it ("/**", or its __node:= name), is refused instead of ignored.
  const std::string node_name = "pronk_topic_" + std::to_string(getpid());
  if (!pronk::services::acceptsNoParameters("pronk topic", node_name)) return 2;
  namespace cli = pronk::cli;
  CLI::App app{
      "Topics of the DDS graph, like `ros2 topic`. A topic without publisher after "
      "--timeout is an error (exit 2).",
      "pronk topic"};
  app.require_subcommand(1);
  Args a;
  const char* kTimeout = "wait for a publisher (pub: for the subscriptions) [s]";
  auto* list = app.add_subcommand("list", "ROS topics seen within --wait seconds");
  list->add_flag("-t", a.types, "adds types and QoS");
  list->add_option("--wait", a.wait_s, "discovery window [s]")
      ->check(cli::positive())
      ->capture_default_str();
  auto* echo = app.add_subcommand("echo", "prints each message as YAML, separated by '---'");
  echo->add_option("-n", a.count, "stop after COUNT messages")->check(cli::intRange(1, 1000000000));
  auto* hz = app.add_subcommand("hz", "prints the receive rate once per second");
  hz->add_option("--duration", a.duration_s, "stop after S seconds")->check(cli::positive());
  auto* pub = app.add_subcommand(
      "pub",
      "publishes YAML (e.g. '{engaged: true}'; missing fields = defaults, a Time given as `now` = "
      "wall clock) as TYPE at --rate HZ until Ctrl-C, --times N messages or --once (= --times "
      "1). First waits for -w N matched subscriptions within --timeout; with --once/--times it "
      "waits for their acknowledgments before exiting. QoS: reliable, transient local (matches "
      "every subscriber, also latched ones), keep last 1.");
  for (auto* sub : {echo, hz, pub}) {  // NAME first: pub's TYPE and YAML follow it
    sub->add_option("NAME", a.name, "topic name")->required();
    sub->add_option("--timeout", a.timeout_s, kTimeout)
        ->check(cli::positive())
        ->capture_default_str();
  }
  pub->add_option("TYPE", a.type, "pkg/msg/Name")->required();
  pub->add_option("YAML", a.yaml, "message fields");
  auto* once = pub->add_flag_callback(
      "-1,--once", [&a] { a.times = 1; }, "= --times 1");
  pub->add_option("-t,--times", a.times, "publish N messages")
      ->check(cli::intRange(1, 1000000000))
      ->excludes(once);
  pub->add_option("-r,--rate", a.rate_hz, "publishing rate [Hz]")
      ->check(cli::positive())
      ->capture_default_str();
  pub->add_option("-w,--wait-matching-subscriptions", a.wait_matching,
                  "subscriptions to wait for (default 1 with --once/--times, else 0)")
      ->check(cli::intRange(0, 1000000));
  std::string durability = "transient_local", reliability = "reliable";
  pub->add_option("--qos-durability", durability)
      ->check(CLI::IsMember({"transient_local", "volatile"}))
      ->capture_default_str();
  pub->add_option("--qos-reliability", reliability)
      ->check(CLI::IsMember({"reliable", "best_effort"}))
      ->capture_default_str();
  if (auto rc = cli::parse(app, argc, argv)) return *rc;
  a.cmd = app.get_subcommands().front()->get_name();
  a.qos.durability = durability == "volatile" ? pronk::services::Durability::kVolatile
                                              : pronk::services::Durability::kTransientLocal;
  a.qos.reliability = reliability == "reliable" ? pronk::services::Reliability::kReliable
                                                : pronk::services::Reliability::kBestEffort;
  pronk::services::installSignalHandlers();
  try {
    if (a.cmd != "list") pronk::services::resolveName(a.name);  // name errors before any DDS work
    if (a.cmd == "pub") pronk::cli::yamlToCdr(pronk::cli::findTypeOrThrow(a.type), a.yaml);
    pronk::services::Node node(node_name);
    if (a.cmd == "list") return cmdList(node, a);
    if (a.cmd == "echo") return cmdEcho(node, a);
    if (a.cmd == "pub") return cmdPub(node, a);
    return cmdHz(node, a);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "pronk topic: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pronk topic: error: %s\n", e.what());
    return 1;
  }
}
