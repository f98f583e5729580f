// pronk-estop engage | release: publishes pronk_msgs/msg/EStop on /pronk/estop (latched) and
// waits until every plant subscribed to it acknowledged the sample. A plant keeps one state per
// `source`: a release only clears the engage of the same source.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "cli_args.hpp"
#include "pronk/msgs/all.hpp"
#include "pronk/msgs/cdr.hpp"
#include "pronk/runtime/runtime.hpp"

namespace {

namespace rt = pronk::rt;
using namespace std::chrono_literals;

void usage(FILE* f) {
  std::fprintf(
      f,
      "usage: pronk estop engage|release [--source NAME] [--reason TEXT] [--topic T]\n"
      "                                  [--timeout S] [--hold]\n"
      "  Publishes the e-stop (reliable, transient local) and waits up to --timeout (default\n"
      "  5 s) for at least one subscriber (a plant) and for the acknowledgment of every matched\n"
      "  subscriber: exit 0 then, 1 when no subscriber or no acknowledgment. --source (default\n"
      "  operator) names who stops; --topic defaults to /pronk/estop. --hold keeps publishing\n"
      "  (latched, for plants that start later) until Ctrl-C.\n");
}

using pronk::cli::parsePositive;

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h")) {
    usage(stdout);
    return 0;
  }
  rt::installSignalHandlers();
  std::string cmd, source = "operator", reason, topic = "/pronk/estop";
  double timeout_s = 5.0;
  bool hold = false;
  try {
    if (argc < 2) throw std::invalid_argument("missing command (engage, release)");
    cmd = argv[1];
    if (cmd != "engage" && cmd != "release")
      throw std::invalid_argument("unknown command '" + cmd + "' (engage, release)");
    for (int i = 2; i < argc; ++i) {
      const std::string o = argv[i];
      auto value = [&]() -> const char* {
        if (i + 1 >= argc) throw std::invalid_argument(o + ": missing value");
        return argv[++i];
      };
      if (o == "--source") {
        source = value();
        if (source.empty()) throw std::invalid_argument("--source: must not be empty");
      } else if (o == "--reason") {
        reason = value();
      } else if (o == "--topic") {
        topic = rt::resolveName(value());
      } else if (o == "--timeout") {
        timeout_s = parsePositive(o, value());
      } else if (o == "--hold") {
        hold = true;
      } else {
        throw std::invalid_argument("unknown option '" + o + "'");
      }
    }
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "pronk estop: error: %s\n", e.what());
    usage(stderr);
    return 2;
  }
  if (reason.empty()) reason = "pronk estop " + cmd;
  const auto timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(timeout_s));
  try {
    rt::Node node("pronk_estop_" + std::to_string(getpid()));
    rt::GenericPublisher pub(node, topic, pronk::msgs::MsgTraits<pronk_msgs::msg::EStop>::kDdsName,
                             rt::Qos::Latched());
    if (!pub.waitForSubscriptions(1, timeout)) {
      std::fprintf(stderr,
                   "pronk estop: error: no subscriber of %s within %g s (is a plant "
                   "running?)\n",
                   topic.c_str(), timeout_s);
      return 1;
    }
    std::this_thread::sleep_for(300ms);  // let the other plants of the graph match too
    pronk_msgs::msg::EStop m;
    const int64_t now = rt::nowNs();
    m.stamp().sec(static_cast<int32_t>(now / 1000000000));
    m.stamp().nanosec(static_cast<uint32_t>(now % 1000000000));
    m.engaged(cmd == "engage");
    m.source(source);
    m.reason(reason);
    if (!pub.publish(pronk::msgs::toCdr(m))) {
      std::fprintf(stderr, "pronk estop: error: publish rejected\n");
      return 1;
    }
    if (!pub.waitForAcknowledgments(timeout)) {
      std::fprintf(stderr, "pronk estop: error: not acknowledged by every subscriber within %g s\n",
                   timeout_s);
      return 1;
    }
    std::printf("e-stop %s (source %s) on %s, acknowledged by %d subscriber(s)\n",
                cmd == "engage" ? "engaged" : "released", source.c_str(), topic.c_str(),
                pub.matchedSubscriptions());
    std::fflush(stdout);
    if (hold) rt::waitForShutdown();
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pronk estop: error: %s\n", e.what());
    return 1;
  }
}
