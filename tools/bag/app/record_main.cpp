// pronk-record: records DDS/ROS 2 topics into a rosbag2 bag (sqlite3, schema 3,
// metadata v5) that `ros2 bag` Humble and Jazzy read. Topics are found through
// graph discovery; each is subscribed with its publisher's reliability and
// durability (transient local publishers are recorded from their history).
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <deque>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <thread>

#include "pronk/bag/raw_dds.hpp"
#include "pronk/bag/writer.hpp"

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }

int usage(std::ostream& os, int code) {
  os << "usage: pronk record [-o DIR] [--duration S] [TOPIC...]\n"
        "  records every ROS 2 topic found by discovery, or only the TOPICs listed\n"
        "  -o DIR          output bag directory (default rosbag2_YYYY_MM_DD-HH_MM_SS)\n"
        "  --duration S    stop after S seconds (default: until SIGINT/SIGTERM)\n"
        "  environment: ROS_DOMAIN_ID, FASTRTPS_DEFAULT_PROFILES_FILE\n";
  return code;
}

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
  std::map<std::string, pronk::bag::QosProfile> writers;  // by remote guid
  pronk::bag::QosProfile subscribed;
  std::unique_ptr<pronk::bag::RawReader> reader;
};

// rosbag2's adaptive QoS: reliable only if every publisher is reliable,
// transient local only if every publisher is transient local.
pronk::bag::QosProfile adapt(const std::map<std::string, pronk::bag::QosProfile>& writers) {
  pronk::bag::QosProfile q;
  q.history = pronk::bag::QosProfile::kKeepLast;
  q.depth = 1000;
  q.reliability = pronk::bag::QosProfile::kReliable;
  q.durability = pronk::bag::QosProfile::kTransientLocal;
  for (const auto& [g, w] : writers) {
    if (w.reliability == pronk::bag::QosProfile::kBestEffort) q.reliability = w.reliability;
    if (w.durability != pronk::bag::QosProfile::kTransientLocal)
      q.durability = pronk::bag::QosProfile::kVolatile;
  }
  return q;
}

}  // namespace

int main(int argc, char** argv) {
  std::string out;
  double duration_s = 0;
  std::set<std::string> wanted;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") return usage(std::cout, 0);
    if (a == "-o" || a == "--output") {
      if (++i >= argc) return usage(std::cerr, 2);
      out = argv[i];
    } else if (a == "--duration") {
      if (++i >= argc) return usage(std::cerr, 2);
      char* end = nullptr;
      duration_s = std::strtod(argv[i], &end);
      if (*end || !(duration_s > 0)) {
        std::cerr << "pronk record: --duration must be a positive number of seconds\n";
        return 2;
      }
    } else if (!a.empty() && a[0] == '-') {
      std::cerr << "pronk record: unknown option '" << a << "'\n";
      return usage(std::cerr, 2);
    } else {
      wanted.insert(a[0] == '/' ? a : "/" + a);
    }
  }
  if (out.empty()) out = defaultName();

  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);

  try {
    pronk::bag::Writer bag(out);
    std::mutex mutex;
    std::deque<pronk::bag::DiscoveredWriter> pending;
    pronk::bag::RawParticipant participant("/pronk_record",
                                           [&](const pronk::bag::DiscoveredWriter& w) {
                                             std::lock_guard<std::mutex> lock(mutex);
                                             pending.push_back(w);
                                           });
    std::map<std::string, TopicState> topics;  // by DDS topic name
    std::cerr << "pronk record: writing " << bag.databasePath()
              << (wanted.empty() ? " (all topics)" : "") << "\n";

    const auto t_start = std::chrono::steady_clock::now();
    while (!g_stop) {
      std::deque<pronk::bag::DiscoveredWriter> batch;
      {
        std::lock_guard<std::mutex> lock(mutex);
        batch.swap(pending);
      }
      std::set<std::string> changed;
      for (const auto& w : batch) {
        const std::string ros_name = pronk::bag::ddsTopicToRos(w.dds_topic);
        if (ros_name.empty() || (!wanted.empty() && !wanted.count(ros_name))) continue;
        TopicState& t = topics[w.dds_topic];
        if (t.ros_name.empty()) {
          t.ros_name = ros_name;
          t.dds_type = w.dds_type;
          t.ros_type = pronk::bag::ddsTypeToRos(w.dds_type);
        } else if (t.dds_type != w.dds_type) {
          std::cerr << "pronk record: ignoring a publisher of " << ros_name << " with type "
                    << w.dds_type << " (recording " << t.dds_type << ")\n";
          continue;
        }
        if (w.alive)
          t.writers[w.guid] = w.qos;
        else
          t.writers.erase(w.guid);
        changed.insert(w.dds_topic);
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
          for (const auto& [g, p] : t.writers) info.offered_qos.push_back(p);
          bag.addTopic(info);
        }
        t.reader.reset();
        t.subscribed = q;
        const std::string ros_name = t.ros_name;
        t.reader = participant.createReader(
            name, t.dds_type, q, [&bag, ros_name](const uint8_t* d, size_t n) {
              try {
                bag.write(ros_name, pronk::bag::Writer::nowNs(), d, n);
              } catch (const std::exception& e) {
                std::cerr << "pronk record: dropped a message on " << ros_name << ": " << e.what()
                          << "\n";
              }
            });
        std::cerr << "pronk record: subscribed " << t.ros_name << " [" << t.ros_type << "] "
                  << (q.reliability == pronk::bag::QosProfile::kReliable ? "reliable"
                                                                         : "best_effort")
                  << ", "
                  << (q.durability == pronk::bag::QosProfile::kTransientLocal ? "transient_local"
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
