// Forwarding latency and throughput of `pronk foxglove` for the 500 Hz joint-state stream with 1
// and 4 WebSocket clients. Three processes, loopback only (pronk's localhost-only DDS mode, a
// private DDS domain, WebSocket on 127.0.0.1):
//   publisher (forked): pronk_msgs/JointState on /pronk/joint_states at --rate Hz, stamp = publish
//                       time (CLOCK_REALTIME), seq counting up;
//   bridge    (forked): pronk::foxglove::Bridge on an ephemeral port (what `pronk foxglove` runs);
//   clients   (this process): websocketpp clients that speak foxglove.websocket.v1, subscribe to
//                       the channel and read the stamp out of each CDR payload.
// Latency "total" = client receive - publish stamp (DDS hop + bridge + WebSocket); "bridge" =
// client receive - the message timestamp the bridge sends (its DDS reception time). Same host
// clock. Throughput = messages per second per client and the share of published samples
// (seq span) that arrived; bridge CPU = utime + stime of the bridge process over the window.
//
// Usage: bench_foxglove [--duration S] [--rate HZ]
#ifndef ASIO_STANDALONE
#define ASIO_STANDALONE
#endif
#ifndef _WEBSOCKETPP_CPP11_STL_
#define _WEBSOCKETPP_CPP11_STL_
#endif
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>
#include <websocketpp/client.hpp>
#include <websocketpp/config/asio_no_tls_client.hpp>

#include "pronk/common/cli.hpp"
#include "pronk/foxglove/bridge.hpp"
#include "pronk/services/runtime.hpp"

using namespace std::chrono_literals;

namespace {

pronk::services::NodeOptions options(int domain) {
  pronk::services::NodeOptions o;
  o.context.localhost_only = true;
  o.context.domain_id = domain;
  return o;
}

[[noreturn]] void runPublisher(int domain, double rate_hz) {
  pronk::services::installSignalHandlers();
  pronk::services::Node node("bench_fox_pub", options(domain));
  auto pub = node.createPublisher<pronk_msgs::msg::JointState>("/pronk/joint_states",
                                                               pronk::services::Qos::SensorData());
  pronk_msgs::msg::JointState js;
  for (int i = 0; i < 12; ++i) js.position()[i] = 0.1 * i;
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(1.0 / rate_hz));
  auto next = std::chrono::steady_clock::now();
  uint64_t seq = 0;
  while (!pronk::services::shutdownRequested()) {
    js.seq(++seq);
    js.stamp(pronk::services::now());
    pub->publish(js);
    next += period;
    std::this_thread::sleep_until(next);
  }
  std::_Exit(0);
}

[[noreturn]] void runBridge(int domain, int port_fd) {
  pronk::services::installSignalHandlers();
  pronk::services::Node node("bench_fox_bridge", options(domain));
  pronk::foxglove::BridgeOptions bo;
  bo.server.port = 0;
  bo.server.log = [](const std::string&) {};
  pronk::foxglove::Bridge bridge(node, bo);
  const uint16_t port = bridge.server().port();
  if (write(port_fd, &port, sizeof port) != sizeof port) std::_Exit(3);
  close(port_fd);
  while (!pronk::services::waitForShutdown(20ms)) bridge.spinOnce();
  std::_Exit(0);
}

