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

#include "cli_args.hpp"
#include "msg_yaml.hpp"
#include "pronk/msgs/type_registry.hpp"
#include "pronk/runtime/ros_args.hpp"
#include "pronk/runtime/runtime.hpp"

namespace {

using namespace std::chrono_literals;

void usage(FILE* f) {
  std::fprintf(
      f,
      "usage: pronk topic list [-t] [--wait S]\n"
      "       pronk topic echo NAME [-n COUNT] [--timeout S]\n"
      "       pronk topic hz NAME [--duration S] [--timeout S]\n"
      "       pronk topic pub NAME TYPE [YAML] [--once | --rate HZ | --times N] [-w N]\n"
      "                 [--timeout S] [--qos-durability transient_local|volatile]\n"
      "                 [--qos-reliability reliable|best_effort]\n"
      "  list: ROS topics seen within --wait seconds (default 1.5); -t adds types and QoS\n"
      "  echo: print each message as YAML, separated by '---'\n"
      "  hz:   print the receive rate once per second\n"
      "  pub:  publish YAML (e.g. '{engaged: true}'; missing fields = defaults, a Time given as\n"
      "        `now` = wall clock) as TYPE (pkg/msg/Name) at --rate HZ (default 1) until Ctrl-C,\n"
      "        --times N messages or --once (= --times 1). First waits for -w N matched\n"
      "        subscriptions (default 1 with --once/--times, else 0) within --timeout; with\n"
      "        --once/--times it waits for their acknowledgments before exiting. QoS: reliable,\n"
      "        transient local (matches every subscriber, also latched ones), keep last 1.\n"
      "  A topic without publisher after --timeout (default 5 s) is an error (exit 2).\n");
}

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
  pronk::rt::Qos qos = pronk::rt::Qos::Latched();
};

long parseCount(const std::string& opt, const char* v, long min) {
  char* end = nullptr;
  const long n = std::strtol(v, &end, 10);
  if (end == v || *end != '\0' || n < min) {
    throw std::invalid_argument(opt + ": expected an integer >= " + std::to_string(min) +
                                ", got '" + v + "'");
  }
  return n;
}

using pronk::cli::parsePositive;

Args parseArgs(int argc, char** argv) {
  Args a;
  if (argc < 2) throw std::invalid_argument("missing command (list, echo, hz)");
  a.cmd = argv[1];
  if (a.cmd != "list" && a.cmd != "echo" && a.cmd != "hz" && a.cmd != "pub") {
    throw std::invalid_argument("unknown command '" + a.cmd + "' (list, echo, hz, pub)");
  }
  int i = 2;
  if (a.cmd != "list") {
    if (argc < 3 || argv[2][0] == '-') throw std::invalid_argument(a.cmd + ": missing topic NAME");
    a.name = argv[2];
    i = 3;
  }
  if (a.cmd == "pub") {
    if (argc < 4 || argv[3][0] == '-') throw std::invalid_argument("pub: missing message TYPE");
    a.type = argv[3];
    i = 4;
    if (i < argc && (argv[i][0] != '-' || argv[i][1] == '\0')) a.yaml = argv[i++];
  }
  for (; i < argc; ++i) {
    const std::string o = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) throw std::invalid_argument(o + ": missing value");
      return argv[++i];
    };
    if (o == "-t" && a.cmd == "list") {
      a.types = true;
    } else if (o == "--wait" && a.cmd == "list") {
      a.wait_s = parsePositive(o, value());
    } else if ((o == "--once" || o == "-1") && a.cmd == "pub") {
      a.times = 1;
    } else if ((o == "--times" || o == "-t") && a.cmd == "pub") {
      a.times = parseCount(o, value(), 1);
    } else if ((o == "--rate" || o == "-r") && a.cmd == "pub") {
      a.rate_hz = parsePositive(o, value());
    } else if ((o == "-w" || o == "--wait-matching-subscriptions") && a.cmd == "pub") {
      a.wait_matching = parseCount(o, value(), 0);
    } else if (o == "--qos-durability" && a.cmd == "pub") {
      const std::string v = value();
      if (v != "transient_local" && v != "volatile")
        throw std::invalid_argument(o + ": expected transient_local or volatile, got '" + v + "'");
      a.qos.durability = v == "volatile" ? pronk::rt::Durability::kVolatile
                                         : pronk::rt::Durability::kTransientLocal;
    } else if (o == "--qos-reliability" && a.cmd == "pub") {
      const std::string v = value();
      if (v != "reliable" && v != "best_effort")
        throw std::invalid_argument(o + ": expected reliable or best_effort, got '" + v + "'");
      a.qos.reliability =
          v == "reliable" ? pronk::rt::Reliability::kReliable : pronk::rt::Reliability::kBestEffort;
    } else if (o == "--timeout" && a.cmd != "list") {
      a.timeout_s = parsePositive(o, value());
    } else if (o == "--duration" && a.cmd == "hz") {
      a.duration_s = parsePositive(o, value());
    } else if (o == "-n" && a.cmd == "echo") {
      const double n = parsePositive(o, value());
      if (n != std::floor(n)) throw std::invalid_argument("-n: expected a positive integer");
      a.count = static_cast<long>(n);
    } else {
      throw std::invalid_argument("unknown option '" + o + "' for " + a.cmd);
    }
  }
  return a;
}

