#include <gtest/gtest.h>

#include <cmath>

#include "pronk/common/archive_yaml.hpp"

namespace pronk::cfg {
namespace {

constexpr double kDeg = M_PI / 180.0;

enum class Mode { kA, kB };

struct Inner {
  double tol = 1e-8;
  int max_iter = 3000;
  std::string hessian = "exact";
  template <class A>
  void serialize(A& a) {
    a.field("tol", tol, in(1e-14, 1e-2));
    a.field("max_iter", max_iter, in(1, 100000));
    a.choice("hessian", hessian, {{"exact", "exact"}, {"limited-memory", "limited-memory"}});
  }
};

struct Named {
  std::string name;
  double t_max_Nm = 1.0;
  template <class A>
  void serialize(A& a) {
    a.field("t_max_Nm", t_max_Nm, positive().required());
  }
};

struct Toy {
  double m_kg = 1.0;
  double angle_rad = 13.0 * kDeg;
  std::array<double, 4> k_Nm_per_rad{100, 100, 100, 100};
  double lo_s = 0.001, hi_s = 0.01;
  bool flag = false;
  Mode mode = Mode::kA;
  std::uint32_t seed = 1;
  std::vector<int> nodes{75, 100, 150};
  std::vector<std::string> buses{"can0"};
  std::vector<Named> models{{"x", 2.0}};
  int n = 150;
  Inner solver;
  template <class A>
  void serialize(A& a) {
    a.field("m_kg", m_kg, positive().required());
    a.field("angle_deg", angle_rad, in(1, 45).scaled(kDeg));
    a.field("k_Nm_per_rad", k_Nm_per_rad, nonNegative());
    a.interval("h_s", lo_s, hi_s, positive());
    a.field("flag", flag);
    a.choice("mode", mode, {{"a", Mode::kA}, {"b", Mode::kB}});
    a.field("seed", seed, in(0, 2147483647));
    a.field("nodes", nodes, in(1, 100000));
    a.numbered("buses", "bus", buses, 1, 4);
    a.namedMap("models", models, &Named::name, [](auto& s, Named& m) { m.serialize(s); });
    a.group("grid", [&](auto& g) { g.field("N", n, in(3, 2000)); });
    a.section("solver", solver);
  }
};

std::string readError(const std::string& yaml) {
  Toy t;
  try {
    readYaml(parseYamlText(yaml, "test"), t);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

void expectError(const std::string& yaml, const std::string& needle) {
  const std::string e = readError(yaml);
  EXPECT_NE(e.find(needle), std::string::npos) << "yaml:\n" << yaml << "\nerror: " << e;
}

TEST(Archive, ReaderKeepsDefaultsOfOptionalKeys) {
  Toy t;
  readYaml(parseYamlText("m_kg: 2.5\nsolver: {max_iter: 10}\n", "t"), t);
  EXPECT_EQ(t.m_kg, 2.5);
  EXPECT_EQ(t.solver.max_iter, 10);
  EXPECT_EQ(t.solver.tol, 1e-8);
  EXPECT_EQ(t.n, 150);
  EXPECT_EQ(t.angle_rad, 13.0 * kDeg);
}

TEST(Archive, ReaderScalesAndReadsEveryKind) {
  Toy t;
  readYaml(parseYamlText("m_kg: 2\nangle_deg: 30\nk_Nm_per_rad: [1, 2, 3, 4]\nh_s: [0.002, 0.02]\n"
                         "flag: true\nmode: b\nseed: 7\nnodes: [10, 20.0]\n"
                         "buses: {bus0: can3, bus1: can4}\nmodels: {x: {t_max_Nm: 5}, y: "
                         "{t_max_Nm: 6}}\ngrid: {N: 40}\n",
                         "t"),
           t);
  EXPECT_EQ(t.angle_rad, 30 * kDeg);
  EXPECT_EQ(t.k_Nm_per_rad[3], 4.0);
  EXPECT_EQ(t.lo_s, 0.002);
  EXPECT_TRUE(t.flag);
  EXPECT_EQ(t.mode, Mode::kB);
  EXPECT_EQ(t.seed, 7u);
  EXPECT_EQ(t.nodes, (std::vector<int>{10, 20}));
  EXPECT_EQ(t.buses, (std::vector<std::string>{"can3", "can4"}));
  ASSERT_EQ(t.models.size(), 2u);
  EXPECT_EQ(t.models[0].t_max_Nm, 5.0);  // replaced by name
  EXPECT_EQ(t.models[1].name, "y");
  EXPECT_EQ(t.n, 40);
}

TEST(Archive, ReaderErrorsNameTheKeyPath) {
  expectError("m_kg: 1\nsolver: {max_iter: 0}\n",
              "solver.max_iter: expected an integer in [1, 100000], got 0");
  expectError("m_kg: 1\nsolver: {max_iter: 1.5}\n", "solver.max_iter: expected an integer");
  expectError("m_kg: 1\nsolver: {max_itr: 5}\n", "solver.max_itr: unknown key");
  expectError("m_kg: 1\nbogus: 5\n", "bogus: unknown key");
  expectError("angle_deg: 5\n", "m_kg: missing required key");
  expectError("m_kg: -1\n", "m_kg: expected a number > 0, got -1");
  expectError("m_kg: abc\n", "m_kg: expected a number > 0, got 'abc'");
  expectError("m_kg: .nan\n", "m_kg: expected a finite number");
  expectError("m_kg: 1\nangle_deg: 60\n", "angle_deg: expected a number in [1, 45], got 60");
  expectError("m_kg: 1\nk_Nm_per_rad: [1, 2]\n", "k_Nm_per_rad: expected a list of 4 numbers");
  expectError("m_kg: 1\nk_Nm_per_rad: [1, 2, -3, 4]\n", "k_Nm_per_rad[2]: expected a number >= 0");
  expectError("m_kg: 1\nh_s: [0.01, 0.001]\n", "h_s: lower bound 0.01 exceeds upper bound 0.001");
  expectError("m_kg: 1\nflag: maybe\n", "flag: expected true or false, got 'maybe'");
  expectError("m_kg: 1\nmode: c\n", "mode: expected one of {a, b}, got 'c'");
  expectError("m_kg: 1\nnodes: [1, 2.5]\n", "nodes[1]: expected an integer in [1, 100000]");
  expectError("m_kg: 1\nnodes: []\n", "nodes: expected a non-empty list");
  expectError("m_kg: 1\nbuses: {bus1: can1}\n", "buses: needs bus0");
  expectError("m_kg: 1\nbuses: {bus0: a, bus2: c}\n", "buses.bus2: unknown key");
  expectError("m_kg: 1\nmodels: {z: {}}\n", "models.z.t_max_Nm: missing required key");
  expectError("m_kg: 1\ngrid: 5\n", "grid: expected a mapping");
  expectError("m_kg: 1\nsolver: {hessian: [1]}\n", "solver.hessian: expected a name");
  expectError("- 1\n", "document: expected a mapping");
}

TEST(Archive, WriterRoundTripsExactly) {
  Toy t;
  t.m_kg = 0.1 + 0.2;  // not a short decimal
  t.angle_rad = 17.3 * kDeg;
  t.k_Nm_per_rad = {1.0 / 3.0, 2e-9, 12345.678, 0};
  t.mode = Mode::kB;
  t.buses = {"can0", "can1"};
  t.solver.hessian = "limited-memory";
  const std::string text = toYamlText(t);
  Toy back;
  back.models.clear();
  readYaml(parseYamlText(text, "written"), back);
  EXPECT_EQ(back.m_kg, t.m_kg);
  EXPECT_EQ(back.angle_rad, t.angle_rad);
  EXPECT_EQ(back.k_Nm_per_rad, t.k_Nm_per_rad);
  EXPECT_EQ(back.mode, t.mode);
  EXPECT_EQ(back.buses, t.buses);
  EXPECT_EQ(back.solver.hessian, t.solver.hessian);
  ASSERT_EQ(back.models.size(), 1u);
  EXPECT_EQ(back.models[0].t_max_Nm, 2.0);
  EXPECT_EQ(toYamlText(back), text);
  EXPECT_NE(text.find("angle_deg: 17.3"), std::string::npos) << text;  // shortest text
  EXPECT_NE(text.find("k_Nm_per_rad: [0.3333333333333333, 2e-09, 12345.678, 0]"), std::string::npos)
      << text;
}

// What --print-config prints and writeResolved writes: every provenance line is a comment, so
// the text (overrides included) loads again as the same config.
TEST(Archive, ResolvedTextIsCommentedYamlThatLoadsAgain) {
  Toy t;
  applyOverrides(t, {"solver.max_iter=500", "mode=b"});
  const std::string comment = provenance("toy.yaml", {"solver.max_iter=500", "mode=b"});
  const std::string text = resolvedText(t, comment);
  EXPECT_EQ(text.rfind("# Resolved config", 0), 0u) << text;
  EXPECT_NE(text.find("\n#   --set solver.max_iter=500\n#   --set mode=b\n"), std::string::npos)
      << text;
  Toy back;
  back.models.clear();
  readYaml(parseYamlText(text, "resolved"), back);
  EXPECT_EQ(back.solver.max_iter, 500);
  EXPECT_EQ(back.mode, Mode::kB);
  EXPECT_EQ(toYamlText(back), toYamlText(t));
}

TEST(Archive, ScaledNumbersRoundTripForManyValues) {
  for (int i = 0; i < 2000; ++i) {
    const double stored = (1.0 + i * 0.0221) * kDeg;
    const double back = std::stod(exactNumber(stored, kDeg)) * kDeg;
    ASSERT_EQ(back, stored) << i;
  }
}

TEST(Archive, OverridesGoThroughTheStrictReader) {
  Toy t;
  applyOverrides(t, {"solver.max_iter=500", "angle_deg=20", "k_Nm_per_rad[1]=7", "mode=b",
                     "buses.bus0=vcan0", "models.x.t_max_Nm=3", "nodes=[5, 6]"});
  EXPECT_EQ(t.solver.max_iter, 500);
  EXPECT_EQ(t.angle_rad, 20 * kDeg);
  EXPECT_EQ(t.k_Nm_per_rad[1], 7.0);
  EXPECT_EQ(t.mode, Mode::kB);
  EXPECT_EQ(t.buses[0], "vcan0");
  EXPECT_EQ(t.models[0].t_max_Nm, 3.0);
  EXPECT_EQ(t.nodes, (std::vector<int>{5, 6}));
  auto error = [](const std::string& set) {
    Toy x;
    try {
      applyOverrides(x, {set});
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(
      error("solver.max_iter=0").find("solver.max_iter: expected an integer in [1, 100000], got 0"),
      std::string::npos);
  EXPECT_NE(error("solver.max_itr=5")
                .find("--set solver.max_itr=5: unknown key solver.max_itr "
                      "(solver has: tol, max_iter, hessian)"),
            std::string::npos)
      << error("solver.max_itr=5");
  EXPECT_NE(error("solverr.tol=1").find("unknown key solverr (top level has: m_kg"),
            std::string::npos);
  EXPECT_NE(error("solver.max_iter").find("expected key.path=value"), std::string::npos);
  EXPECT_NE(error("=3").find("expected key.path=value"), std::string::npos);
  EXPECT_NE(error("k_Nm_per_rad[4]=1").find("k_Nm_per_rad has no entry [4] (4 entries)"),
            std::string::npos);
  EXPECT_NE(error("k_Nm_per_rad[x]=1").find("malformed index"), std::string::npos);
  EXPECT_NE(error("m_kg[0]=1").find("m_kg has no entry [0] (not a list)"), std::string::npos);
  EXPECT_NE(error("solver=1").find("solver is a section"), std::string::npos);
  EXPECT_NE(error("a..b=1").find("empty key"), std::string::npos);
  EXPECT_NE(error("m_kg=[1").find("invalid value"), std::string::npos);
  EXPECT_NE(error("mode=c").find("mode: expected one of {a, b}, got 'c'"), std::string::npos);
  EXPECT_NE(error("solver={tol: 1}").find("one by one"), std::string::npos);
}

TEST(Archive, KeyListNamesEveryLeaf) {
  std::vector<std::string> paths;
  for (const Leaf& l : keyList(Toy{})) paths.push_back(l.path);
  const std::vector<std::string> expected = {
      "m_kg",   "angle_deg",  "k_Nm_per_rad",    "h_s",           "flag",
      "mode",   "seed",       "nodes",           "buses.bus0",    "models.x.t_max_Nm",
      "grid.N", "solver.tol", "solver.max_iter", "solver.hessian"};
  EXPECT_EQ(paths, expected);
}

// Sections and named maps are visited the same way by every archive (ArchiveBase): the range
// checker reaches into both and names the item's key path.
TEST(Archive, RangeCheckerReachesSectionsAndNamedMaps) {
  Toy t;
  EXPECT_NO_THROW(checkRanges(t));
  t.models.push_back({"y", -1.0});
  try {
    checkRanges(t);
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("models.y.t_max_Nm"), std::string::npos) << e.what();
  }
  t.models.pop_back();
  t.solver.max_iter = 0;
  try {
    checkRanges(t);
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("solver.max_iter"), std::string::npos) << e.what();
  }
  t.solver.max_iter = 10;
  t.models.push_back({"y", 4.0});
  const std::string text = toYamlText(t);  // the writer: one mapping per item, by name
  EXPECT_NE(text.find("models:\n  x:\n    t_max_Nm: 2\n  y:\n    t_max_Nm: 4"), std::string::npos)
      << text;
}

TEST(Archive, RangesAreDescribedAsTheyAreChecked) {
  EXPECT_EQ(describeRange({1, 45}), "[1, 45]");
  EXPECT_EQ(describeRange(Range::Positive()), "> 0");
  EXPECT_EQ(describeRange(Range::NonNegative()), ">= 0");
  EXPECT_EQ(describeRange({std::numeric_limits<double>::min(), 5}), "(0, 5]");
  EXPECT_EQ(describeRange(Range::Any()), "");
}

}  // namespace
}  // namespace pronk::cfg
