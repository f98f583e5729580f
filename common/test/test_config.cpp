// The one strict reader (cfg::YamlReader) where the retired StrictMap had its bugs: a nested
// section read, then a sibling read, must leave both (and the source tree) intact; a file that
// cannot be read is named.
#include <gtest/gtest.h>

#include "pronk/common/archive_yaml.hpp"
#include "pronk/common/config.hpp"

namespace pronk::cfg {
namespace {

struct A {
  int x = 0, y = 0;
  template <class Ar>
  void serialize(Ar& a) {
    a.field("x", x, required());
    a.field("y", y, required());
  }
};
struct B {
  int z = 0;
  template <class Ar>
  void serialize(Ar& a) {
    a.field("z", z, required());
  }
};
struct Root {
  A a;
  B b;
  int c = 0;
  template <class Ar>
  void serialize(Ar& ar) {
    ar.section("a", a);
    ar.section("b", b);
    ar.field("c", c, required());
  }
};

TEST(ConfigReader, NestedSectionsSurviveSiblingReads) {
  const YAML::Node n = YAML::Load("a: {x: 1, y: 2}\nb: {z: 3}\nc: 4\n");
  Root r;
  readYaml(n, r);
  EXPECT_EQ(r.a.x, 1);
  EXPECT_EQ(r.a.y, 2);
  EXPECT_EQ(r.b.z, 3);
  EXPECT_EQ(r.c, 4);
  // Reading wrote nothing into the source tree (yaml-cpp's non-const lookups insert and rebind).
  EXPECT_TRUE(n["a"].IsMap());
  EXPECT_EQ(n["a"]["x"].as<int>(), 1);
  EXPECT_EQ(n.size(), 3u);
  EXPECT_EQ(n["a"].size(), 2u);
  EXPECT_EQ(emit(n), emit(YAML::Load("a: {x: 1, y: 2}\nb: {z: 3}\nc: 4\n")));
}

TEST(ConfigReader, ErrorsNameTheKeyPathAndFile) {
  Root r;
  try {
    readYaml(YAML::Load("a: {x: 1, y: 2, w: 0}\nb: {z: 3}\nc: 4\n"), r, "node");
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("node.a.w: unknown key"), std::string::npos) << e.what();
  }
  try {
    readYaml(YAML::Load("a: {x: 1, y: 2}\nb: {}\nc: 4\n"), r, "node");
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("node.b.z: missing required key"), std::string::npos)
        << e.what();
  }
  try {
    loadYamlFile("/nonexistent/file.yaml");
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/file.yaml: cannot open file"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace pronk::cfg
