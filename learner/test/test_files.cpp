// H and weights files: exact round trip, strict loading.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "linear_plant.hpp"
#include "pronk/learner/filc.hpp"
#include "pronk/testing/interrupted_write.hpp"

namespace pronk::learner {
namespace {

std::string tmpPath(const std::string& name) { return ::testing::TempDir() + "/" + name; }

TEST(Files, LiftedModelRoundTripIsExact) {
  test::LinearPlant plant;
  FilcConfig cfg;
  cfg.instance_nodes = {70, 85, 100};
  FilcProblem p(test::linearTestPlan(), cfg);
  const LiftedModel m = identifyLiftedModel(p, plant);
  const std::string path = tmpPath("h.json");
  saveLiftedModel(m, path);
  const LiftedModel r = loadLiftedModel(path);
  EXPECT_EQ(r.H, m.H);
  EXPECT_EQ(r.d, m.d);
  EXPECT_EQ(r.instance_nodes, m.instance_nodes);
  EXPECT_EQ(r.output_times_s, m.output_times_s);
  EXPECT_EQ(r.variance_s2, m.variance_s2);
  EXPECT_EQ(r.excitation_amplitude, m.excitation_amplitude);
  EXPECT_NO_THROW(r.checkCompatible(p));
  // A model for another basis is refused.
  FilcConfig other = cfg;
  other.variance_s2 = 1e-3;
  EXPECT_THROW(r.checkCompatible(FilcProblem(test::linearTestPlan(), other)),
               std::invalid_argument);
  other = cfg;
  other.instance_nodes = {75, 100, 150};
  EXPECT_THROW(r.checkCompatible(FilcProblem(test::linearTestPlan(), other)),
               std::invalid_argument);
}

TEST(Files, WeightsRoundTripIsExact) {
  WeightsFile w;
  w.alpha = Eigen::VectorXd::LinSpaced(18, -1.0 / 3.0, 7.0 / 9.0);
  w.variance_s2 = 4e-4;
  w.instance_nodes = {75, 100, 150};
  w.t_touchdown_s = 0.123456789;
  w.t_takeoff_s = 0.3;
  w.mode = "episodic";
  const std::string path = tmpPath("w.json");
  saveWeights(w, path);
  const WeightsFile r = loadWeights(path);
  EXPECT_EQ(r.alpha, w.alpha);
  EXPECT_EQ(r.instance_nodes, w.instance_nodes);
  EXPECT_EQ(r.t_touchdown_s, w.t_touchdown_s);
  EXPECT_EQ(r.mode, "episodic");
}

// A save killed mid-file (SIGXFSZ at a 128-byte file size limit) keeps the previous weights.
TEST(Files, WeightsSaveIsAtomic) {
  WeightsFile w;
  w.alpha = Eigen::VectorXd::LinSpaced(18, -1.0, 1.0);
  w.variance_s2 = 4e-4;
  w.instance_nodes = {75, 100, 150};
  w.t_touchdown_s = 0.1;
  w.t_takeoff_s = 0.3;
  w.mode = "episodic";
  const std::string path = tmpPath("w_atomic.json");
  std::remove((path + ".tmp").c_str());
  saveWeights(w, path);
  const std::string before = pronk::testing::fileBytes(path);
  ASSERT_GT(before.size(), 128u);
  WeightsFile next = w;
  next.alpha *= 2.0;
  const int status = pronk::testing::runWithFileSizeLimit(
      128, [] {}, [&] { saveWeights(next, path); });
  ASSERT_TRUE(pronk::testing::killedByFileSizeLimit(status)) << "status " << status;
  EXPECT_EQ(pronk::testing::fileBytes(path + ".tmp").size(), 128u);
  EXPECT_EQ(pronk::testing::fileBytes(path), before);
  EXPECT_EQ(loadWeights(path).alpha, w.alpha);
  // An uninterrupted save replaces the file.
  saveWeights(next, path);
  EXPECT_EQ(loadWeights(path).alpha, next.alpha);
}

TEST(Files, BadFilesAreRejectedWithTheField) {
  const std::string path = tmpPath("bad.json");
  {
    std::ofstream(path)
        << R"({"format": "pronk.ilc_weights/1", "weights_Nms": [1, 2], "variance_s2": 0.0004,
      "instance_nodes": [75, 100, 150], "t_touchdown_s": 0.1, "t_takeoff_s": 0.2, "add_nominal": true})";
  }
  try {
    loadWeights(path);
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("weights_Nms"), std::string::npos) << e.what();
  }
  { std::ofstream(path) << R"({"format": "pronk.ilc_model/1", "rows": 18})"; }
  try {
    loadLiftedModel(path);
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cols"), std::string::npos) << e.what();
  }
  { std::ofstream(path) << "not json"; }
  EXPECT_THROW(loadLiftedModel(path), std::invalid_argument);
  EXPECT_THROW(loadWeights(tmpPath("missing.json")), std::runtime_error);
}

}  // namespace
}  // namespace pronk::learner