int cmdList(pronk::rt::Node& node, const Args& a) {
  pronk::rt::waitForShutdown(std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(a.wait_s)));
  for (const auto& t : node.context().graph().topics()) {
    if (pronk::rt::ddsTopicKind(t.dds_topic) != 't') continue;  // services and raw DDS: hidden
    if (!a.types) {
      std::printf("%s\n", t.ros_name.c_str());
      continue;
    }
    std::string qos;
    for (const auto& q : t.writer_qos) {
      qos +=
          std::string(qos.empty() ? "" : "; ") +
          (q.reliability == pronk::rt::Reliability::kReliable ? "reliable" : "best_effort") + "/" +
          (q.durability == pronk::rt::Durability::kTransientLocal ? "transient_local" : "volatile");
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
  pronk::rt::Qos qos;
};

Target discover(pronk::rt::Node& node, const std::string& fq, double timeout_s) {
  pronk::rt::EndpointInfo e;
  const std::string dds_topic = pronk::rt::topicToDds(fq);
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
    any_best_effort = any_best_effort || ep.qos.reliability == pronk::rt::Reliability::kBestEffort;
    all_tl = all_tl && ep.qos.durability == pronk::rt::Durability::kTransientLocal;
  }
  t.qos = pronk::rt::Qos::Default();
  if (any_best_effort) t.qos.reliability = pronk::rt::Reliability::kBestEffort;
  if (all_tl) t.qos.durability = pronk::rt::Durability::kTransientLocal;
  return t;
}

int cmdEcho(pronk::rt::Node& node, const Args& a) {
  const std::string fq = pronk::rt::resolveName(a.name);
  const Target t = discover(node, fq, a.timeout_s);
  std::mutex m;
  long printed = 0;
  int rc = 0;
  pronk::rt::GenericSubscription sub(
      node, fq, t.dds_type, t.qos, [&](const pronk::rt::SerializedMessage& msg) {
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
        if (a.count > 0 && ++printed >= a.count) pronk::rt::requestShutdown();
      });
  pronk::rt::waitForShutdown();
  return rc;
}

int cmdHz(pronk::rt::Node& node, const Args& a) {
  const std::string fq = pronk::rt::resolveName(a.name);
  const Target t = discover(node, fq, a.timeout_s);
  std::mutex m;
  std::deque<int64_t> stamps;  // reception times in the last window
  long total = 0;
  pronk::rt::GenericSubscription sub(node, fq, t.dds_type, t.qos,
                                     [&](const pronk::rt::SerializedMessage&) {
                                       std::lock_guard<std::mutex> lock(m);
                                       stamps.push_back(pronk::rt::nowNs());
                                       if (stamps.size() > 10000) stamps.pop_front();
                                       ++total;
                                     });
  const auto t0 = std::chrono::steady_clock::now();
  while (!pronk::rt::waitForShutdown(1s)) {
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

int cmdPub(pronk::rt::Node& node, const Args& a) {
  const std::string fq = pronk::rt::resolveName(a.name);
  const pronk::msgs::TypeInfo& info = pronk::cli::findTypeOrThrow(a.type);
  std::vector<uint8_t> cdr = pronk::cli::yamlToCdr(info, a.yaml);  // bad YAML: exit 2 here
  pronk::rt::GenericPublisher pub(node, fq, info.dds_name, a.qos);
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
    if (pronk::rt::waitForShutdown(std::chrono::duration_cast<std::chrono::nanoseconds>(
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
  if (!pronk::rt::initCommandLine(argc, argv, "pronk-topic")) return 2;  // --ros-args
  if (argc >= 2 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h")) {
    usage(stdout);
    return 0;
  }
  pronk::rt::installSignalHandlers();
  Args a;
  try {
    a = parseArgs(argc, argv);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "pronk topic: error: %s\n", e.what());
    usage(stderr);
    return 2;
  }
  try {
    if (a.cmd != "list") pronk::rt::resolveName(a.name);  // name errors before any DDS work
    if (a.cmd == "pub") pronk::cli::yamlToCdr(pronk::cli::findTypeOrThrow(a.type), a.yaml);
    pronk::rt::Node node("pronk_topic_" + std::to_string(getpid()));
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
