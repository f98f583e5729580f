// pronk-estop engage | release: publishes pronk_msgs/msg/EStop on /pronk/estop (latched) and
// waits until every plant subscribed to it acknowledged the sample. A plant keeps one state per
// `source`: a release only clears the engage of the same source.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "pronk/common/cli.hpp"
#include "pronk/msgs/all.hpp"
#include "pronk/msgs/cdr.hpp"
#include "pronk/services/runtime.hpp"

namespace {

namespace services = pronk::services;
using namespace std::chrono_literals;

}  // namespace

int main(int argc, char** argv) {
  namespace cli = pronk::cli;
  CLI::App app{
      "Publishes the e-stop (reliable, transient local) and waits up to --timeout for at "
      "least one subscriber (a plant) and for the acknowledgment of every matched "
      "subscriber: exit 0 then, 1 when no subscriber or no acknowledgment. A plant keeps "
      "one state per --source: a release only clears the engage of the same source.",
      "pronk estop"};
  std::string cmd, source = "operator", reason, topic = "/pronk/estop";
  double timeout_s = 5.0;
  bool hold = false;
  app.add_option("COMMAND", cmd, "engage or release")
      ->required()
      ->check(CLI::IsMember({"engage", "release"}));
  app.add_option("--source", source, "who stops")
      ->capture_default_str()
      ->check(CLI::Validator(
          [](std::string& v) { return v.empty() ? std::string("must not be empty") : ""; },
          "NAME"));
  app.add_option("--reason", reason, "free text (default: pronk estop COMMAND)");
  app.add_option("--topic", topic, "e-stop topic")->capture_default_str();
  app.add_option("--timeout", timeout_s, "wait for subscribers and acknowledgments [s]")
      ->check(cli::positive())
      ->capture_default_str();
  app.add_flag("--hold", hold,
               "keep publishing (latched, for plants that start later) until Ctrl-C");
  if (auto rc = cli::parse(app, argc, argv)) return *rc;
  try {
    topic = services::resolveName(topic);
  } catch (const std::invalid_argument& e) {
    return cli::report(app, std::string("--topic: ") + e.what());
  }
  services::installSignalHandlers();
  if (reason.empty()) reason = "pronk estop " + cmd;
  const auto timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(timeout_s));
  try {
    services::Node node("pronk_estop_" + std::to_string(getpid()));
    services::GenericPublisher pub(node, topic,
                                   pronk::msgs::MsgTraits<pronk_msgs::msg::EStop>::kDdsName,
                                   services::Qos::Latched());
    if (!pub.waitForSubscriptions(1, timeout)) {
      std::fprintf(stderr,
                   "pronk estop: error: no subscriber of %s within %g s (is a plant "
                   "running?)\n",
                   topic.c_str(), timeout_s);
      return 1;
    }
    std::this_thread::sleep_for(300ms);  // let the other plants of the graph match too
    pronk_msgs::msg::EStop m;
    const int64_t now = services::nowNs();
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
    if (hold) services::waitForShutdown();
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pronk estop: error: %s\n", e.what());
    return 1;
  }
}
