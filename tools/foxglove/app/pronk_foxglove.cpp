// pronk-foxglove (`pronk foxglove`): Foxglove WebSocket server (protocol v1) for every ROS topic
// on the DDS graph, so Foxglove or Lichtblick show pronk live without ROS 2 (docs/tools.md).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include "pronk/common/cli.hpp"
#include "pronk/foxglove/bridge.hpp"
#include "pronk/services/params.hpp"
#include "pronk/services/ros_args.hpp"
#include "pronk/services/signals.hpp"

namespace {

void printStats(pronk::foxglove::Bridge& b) {
  for (const auto& t : b.counters()) {
    if (t.received == 0) continue;
    std::cerr << "pronk foxglove: " << t.topic << ": " << t.received << " received from DDS\n";
  }
  for (const auto& s : b.server().stats()) {
    std::cerr << "pronk foxglove: client " << s.client << " " << s.topic << ": sent " << s.sent
              << ", dropped " << s.dropped << "\n";
  }
  std::cerr << "pronk foxglove: total sent " << b.server().totalSent() << ", dropped "
            << b.server().totalDropped() << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (!pronk::services::initCommandLine(argc, argv, "pronk-foxglove")) return 2;  // --ros-args
  // No ROS parameters: a parameters file or -p for this node is refused, not ignored.
  if (!pronk::services::acceptsNoParameters("pronk foxglove", "pronk_foxglove")) return 2;
  namespace cli = pronk::cli;
  CLI::App app{
      "Foxglove WebSocket server (foxglove.websocket.v1) for every topic DDS discovery "
      "finds: channels with encoding cdr and ros2msg schemas, raw CDR forwarded.",
      "pronk foxglove"};
  app.footer(
      "Open ws://localhost:PORT in Foxglove or Lichtblick (\"Foxglove WebSocket\").\n"
      "Environment: ROS_DOMAIN_ID, PRONK_LOCALHOST_ONLY\n");
  pronk::foxglove::BridgeOptions o;
  double stats_s = 0, send_buffer_kib = double(o.server.max_send_buffer_bytes) / 1024;
  app.add_option("--port", o.server.port, "TCP port (0 = any free port; the port is printed)")
      ->check(cli::intRange(0, 65535))
      ->capture_default_str();
  app.add_option("--address", o.server.address,
                 "listen address (default loopback only; 0.0.0.0 for all)")
      ->capture_default_str();
  app.add_option("--topics", o.topics, "only ROS topic names the regex matches entirely")
      ->capture_default_str();
  app.add_option("--queue-size", o.server.queue_size,
                 "messages queued per client and channel before the oldest is dropped")
      ->check(cli::intRange(1, 1000000))
      ->capture_default_str();
  app.add_option("--send-buffer-kib", send_buffer_kib,
                 "per connection: websocketpp buffer limit and socket send buffer; beyond it "
                 "messages wait in the queue")
      ->check(cli::inRange(1, 1 << 20))
      ->capture_default_str();
  app.add_flag("--sim-time", o.sim_time,
               "capability time: Time frames and message stamps from /clock (/clock is then "
               "always bridged, whatever --topics says)");
  app.add_flag("--client-publish", o.client_publish,
               "capability clientPublish: clients may publish pronk message types (through the "
               "runtime publisher, plants validate them)");
  app.add_option("--stats-s", stats_s,
                 "print forwarded/dropped counts every S seconds (0 = at exit only)")
      ->check(cli::inRange(0, 86400))
      ->capture_default_str();
  if (auto rc = cli::parse(app, argc, argv)) return *rc;
  o.server.max_send_buffer_bytes = static_cast<std::size_t>(send_buffer_kib * 1024);
  pronk::services::installSignalHandlers();
  try {
    pronk::services::Node node("pronk_foxglove");
    pronk::foxglove::Bridge bridge(node, o);
    std::cerr << "pronk foxglove: listening on ws://" << o.server.address << ":"
              << bridge.server().port() << " (topics " << o.topics
              << (o.sim_time ? ", sim time" : "") << (o.client_publish ? ", client publish" : "")
              << ")" << std::endl;
    auto next_stats = std::chrono::steady_clock::now() +
                      std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                          std::chrono::duration<double>(stats_s));
    while (!pronk::services::waitForShutdown(std::chrono::milliseconds(20))) {
      bridge.spinOnce();
      if (stats_s > 0 && std::chrono::steady_clock::now() >= next_stats) {
        printStats(bridge);
        next_stats += std::chrono::duration_cast<std::chrono::steady_clock::duration>(
            std::chrono::duration<double>(stats_s));
      }
    }
    printStats(bridge);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "pronk foxglove: " << e.what() << "\n";
    return 2;
  }
}
