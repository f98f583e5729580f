// pronk-record: records DDS/ROS 2 topics into a rosbag2 bag (sqlite3, schema 3,
// metadata v5) that `ros2 bag` Humble and Jazzy read. Topics are found through
// graph discovery (pronk::services's graph); each is subscribed, with the runtime's
// generic (serialized) subscription, with its publishers' reliability and durability
// (transient local publishers are recorded from their history).
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "pronk/bag/runtime_bridge.hpp"
#include "pronk/bag/writer.hpp"
#include "pronk/common/cli.hpp"
#include "pronk/services/generic.hpp"
#include "pronk/services/graph.hpp"
#include "pronk/services/node.hpp"
#include "pronk/services/params.hpp"
#include "pronk/services/ros_args.hpp"

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }

std::string defaultName() {
  std::time_t t = std::time(nullptr);
  std::tm tm{};
  localtime_r(&t, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, "rosbag2_%Y_%m_%d-%H_%M_%S", &tm);
  return buf;
}

struct TopicState {
  std::string ros_name;
  std::string ros_type;
  std::string dds_type;
  std::map<std::string, pronk::services::Qos> writers;  // by remote guid
  pronk::services::Qos subscribed;
  std::unique_ptr<pronk::services::GenericSubscription> reader;
};

// rosbag2's adaptive QoS: reliable only if every publisher is reliable,
// transient local only if every publisher is transient local.
pronk::services::Qos adapt(const std::map<std::string, pronk::services::Qos>& writers) {
  pronk::services::Qos q = pronk::services::Qos().keepLast(1000).reliable().transientLocal();
  for (const auto& [g, w] : writers) {
    if (w.reliability == pronk::services::Reliability::kBestEffort) q.bestEffort();
    if (w.durability != pronk::services::Durability::kTransientLocal)
      q.durability = pronk::services::Durability::kVolatile;
  }
  return q;
}

}  // namespace

int main(int argc, char** argv) {
  if (!pronk::services::initCommandLine(argc, argv, "pronk-record")) return 2;  // --ros-args
  // No ROS parameters: a parameters file or -p for this node is refused, not ignored.
  if (!pronk::services::acceptsNoParameters("pronk record", "pronk_record")) return 2;
  namespace cli = pronk::cli;
  CLI::App app{
      "Records every ROS 2 topic found by discovery, or only the TOPICs listed. "
      "Environment: ROS_DOMAIN_ID, PRONK_LOCALHOST_ONLY, FASTRTPS_DEFAULT_PROFILES_FILE.",
      "pronk record"};
  std::string out;
  double duration_s = 0;
  std::vector<std::string> topic_args;
  app.add_option("-o,--output", out, "output bag directory (default rosbag2_YYYY_MM_DD-HH_MM_SS)");
  app.add_option("--duration", duration_s, "stop after S seconds (default: until SIGINT/SIGTERM)")
      ->check(cli::positive());
  app.add_option("TOPIC", topic_args, "topics to record (default: all)");
  if (auto rc = cli::parse(app, argc, argv)) return *rc;
  std::set<std::string> wanted;
  for (const auto& a : topic_args) wanted.insert(a[0] == '/' ? a : "/" + a);
  if (out.empty()) out = defaultName();

  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);

  try {
    pronk::services::Node node("pronk_record");  // first: a bad ROS_DOMAIN_ID leaves no empty bag
    pronk::bag::Writer bag(out);
    pronk::services::GraphCache& graph = node.context().graph();
    std::map<std::string, TopicState> topics;  // by DDS topic name
    std::set<std::string> ignored;             // writer guids of a topic with another type
    std::cerr << "pronk record: writing " << bag.databasePath()
              << (wanted.empty() ? " (all topics)" : "") << "\n";

    const auto t_start = std::chrono::steady_clock::now();
    uint64_t graph_seen = 0;
    while (!g_stop) {
      const uint64_t graph_now = graph.version();
      std::set<std::string> changed;
      if (graph_now != graph_seen) {
        graph_seen = graph_now;
        // Current writers of every wanted ROS topic (a topic keeps its first type).
        std::map<std::string, std::map<std::string, pronk::services::Qos>> current;
        for (const pronk::services::EndpointInfo& e : graph.endpoints()) {
          if (!e.is_writer) continue;
          const std::string ros_name = pronk::bag::ddsTopicToRos(e.dds_topic);
          if (ros_name.empty() || (!wanted.empty() && !wanted.count(ros_name))) continue;
          TopicState& t = topics[e.dds_topic];
          if (t.ros_name.empty()) {
            t.ros_name = ros_name;
            t.dds_type = e.dds_type;
            t.ros_type = e.ros_type;
          } else if (t.dds_type != e.dds_type) {
            if (ignored.insert(e.guid).second) {
              std::cerr << "pronk record: ignoring a publisher of " << ros_name << " with type "
                        << e.dds_type << " (recording " << t.dds_type << ")\n";
            }
            continue;
          }
          current[e.dds_topic][e.guid] = e.qos;
        }
        for (auto& [name, t] : topics) {
          auto& now = current[name];
          if (now != t.writers) {
            t.writers = now;
            changed.insert(name);
          }
        }
      }
      for (const auto& name : changed) {
        TopicState& t = topics[name];
        if (t.writers.empty()) continue;  // keep the reader of a topic whose publishers left
        const auto q = adapt(t.writers);
        if (t.reader && q.reliability == t.subscribed.reliability &&
            q.durability == t.subscribed.durability) {
          continue;
        }
        if (!bag.hasTopic(t.ros_name)) {
          pronk::bag::TopicInfo info;
          info.name = t.ros_name;
          info.type = t.ros_type;
          for (const auto& [g, p] : t.writers)
            info.offered_qos.push_back(pronk::bag::offeredProfile(p));
          bag.addTopic(info);
        }
        t.reader.reset();
        t.subscribed = q;
        const std::string ros_name = t.ros_name;
        t.reader = std::make_unique<pronk::services::GenericSubscription>(
            node, name, t.dds_type, q,
            [&bag, ros_name](const pronk::services::SerializedMessage& m) {
              try {
                bag.write(ros_name, pronk::bag::Writer::nowNs(), m.data.data(), m.data.size());
              } catch (const std::exception& e) {
                std::cerr << "pronk record: dropped a message on " << ros_name << ": " << e.what()
                          << "\n";
              }
            },
            /*raw_dds_topic=*/true);
        std::cerr << "pronk record: subscribed " << t.ros_name << " [" << t.ros_type << "] "
                  << (q.reliability == pronk::services::Reliability::kReliable ? "reliable"
                                                                               : "best_effort")
                  << ", "
                  << (q.durability == pronk::services::Durability::kTransientLocal
                          ? "transient_local"
                          : "volatile")
                  << "\n";
      }
      bag.poll();
      if (duration_s > 0 &&
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count() >=
              duration_s) {
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    for (auto& [n, t] : topics) t.reader.reset();  // no callback may run past here
    bag.close();
    std::cerr << "pronk record: closed " << out << " with " << bag.messageCount() << " messages\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "pronk record: " << e.what() << "\n";
    return 2;
  }
}
