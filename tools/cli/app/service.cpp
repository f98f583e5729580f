// pronk-service list | call NAME TYPE [YAML]  -- like `ros2 service`, over the same DDS graph.
// `call` fills the request from YAML (tools/cli/include/pronk/cli/msg_yaml.hpp), sends it the way
// rmw_fastrtps does (rq/<name>Request, reply matched by related_sample_identity) and prints the
// reply as YAML.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>

#include <fastdds/dds/topic/TopicDataType.hpp>

#include "pronk/cli/msg_yaml.hpp"
#include "pronk/common/cli.hpp"
#include "pronk/services/runtime.hpp"

namespace {

namespace fdds = eprosima::fastdds::dds;

struct SrvTypes {
  const pronk::msgs::TypeInfo* request = nullptr;
  const pronk::msgs::TypeInfo* response = nullptr;
};

SrvTypes findService(const std::string& type) {
  std::string t = type;
  const auto slash = t.find('/');
  if (slash != std::string::npos && t.find('/', slash + 1) == std::string::npos) {
    t = t.substr(0, slash) + "/srv" + t.substr(slash);  // pkg/Name -> pkg/srv/Name
  }
  SrvTypes s;
  if (t.find("/srv/") != std::string::npos) {
    s.request = pronk::msgs::findType(t + "_Request");
    s.response = pronk::msgs::findType(t + "_Response");
  }
  if (s.request == nullptr || s.response == nullptr) {
    std::string known;
    for (const auto& i : pronk::msgs::allTypes()) {
      const auto p = i.ros_name.rfind("_Request");
      if (i.ros_name.find("/srv/") != std::string::npos && p != std::string::npos &&
          p + 8 == i.ros_name.size())
        known += " " + i.ros_name.substr(0, p);
    }
    throw std::invalid_argument("unknown service type '" + type + "' (known:" + known + ")");
  }
  return s;
}

int cmdList(pronk::services::Node& node, bool types, double wait_s) {
  pronk::services::waitForShutdown(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(wait_s)));
  std::map<std::string, std::string> services;  // name -> type (from the request topic)
  for (const auto& t : node.context().graph().topics()) {
    if (pronk::services::ddsTopicKind(t.dds_topic) != 'q') continue;
    std::string type = t.ros_type;
    const auto p = type.rfind("_Request");
    if (p != std::string::npos && p + 8 == type.size()) type = type.substr(0, p);
    services[t.ros_name] = type;
  }
  for (const auto& [name, type] : services) {
    if (types)
      std::printf("%s [%s]\n", name.c_str(), type.c_str());
    else
      std::printf("%s\n", name.c_str());
  }
  std::fflush(stdout);
  return 0;
}

std::string toYaml(const pronk::msgs::TypeInfo& t, const std::vector<uint8_t>& cdr) {
  std::ostringstream os;
  t.print_yaml(cdr.data(), cdr.size(), os);
  return os.str();
}

int cmdCall(pronk::services::Node& node, const std::string& name, const SrvTypes& st,
            const std::string& yaml, double timeout_s) {
  const std::string fq = pronk::services::resolveName(name);
  const std::vector<uint8_t> req_cdr = pronk::cli::yamlToCdr(*st.request, yaml);
  // The runtime's client core works on typed samples: decode our CDR into one with the
  // generated type support, and serialize the typed reply back to CDR for the printer.
  std::unique_ptr<fdds::TopicDataType> req_type(st.request->create_type_support());
  std::shared_ptr<fdds::TopicDataType> res_type(st.response->create_type_support());
  void* req = req_type->createData();
  struct Free {
    fdds::TopicDataType* t;
    void* d;
    ~Free() { t->deleteData(d); }
  } free_req{req_type.get(), req};
  {
    eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(req_cdr.size()));
    std::copy(req_cdr.begin(), req_cdr.end(), payload.data);
    payload.length = static_cast<uint32_t>(req_cdr.size());
    if (!req_type->deserialize(&payload, req)) {
      throw std::runtime_error("request does not decode as " + st.request->ros_name);
    }
  }
  pronk::services::detail::ClientCore client(
      pronk::services::detail::nodeImpl(node), fq, req_type.get(), res_type.get(),
      [res_type] { return res_type->createData(); },
      [res_type](void* p) { res_type->deleteData(p); });
  std::printf("requester: making request to %s:\n%s", fq.c_str(),
              toYaml(*st.request, req_cdr).c_str());
  std::fflush(stdout);
  const auto timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(timeout_s));
  std::vector<uint8_t> res_cdr;
  const bool ok = client.call(
      req, &res_cdr,
      [res_type](void* dst, void* src) {
        eprosima::fastrtps::rtps::SerializedPayload_t payload(
            res_type->getSerializedSizeProvider(src)());
        if (!res_type->serialize(src, &payload)) throw std::runtime_error("cannot serialize reply");
        auto* out = static_cast<std::vector<uint8_t>*>(dst);
        out->assign(payload.data, payload.data + payload.length);
      },
      timeout, [] { return pronk::services::shutdownRequested(); });
  if (!ok) {
    std::fprintf(stderr, "pronk service: error: no reply from %s within %g s%s\n", fq.c_str(),
                 timeout_s,
                 client.waitForService(std::chrono::nanoseconds(0))
                     ? ""
                     : " (service not found: see `pronk service list`)");
    return 1;
  }
  std::printf("\nresponse:\n%s", toYaml(*st.response, res_cdr).c_str());
  std::fflush(stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  namespace cli = pronk::cli;
  CLI::App app{"Services of the DDS graph, like `ros2 service`.", "pronk service"};
  app.require_subcommand(1);
  std::string name, type, yaml;
  bool types = false;
  double wait_s = 1.5, timeout_s = 10.0;
  auto* list = app.add_subcommand("list", "services seen within --wait seconds");
  list->add_flag("-t", types, "adds the type");
  list->add_option("--wait", wait_s, "discovery window [s]")
      ->check(cli::positive())
      ->capture_default_str();
  auto* call = app.add_subcommand(
      "call",
      "sends one request and prints the response as YAML; no server or no reply within "
      "--timeout -> exit 1");
  call->add_option("NAME", name, "service name")->required();
  call->add_option("TYPE", type, "pkg/srv/Name")->required();
  call->add_option("YAML", yaml, "fills the request (missing fields = defaults)");
  call->add_option("--timeout", timeout_s, "discovery and reply [s]")
      ->check(cli::positive())
      ->capture_default_str();
  if (auto rc = cli::parse(app, argc, argv)) return *rc;
  const std::string cmd = app.get_subcommands().front()->get_name();
  SrvTypes st;
  if (cmd == "call") {
    try {  // name, type and request errors before any DDS work
      pronk::services::resolveName(name);
      st = findService(type);
      pronk::cli::yamlToCdr(*st.request, yaml);
    } catch (const std::invalid_argument& e) {
      return cli::report(app, e.what());
    }
  }
  pronk::services::installSignalHandlers();
  try {
    pronk::services::Node node("pronk_service_" + std::to_string(getpid()));
    if (cmd == "list") return cmdList(node, types, wait_s);
    return cmdCall(node, name, st, yaml, timeout_s);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "pronk service: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pronk service: error: %s\n", e.what());
    return 1;
  }
}
