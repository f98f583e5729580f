// pronk-replay: republishes a rosbag2 bag with its recorded timing and QoS
// (transient local topics as latched writers) so that dashboards and the learner
// consume a recording as if it were live. DDS through pronk::services's generic
// (serialized) publisher.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "pronk/bag/reader.hpp"
#include "pronk/bag/runtime_bridge.hpp"
#include "pronk/common/cli.hpp"
#include "pronk/services/generic.hpp"
#include "pronk/services/node.hpp"
#include "pronk/services/params.hpp"
#include "pronk/services/ros_args.hpp"

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }

// Sleeps until `t` or a stop request.
void sleepUntil(std::chrono::steady_clock::time_point t) {
  while (!g_stop) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= t) return;
    std::this_thread::sleep_for(
        std::min<std::chrono::steady_clock::duration>(t - now, std::chrono::milliseconds(50)));
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (!pronk::services::initCommandLine(argc, argv, "pronk-replay")) return 2;  // --ros-args
  // No ROS parameters: a parameters file or -p for this node is refused, not ignored.
  if (!pronk::services::acceptsNoParameters("pronk replay", "pronk_replay")) return 2;
  namespace cli = pronk::cli;
  CLI::App app{"Publishes the messages of a bag at their recorded pace.", "pronk replay"};
  std::string path;
  double rate = 1.0, delay_s = 0.5;
  bool loop = false;
  bool wait_subscribers = false;
  std::vector<std::string> topic_args;
  app.add_option("BAG", path, "bag directory or .db3 file")->required();
  app.add_option("-r,--rate", rate, "playback speed factor")
      ->check(cli::positiveUpTo(1e9))
      ->capture_default_str();
  app.add_flag("-l,--loop", loop, "start again at the end");
  app.add_option("--delay", delay_s, "wait after creating the publishers (discovery) [s]")
      ->check(cli::inRange(0, 1e9))
      ->capture_default_str();
  app.add_flag("--wait-for-subscribers", wait_subscribers,
               "first wait (max 10 s) until every topic has a subscriber");
  app.add_option("--topics", topic_args, "only these topics");
  if (auto rc = cli::parse(app, argc, argv)) return *rc;
  std::set<std::string> topics;
  for (const auto& t : topic_args) topics.insert(t[0] == '/' ? t : "/" + t);
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);

  std::unique_ptr<pronk::bag::Reader> reader;
  try {
    reader = std::make_unique<pronk::bag::Reader>(path);
    reader->setTopicFilter(topics);
  } catch (const std::exception& e) {
    std::cerr << "pronk replay: " << e.what() << "\n";
    return 2;
  }
  try {
    pronk::services::Node node("pronk_replay");
    std::map<std::string, std::unique_ptr<pronk::services::GenericPublisher>> writers;
    for (const auto& t : reader->topics()) {
      if (!topics.empty() && !topics.count(t.name)) continue;
      if (t.serialization_format != "cdr") {
        std::cerr << "pronk replay: skipping " << t.name << " (serialization "
                  << t.serialization_format << ")\n";
        continue;
      }
      pronk::bag::QosProfile q;
      if (!t.offered_qos.empty()) {
        q = t.offered_qos.front();
        // Reliable/transient local only if every recorded publisher offered it.
        for (const auto& o : t.offered_qos) {
          if (o.reliability == pronk::bag::QosProfile::kBestEffort) q.reliability = o.reliability;
          if (o.durability != pronk::bag::QosProfile::kTransientLocal)
            q.durability = pronk::bag::QosProfile::kVolatile;
        }
      }
      // Latched topics: keep the last sample for late subscribers; others a deep history so a
      // reliable subscriber that falls behind does not lose samples.
      const bool latched = q.durability == pronk::bag::QosProfile::kTransientLocal;
      const int32_t depth = q.history == pronk::bag::QosProfile::kKeepLast && q.depth > 0
                                ? std::max<int32_t>(q.depth, latched ? 1 : 1000)
                                : (latched ? 1 : 1000);
      writers[t.name] = std::make_unique<pronk::services::GenericPublisher>(
          node, pronk::bag::rosTopicToDds(t.name), pronk::bag::rosTypeToDds(t.type),
          pronk::bag::toRuntimeQos(q, depth), /*raw_dds_topic=*/true);
    }
    if (wait_subscribers) {
      const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
      auto all_matched = [&] {
        for (const auto& [n, w] : writers)
          if (w->matchedSubscriptions() < 1) return false;
        return true;
      };
      while (!g_stop && !all_matched() && std::chrono::steady_clock::now() < end) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
      if (!all_matched())
        std::cerr << "pronk replay: not every topic has a subscriber; starting anyway\n";
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(delay_s));
    uint64_t published = 0;
    do {
      reader->rewind();
      int64_t t0_bag = 0, t_last_bag = 0;
      auto t0_wall = std::chrono::steady_clock::now();
      bool first = true;
      uint64_t in_pass = 0;
      while (!g_stop) {
        auto m = reader->next();
        if (!m) break;
        if (first) {
          t0_bag = m->timestamp_ns;
          t0_wall = std::chrono::steady_clock::now();
          first = false;
        }
        t_last_bag = m->timestamp_ns;
        ++in_pass;
        const double dt_s = 1e-9 * static_cast<double>(m->timestamp_ns - t0_bag) / rate;
        sleepUntil(t0_wall + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                 std::chrono::duration<double>(dt_s)));
        if (g_stop) break;
        auto it = writers.find(m->topic);
        if (it == writers.end()) continue;
        if (!it->second->publish(m->data)) {
          std::cerr << "pronk replay: write failed on " << m->topic << "\n";
        }
        ++published;
      }
      if (loop && in_pass > 0) {
        // Keep the recorded rhythm across the wrap: one mean message interval (1 s for a
        // single-message bag) before the first message of the next pass.
        const double span_s = 1e-9 * static_cast<double>(t_last_bag - t0_bag);
        const double gap_s = (in_pass > 1 ? span_s / static_cast<double>(in_pass - 1) : 1.0) / rate;
        sleepUntil(std::chrono::steady_clock::now() +
                   std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                       std::chrono::duration<double>(gap_s)));
      } else if (loop) {
        break;  // nothing to play (empty bag or no message on the selected topics)
      }
    } while (loop && !g_stop);
    for (auto& [n, w] : writers) w->waitForAcknowledgments(std::chrono::seconds(2));
    std::cerr << "pronk replay: published " << published << " messages\n";
    return 0;
  } catch (const std::invalid_argument& e) {  // e.g. a bad ROS_DOMAIN_ID
    std::cerr << "pronk replay: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "pronk replay: " << e.what() << "\n";
    return 1;
  }
}
