// pronk-foxglove (`pronk foxglove`): Foxglove WebSocket server (protocol v1) for every ROS topic
// on the DDS graph, so Foxglove or Lichtblick show pronk live without ROS 2 (docs/tools.md).
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <string>

#include "pronk/foxglove/bridge.hpp"
#include "pronk/runtime/ros_args.hpp"
#include "pronk/runtime/signals.hpp"

namespace {

int usage(std::ostream& os, int code) {
  os << "usage: pronk foxglove [--port 8765] [--address 127.0.0.1] [--topics REGEX]\n"
        "                      [--queue-size 200] [--send-buffer-kib 1024] [--sim-time]\n"
        "                      [--client-publish] [--stats-s 0]\n"
        "  Foxglove WebSocket server (foxglove.websocket.v1) for every topic DDS discovery\n"
        "  finds: channels with encoding cdr and ros2msg schemas, raw CDR forwarded.\n"
        "  --port P            TCP port (0 = any free port; the port is printed)\n"
        "  --address A         listen address (default loopback only; 0.0.0.0 for all)\n"
        "  --topics REGEX      only ROS topic names the regex matches entirely (default .*)\n"
        "  --queue-size N      messages queued per client and channel before the oldest is\n"
        "                      dropped (default 200)\n"
        "  --send-buffer-kib K per connection: websocketpp buffer limit and socket send buffer\n"
        "                      (default 1024); beyond it messages wait in the queue\n"
        "  --sim-time          capability time: Time frames and message stamps from /clock\n"
        "                      (/clock is then always bridged, whatever --topics says)\n"
        "  --client-publish    capability clientPublish: clients may publish pronk message\n"
        "                      types (through the runtime publisher, plants validate them)\n"
        "  --stats-s S         print forwarded/dropped counts every S seconds (0 = at exit only)\n"
        "  Open ws://localhost:PORT in Foxglove or Lichtblick (\"Foxglove WebSocket\").\n"
        "  environment: ROS_DOMAIN_ID, PRONK_LOCALHOST_ONLY\n";
  return code;
}

bool number(const std::string& key, const char* v, double lo, double hi, double& out) {
  char* end = nullptr;
  out = std::strtod(v, &end);
  if (!end || *end || !(out >= lo && out <= hi)) {
    std::cerr << "pronk foxglove: " << key << ": expected a number in [" << lo << ", " << hi
              << "], got '" << v << "'\n";
    return false;
  }
  return true;
}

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
  if (!pronk::rt::initCommandLine(argc, argv, "pronk-foxglove")) return 2;  // --ros-args
  pronk::foxglove::BridgeOptions o;
  double stats_s = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") return usage(std::cout, 0);
    const bool has_value = a == "--port" || a == "--address" || a == "--topics" ||
                           a == "--queue-size" || a == "--send-buffer-kib" || a == "--stats-s";
    if (has_value && i + 1 >= argc) {
      std::cerr << "pronk foxglove: " << a << ": missing value\n";
      return 2;
    }
    double d = 0;
    if (a == "--port") {
      if (!number(a, argv[++i], 0, 65535, d) || d != static_cast<int>(d)) return 2;
      o.server.port = static_cast<uint16_t>(d);
    } else if (a == "--address") {
      o.server.address = argv[++i];
    } else if (a == "--topics") {
      o.topics = argv[++i];
    } else if (a == "--queue-size") {
      if (!number(a, argv[++i], 1, 1e6, d)) return 2;
      o.server.queue_size = static_cast<std::size_t>(d);
    } else if (a == "--send-buffer-kib") {
      if (!number(a, argv[++i], 1, 1 << 20, d)) return 2;
      o.server.max_send_buffer_bytes = static_cast<std::size_t>(d * 1024);
    } else if (a == "--stats-s") {
      if (!number(a, argv[++i], 0, 86400, d)) return 2;
      stats_s = d;
    } else if (a == "--sim-time") {
      o.sim_time = true;
    } else if (a == "--client-publish") {
      o.client_publish = true;
    } else {
      std::cerr << "pronk foxglove: unknown argument '" << a << "'\n";
      return usage(std::cerr, 2);
    }
  }
  pronk::rt::installSignalHandlers();
  try {
    pronk::rt::Node node("pronk_foxglove");
    pronk::foxglove::Bridge bridge(node, o);
    std::cerr << "pronk foxglove: listening on ws://" << o.server.address << ":"
              << bridge.server().port() << " (topics " << o.topics
              << (o.sim_time ? ", sim time" : "") << (o.client_publish ? ", client publish" : "")
              << ")" << std::endl;
    auto next_stats = std::chrono::steady_clock::now() +
                      std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                          std::chrono::duration<double>(stats_s));
    while (!pronk::rt::waitForShutdown(std::chrono::milliseconds(20))) {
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
