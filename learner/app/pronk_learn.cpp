// pronk-learn: fILC against the pronk::sim plant (docs/learner.md).
//
//   pronk-learn --plan plan.json --iterations 150 --out DIR            (episodic)
//   pronk-learn --continuous --plan plan.json --iterations 110 --terrain flat|rough
//               [--seed N] [--amplitude M] [--weights-in FILE] --out DIR
//
// Parses the flags (CLI11, pronk/common/cli.hpp) and runs a LearnApp (learn_app.hpp).
// Exit codes: 0 success, 1 learning/plant failure, 2 bad input.
#include <cstdio>
#include <exception>
#include <memory>
#include <stdexcept>

#include "learn_app.hpp"
#include "pronk/common/cli.hpp"

int main(int argc, char** argv) {
  namespace cli = pronk::cli;
  pronk::learner::LearnArgs a;
  CLI::App app{
      "fILC against the pronk::sim plant, episodic (default: reset to the plan's apex "
      "every iteration) or continuous (no reset between strides).",
      "pronk-learn"};
  app.add_option("--plan", a.plan, "reference plan (pronk-plan output)")->required();
  app.add_option("--out", a.out, "output directory")->required();
  app.add_option("--iterations", a.iterations,
                 "learning iterations (default 150 episodic, 110 continuous)")
      ->check(cli::intRange(1, 100000));
  app.add_flag("--continuous", a.continuous,
               "no reset between strides (110 iterations), from standstill");
  app.add_option("--terrain", a.terrain, "continuous terrain: flat | rough (default flat)")
      ->check(CLI::IsMember({"flat", "rough"}));
  app.add_option("--seed", a.seed, "rough terrain seed (default 1)")
      ->check(cli::intRange(0, 4294967295L));
  app.add_option("--amplitude", a.amplitude, "rough terrain amplitude in m (default 0.02)")
      ->check(cli::inRange(0.0, 0.2));
  app.add_flag("--from-apex", a.from_apex,
               "continuous: start at the plan's apex instead of standstill");
  app.add_option("--state-in", a.state_in,
                 "continuous: start from a saved plant state (final_state.json of a previous "
                 "cycle, x moved to 0) instead of standstill");
  app.add_option("--config", a.config,
                 "learner YAML (default learner/config/continuous.yaml, or episodic.yaml / "
                 "episodic_stiff.yaml for a plan with / without springs)");
  app.add_option("--sim-config", a.sim_config,
                 "sim YAML (default: the learner config's sim_config, else "
                 "sim/config/default.yaml)");
  app.add_option("--workers", a.workers,
                 "parallel simulators for H identification (default: cores)")
      ->check(cli::intRange(1, 256));
  app.add_option("--h-in", a.h_in, "use this H instead of identifying it");
  app.add_option("--weights-in", a.weights_in, "initial weights (e.g. from a previous cycle)");
  app.add_flag("--replace-nominal", a.replace_nominal,
               "learned feedforward replaces the plan torques");
  app.add_option("--reidentify", a.reidentify,
                 "episodic extension: re-identify H at the current weights every N iterations")
      ->check(cli::intRange(0, 100000));
  bool no_plots = false;
  app.add_flag("--no-plots", no_plots, "skip the matplotlib PNGs");
  app.add_flag("--quiet", a.quiet, "no per-iteration lines");
  cli::addSetOption(app, a.sets,
                    "the learner config (filc.q=0.05) or, prefixed sim., the plant config "
                    "(sim.contact.friction_mu=0.6)");
  if (auto rc = cli::parse(app, argc, argv)) return *rc;
  a.plots = !no_plots;
  if (!a.continuous && a.terrain != "flat") return cli::report(app, "--terrain needs --continuous");
  if (!a.continuous && !a.state_in.empty())
    return cli::report(app, "--state-in needs --continuous");

  std::unique_ptr<pronk::learner::LearnApp> learn;
  try {
    learn = std::make_unique<pronk::learner::LearnApp>(a);  // reads plan and configs
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pronk-learn: %s\n", e.what());
    return 2;
  }
  try {
    return learn->run();
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "pronk-learn: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pronk-learn: %s\n", e.what());
    return 1;
  }
}
