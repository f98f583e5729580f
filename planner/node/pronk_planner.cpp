// pronk-planner: the stride planner as a DDS service (docs/planner.md, "DDS service").
//
//   pronk-planner [--params FILE] [--config-dir DIR] [--default-case NAME]
//                 [--timeout-s S] [--preload CASE[,CASE...]] [--service NAME] [--reference TOPIC]
//                 [--print-config]
//
// Serves pronk_msgs/srv/PlanRequest on /pronk/plan and latches the latest converged plan on
// /pronk/reference. Solves run in one forked worker process that is kept between requests
// (Ipopt 3.11 + MUMPS is not thread-safe, and the worker can be killed on timeout and is then
// forked again); solves are serialised (one at a time).
// Converged plans are cached by (case, overrides, theta_virt); a new request warm-starts from
// the cached plan of the same case with the nearest theta_virt (from the worker's primal-dual
// solver state when it still holds it, else from the plan).
// Parameters (ROS-style file, node name "planner"; PRONK_PARAMS_FILE when --params is absent):
//   planner: {ros__parameters: {config_dir: DIR, default_case: elastic, solve_timeout_s: 120.0,
//             max_cache_entries: 64, preload: "elastic,stiff"}}
// Command-line options override the file; --print-config prints the result as a parameters file
// (checked like a start, nothing served) and exits. Exit codes: 0 clean shutdown (SIGINT/SIGTERM),
// 1 runtime failure, 2 bad arguments or parameters.
// The service (cache, warm starts, request checks): planner_service.hpp; the worker process:
// solver_worker.hpp; override keys: plan_overrides.hpp.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "plan_overrides.hpp"
#include "planner_service.hpp"
#include "pronk/common/archive_yaml.hpp"
#include "pronk/common/cli.hpp"
#include "pronk/common/config.hpp"
#include "pronk/services/params.hpp"
#include "pronk/services/ros_args.hpp"
#include "pronk/services/runtime.hpp"

namespace {

using namespace pronk::planner::node;
namespace cli = pronk::cli;
namespace services = pronk::services;

bool readableCase(const NodeParams& p, const std::string& c) {
  return validCaseName(c) && ::access((p.config_dir + "/" + c + ".yaml").c_str(), R_OK) == 0;
}

int run(const NodeParams& p) {
  const std::vector<std::string> preload = splitList(p.preload);
  services::installSignalHandlers();
  services::Node node("planner");
  PlannerService service(p, node);
  auto srv = node.createService<pronk::srv::PlanRequest>(
      p.service, [&service](const Request& req, Response& res) { service.handle(req, res); });
  node.logger().info("serving " + node.resolve(p.service) + ", latching " +
                     node.resolve(p.reference_topic) + " (config_dir " + p.config_dir +
                     ", timeout " + fmt(p.solve_timeout_s) + " s)");
  for (const std::string& c : preload) {
    if (services::shutdownRequested()) break;
    Request req;
    req.case_name(c);
    Response res;
    service.handle(req, res);
    node.logger().info("preload '" + c + "': " + (res.ok() ? "ok" : "FAILED") + ", " +
                       res.status() + ", " + res.message());
  }
  services::waitForShutdown();
  node.logger().info("shutting down");
  service.drain();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (!services::initCommandLine(argc, argv, "pronk-planner")) return 2;  // --ros-args
  CLI::App app{
      "The stride planner as a DDS service: serves pronk_msgs/srv/PlanRequest and "
      "latches the latest converged plan. Flags override the parameters file.",
      "pronk-planner"};
  std::string params_file;
  if (const char* env = std::getenv("PRONK_PARAMS_FILE")) params_file = env;
  std::optional<std::string> config_dir, default_case, preload, service, reference;
  std::optional<double> timeout_s;
  app.add_option("--params", params_file,
                 "ROS-style parameters file, node name planner (default: PRONK_PARAMS_FILE)");
  app.add_option("--config-dir", config_dir, "folder of the case files <case>.yaml");
  app.add_option("--default-case", default_case, "case of a request without case_name");
  app.add_option("--timeout-s", timeout_s, "solve_timeout_s: a solve is killed after it [s]")
      ->check(cli::inRange(kSolveTimeoutMinS, kSolveTimeoutMaxS));
  app.add_option("--preload", preload, "CASE[,CASE...] solved at start");
  app.add_option("--service", service, "service name (default /pronk/plan)");
  app.add_option("--reference", reference, "latched plan topic (default /pronk/reference)");
  bool print_config = false;
  cli::addPrintConfigFlag(app, print_config, "parameters", "--params file + -p + flags");
  if (auto rc = cli::parse(app, argc, argv)) return *rc;
  try {
    NodeParams p;
    if (!params_file.empty()) loadParams(params_file, p);
    // -p name:=value ROS arguments: the same names as the file's, through the same field list.
    const std::vector<std::string> assignments = services::nodeParameterAssignments("", "planner");
    pronk::cfg::applyOverrides(p, assignments);
    std::string comment = pronk::cfg::provenance(params_file, assignments);
    auto flag = [&comment](const char* name, const auto& given, auto& param) {
      if (!given) return;
      param = *given;
      if constexpr (std::is_same_v<std::decay_t<decltype(param)>, double>)
        comment += std::string("\n  ") + name + " " + pronk::cfg::exactNumber(param);
      else
        comment += std::string("\n  ") + name + " " + param;
    };
    flag("--config-dir", config_dir, p.config_dir);
    flag("--default-case", default_case, p.default_case);
    flag("--timeout-s", timeout_s, p.solve_timeout_s);
    flag("--preload", preload, p.preload);
    flag("--service", service, p.service);
    flag("--reference", reference, p.reference_topic);
    if (!readableCase(p, p.default_case))
      return cli::report(
          app, "default_case: no readable " + p.config_dir + "/" + p.default_case + ".yaml");
    for (const std::string& c : splitList(p.preload)) {
      if (!readableCase(p, c))
        return cli::report(
            app, "preload: unknown case '" + c + "' (no " + p.config_dir + "/" + c + ".yaml)");
    }
    if (print_config) {  // a parameters file of node planner (--params reads it back)
      pronk::cfg::printResolved(services::ParametersFile<NodeParams>{"planner", p}, comment);
      return 0;
    }
    return run(p);
  } catch (const pronk::ConfigError& e) {  // the parameters file
    return cli::report(app, e.what());
  } catch (const std::invalid_argument& e) {  // bad ROS_DOMAIN_ID, bad names
    std::fprintf(stderr, "pronk-planner: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pronk-planner: %s\n", e.what());
    return 1;
  }
}
