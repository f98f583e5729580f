// pronk-learner: fILC over DDS (docs/learner.md, section "DDS process").
//
//   pronk-learner [--plan FILE | --reference /pronk/reference] --iterations N --out DIR
//                 [--workers /pronk/sim/episode,/pronk/sim/episode_1] [--config FILE]
//                 [--sim-config FILE] [--call-timeout-s S] [--wait-s S] [--in-flight N]
//   pronk-learner --continuous --h-in H.json [--weights-in W.json] --iterations N --out DIR
//                 [--plan FILE | --reference TOPIC] [--config FILE] [--sim-config FILE]
//                 [--settle-s S] [--stand-timeout-s S] [--stream-timeout-s S]
//                 [--command-rate-hz R]
//
// Parses the flags (learner_args.hpp) and runs a LearnerNode (learner_node.hpp): episodic on
// the sim's episode services (DdsEpisodicPlant), or continuous through the streaming topics of
// a running plant (DdsContinuousPlant). Exit codes: 0 completed or interrupted (SIGINT/SIGTERM,
// best weights kept), 1 learning stopped / plant failure / no worker, 2 bad input.
#include <cstdio>
#include <stdexcept>

#include "learner_args.hpp"
#include "learner_node.hpp"
#include "pronk/common/archive_yaml.hpp"
#include "pronk/common/config.hpp"
#include "pronk/common/data_dir.hpp"
#include "pronk/learner/config.hpp"
#include "pronk/services/params.hpp"
#include "pronk/services/ros_args.hpp"
#include "pronk/services/runtime.hpp"
#include "pronk/sim/episode.hpp"

int main(int argc, char** argv) {
  if (!pronk::services::initCommandLine(argc, argv, "pronk-learner")) return 2;  // --ros-args
  pronk::learner::LearnerArgs args;
  try {  // the node's ROS parameters: the key paths of --set (filc.q, sim.contact.friction_mu)
    args.sets = pronk::services::nodeParameterAssignments(
        pronk::services::paramsFileFromEnvironment(),
        pronk::services::remappedNodeName(pronk::services::globalRosArgs(), "learner"));
  } catch (const pronk::ConfigError& e) {
    std::fprintf(stderr, "pronk-learner: error: %s\n", e.what());
    return 2;
  }
  if (auto rc = pronk::learner::parseLearnerArgs(argc, argv, &args)) return *rc;
  try {  // a bad key or value is exit 2 now, not after the reference arrives
    std::vector<std::string> learner_sets, sim_sets;
    pronk::cfg::splitSets(args.sets, "sim.", learner_sets, sim_sets);
    const pronk::learner::FilcConfig c = pronk::learner::loadFilcConfig(args.config, learner_sets);
    if (!args.sim_config.empty())
      pronk::sim::loadSimConfig(args.sim_config, sim_sets);
    else if (!sim_sets.empty()) {
      const std::string rel = c.sim_config.empty() ? "sim/config/default.yaml" : c.sim_config;
      pronk::sim::loadSimConfig(rel.front() == '/' ? rel : pronk::dataPath(rel), sim_sets);
    }
  } catch (const pronk::ConfigError& e) {
    std::fprintf(stderr, "pronk-learner: error: %s\n", e.what());
    return 2;
  }
  pronk::services::installSignalHandlers();
  try {
    pronk::learner::LearnerNode node(args);
    return node.run();
  } catch (const pronk::ConfigError& e) {
    std::fprintf(stderr, "pronk-learner: config: %s\n", e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "pronk-learner: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pronk-learner: error: %s\n", e.what());
    return 1;
  }
}