double cpuSeconds(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  std::string s((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const auto rp = s.rfind(')');
  if (rp == std::string::npos) return 0;
  std::vector<std::string> fields;
  std::string tok;
  for (std::size_t i = rp + 2; i <= s.size(); ++i) {
    if (i == s.size() || s[i] == ' ') {
      fields.push_back(tok);
      tok.clear();
    } else {
      tok += s[i];
    }
  }
  // fields[0] = state (field 3); utime = field 14, stime = field 15
  if (fields.size() < 13) return 0;
  return (std::stod(fields[11]) + std::stod(fields[12])) /
         static_cast<double>(sysconf(_SC_CLK_TCK));
}

using WsClient = websocketpp::client<websocketpp::config::asio_client>;

struct Sample {
  int64_t recv_ns, total_ns, bridge_ns;
  uint64_t seq;
};

struct ClientState {
  websocketpp::connection_hdl hdl;
  std::mutex mu;
  std::vector<Sample> samples;
  bool subscribed = false;
};

uint64_t le(const uint8_t* p, int n) {
  uint64_t v = 0;
  for (int i = n - 1; i >= 0; --i) v = v << 8 | p[i];
  return v;
}

struct Row {
  int clients;
  double rate_per_client, forwarded, p50_total, p99_total, p50_bridge, p99_bridge, max_total,
      cpu_ms_per_s;
};

Row runRow(int nclients, uint16_t port, pid_t bridge_pid, double duration_s) {
  WsClient ws;
  ws.clear_access_channels(websocketpp::log::alevel::all);
  ws.clear_error_channels(websocketpp::log::elevel::all);
  ws.init_asio();
  std::vector<std::unique_ptr<ClientState>> states;
  std::atomic<bool> measuring{false};
  for (int k = 0; k < nclients; ++k) {
    states.push_back(std::make_unique<ClientState>());
    ClientState* st = states.back().get();
    websocketpp::lib::error_code ec;
    auto con = ws.get_connection("ws://127.0.0.1:" + std::to_string(port), ec);
    if (ec) throw std::runtime_error("connect: " + ec.message());
    con->add_subprotocol(pronk::foxglove::kSubprotocol);
    con->set_message_handler([&ws, st, &measuring](websocketpp::connection_hdl h,
                                                   WsClient::message_ptr msg) {
      const std::string& p = msg->get_payload();
      if (msg->get_opcode() == websocketpp::frame::opcode::text) {
        auto j = nlohmann::json::parse(p);
        if (j["op"] != "advertise" || st->subscribed) return;
        for (const auto& ch : j["channels"]) {
          if (ch["topic"] != "/pronk/joint_states") continue;
          nlohmann::json sub = {{"op", "subscribe"},
                                {"subscriptions", {{{"id", 1}, {"channelId", ch["id"]}}}}};
          ws.send(h, sub.dump(), websocketpp::frame::opcode::text);
          st->subscribed = true;
        }
        return;
      }
      const int64_t now = pronk::services::nowNs();
      const auto* b = reinterpret_cast<const uint8_t*>(p.data());
      // 0x01 | u32 sub id | u64 bridge timestamp | CDR: 4-byte header, Time{i32 sec, u32 nsec},
      // u64 seq (aligned to 8 after the header: offset 8 in the payload body)
      if (p.size() < 13 + 4 + 16 || b[0] != pronk::foxglove::kOpMessageData || !measuring) return;
      const int64_t bridge_ts = static_cast<int64_t>(le(b + 5, 8));
      const uint8_t* cdr = b + 13 + 4;
      const int64_t stamp = static_cast<int64_t>(static_cast<int32_t>(le(cdr, 4))) * 1000000000LL +
                            static_cast<int64_t>(le(cdr + 4, 4));
      const uint64_t seq = le(cdr + 8, 8);
      std::lock_guard<std::mutex> lock(st->mu);
      st->samples.push_back({now, now - stamp, now - bridge_ts, seq});
    });
    st->hdl = con->get_handle();
    ws.connect(con);
  }
  std::thread io([&ws] { ws.run(); });
  std::this_thread::sleep_for(1500ms);  // handshake, subscribe, DDS reader created on demand
  measuring = true;
  const double cpu0 = cpuSeconds(bridge_pid);
  const auto t0 = std::chrono::steady_clock::now();
  std::this_thread::sleep_for(std::chrono::duration<double>(duration_s));
  measuring = false;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu1 = cpuSeconds(bridge_pid);
  for (auto& st : states) {
    websocketpp::lib::error_code ec;
    ws.close(st->hdl, websocketpp::close::status::normal, "done", ec);
  }
  std::this_thread::sleep_for(200ms);
  ws.stop();
  io.join();

  std::vector<int64_t> total, bridge;
  double rate_sum = 0, fwd_min = 1e9;
  for (auto& st : states) {
    std::lock_guard<std::mutex> lock(st->mu);
    for (const Sample& s : st->samples) {
      total.push_back(s.total_ns);
      bridge.push_back(s.bridge_ns);
    }
    rate_sum += st->samples.size() / wall;
    if (st->samples.size() >= 2) {
      const double span = static_cast<double>(st->samples.back().seq - st->samples.front().seq + 1);
      fwd_min = std::min(fwd_min, st->samples.size() / span);
    } else {
      fwd_min = 0;
    }
  }
  auto pct = [](std::vector<int64_t>& v, double q) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<std::size_t>(q * v.size()))] * 1e-3;  // us
  };
  Row r{};
  r.clients = nclients;
  r.rate_per_client = rate_sum / nclients;
  r.forwarded = fwd_min;
  r.p50_total = pct(total, 0.5);
  r.p99_total = pct(total, 0.99);
  r.max_total = total.empty() ? 0 : total.back() * 1e-3;
  r.p50_bridge = pct(bridge, 0.5);
  r.p99_bridge = pct(bridge, 0.99);
  r.cpu_ms_per_s = 1e3 * (cpu1 - cpu0) / wall;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  namespace cli = pronk::cli;
  CLI::App app{
      "Foxglove bridge throughput and latency: a publisher process, the bridge and "
      "WebSocket clients.",
      "bench_foxglove"};
  double duration = 10, rate = 500;
  app.add_option("--duration", duration, "per row [s]")
      ->check(cli::positiveUpTo(3600))
      ->capture_default_str();
  app.add_option("--rate", rate, "published messages per second")
      ->check(cli::positiveUpTo(100000))
      ->capture_default_str();
  if (auto rc = cli::parse(app, argc, argv)) return *rc;
  const int domain = 100 + static_cast<int>(getpid() % 100);  // private: other benches coexist
  int fds[2];
  if (pipe(fds) != 0) return 3;
  const pid_t pub = fork();
  if (pub == 0) runPublisher(domain, rate);
  const pid_t br = fork();
  if (br == 0) {
    close(fds[0]);
    runBridge(domain, fds[1]);
  }
  close(fds[1]);
  uint16_t port = 0;
  if (read(fds[0], &port, sizeof port) != sizeof port) {
    std::fprintf(stderr, "bench_foxglove: bridge did not start\n");
    kill(pub, SIGTERM);
    return 3;
  }
  std::this_thread::sleep_for(1s);  // DDS discovery: the channel exists before clients connect
  std::printf(
      "bench_foxglove: JointState at %.0f Hz -> pronk foxglove -> N WebSocket clients, "
      "%.0f s per row, loopback (machine shared: figures are indicative)\n",
      rate, duration);
  std::printf("%7s %12s %10s %11s %11s %11s %12s %12s %13s\n", "clients", "msg/s/client",
              "forwarded", "p50 tot us", "p99 tot us", "max tot us", "p50 brg us", "p99 brg us",
              "bridge cpu %");
  int rc = 0;
  for (int n : {1, 4}) {
    try {
      const Row r = runRow(n, port, br, duration);
      std::printf("%7d %12.1f %9.1f%% %11.0f %11.0f %11.0f %12.0f %12.0f %13.1f\n", r.clients,
                  r.rate_per_client, 100 * r.forwarded, r.p50_total, r.p99_total, r.max_total,
                  r.p50_bridge, r.p99_bridge, r.cpu_ms_per_s / 10.0);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench_foxglove: %s\n", e.what());
      rc = 1;
    }
  }
  kill(br, SIGTERM);
  kill(pub, SIGTERM);
  waitpid(br, nullptr, 0);
  waitpid(pub, nullptr, 0);
  return rc;
}
