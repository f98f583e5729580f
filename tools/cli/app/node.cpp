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

#include "pronk/common/cli.hpp"
#include "pronk/services/discovery_info.hpp"
#include "pronk/services/runtime.hpp"

namespace {

namespace services = pronk::services;

std::string fqName(const services::NodeEntities& n) {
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
  namespace cli = pronk::cli;
  CLI::App app{
      "ROS nodes of the graph from every participant's ros_discovery_info, like `ros2 "
      "node`.",
      "pronk node"};
  app.require_subcommand(1);
  std::string target;
  double wait_s = 2.0;
  bool all = false;
  auto* list = app.add_subcommand(
      "list",
      "fully qualified names of the nodes seen within --wait seconds, sorted; this tool's own "
      "node and other pronk CLI nodes are hidden unless -a");
  list->add_flag("-a,--all", all, "also the pronk CLI nodes");
  auto* info = app.add_subcommand(
      "info",
      "the node's publishers, subscribers, service servers and clients (topic [type]); an "
      "unknown node -> exit 2");
  info->add_option("NODE", target, "fully qualified node name")->required();
  for (auto* sub : {list, info})
    sub->add_option("--wait", wait_s, "discovery window [s]")
        ->check(cli::positive())
        ->capture_default_str();
  if (auto rc = cli::parse(app, argc, argv)) return *rc;
  const std::string cmd = app.get_subcommands().front()->get_name();
  services::installSignalHandlers();
  try {
    services::Node node("pronk_node_" + std::to_string(getpid()));
    std::mutex m;
    std::map<std::vector<uint8_t>, services::ParticipantEntities>
        participants;  // by participant gid
    long undecodable = 0;
    services::Qos qos = services::Qos::Latched();  // rmw: reliable, transient local
    services::GenericSubscription sub(
        node, services::kDiscoveryInfoTopic, services::kDiscoveryInfoType, qos,
        [&](const services::SerializedMessage& msg) {
          auto p = services::decodeParticipantEntitiesAnyGid(msg.data);
          std::lock_guard<std::mutex> lock(m);
          if (!p) {
            ++undecodable;
            return;
          }
          participants[p->gid] = *p;  // each sample is the participant's whole current state
        },
        /*raw_dds_topic=*/true);
    services::waitForShutdown(std::chrono::duration_cast<std::chrono::nanoseconds>(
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
    const services::NodeEntities* found = nullptr;
    for (const auto& [gid, p] : participants)
      for (const auto& n : p.nodes)
        if (fqName(n) == target || (target[0] != '/' && n.node_name == target)) found = &n;
    if (found == nullptr) {
      std::fprintf(stderr, "pronk node: error: node '%s' not found (see `pronk node list`)\n",
                   target.c_str());
      return 2;
    }
    std::map<std::string, const services::EndpointInfo*> by_guid;
    const auto endpoints = node.context().graph().endpoints();
    for (const auto& e : endpoints) by_guid[e.guid] = &e;
    std::map<char, std::set<std::string>> pubs, subs;  // kind -> "name [type]"
    auto collect = [&](const std::vector<std::vector<uint8_t>>& gids, bool writer) {
      for (const auto& g : gids) {
        auto it = by_guid.find(services::gidToGuidString(g));
        if (it == by_guid.end()) continue;
        const services::EndpointInfo& e = *it->second;
        const char kind = services::ddsTopicKind(e.dds_topic);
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
