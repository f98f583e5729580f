// msg_yaml: YAML -> CDR against the generated types (byte for byte), defaults, strict errors.
#include "pronk/cli/msg_yaml.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <sstream>

#include "pronk/msgs/all.hpp"
#include "pronk/msgs/cdr.hpp"

namespace {

using pronk::cli::findTypeOrThrow;
using pronk::cli::yamlToCdr;

std::string printed(const pronk::msgs::TypeInfo& t, const std::vector<uint8_t>& cdr) {
  std::ostringstream os;
  t.print_yaml(cdr.data(), cdr.size(), os);
  return os.str();
}

// Every registered type: sample -> YAML (the generated printer) -> yamlToCdr == sample bytes.
TEST(MsgYaml, RoundTripsEveryRegisteredTypeByteForByte) {
  int n = 0;
  for (const auto& t : pronk::msgs::allTypes()) {
    for (uint64_t seed : {1u, 7u}) {
      const auto sample = t.make_sample(seed);
      const std::string yaml = printed(t, sample);
      std::vector<uint8_t> out;
      ASSERT_NO_THROW(out = yamlToCdr(t, yaml)) << t.ros_name << "\n" << yaml;
      EXPECT_EQ(out, sample) << t.ros_name << "\n" << yaml;
      ++n;
    }
  }
  EXPECT_GE(n, 2 * 20);
}

TEST(MsgYaml, MissingFieldsAreZeroAndPartialMessagesDecode) {
  const auto& t = findTypeOrThrow("pronk_msgs/msg/EStop");
  const auto cdr = yamlToCdr(t, std::string("{engaged: true, source: operator}"));
  const auto m = pronk::msgs::fromCdr<pronk_msgs::msg::EStop>(cdr);
  EXPECT_TRUE(m.engaged());
  EXPECT_EQ(m.source(), "operator");
  EXPECT_EQ(m.reason(), "");
  EXPECT_EQ(m.stamp().sec(), 0);
  // Empty input = all defaults; fixed arrays get their full length.
  const auto& js = findTypeOrThrow("pronk_msgs/JointState");
  const auto j = pronk::msgs::fromCdr<pronk_msgs::msg::JointState>(yamlToCdr(js, std::string("")));
  EXPECT_EQ(j.position().size(), 12u);
  EXPECT_EQ(j.position()[11], 0.0);
}

TEST(MsgYaml, SignsAndNestedValuesLandInTheRightField) {
  const auto& t = findTypeOrThrow("pronk_msgs/msg/JointCommand");
  std::string pos = "[";
  for (int i = 0; i < 12; ++i) pos += (i ? ", " : "") + std::to_string(-0.5 * i);
  pos += "]";
  const auto cdr = yamlToCdr(t, "{stamp: {sec: -3, nanosec: 5}, q_ref: " + pos + "}");
  const auto m = pronk::msgs::fromCdr<pronk_msgs::msg::JointCommand>(cdr);
  EXPECT_EQ(m.stamp().sec(), -3);
  EXPECT_EQ(m.stamp().nanosec(), 5u);
  EXPECT_DOUBLE_EQ(m.q_ref()[3], -1.5);
  EXPECT_DOUBLE_EQ(m.q_ref()[0], 0.0);
}

TEST(MsgYaml, TimeNowIsTheWallClock) {
  const auto& t = findTypeOrThrow("pronk_msgs/msg/EStop");
  const auto m =
      pronk::msgs::fromCdr<pronk_msgs::msg::EStop>(yamlToCdr(t, std::string("{stamp: now}")));
  const auto now_s = std::chrono::duration_cast<std::chrono::seconds>(
                         std::chrono::system_clock::now().time_since_epoch())
                         .count();
  EXPECT_NEAR(static_cast<double>(m.stamp().sec()), static_cast<double>(now_s), 2.0);
}

void expectError(const std::string& type, const std::string& yaml, const std::string& what) {
  try {
    yamlToCdr(findTypeOrThrow(type), yaml);
    ADD_FAILURE() << "no error for " << yaml;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

TEST(MsgYaml, StrictErrorsNameTheField) {
  expectError("pronk_msgs/msg/EStop", "{engagd: true}", "unknown field 'engagd'");
  expectError("pronk_msgs/msg/EStop", "{stamp: {secs: 1}}", "stamp: unknown field 'secs'");
  expectError("pronk_msgs/msg/EStop", "{engaged: maybe}", "engaged: expected true or false");
  expectError("pronk_msgs/msg/JointState", "{position: [1, 2]}", "position: expected 12 elements");
  expectError("pronk_msgs/msg/JointState", "{seq: -1}", "seq: expected an integer");
  expectError("builtin_interfaces/msg/Time", "{nanosec: 4294967296}",
              "nanosec: expected an integer");
  expectError("pronk_msgs/msg/Diagnostics", "{level: 256}",
              "level: expected an integer in [0, 255]");
  expectError("pronk_msgs/msg/Diagnostics", "{values: [{key: a, valu: b}]}",
              "values[0]: unknown field 'valu'");
  expectError("pronk_msgs/msg/EStop", "[1, 2]", "expected a mapping");
  expectError("pronk_msgs/msg/EStop", "{a: [}", "bad YAML");
  EXPECT_THROW(findTypeOrThrow("pronk_msgs/msg/Nope"), std::invalid_argument);
}

}  // namespace
