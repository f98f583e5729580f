#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "pronk/common/plan.hpp"
#include "pronk/testing/interrupted_write.hpp"

namespace pronk {
namespace {

Plan makePlan() {
  Plan p;
  p.case_name = "elastic";
  p.N = 4;
  p.n_td = 1;
  p.n_to = 3;
  p.h = 0.01;
  for (int i = 0; i <= p.N; ++i) {
    p.t.push_back(i * p.h);
    p.x.push_back({0.01 * i, 0.3, 0.0, 1.0, 0.0, 0.0});
    p.joint_angles.push_back(i >= 1 && i <= 3 ? std::optional<SagittalInput>({0.7, -1.5, 0.7, -1.5})
                                              : std::nullopt);
  }
  for (int i = 0; i < p.N; ++i) p.u.push_back({1, 2, 3, 4});
  p.solver.status = "converged";
  return p;
}

TEST(Plan, JsonRoundTrip) {
  const Plan p = makePlan();
  const Plan q = planFromJson(planToJson(p));
  EXPECT_EQ(q.case_name, "elastic");
  EXPECT_EQ(q.N, 4);
  EXPECT_EQ(q.x[2][0], p.x[2][0]);
  EXPECT_FALSE(q.joint_angles[0].has_value());
  EXPECT_TRUE(q.joint_angles[2].has_value());
  EXPECT_EQ(q.solver.status, "converged");
}

TEST(Plan, FileWriteReplacesTheFileAndLeavesNoTemporary) {
  const std::string path = ::testing::TempDir() + "/plan_test.json";
  writePlanFile(makePlan(), path);
  EXPECT_EQ(readPlanFile(path).u[3][3], 4.0);
  Plan p = makePlan();
  p.u[3][3] = 5.0;
  writePlanFile(p, path);
  EXPECT_EQ(readPlanFile(path).u[3][3], 5.0);
  EXPECT_FALSE(std::ifstream(path + ".tmp").good());
  std::remove(path.c_str());
}

// A writer killed in the middle of the file (SIGXFSZ at a 256-byte file size limit) leaves the
// previous plan intact, byte for byte.
TEST(Plan, FileWriteIsAtomic) {
  const std::string path = ::testing::TempDir() + "/plan_atomic_test.json";
  std::remove((path + ".tmp").c_str());
  writePlanFile(makePlan(), path);
  const std::string before = testing::fileBytes(path);
  ASSERT_GT(before.size(), 256u);
  Plan bigger = makePlan();
  bigger.case_name = "interrupted";
  for (auto& u : bigger.u) u = {9, 9, 9, 9};
  const int status = testing::runWithFileSizeLimit(
      256, [] {}, [&] { writePlanFile(bigger, path); });
  ASSERT_TRUE(testing::killedByFileSizeLimit(status)) << "status " << status;
  EXPECT_EQ(testing::fileBytes(path + ".tmp").size(), 256u);  // really cut mid-write
  EXPECT_EQ(testing::fileBytes(path), before);
  EXPECT_EQ(readPlanFile(path).case_name, "elastic");
  std::remove(path.c_str());
  std::remove((path + ".tmp").c_str());
}

TEST(Plan, RejectsBadInput) {
  Plan p = makePlan();
  p.u.pop_back();
  EXPECT_THROW(p.validate(), std::invalid_argument);
  EXPECT_THROW(planFromJson("{not json"), std::invalid_argument);
  EXPECT_THROW(planFromJson("{}"), std::invalid_argument);
}

}  // namespace
}  // namespace pronk
