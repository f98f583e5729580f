#include "learner_args.hpp"

#include <algorithm>

#include "pronk/common/cli.hpp"
#include "pronk/common/data_dir.hpp"

namespace pronk::learner {

std::optional<int> parseLearnerArgs(int argc, char** argv, LearnerArgs* out) {
  namespace cli = pronk::cli;
  LearnerArgs& a = *out;
  CLI::App app{
      "fILC over DDS: episodic on the sim's episode services (pronk-sim-node episode "
      "workers), or --continuous stride by stride on the streaming topics of a running plant "
      "(pronk-sim-node realtime / pronk-hw-bridge).",
      "pronk-learner"};
  app.add_option("--out", a.out, "output directory")->required();
  app.add_option("--plan", a.plan, "reference plan (default: wait for latched /pronk/reference)");
  app.add_option("--reference", a.reference, "reference topic (default /pronk/reference)");
  std::string workers = "auto";
  app.add_option("--workers", workers,
                 "comma-separated episode services, or auto (default): every service "
                 "/pronk/sim/episode* that graph discovery finds");
  app.add_option("--discover-s", a.discover_s,
                 "auto: keep discovering this long after the first worker (default 2)")
      ->check(cli::inRange(0.0, 600));
  auto* iterations = app.add_option("--iterations", a.iterations,
                                    "learning iterations (default 150; continuous 110 strides)")
                         ->check(cli::intRange(1, 100000));
  app.add_option("--config", a.config,
                 "learner YAML (default learner/config/episodic.yaml; continuous "
                 "learner/config/continuous.yaml)");
  app.add_option("--sim-config", a.sim_config,
                 "sim YAML for the joint PD gains (default: the learner config's sim_config, "
                 "else sim/config/default.yaml)");
  app.add_option("--call-timeout-s", a.call_timeout_s, "timeout of one episode call (default 30)")
      ->check(cli::inRange(0.1, 3600));
  app.add_option("--wait-s", a.wait_s,
                 "wait for the reference, once for the whole worker set, and for a live worker "
                 "when all are lost (default 60)")
      ->check(cli::inRange(0.1, 3600));
  app.add_option("--in-flight", a.in_flight,
                 "requests outstanding per worker (default 2: the next one waits at the worker "
                 "while it simulates)")
      ->check(cli::intRange(1, 8));
  app.add_flag("--continuous", a.continuous,
               "learn stride by stride on the running robot (default 110 strides)");
  app.add_option("--h-in", a.h_in,
                 "continuous: H.json (pronk.ilc_model/1, e.g. from pronk-learn "
                 "--continuous)");
  app.add_option("--weights-in", a.weights_in, "continuous: initial weights (pronk.ilc_weights/1)");
  app.add_option("--settle-s", a.settle_s,
                 "continuous: standstill before the first stride, plant time (default 1.5)")
      ->check(cli::inRange(0.0, 60));
  app.add_option("--stand-timeout-s", a.stand_timeout_s,
                 "continuous: wall time to wait for the stream and standstill (default 60)")
      ->check(cli::inRange(0.1, 3600));
  app.add_option("--stream-timeout-s", a.stream_timeout_s,
                 "continuous: longest tolerated gap of /pronk/base_state, wall (default 5)")
      ->check(cli::inRange(0.1, 600));
  app.add_option("--command-rate-hz", a.command_rate_hz,
                 "continuous: hold command (sim config PD) rate, 0 = none (default 100)")
      ->check(cli::inRange(0.0, 1000));
  std::vector<std::string> sets;
  cli::addSetOption(app, sets,
                    "the learner config (filc.q=0.05) or, prefixed sim., the plant config");
  if (auto rc = cli::parse(app, argc, argv)) return rc;
  a.sets.insert(a.sets.end(), sets.begin(), sets.end());  // after the ROS parameters

  a.workers.clear();
  for (std::size_t pos = 0; pos <= workers.size();) {
    const std::size_t comma = std::min(workers.find(',', pos), workers.size());
    if (comma > pos) a.workers.push_back(workers.substr(pos, comma - pos));
    pos = comma + 1;
  }
  if (a.workers.empty()) return cli::report(app, "--workers: empty list");
  if (a.workers.size() > 1 &&
      std::find(a.workers.begin(), a.workers.end(), "auto") != a.workers.end())
    return cli::report(app, "--workers: 'auto' cannot be combined with service names");
  if (a.continuous && a.h_in.empty())
    return cli::report(app, "--continuous: needs --h-in H.json (H identified in simulation)");
  if (!a.continuous && (!a.h_in.empty() || !a.weights_in.empty()))
    return cli::report(app, "--h-in / --weights-in: only with --continuous");
  if (iterations->count() == 0) a.iterations = a.continuous ? 110 : 150;
  if (a.config.empty())
    a.config = pronk::dataPath(a.continuous ? "learner/config/continuous.yaml"
                                            : "learner/config/episodic.yaml");
  return std::nullopt;
}

}  // namespace pronk::learner
