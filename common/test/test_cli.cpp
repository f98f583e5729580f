#include "pronk/common/cli.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace {

struct Argv {
  explicit Argv(std::vector<std::string> a) : args(std::move(a)) {
    for (auto& s : args) ptrs.push_back(s.data());
  }
  int argc() { return static_cast<int>(ptrs.size()); }
  char** argv() { return ptrs.data(); }
  std::vector<std::string> args;
  std::vector<char*> ptrs;
};

struct Flags {
  CLI::App app{"test program", "prog"};
  double duration_s = 2.0;
  double theta_deg = 10.0;
  long count = 1;
  Flags() {
    app.add_option("--duration", duration_s, "[s]")->check(pronk::cli::positiveUpTo(3600));
    app.add_option("--theta", theta_deg, "[deg]")->check(pronk::cli::inRange(5, 30));
    app.add_option("--count", count)->check(pronk::cli::intRange(1, 1000));
  }
  std::optional<int> run(std::vector<std::string> a) {
    a.insert(a.begin(), "prog");
    Argv v(a);
    return pronk::cli::parse(app, v.argc(), v.argv());
  }
};

TEST(Cli, GoodValuesParse) {
  Flags f;
  EXPECT_EQ(f.run({"--duration", "3600", "--theta", "5", "--count", "1000"}), std::nullopt);
  EXPECT_DOUBLE_EQ(f.duration_s, 3600.0);
  EXPECT_DOUBLE_EQ(f.theta_deg, 5.0);
  EXPECT_EQ(f.count, 1000);
}

TEST(Cli, BadValuesExitTwoWithTheRealRange) {
  for (const auto& bad : std::vector<std::vector<std::string>>{
           {"--duration", "0"},
           {"--duration", "3600.5"},
           {"--duration", "nan"},
           {"--duration", "inf"},
           {"--duration", "1s"},
           {"--theta", "4.99"},
           {"--count", "1.5"},
           {"--count", "0"},
           {"--unknown"},
           {"stray"},
       }) {
    Flags f;
    testing::internal::CaptureStderr();
    const auto rc = f.run(bad);
    const std::string err = testing::internal::GetCapturedStderr();
    ASSERT_TRUE(rc.has_value()) << bad[0];
    EXPECT_EQ(*rc, pronk::cli::kUsageExit) << bad[0];
    EXPECT_NE(err.find("prog: error: "), std::string::npos) << err;
  }
  Flags f;
  testing::internal::CaptureStderr();
  f.run({"--duration", "0"});
  EXPECT_NE(testing::internal::GetCapturedStderr().find("(0, 3600]"), std::string::npos);
  testing::internal::CaptureStderr();
  f.run({"--theta", "31"});
  EXPECT_NE(testing::internal::GetCapturedStderr().find("[5, 30]"), std::string::npos);
}

TEST(Cli, HelpExitsZeroAndListsFlags) {
  Flags f;
  testing::internal::CaptureStdout();
  EXPECT_EQ(f.run({"--help"}), 0);
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_NE(out.find("--duration"), std::string::npos) << out;
  EXPECT_NE(out.find("(0, 3600]"), std::string::npos) << out;
}

TEST(Cli, UnknownSubcommandIsNamedWithTheChoices) {
  CLI::App app{"tool with subcommands", "tool"};
  app.require_subcommand(1);
  double wait_s = 1.0;
  app.add_subcommand("list", "")->add_option("--wait", wait_s)->check(pronk::cli::positive());
  app.add_subcommand("get", "");
  Argv bad({"tool", "nope"});
  testing::internal::CaptureStderr();
  EXPECT_EQ(pronk::cli::parse(app, bad.argc(), bad.argv()), pronk::cli::kUsageExit);
  std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("tool: error: unknown subcommand 'nope' (list, get)"), std::string::npos)
      << err;
  // A bad value inside a known subcommand keeps CLI11's message naming the flag.
  CLI::App app2{"tool with subcommands", "tool"};
  app2.require_subcommand(1);
  app2.add_subcommand("list", "")->add_option("--wait", wait_s)->check(pronk::cli::positive());
  Argv bad_value({"tool", "list", "--wait", "0"});
  testing::internal::CaptureStderr();
  EXPECT_EQ(pronk::cli::parse(app2, bad_value.argc(), bad_value.argv()), pronk::cli::kUsageExit);
  err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("--wait: expected a finite number > 0, got '0'"), std::string::npos) << err;
}

