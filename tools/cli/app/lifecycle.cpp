// pronk-lifecycle nodes | get NODE | set NODE TRANSITION  -- like `ros2 lifecycle`, through the
// lifecycle_msgs services every managed pronk node offers (<node>/get_state, <node>/change_state).
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>
#include <vector>

#include "pronk/common/cli.hpp"
#include "pronk/msgs/all.hpp"
#include "pronk/services/runtime.hpp"

namespace {

using namespace std::chrono_literals;
namespace services = pronk::services;

std::set<std::string> managedNodes(services::Node& node) {
  std::set<std::string> out;
  const std::string suffix = "/change_state";
  for (const auto& t : node.context().graph().topics()) {
    if (services::ddsTopicKind(t.dds_topic) != 'q' || t.writers + t.readers == 0) continue;
    const std::string& n = t.ros_name;
    if (n.size() > suffix.size() && n.compare(n.size() - suffix.size(), suffix.size(), suffix) == 0)
      out.insert(n.substr(0, n.size() - suffix.size()));
  }
  return out;
}

/// Resolves NODE against the managed nodes on the graph, waiting up to `timeout`.
std::string findNode(services::Node& node, const std::string& wanted,
                     std::chrono::nanoseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  const bool absolute = !wanted.empty() && wanted[0] == '/';
  for (;;) {
    std::vector<std::string> hits;
    for (const auto& n : managedNodes(node)) {
      if (absolute ? n == wanted
                   : (n == "/" + wanted || (n.size() > wanted.size() + 1 &&
                                            n.compare(n.size() - wanted.size() - 1,
                                                      std::string::npos, "/" + wanted) == 0)))
        hits.push_back(n);
    }
    if (hits.size() == 1) return hits[0];
    if (hits.size() > 1) {
      std::string list;
      for (const auto& h : hits) list += " " + h;
      throw std::invalid_argument("node '" + wanted + "' is ambiguous:" + list);
    }
    if (std::chrono::steady_clock::now() >= deadline || services::shutdownRequested()) break;
    std::this_thread::sleep_for(50ms);
  }
  throw std::invalid_argument("managed node '" + wanted +
                              "' not found (no <node>/change_state service; see `pronk lifecycle "
                              "nodes`)");
}

std::optional<lifecycle_msgs::msg::State> getState(services::Node& node, const std::string& fq,
                                                   std::chrono::nanoseconds timeout) {
  services::Client<pronk::srv::GetState> c(node, fq + "/get_state");
  auto r = c.call(lifecycle_msgs::srv::GetState_Request{}, timeout, services::shutdownRequested);
  if (!r) return std::nullopt;
  return r->current_state();
}

}  // namespace

int main(int argc, char** argv) {
  namespace cli = pronk::cli;
  CLI::App app{
      "Managed nodes through the lifecycle_msgs services every managed pronk node offers "
      "(<node>/get_state, <node>/change_state), like `ros2 lifecycle`. NODE is a fully "
      "qualified name (/pronk/hw_bridge) or a unique last part (hw_bridge).",
      "pronk lifecycle"};
  app.require_subcommand(1);
  std::string target, transition;
  double wait_s = 1.5, timeout_s = 10.0;
  const char* kTimeout = "bounds discovery and the reply [s]";
  auto* nodes = app.add_subcommand("nodes", "managed nodes seen within --wait seconds");
  nodes->add_option("--wait", wait_s, "discovery window [s]")
      ->check(cli::positive())
      ->capture_default_str();
  auto* get = app.add_subcommand("get", "prints the node's state, e.g. `inactive [2]`");
  get->add_option("NODE", target, "managed node")->required();
  get->add_option("--timeout", timeout_s, kTimeout)->check(cli::positive())->capture_default_str();
  auto* set = app.add_subcommand(
      "set",
      "requests a transition; exit 0 when the node reports success, 1 when it refuses or "
      "does not answer");
  set->add_option("NODE", target, "managed node")->required();
  set->add_option("TRANSITION", transition,
                  "configure, cleanup, activate, deactivate, shutdown or an id 1..7")
      ->required();
  set->add_option("--timeout", timeout_s, kTimeout)->check(cli::positive())->capture_default_str();
  if (auto rc = cli::parse(app, argc, argv)) return *rc;
  const std::string cmd = app.get_subcommands().front()->get_name();
  if (cmd == "set") {  // transition check before any DDS work (shutdown is resolved later)
    char* end = nullptr;
    const long id = std::strtol(transition.c_str(), &end, 10);
    try {
      if (*end == '\0') {
        if (id < 1 || id > 7)
          throw std::invalid_argument("transition id " + transition + " out of range 1..7");
      } else {
        services::parseTransition(transition,
                                  services::LifecycleState::kActive);  // throws on unknown label
      }
    } catch (const std::invalid_argument& e) {
      return cli::report(app, e.what());
    }
  }
  services::installSignalHandlers();
  const auto timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(timeout_s));
  try {
    services::Node node("pronk_lifecycle_" + std::to_string(getpid()));
    if (cmd == "nodes") {
      services::waitForShutdown(std::chrono::duration_cast<std::chrono::nanoseconds>(
          std::chrono::duration<double>(wait_s)));
      for (const auto& n : managedNodes(node)) std::printf("%s\n", n.c_str());
      std::fflush(stdout);
      return 0;
    }
    const std::string fq = findNode(node, target, timeout);
    const auto state = getState(node, fq, timeout);
    if (!state) {
      std::fprintf(stderr, "pronk lifecycle: error: %s/get_state: no reply within %g s\n",
                   fq.c_str(), timeout_s);
      return 1;
    }
    if (cmd == "get") {
      std::printf("%s [%u]\n", state->label().c_str(), static_cast<unsigned>(state->id()));
      std::fflush(stdout);
      return 0;
    }
    uint8_t id = 0;
    char* end = nullptr;
    const long num = std::strtol(transition.c_str(), &end, 10);
    if (*end == '\0' && !transition.empty()) {
      id = static_cast<uint8_t>(num);
    } else {
      id = static_cast<uint8_t>(services::parseTransition(
          transition, static_cast<services::LifecycleState>(state->id())));
    }
    services::Client<pronk::srv::ChangeState> c(node, fq + "/change_state");
    lifecycle_msgs::srv::ChangeState_Request req;
    req.transition().id(id);
    req.transition().label(transition);
    const auto r = c.call(req, timeout, services::shutdownRequested);
    if (!r) {
      std::fprintf(stderr, "pronk lifecycle: error: %s/change_state: no reply within %g s\n",
                   fq.c_str(), timeout_s);
      return 1;
    }
    if (!r->success()) {
      std::fprintf(stderr, "Transitioning failed: %s refused '%s' in state %s\n", fq.c_str(),
                   transition.c_str(), state->label().c_str());
      return 1;
    }
    const auto after = getState(node, fq, timeout);
    std::printf("Transitioning successful: %s %s -> %s\n", fq.c_str(), state->label().c_str(),
                after ? after->label().c_str() : "?");
    std::fflush(stdout);
    return 0;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "pronk lifecycle: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pronk lifecycle: error: %s\n", e.what());
    return 1;
  }
}
