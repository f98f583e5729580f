#include "pronk/services/ros_args.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <stdexcept>

#include "pronk/services/names.hpp"

namespace pronk::services {
namespace {

std::string bad(const std::string& arg, const std::string& why) {
  return "--ros-args: '" + arg + "': " + why;
}

// "[node:]from:=to" -> rule; the node prefix is a plain node name (rcl: "nodename:").
RemapRule parseRule(const std::string& arg) {
  const auto eq = arg.find(":=");
  if (eq == std::string::npos) throw std::invalid_argument(bad(arg, "expected from:=to"));
  RemapRule r;
  std::string lhs = arg.substr(0, eq);
  r.to = arg.substr(eq + 2);
  const auto colon = lhs.find(':');
  if (colon != std::string::npos) {
    r.node = lhs.substr(0, colon);
    lhs = lhs.substr(colon + 1);
    const std::string err = validateNodeName(r.node);
    if (!err.empty()) throw std::invalid_argument(bad(arg, err));
  }
  r.from = lhs;
  if (r.from.empty() || r.to.empty()) throw std::invalid_argument(bad(arg, "empty side of :="));
  return r;
}

// Validates a topic/service name pattern by expanding it against a placeholder node.
void checkName(const std::string& arg, const std::string& name) {
  try {
    (void)resolveName(name, "node", "/ns");
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(bad(arg, e.what()));
  }
}

std::string expand(const std::string& name, const std::string& node, const std::string& ns) {
  return resolveName(name, node, ns);
}

std::mutex g_mutex;
RosArgs g_args;
std::string g_default_ns = "/";

}  // namespace

RosArgs parseRosArgs(const std::vector<std::string>& args, std::vector<std::string>* rest) {
  RosArgs a;
  std::vector<std::string> others;
  bool in_ros = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& s = args[i];
    if (i == 0) {
      others.push_back(s);
      continue;
    }
    if (s == "--ros-args") {
      in_ros = true;
      continue;
    }
    if (!in_ros) {
      others.push_back(s);
      continue;
    }
    if (s == "--") {
      in_ros = false;
      continue;
    }
    auto value = [&](const char* what) -> std::string {
      if (i + 1 >= args.size() || args[i + 1] == "--" || args[i + 1] == "--ros-args")
        throw std::invalid_argument(bad(s, std::string("needs ") + what));
      return args[++i];
    };
    if (s == "-r" || s == "--remap") {
      const std::string v = value("a rule from:=to");
      RemapRule r = parseRule(v);
      if (r.from == "__ns") {
        if (r.to != "/") {
          const std::string err = validateFullName(r.to);
          if (!err.empty()) throw std::invalid_argument(bad(v, "namespace " + err));
        }
        a.namespaces.push_back(r);
      } else if (r.from == "__node" || r.from == "__name") {
        const std::string err = validateNodeName(r.to);
        if (!err.empty()) throw std::invalid_argument(bad(v, err));
        a.node_names.push_back(r);
      } else if (r.from.rfind("__", 0) == 0) {
        throw std::invalid_argument(bad(v, "unknown special rule (known: __ns, __node, __name)"));
      } else {
        checkName(v, r.from);
        checkName(v, r.to);
        a.remaps.push_back(r);
      }
    } else if (s == "--params-file") {
      a.params_files.push_back(value("a file"));
    } else if (s == "-p" || s == "--param") {
      const std::string v = value("name:=value");
      const auto eq = v.find(":=");
      if (eq == std::string::npos || eq == 0)
        throw std::invalid_argument(bad(v, "expected name:=value"));
      a.params.emplace_back(v.substr(0, eq), v.substr(eq + 2));
    } else if (s == "--log-level") {
      const std::string v = value("a level");
      if (v != "debug" && v != "info" && v != "warn" && v != "error" && v != "fatal")
        throw std::invalid_argument(bad(v, "log level must be debug, info, warn, error or fatal"));
      a.log_level = v;
    } else if (s == "-e" || s == "--enclave") {
      a.enclave = value("an enclave path");
    } else if (s == "--disable-rosout-logs" || s == "--disable-stdout-logs" ||
               s == "--enable-rosout-logs" || s == "--enable-stdout-logs" ||
               s == "--disable-external-lib-logs" || s == "--enable-external-lib-logs") {
      // rcl logging switches: accepted so launch files written for ROS 2 run; pronk logs to
      // stderr only.
    } else {
      throw std::invalid_argument(bad(s,
                                      "unknown ROS argument (known: -r/--remap, -p/--param, "
                                      "--params-file, --log-level, -e/--enclave)"));
    }
  }
  if (rest != nullptr) *rest = std::move(others);
  return a;
}

std::string remappedNodeName(const RosArgs& a, const std::string& node_name) {
  std::string out = node_name;
  for (const RemapRule& r : a.node_names)
    if (r.node.empty() || r.node == node_name) out = r.to;
  return out;
}

std::string remappedNamespace(const RosArgs& a, const std::string& node_name,
                              const std::string& node_namespace) {
  std::string out = node_namespace;
  for (const RemapRule& r : a.namespaces)
    if (r.node.empty() || r.node == node_name) out = r.to;
  return out;
}

std::string remapName(const RosArgs& a, const std::string& fq_name, const std::string& node_name,
                      const std::string& node_namespace) {
  for (const RemapRule& r : a.remaps) {
    if (!r.node.empty() && r.node != node_name) continue;
    if (expand(r.from, node_name, node_namespace) == fq_name)
      return expand(r.to, node_name, node_namespace);
  }
  return fq_name;
}

void setGlobalRosArgs(const RosArgs& a, const std::string& default_namespace) {
  if (default_namespace != "/") {
    const std::string err = validateFullName(default_namespace);
    if (!err.empty())
      throw std::invalid_argument("default namespace '" + default_namespace + "': " + err);
  }
  std::lock_guard<std::mutex> lock(g_mutex);
  g_args = a;
  g_default_ns = default_namespace;
}

void init(int& argc, char** argv, const std::string& default_namespace) {
  std::vector<std::string> args(argv, argv + argc);
  std::vector<std::string> rest;
  RosArgs a = parseRosArgs(args, &rest);
  if (!a.params_files.empty()) {
    const std::string& f = a.params_files.back();
    if (!std::filesystem::exists(f))
      throw std::invalid_argument("--params-file '" + f + "': no such file");
    ::setenv("PRONK_PARAMS_FILE", std::filesystem::absolute(f).c_str(), 1);
  }
  if (a.log_level)  // pronk has no fatal level
    ::setenv("PRONK_LOG_LEVEL", *a.log_level == "fatal" ? "error" : a.log_level->c_str(), 1);
  setGlobalRosArgs(a, default_namespace);
  // Compact argv in place: the survivors keep their original pointers and order.
  int out = 1;
  std::size_t k = 1;
  for (int i = 1; i < argc && k < rest.size(); ++i) {
    if (rest[k] == argv[i]) {
      argv[out++] = argv[i];
      ++k;
    }
  }
  for (int i = out; i < argc; ++i) argv[i] = nullptr;
  argc = out;
}

bool initCommandLine(int& argc, char** argv, const char* program,
                     const std::string& default_namespace) {
  try {
    init(argc, argv, default_namespace);
    return true;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    return false;
  }
}

const RosArgs& globalRosArgs() {
  std::lock_guard<std::mutex> lock(g_mutex);
  return g_args;
}

std::string processDefaultNamespace() {
  std::lock_guard<std::mutex> lock(g_mutex);
  return g_default_ns;
}

}  // namespace pronk::services
