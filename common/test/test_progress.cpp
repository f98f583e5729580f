#include "pronk/common/progress.hpp"

#include <gtest/gtest.h>

#include <thread>

#include "pronk/common/data_dir.hpp"

TEST(Progress, FormatsDurations) {
  EXPECT_EQ(pronk::formatDuration(0.4), "0s");
  EXPECT_EQ(pronk::formatDuration(41.2), "41s");
  EXPECT_EQ(pronk::formatDuration(472.0), "7:52");
  EXPECT_EQ(pronk::formatDuration(3725.0), "1:02:05");
  EXPECT_EQ(pronk::formatDuration(-3.0), "0s");
}

TEST(Progress, TagCountsAndEstimatesTheRest) {
  pronk::Progress p(150);
  EXPECT_EQ(p.tag(0), "[  0/150 0s eta ?]");
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  // 1 item in ~1.1 s -> ~164 s left for the other 149: shown as m:ss.
  const std::string t = p.tag(1);
  EXPECT_EQ(t.rfind("[  1/150 1s eta 2:", 0), 0u) << t;
  EXPECT_EQ(p.tag(150).substr(0, 10), "[150/150 1");
  EXPECT_NE(p.tag(150).find("eta 0s]"), std::string::npos);
  EXPECT_EQ(p.tag(999).substr(0, 9), "[150/150 ");  // clamped
}

TEST(DataDir, FallsBackToTheSourceTreeInTheBuildTree) {
  // Test binaries have no share/pronk next to them: the data root is the source tree.
  EXPECT_EQ(pronk::dataPath("sim/models/ego.urdf"), pronk::dataRoot() + "/sim/models/ego.urdf");
  std::FILE* f = std::fopen(pronk::dataPath("sim/models/ego.urdf").c_str(), "r");
  EXPECT_NE(f, nullptr) << pronk::dataRoot();
  if (f) std::fclose(f);
  EXPECT_NE(pronk::executableDir(), ".");
}
