// Per-phase episode accounting (MeteredEpisodicPlant) and the reuse of an identification's d
// episode by the iteration at the same weights (LiftedModel::d_run).
#include <gtest/gtest.h>

#include "linear_plant.hpp"
#include "pronk/learner/learning.hpp"
#include "pronk/learner/metered_plant.hpp"

namespace pronk::learner {
namespace {

FilcConfig squareConfig() {
  FilcConfig cfg;
  cfg.instance_nodes = {70, 85, 100};  // inside stance: H (18 x 18) has full rank
  cfg.q = 1.0;
  cfg.s = 1e-3;
  cfg.excitation_amplitude = 0.1;
  cfg.weight_bound = 1e6;
  return cfg;
}

struct LearnRun {
  EpisodicOutcome out;
  std::vector<PhaseStats> phases;
  int plant_runs = 0;
};

LearnRun learn(bool reuse, int iterations, int reidentify_every) {
  test::LinearPlant lin;
  MeteredEpisodicPlant plant(lin, "H identification");
  const FilcProblem p(test::linearTestPlan(), squareConfig());
  const LiftedModel m = identifyLiftedModel(p, plant);
  EpisodicOptions opt;
  opt.iterations = iterations;
  opt.reidentify_every = reidentify_every;
  opt.record_final_trajectory = false;
  opt.reuse_identification_episode = reuse;
  opt.on_phase = [&](const std::string& name) { plant.setPhase(name); };
  LearnRun r;
  r.out = runEpisodic(p, m, plant, opt);
  r.phases = plant.phases();
  r.plant_runs = lin.runs;
  return r;
}

TEST(MeteredEpisodicPlant, BooksEpisodesPerPhase) {
  const LearnRun r = learn(false, 12, 5);  // re-identifications before iterations 5 and 10
  ASSERT_EQ(r.phases.size(), 3u);
  EXPECT_EQ(r.phases[0].name, "H identification");
  EXPECT_EQ(r.phases[0].episodes, 19);
  EXPECT_EQ(r.phases[0].calls, 1);
  EXPECT_EQ(r.phases[1].name, "iterations");
  EXPECT_EQ(r.phases[1].episodes, 12);
  EXPECT_EQ(r.phases[2].name, "H re-identification");
  EXPECT_EQ(r.phases[2].episodes, 2 * 19);
  EXPECT_EQ(r.phases[2].calls, 2);
  int total = 0;
  for (const auto& ph : r.phases) {
    EXPECT_GE(ph.wall_s, 0.0);
    EXPECT_GE(ph.cpu_s, 0.0);
    total += ph.episodes;
  }
  EXPECT_EQ(total, r.plant_runs);  // every episode the plant ran is booked once
  EXPECT_EQ(r.out.reused_episodes, 0);
}

TEST(EpisodicReuse, IterationAtTheIdentificationWeightsUsesItsEpisode) {
  const LearnRun fresh = learn(false, 12, 5);
  const LearnRun reused = learn(true, 12, 5);
  // Iteration 0 (alpha = 0, the first d) and iterations 5 and 10 (d of the re-identifications).
  EXPECT_EQ(reused.out.reused_episodes, 3);
  EXPECT_EQ(reused.plant_runs, fresh.plant_runs - 3);
  ASSERT_EQ(reused.out.history.size(), fresh.out.history.size());
  for (std::size_t j = 0; j < fresh.out.history.size(); ++j)
    EXPECT_EQ(reused.out.history[j].mae, fresh.out.history[j].mae) << "iteration " << j;
  EXPECT_EQ(reused.out.final_weights, fresh.out.final_weights);
  // Learning converges on the linear plant either way (the reuse changes nothing).
  EXPECT_LT(reused.out.history.back().mae, 0.1 * reused.out.history.front().mae);
}

TEST(EpisodicReuse, NoReuseWhenTheWeightsDiffer) {
  test::LinearPlant lin;
  const FilcProblem p(test::linearTestPlan(), squareConfig());
  const LiftedModel m = identifyLiftedModel(p, lin);
  EpisodicOptions opt;
  opt.iterations = 3;
  opt.record_final_trajectory = false;
  opt.initial_weights = Eigen::VectorXd::Constant(p.numColumns(), 0.01);  // not the d weights
  const EpisodicOutcome out = runEpisodic(p, m, lin, opt);
  EXPECT_EQ(out.reused_episodes, 0);
  EXPECT_EQ(lin.runs, 19 + 3);
}

TEST(EpisodicReidentification, AFailedReidentificationStopsWithTheBestWeights) {
  test::LinearPlant lin;
  const FilcProblem p(test::linearTestPlan(), squareConfig());
  const LiftedModel m = identifyLiftedModel(p, lin);
  EpisodicOptions opt;
  opt.iterations = 10;
  opt.reidentify_every = 3;
  opt.record_final_trajectory = false;
  // The plant breaks when the first re-identification starts (its H is not finite).
  opt.on_phase = [&](const std::string& name) {
    if (name == "H re-identification") lin.inject_nan = true;
  };
  const EpisodicOutcome out = runEpisodic(p, m, lin, opt);
  EXPECT_EQ(out.status, LearnStatus::kPlantFailed);
  ASSERT_EQ(out.history.size(), 4u);  // iterations 0-2, then the failed re-identification
  EXPECT_FALSE(out.history.back().plant_ok);
  EXPECT_NE(out.history.back().plant_status.find("non-finite"), std::string::npos);
  EXPECT_EQ(out.final_weights, out.best_weights);
  EXPECT_LT(out.best_mae, out.history.front().mae);  // learning had improved before the failure
}

TEST(PhaseTable, NamesEveryPhaseAndTheTotal) {
  std::vector<PhaseStats> ph{{"H identification", 1, 19, 0.5, 0.9},
                             {"iterations", 10, 10, 1.0, 1.0}};
  const std::string t = formatPhaseTable(ph, 1.6, 2.0);
  EXPECT_NE(t.find("H identification"), std::string::npos);
  EXPECT_NE(t.find("plant total"), std::string::npos);
  EXPECT_NE(t.find("learner (outside plant)"), std::string::npos);
  EXPECT_NE(t.find("    29 "), std::string::npos);  // 19 + 10 episodes in total
}

}  // namespace
}  // namespace pronk::learner
