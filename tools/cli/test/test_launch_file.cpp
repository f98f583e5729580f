// launch_file: the ROS 2 YAML launch subset (args, substitutions, include, node -> --ros-args,
// param files) and the old processes: schema, with strict errors naming the key.
#include "pronk/cli/launch_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <string>

namespace {

using pronk::cli::launch::LaunchError;
using pronk::cli::launch::parseLaunchFile;

class LaunchFile : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/test_launch_file_XXXXXX";
    dir_ = mkdtemp(tmpl);
    write("bin/pronk-fake", "#!/bin/sh\nexit 0\n");
    chmod((dir_ + "/bin/pronk-fake").c_str(), 0755);
  }
  void TearDown() override { std::system(("rm -rf '" + dir_ + "'").c_str()); }
  std::string write(const std::string& rel, const std::string& text) {
    const std::string p = dir_ + "/" + rel;
    std::system(("mkdir -p '" + p.substr(0, p.find_last_of('/')) + "'").c_str());
    std::ofstream(p) << text;
    return p;
  }
  pronk::cli::launch::LaunchSpec parse(const std::string& rel,
                                       const std::map<std::string, std::string>& args = {}) {
    return parseLaunchFile(dir_ + "/" + rel, args, dir_ + "/tmp", dir_ + "/bin");
  }
  std::string error(const std::string& rel, const std::map<std::string, std::string>& args = {}) {
    try {
      parse(rel, args);
    } catch (const LaunchError& e) {
      return e.what();
    }
    return "no error";
  }
  std::string dir_;
};

TEST_F(LaunchFile, NodeBecomesRos2CommandLine) {
  write("a.launch.yaml", R"yaml(launch:
- arg: {name: rtf, default: "1.0", description: real-time factor}
- node:
    pkg: pronk
    exec: pronk-fake
    name: sim
    namespace: robot
    args: "realtime --rtf $(var rtf) --out '$(dirname)/a b'"
    param: [{name: rate_hz, value: 500}, {name: tag, value: "x$(var rtf)"}, {from: "$(dirname)/p.yaml"}]
    remap: [{from: /pronk/joint_states, to: /robot/joint_states}]
    env: [{name: FOO, value: bar}]
)yaml");
  write("p.yaml", "/**:\n  ros__parameters: {a: 1}\n");
  const auto s = parse("a.launch.yaml", {{"rtf", "0.5"}});
  ASSERT_EQ(s.processes.size(), 1u);
  const auto& p = s.processes[0];
  EXPECT_EQ(p.name, "sim");
  EXPECT_EQ(p.executable, dir_ + "/bin/pronk-fake");
  EXPECT_FALSE(p.required);
  const std::vector<std::string> want = {"realtime",
                                         "--rtf",
                                         "0.5",
                                         "--out",
                                         dir_ + "/a b",
                                         "--ros-args",
                                         "-r",
                                         "__node:=sim",
                                         "-r",
                                         "__ns:=/robot",
                                         "--params-file",
                                         dir_ + "/tmp/params_0.yaml",
                                         "--params-file",
                                         dir_ + "/p.yaml",
                                         "-r",
                                         "/pronk/joint_states:=/robot/joint_states"};
  EXPECT_EQ(p.args, want);
  ASSERT_EQ(s.param_files.size(), 1u);
  EXPECT_NE(s.param_files[0].second.find("/**:"), std::string::npos);
  EXPECT_NE(s.param_files[0].second.find("rate_hz: 500"), std::string::npos);
  EXPECT_NE(s.param_files[0].second.find("tag: x0.5"), std::string::npos);
  ASSERT_EQ(p.env.size(), 1u);
  EXPECT_EQ(p.env[0].first, "FOO");
  ASSERT_EQ(s.args.size(), 1u);
  EXPECT_EQ(s.args[0].description, "real-time factor");
}

TEST_F(LaunchFile, NodeWithoutRosKeysGetsNoRosArgs) {
  write("a.yaml",
        "launch:\n- node: {pkg: pronk, exec: pronk-fake, args: x}\n"
        "- node: {pkg: pronk, exec: pronk-fake, on_exit: shutdown}\n");
  const auto s = parse("a.yaml");
  ASSERT_EQ(s.processes.size(), 2u);
  EXPECT_EQ(s.processes[0].args, std::vector<std::string>{"x"});
  EXPECT_EQ(s.processes[0].name, "pronk-fake");
  EXPECT_EQ(s.processes[1].name, "pronk-fake-2");  // unique output prefixes
  EXPECT_TRUE(s.processes[1].required);
}

