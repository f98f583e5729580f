// pronk-node list | info NODE  -- like `ros2 node list/info`: the ROS nodes of the graph from
// every participant's ros_discovery_info (rmw_dds_common/msg/ParticipantEntitiesInfo, published
// by each pronk process as rmw_fastrtps does; docs/runtime.md "Node graph"), joined with the DDS
// endpoints for `info`.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "cli_args.hpp"
#include "pronk/runtime/discovery_info.hpp"
#include "pronk/runtime/runtime.hpp"

namespace {

namespace rt = pronk::rt;

void usage(FILE* f) {
  std::fprintf(f,
               "usage: pronk node list [--wait S] [-a]\n"
               "       pronk node info NODE [--wait S]\n"
               "  list: fully qualified names of the nodes seen within --wait seconds (default\n"
               "        2), sorted; this tool's own node and other pronk CLI nodes are hidden\n"
               "        unless -a\n"
               "  info: the node's publishers, subscribers, service servers and clients\n"
               "        (topic [type]); an unknown node -> exit 2\n");
}

using pronk::cli::parsePositive;

std::string fqName(const rt::NodeEntities& n) {
  return (n.node_namespace == "/" || n.node_namespace.empty() ? "" : n.node_namespace) + "/" +
         n.node_name;
}

// Names of pronk's command-line tools (pronk_topic_<pid>, ...): hidden like ros2's _ros2cli.
bool isCliNode(const std::string& name) {
  for (const char* p :
       {"pronk_topic_", "pronk_node_", "pronk_service_", "pronk_lifecycle_", "pronk_estop_"}) {
    if (name.rfind(p, 0) == 0) return true;
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h")) {
    usage(stdout);
    return 0;
  }
  rt::installSignalHandlers();
  std::string cmd, target;
  double wait_s = 2.0;
  bool all = false;
  try {
    if (argc < 2) throw std::invalid_argument("missing command (list, info)");
    cmd = argv[1];
    int i = 2;
    if (cmd == "info") {
      if (argc < 3 || argv[2][0] == '-') throw std::invalid_argument("info: missing NODE");
      target = argv[2];
      i = 3;
    } else if (cmd != "list") {
      throw std::invalid_argument("unknown command '" + cmd + "' (list, info)");
    }
    for (; i < argc; ++i) {
      const std::string o = argv[i];
      if (o == "--wait" && i + 1 < argc)
        wait_s = parsePositive(o, argv[++i]);
      else if ((o == "-a" || o == "--all") && cmd == "list")
        all = true;
      else
        throw std::invalid_argument("unknown option '" + o + "' for " + cmd);
    }
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "pronk node: error: %s\n", e.what());
    usage(stderr);
    return 2;
  }
  try {
    rt::Node node("pronk_node_" + std::to_string(getpid()));
    std::mutex m;
    std::map<std::vector<uint8_t>, rt::ParticipantEntities> participants;  // by participant gid
    long undecodable = 0;
    rt::Qos qos = rt::Qos::Latched();  // rmw: reliable, transient local
    rt::GenericSubscription sub(
        node, rt::kDiscoveryInfoTopic, rt::kDiscoveryInfoType, qos,
        [&](const rt::SerializedMessage& msg) {
          auto p = rt::decodeParticipantEntitiesAnyGid(msg.data);
          std::lock_guard<std::mutex> lock(m);
          if (!p) {
            ++undecodable;
            return;
          }
          participants[p->gid] = *p;  // each sample is the participant's whole current state
        },
        /*raw_dds_topic=*/true);
    rt::waitForShutdown(std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::chrono::duration<double>(wait_s)));
    std::lock_guard<std::mutex> lock(m);
    if (undecodable > 0)
      std::fprintf(stderr, "pronk node: %ld ros_discovery_info sample(s) not decodable\n",
                   undecodable);
    if (cmd == "list") {
      std::set<std::string> names;
      for (const auto& [gid, p] : participants) {
        for (const auto& n : p.nodes) {
          if (n.node_name == node.name()) continue;
          if (!all && isCliNode(n.node_name)) continue;
          names.insert(fqName(n));
        }
      }
      for (const auto& n : names) std::printf("%s\n", n.c_str());
      std::fflush(stdout);
      return 0;
    }
    // info
    const rt::NodeEntities* found = nullptr;
    for (const auto& [gid, p] : participants)
      for (const auto& n : p.nodes)
        if (fqName(n) == target || (target[0] != '/' && n.node_name == target)) found = &n;
    if (found == nullptr) {
      std::fprintf(stderr, "pronk node: error: node '%s' not found (see `pronk node list`)\n",
                   target.c_str());
      return 2;
    }
    std::map<std::string, const rt::EndpointInfo*> by_guid;
    const auto endpoints = node.context().graph().endpoints();
    for (const auto& e : endpoints) by_guid[e.guid] = &e;
    std::map<char, std::set<std::string>> pubs, subs;  // kind -> "name [type]"
    auto collect = [&](const std::vector<std::vector<uint8_t>>& gids, bool writer) {
      for (const auto& g : gids) {
        auto it = by_guid.find(rt::gidToGuidString(g));
        if (it == by_guid.end()) continue;
        const rt::EndpointInfo& e = *it->second;
        const char kind = rt::ddsTopicKind(e.dds_topic);
        if (kind == 0) continue;
        std::string type = e.ros_type;
        for (const char* suffix : {"_Request", "_Response"}) {
          const auto p = type.rfind(suffix);
          if (p != std::string::npos && p + std::string(suffix).size() == type.size())
            type = type.substr(0, p);
        }
        (writer ? pubs : subs)[kind].insert(e.ros_name + " [" + type + "]");
      }
    };
    collect(found->writer_gids, true);
    collect(found->reader_gids, false);
    std::printf("%s\n", fqName(*found).c_str());
    auto section = [](const char* title, const std::set<std::string>& items) {
      std::printf("  %s:\n", title);
      for (const auto& s : items) std::printf("    %s\n", s.c_str());
    };
    section("Subscribers", subs['t']);
    section("Publishers", pubs['t']);
    section("Service Servers", subs['q']);  // a server reads requests
    section("Service Clients", pubs['q']);  // a client writes requests
    std::fflush(stdout);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pronk node: error: %s\n", e.what());
    return 1;
  }
}