// A flag the chosen subcommand does not take is named, with the subcommands that take it, instead
// of CLI11's "The following arguments were not expected: 5 --rate" (reversed, unattributed).
TEST(Cli, FlagOfAnotherSubcommandIsNamedWithItsOwners) {
  auto expectError = [](std::vector<std::string> args, const std::string& needle) {
    CLI::App app{"tool with subcommands", "tool"};
    app.require_subcommand(1);
    double wait_s = 1.0, rate_hz = 1.0, timeout_s = 1.0;
    std::string name;
    auto* list = app.add_subcommand("list", "");
    list->add_option("--wait", wait_s);
    auto* echo = app.add_subcommand("echo", "");
    auto* pub = app.add_subcommand("pub", "");
    pub->add_option("-r,--rate", rate_hz);
    for (auto* sub : {echo, pub}) {
      sub->add_option("NAME", name);
      sub->add_option("--timeout", timeout_s);
    }
    args.insert(args.begin(), "tool");
    Argv v(args);
    testing::internal::CaptureStderr();
    EXPECT_EQ(pronk::cli::parse(app, v.argc(), v.argv()), pronk::cli::kUsageExit);
    const std::string err = testing::internal::GetCapturedStderr();
    EXPECT_NE(err.find("tool: error: " + needle), std::string::npos) << err;
  };
  expectError({"echo", "/x", "--rate", "5"}, "--rate: not a flag of `tool echo` (a flag of: pub)");
  expectError({"echo", "/x", "-r", "5"}, "-r: not a flag of `tool echo` (a flag of: pub)");
  expectError({"list", "--timeout=1"},
              "--timeout: not a flag of `tool list` (a flag of: echo, pub)");
  expectError({"pub", "/x", "--bogus"}, "--bogus: not a flag of `tool pub` (see --help)");
  // A stray value (no flag to blame) keeps CLI11's message.
  expectError({"echo", "/x", "extra"}, "The following argument was not expected: extra");
}

struct NodeOptions {
  double rate_hz = 500.0;
  int fifo_priority = 0;
  template <class A>
  void serialize(A& a) {
    a.field("rate_hz", rate_hz, pronk::cfg::in(100, 5000));
    a.field("fifo_priority", fifo_priority, pronk::cfg::in(0, 99));
  }
};

// A flag bound to an options field takes the field's range; parsing again after the options were
// set from a parameters file lets the flags given win and keeps repeatable flags as given.
TEST(Cli, FlagsTakeFieldRangesAndWinWhenParsedAgain) {
  NodeOptions o;
  std::vector<std::string> sets;
  CLI::App app{"node", "node"};
  app.add_option("--rate-hz", o.rate_hz)->check(pronk::cli::fieldRange(o, "rate_hz"));
  app.add_option("--fifo", o.fifo_priority)->check(pronk::cli::fieldRange(o, "fifo_priority"));
  pronk::cli::addSetOption(app, sets);
  Argv good({"node", "--fifo", "20", "--set", "a=1", "--set", "b=2"});
  ASSERT_EQ(pronk::cli::parse(app, good.argc(), good.argv()), std::nullopt);
  o.rate_hz = 1000.0;  // from a parameters file
  o.fifo_priority = 5;
  pronk::cli::reparse(app, good.argc(), good.argv());
  EXPECT_EQ(o.rate_hz, 1000.0);    // no flag: the file's value stays
  EXPECT_EQ(o.fifo_priority, 20);  // the flag wins
  EXPECT_EQ(sets, (std::vector<std::string>{"a=1", "b=2"}));
  for (const auto& [args, needle] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"node", "--rate-hz", "50"}, "--rate-hz: expected a number in [100, 5000], got '50'"},
           {{"node", "--fifo", "1.5"}, "--fifo: expected an integer in [0, 99], got '1.5'"}}) {
    Argv bad(args);
    testing::internal::CaptureStderr();
    EXPECT_EQ(pronk::cli::parse(app, bad.argc(), bad.argv()), pronk::cli::kUsageExit);
    const std::string err = testing::internal::GetCapturedStderr();
    EXPECT_NE(err.find(needle), std::string::npos) << err;
  }
  EXPECT_THROW(pronk::cli::fieldRange(o, "rate"), std::logic_error);
}

}  // namespace