TEST_F(LaunchFile, IncludePassesArgsAndScopesThem) {
  write("sub/inner.yaml", R"yaml(launch:
- arg: {name: who}
- executable: {cmd: "sh -c 'echo $(var who)' $(dirname)", name: "say_$(var who)"}
)yaml");
  write("outer.yaml", R"yaml(launch:
- arg: {name: who, default: outer}
- set_env: {name: PRONK_X, value: "1"}
- include: {file: "$(dirname)/sub/inner.yaml", arg: [{name: who, value: "in$(var who)"}]}
- executable: {cmd: "sh -c true", name: "after_$(var who)"}
- group:
    children:
    - let: {name: who, value: grouped}
    - executable: {cmd: "sh -c true", name: "g_$(var who)"}
- executable: {cmd: "sh -c true", name: "end_$(var who)", if: "$(env PRONK_TEST_UNSET_VAR true)"}
- executable: {cmd: "sh -c true", name: skipped, unless: "true"}
)yaml");
  const auto s = parse("outer.yaml");
  ASSERT_EQ(s.processes.size(), 4u);
  EXPECT_EQ(s.processes[0].name, "say_inouter");
  EXPECT_EQ(s.processes[0].args, (std::vector<std::string>{"-c", "echo inouter", dir_ + "/sub"}));
  ASSERT_EQ(s.processes[0].env.size(), 1u);       // set_env reaches the include
  EXPECT_EQ(s.processes[1].name, "after_outer");  // the include's arg did not leak
  EXPECT_EQ(s.processes[2].name, "g_grouped");
  EXPECT_EQ(s.processes[3].name, "end_outer");  // the group's let stayed inside
}

TEST_F(LaunchFile, EnvSubstitution) {
  setenv("PRONK_TEST_LAUNCH_ENV", "v1", 1);
  EXPECT_EQ(pronk::cli::launch::substitute("a$(env PRONK_TEST_LAUNCH_ENV)b", {}, "/d"), "av1b");
  EXPECT_EQ(pronk::cli::launch::substitute("$(env PRONK_TEST_UNSET_VAR dflt)", {}, "/d"), "dflt");
  EXPECT_EQ(pronk::cli::launch::substitute("$(var $(env PRONK_TEST_LAUNCH_ENV))",
                                           {{"v1", "nested"}}, "/d"),
            "nested");
  EXPECT_THROW(pronk::cli::launch::substitute("$(env PRONK_TEST_UNSET_VAR)", {}, "/d"),
               LaunchError);
  EXPECT_THROW(pronk::cli::launch::substitute("$(var", {}, "/d"), LaunchError);
  EXPECT_THROW(pronk::cli::launch::substitute("$(find-pkg-share other)", {}, "/d"), LaunchError);
}

TEST_F(LaunchFile, StrictErrorsNameTheKey) {
  write("e1.yaml", "launch:\n- node: {pkg: pronk, exec: pronk-fake, nmae: x}\n");
  EXPECT_NE(error("e1.yaml").find("launch[0].node.nmae: unknown key"), std::string::npos)
      << error("e1.yaml");
  write("e2.yaml", "launch:\n- arg: {name: need}\n- node: {pkg: pronk, exec: pronk-fake}\n");
  EXPECT_NE(error("e2.yaml").find("argument 'need' has no default"), std::string::npos);
  EXPECT_EQ(error("e2.yaml", {{"need", "1"}}), "no error");
  EXPECT_NE(
      error("e2.yaml", {{"need", "1"}, {"other", "2"}}).find("'other' given but not declared"),
      std::string::npos);
  write("e3.yaml", "launch:\n- node: {pkg: pronk, exec: pronk-fake, args: \"$(var nope)\"}\n");
  EXPECT_NE(error("e3.yaml").find("launch[0].node.args: $(var nope): undeclared argument"),
            std::string::npos)
      << error("e3.yaml");
  write("e4.yaml", "launch:\n- node: {pkg: pronk, exec: no-such-exe-xyz}\n");
  EXPECT_NE(error("e4.yaml").find("launch[0].node.exec: executable 'no-such-exe-xyz' not found"),
            std::string::npos);
  write("e5.yaml", "launch:\n- timer: {period: 1}\n");
  EXPECT_NE(error("e5.yaml").find("unknown entity 'timer'"), std::string::npos);
  write("e6.yaml", "launch:\n- include: {file: \"$(dirname)/e6.yaml\"}\n");
  EXPECT_NE(error("e6.yaml").find("include depth"), std::string::npos);
  write("e7.yaml", "launch:\n- node: {exec: pronk-fake}\n");
  EXPECT_NE(error("e7.yaml").find("launch[0].node.pkg: missing required key"), std::string::npos);
  write("e8.yaml", "launch:\n- arg: {name: x, default: a}\n");
  EXPECT_NE(error("e8.yaml").find("no node or executable"), std::string::npos);
  write("e9.yaml", "launch:\n- executable: {cmd: \"sh\", if: maybe}\n");
  EXPECT_NE(error("e9.yaml").find("launch[0].executable.if: expected true or false"),
            std::string::npos);
}

TEST_F(LaunchFile, OldProcessesSchemaStillParses) {
  write("old.yaml",
        "grace_period_s: 2.0\nprocesses:\n  - {name: a, executable: pronk-fake, args: [x]}\n");
  const auto s = parse("old.yaml");
  ASSERT_EQ(s.processes.size(), 1u);
  EXPECT_TRUE(s.processes[0].required);
  EXPECT_DOUBLE_EQ(s.grace_period_s, 2.0);
  EXPECT_NE(error("old.yaml", {{"a", "1"}}).find("need the ROS 2 format"), std::string::npos);
}

TEST(SplitCommandLine, QuotesAndSubstitutionsStayTogether) {
  EXPECT_EQ(pronk::cli::launch::splitCommandLine("a 'b c' \"d\\\"e\" $(env X y z) f\\ g"),
            (std::vector<std::string>{"a", "b c", "d\"e", "$(env X y z)", "f g"}));
  EXPECT_THROW(pronk::cli::launch::splitCommandLine("a 'b"), LaunchError);
}

}  // namespace
