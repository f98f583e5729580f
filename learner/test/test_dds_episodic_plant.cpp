// DdsEpisodicPlant on two real `pronk-sim-node episode` workers (run in a network namespace,
// ctest `test_dds_episodic_plant`): a batch gives, in input order, exactly what single runs give;
// a single episode (run(), the path of every learning iteration) still completes, bit for bit
// the same, after the worker it would go to first was killed with SIGKILL. No timing asserts:
// every wait is bounded by generous limits only.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "../node/dds_episodic_plant.hpp"
#include "pronk/common/plan.hpp"
#include "pronk/learner/config.hpp"
#include "pronk/learner/filc.hpp"
#include "pronk/testing/child_process.hpp"

namespace {

using namespace std::chrono_literals;
using pronk::learner::DdsEpisodicPlant;
using pronk::learner::EpisodeSpec;
using pronk::learner::PlantResult;
using Clock = std::chrono::steady_clock;

const std::string kSrc = PRONK_SOURCE_DIR;

struct Workers {
  std::vector<pid_t> pids;
  std::vector<std::string> names;
  ~Workers() {
    for (pid_t p : pids) {
      if (p <= 0) continue;
      kill(p, SIGTERM);
      pronk::testing::waitExit(p, std::chrono::seconds(15));
    }
  }
};

bool sameOutputs(const PlantResult& a, const PlantResult& b) {
  if (a.outputs.size() != b.outputs.size()) return false;
  for (std::size_t i = 0; i < a.outputs.size(); ++i)
    if (a.outputs[i] != b.outputs[i]) return false;
  return true;
}

TEST(DdsEpisodicPlant, BatchAndSingleRunsAgreeAndASingleRunSurvivesALostWorker) {
  const pronk::Plan plan = pronk::readPlanFile(kSrc + "/planner/examples/elastic_plan.json");
  const pronk::learner::FilcConfig cfg =
      pronk::learner::loadFilcConfig(kSrc + "/learner/config/episodic.yaml");
  const std::string sim_file =
      kSrc + "/" + (cfg.sim_config.empty() ? "sim/config/default.yaml" : cfg.sim_config);
  const pronk::sim::SimConfig sim_cfg = pronk::sim::loadSimConfig(sim_file);
  const pronk::learner::FilcProblem problem(plan, cfg);
  std::vector<EpisodeSpec> specs;
  for (int k = 0; k < 4; ++k) {  // the nominal episode and three excited columns
    Eigen::VectorXd alpha = Eigen::VectorXd::Zero(problem.numColumns());
    if (k > 0) alpha(k - 1) = cfg.excitation_amplitude;
    EpisodeSpec s;
    s.x0 = problem.initialState();
    s.profile = problem.profile(alpha);
    s.output_times_s = problem.outputTimes();
    s.duration_s = problem.duration();
    specs.push_back(s);
  }

  Workers w;
  const std::string log_dir = ::testing::TempDir();
  for (int k = 0; k < 2; ++k) {
    w.names.push_back("/pronk/sim/episode_test_" + std::to_string(k));
    w.pids.push_back(pronk::testing::spawnProcess(
        {PRONK_SIM_NODE, "episode", "--service", w.names.back(), "--config", sim_file},
        {log_dir + "/test_dds_episodic_plant_worker_" + std::to_string(k) + ".log", "", false}));
  }
  pronk::services::Node node("test_dds_episodic_plant");
  std::vector<std::shared_ptr<DdsEpisodicPlant::EpisodeClient>> clients;
  for (const auto& n : w.names) clients.push_back(node.createClient<pronk::srv::Episode>(n));
  for (auto& c : clients) ASSERT_TRUE(c->waitForService(120s)) << "episode worker not up";
  DdsEpisodicPlant plant(node, clients, w.names, {true, true}, sim_cfg, 120s, 120s, 2);

  std::vector<PlantResult> single;
  for (const auto& s : specs) {
    single.push_back(plant.run(s));
    ASSERT_TRUE(single.back().ok) << single.back().status;
  }
  // Different excitations give different outputs (else the comparisons below prove nothing).
  EXPECT_FALSE(sameOutputs(single[0], single[1]));
  const std::vector<PlantResult> batch = plant.runBatch(specs);
  ASSERT_EQ(batch.size(), specs.size());
  for (std::size_t i = 0; i < specs.size(); ++i) {
    ASSERT_TRUE(batch[i].ok) << batch[i].status;
    EXPECT_TRUE(sameOutputs(batch[i], single[i])) << "episode " << i;
  }
  const DdsEpisodicPlant::BatchTiming bt = plant.lastBatchTiming();
  ASSERT_EQ(bt.episodes.size(), 2u);
  EXPECT_EQ(bt.episodes[0] + bt.episodes[1], 4);

  // run() goes to the first live worker, worker 0: kill it. Whether the plant sees the loss
  // before the call or during it, the episode must complete on worker 1, unchanged.
  kill(w.pids[0], SIGKILL);
  pronk::testing::waitExit(w.pids[0], std::chrono::seconds(15));
  w.pids[0] = -1;
  const PlantResult after = plant.run(specs[2]);
  ASSERT_TRUE(after.ok) << after.status;
  EXPECT_TRUE(sameOutputs(after, single[2]));
  const auto deadline = Clock::now() + 60s;
  while (plant.liveWorkers().size() != 1 && Clock::now() < deadline)
    std::this_thread::sleep_for(50ms);
  ASSERT_EQ(plant.liveWorkers(), std::vector<std::string>{w.names[1]});
  std::printf("episodes re-dispatched: %ld\n", plant.redispatched());
}

}  // namespace
