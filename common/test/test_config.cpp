#include <gtest/gtest.h>

#include "pronk/common/config.hpp"

namespace pronk {
namespace {

TEST(StrictMap, ReadsValuesAndDefaults) {
  YAML::Node n = YAML::Load("a_m: 1.5\nsub: {k: 3}\nflag: true\n");
  StrictMap m(n, "root");
  double b = 7.0;
  EXPECT_DOUBLE_EQ(m.requiredDouble("a_m"), 1.5);
  m.optionalDouble("b_m", b);
  EXPECT_DOUBLE_EQ(b, 7.0);
  EXPECT_TRUE(m.requiredBool("flag"));
  StrictMap sub = m.child("sub");
  EXPECT_EQ(sub.requiredInt("k"), 3);
  sub.finish();
  m.finish();
}

TEST(StrictMap, UnknownKeyNamed) {
  YAML::Node n = YAML::Load("a: 1\nzzz: 2\n");
  StrictMap m(n, "planner");
  m.requiredDouble("a");
  try {
    m.finish();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("planner.zzz"), std::string::npos);
  }
}

TEST(StrictMap, MissingKeyNamed) {
  YAML::Node n = YAML::Load("a: 1\n");
  StrictMap m(n, "sim");
  try {
    m.requiredDouble("b");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("sim.b: missing"), std::string::npos);
  }
}

TEST(StrictMap, RangeAndTypeErrors) {
  YAML::Node n = YAML::Load("h: 5\nname: x\nlist: [1, 2]\nnan: .nan\n");
  StrictMap m(n, "");
  EXPECT_THROW(m.requiredDouble("h", {0.0, 1.0}), ConfigError);
  EXPECT_THROW(m.requiredDouble("name"), ConfigError);
  std::array<double, 3> a{};
  EXPECT_THROW(m.optionalArray("list", a), ConfigError);
  EXPECT_THROW(m.requiredDouble("nan"), ConfigError);
  EXPECT_THROW(m.requiredEnum("name", {"a", "b"}), ConfigError);
}

TEST(StrictMap, BadFileNamed) {
  EXPECT_THROW(StrictMap::LoadFile("/nonexistent/file.yaml"), ConfigError);
}

}  // namespace
}  // namespace pronk

namespace pronk {
namespace {

TEST(StrictMap, NestedSectionsSurviveSiblingReads) {
  YAML::Node n = YAML::Load("a: {x: 1, y: 2}\nb: {z: 3}\nc: 4\n");
  StrictMap root(n, "");
  StrictMap a = root.child("a");
  EXPECT_EQ(a.requiredInt("x"), 1);
  StrictMap b = root.child("b");
  EXPECT_EQ(root.requiredInt("c"), 4);
  EXPECT_EQ(a.requiredInt("y"), 2);
  EXPECT_EQ(b.requiredInt("z"), 3);
  a.finish();
  b.finish();
  root.finish();
  EXPECT_TRUE(n["a"].IsMap());
  EXPECT_EQ(n["a"]["x"].as<int>(), 1);
}

}  // namespace
}  // namespace pronk
