// Unit tests of the runtime pieces that need no DDS traffic: names, QoS, domain id,
// parameters, lifecycle state machine, logging, message registry / CDR / YAML printing.
// Size (~570 lines): one short test group per runtime piece, no shared fixture to split on.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "pronk/common/archive_yaml.hpp"
#include "pronk/common/config.hpp"
#include "pronk/msgs/all.hpp"
#include "pronk/msgs/cdr.hpp"
#include "pronk/msgs/type_registry.hpp"
#include "pronk/services/context.hpp"
#include "pronk/services/lifecycle.hpp"
#include "pronk/services/log.hpp"
#include "pronk/services/names.hpp"
#include "pronk/services/params.hpp"
#include "pronk/services/qos.hpp"
#include "pronk/services/time.hpp"

using namespace pronk::services;

TEST(Names, ResolveAndMangle) {
  EXPECT_EQ(resolveName("/pronk/joint_states"), "/pronk/joint_states");
  EXPECT_EQ(resolveName("joint_states", "sim", "/"), "/joint_states");
  EXPECT_EQ(resolveName("joint_states", "sim", "/robot1"), "/robot1/joint_states");
  EXPECT_EQ(resolveName("~/change_state", "sim", "/"), "/sim/change_state");
  EXPECT_EQ(resolveName("~/change_state", "sim", "/ns"), "/ns/sim/change_state");
  EXPECT_EQ(topicToDds("/pronk/joint_states"), "rt/pronk/joint_states");
  EXPECT_EQ(serviceRequestToDds("/pronk/plan"), "rq/pronk/planRequest");
  EXPECT_EQ(serviceReplyToDds("/pronk/plan"), "rr/pronk/planReply");
  EXPECT_EQ(ddsToRosName("rt/pronk/joint_states"), "/pronk/joint_states");
  EXPECT_EQ(ddsToRosName("rq/pronk/planRequest"), "/pronk/plan");
  EXPECT_EQ(ddsToRosName("rr/pronk/planReply"), "/pronk/plan");
  EXPECT_EQ(ddsToRosName("ros_discovery_info"), "");
  EXPECT_EQ(ddsTopicKind("rq/pronk/planRequest"), 'q');
  EXPECT_EQ(ddsTopicKind("rr/pronk/planReply"), 'r');
  EXPECT_EQ(ddsTopicKind("rt/x"), 't');
  EXPECT_EQ(ddsTopicKind("rq/x"), 0);
}

TEST(Names, RejectsInvalidNames) {
  for (const std::string bad : {"", "/", "/a//b", "/a/", "/1abc", "/a b", "/a-b", "/a/__x", "~x"}) {
    EXPECT_THROW(resolveName(bad, "sim", "/"), std::invalid_argument) << "'" << bad << "'";
  }
  EXPECT_THROW(resolveName("/" + std::string(300, 'a')), std::invalid_argument);
  EXPECT_EQ(validateNodeName("sim"), "");
  EXPECT_NE(validateNodeName("sim/x"), "");
  EXPECT_NE(validateNodeName("9sim"), "");
  EXPECT_NE(validateNodeName(""), "");
}

TEST(Qos, PresetsMirrorRmwProfiles) {
  const Qos s = Qos::SensorData();
  EXPECT_EQ(s.reliability, Reliability::kBestEffort);
  EXPECT_EQ(s.durability, Durability::kVolatile);
  EXPECT_EQ(s.history, History::kKeepLast);
  EXPECT_EQ(s.depth, 5);
  const Qos d = Qos::Default();
  EXPECT_EQ(d.reliability, Reliability::kReliable);
  EXPECT_EQ(d.durability, Durability::kVolatile);
  EXPECT_EQ(d.depth, 10);
  const Qos l = Qos::Latched();
  EXPECT_EQ(l.reliability, Reliability::kReliable);
  EXPECT_EQ(l.durability, Durability::kTransientLocal);
  EXPECT_EQ(l.depth, 1);
  EXPECT_EQ(l.toString(), "reliable, transient_local, keep_last(1)");
  // Request/offered compatibility.
  EXPECT_TRUE(qosCompatible(d, s));
  EXPECT_FALSE(qosCompatible(s, d));
  EXPECT_TRUE(qosCompatible(l, d));
  EXPECT_FALSE(qosCompatible(d, l));
  Qos bad = Qos::Default();
  bad.depth = 0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

TEST(DomainId, ValidatesRange) {
  EXPECT_EQ(parseDomainId("0"), 0);
  EXPECT_EQ(parseDomainId("42"), 42);
  EXPECT_EQ(parseDomainId("232"), 232);
  for (const std::string bad : {"233", "-1", "abc", "", "1.5", " 3", "99999"}) {
    try {
      parseDomainId(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("ROS_DOMAIN_ID"), std::string::npos) << e.what();
    }
  }
}

namespace {
std::string writeTemp(const std::string& text) {
  char name[] = "/tmp/pronk_params_XXXXXX";
  const int fd = mkstemp(name);
  EXPECT_GE(fd, 0);
  close(fd);
  std::ofstream(name) << text;
  return name;
}
}  // namespace

namespace {
// Node parameters read like any config: through a field list and the strict reader.
struct SimParams {
  double rate_hz = 0.0;
  bool use_sim_time = true;
  template <class A>
  void serialize(A& a) {
    a.field("rate_hz", rate_hz, pronk::cfg::positive().required());
    a.field("use_sim_time", use_sim_time);
  }
};
struct LearnerParams {
  int iterations = 0;
  template <class A>
  void serialize(A& a) {
    a.field("iterations", iterations, pronk::cfg::required());
  }
};
}  // namespace

TEST(Params, StrictNodeParameters) {
  const std::string path = writeTemp(
      "/**:\n  ros__parameters:\n    rate_hz: 500.0\n    use_sim_time: false\n"
      "sim:\n  ros__parameters:\n    rate_hz: 1000.0\n"
      "learner:\n  ros__parameters:\n    iterations: 3\n");
  SimParams sim;
  pronk::cfg::readYaml(loadNodeParameters(path, "sim"), sim, "sim");
  EXPECT_DOUBLE_EQ(sim.rate_hz, 1000.0);
  EXPECT_FALSE(sim.use_sim_time);

  LearnerParams learner;
  try {  // rate_hz, use_sim_time from /** are not the learner's
    pronk::cfg::readYaml(loadNodeParameters(path, "learner"), learner, "learner");
    ADD_FAILURE();
  } catch (const pronk::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("learner.rate_hz, learner.use_sim_time: unknown key"),
              std::string::npos)
        << e.what();
  }
  std::remove(path.c_str());

  const std::string bad = writeTemp("sim:\n  ros_parameters:\n    x: 1\n");
  try {
    loadNodeParameters(bad, "sim");
    ADD_FAILURE();
  } catch (const pronk::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("sim.ros_parameters"), std::string::npos) << e.what();
  }
  std::remove(bad.c_str());
  const std::string broken = writeTemp("sim: [1, 2\n");
  EXPECT_THROW(loadNodeParameters(broken, "sim"), pronk::ConfigError);
  std::remove(broken.c_str());
  EXPECT_THROW(loadNodeParameters("/nonexistent/params.yaml", "sim"), pronk::ConfigError);
}

TEST(Lifecycle, TransitionTable) {
  using S = LifecycleState;
  using T = Transition;
  EXPECT_EQ(transitionTarget(S::kUnconfigured, T::kConfigure), S::kInactive);
  EXPECT_EQ(transitionTarget(S::kInactive, T::kActivate), S::kActive);
  EXPECT_EQ(transitionTarget(S::kActive, T::kDeactivate), S::kInactive);
  EXPECT_EQ(transitionTarget(S::kInactive, T::kCleanup), S::kUnconfigured);
  EXPECT_EQ(transitionTarget(S::kActive, T::kActiveShutdown), S::kFinalized);
  EXPECT_EQ(transitionTarget(S::kInactive, T::kInactiveShutdown), S::kFinalized);
  EXPECT_EQ(transitionTarget(S::kUnconfigured, T::kUnconfiguredShutdown), S::kFinalized);
  EXPECT_FALSE(transitionTarget(S::kUnconfigured, T::kActivate));
  EXPECT_FALSE(transitionTarget(S::kActive, T::kConfigure));
  EXPECT_FALSE(transitionTarget(S::kActive, T::kCleanup));
  EXPECT_FALSE(transitionTarget(S::kInactive, T::kActiveShutdown));
  for (int t = 1; t <= 7; ++t) {
    EXPECT_FALSE(transitionTarget(S::kFinalized, static_cast<T>(t)));
  }
  EXPECT_EQ(parseTransition("shutdown", S::kActive), T::kActiveShutdown);
  EXPECT_THROW(parseTransition("explode", S::kActive), std::invalid_argument);
  // Ids are those of lifecycle_msgs.
  EXPECT_EQ(static_cast<int>(T::kConfigure),
            lifecycle_msgs::msg::Transition_Constants::TRANSITION_CONFIGURE);
  EXPECT_EQ(static_cast<int>(S::kActive),
            lifecycle_msgs::msg::State_Constants::PRIMARY_STATE_ACTIVE);
}

TEST(Log, StructuredLine) {
  const std::string line = formatLogLine(LogLevel::kWarn, "sim", "two\nlines");
  // [YYYY-MM-DDTHH:MM:SS.uuuuuuZ] [WARN] [sim] two lines
  ASSERT_GE(line.size(), 30u);
  EXPECT_EQ(line[0], '[');
  EXPECT_EQ(line[11], 'T');
  EXPECT_EQ(line[27], 'Z');
  EXPECT_NE(line.find("] [WARN] [sim] two lines"), std::string::npos) << line;
  EXPECT_EQ(parseLogLevel("debug"), LogLevel::kDebug);
  EXPECT_THROW(parseLogLevel("loud"), std::invalid_argument);
}

TEST(Time, SplitsNanoseconds) {
  auto t = toTimeMsg(1'500'000'000LL);
  EXPECT_EQ(t.sec(), 1);
  EXPECT_EQ(t.nanosec(), 500'000'000u);
  auto n = toTimeMsg(-1);
  EXPECT_EQ(n.sec(), -1);
  EXPECT_EQ(n.nanosec(), 999'999'999u);
  EXPECT_EQ(toNs(n), -1);
  EXPECT_GT(nowNs(), 1'600'000'000'000'000'000LL);
}

TEST(Messages, RegisteredNamesFollowRos2) {
  EXPECT_STREQ(pronk::msgs::MsgTraits<pronk_msgs::msg::JointState>::kDdsName,
               "pronk_msgs::msg::dds_::JointState_");
  pronk_msgs::msg::JointStatePubSubType ts;
  EXPECT_STREQ(ts.getName(), "pronk_msgs::msg::dds_::JointState_");
  pronk_msgs::srv::Episode_RequestPubSubType es;
  EXPECT_STREQ(es.getName(), "pronk_msgs::srv::dds_::Episode_Request_");
  lifecycle_msgs::srv::ChangeState_ResponsePubSubType cs;
  EXPECT_STREQ(cs.getName(), "lifecycle_msgs::srv::dds_::ChangeState_Response_");
  EXPECT_EQ(pronk::msgs::rosToDdsTypeName("pronk_msgs/msg/Plan"), "pronk_msgs::msg::dds_::Plan_");
  EXPECT_EQ(pronk::msgs::ddsToRosTypeName("pronk_msgs::msg::dds_::Plan_"), "pronk_msgs/msg/Plan");
  EXPECT_EQ(pronk::msgs::ddsToRosTypeName("HelloWorld"), "HelloWorld");
  EXPECT_THROW(pronk::msgs::rosToDdsTypeName("Plan"), std::invalid_argument);
  for (const auto& t : pronk::msgs::allTypes()) {
    EXPECT_EQ(pronk::msgs::rosToDdsTypeName(t.ros_name), t.dds_name);
    EXPECT_EQ(pronk::msgs::findType(t.ros_name), &t);
    std::unique_ptr<eprosima::fastdds::dds::TopicDataType> type(t.create_type_support());
    EXPECT_EQ(std::string(type->getName()), t.dds_name);
  }
  EXPECT_EQ(pronk::msgs::findType("pronk_msgs/msg/Nope"), nullptr);
}

// The vendored ROS 2 packages (idl/std_msgs, sensor_msgs, ...) give ROS's own type names and
// wire bytes, and coexist with pronk_msgs types of the same short name.
TEST(Messages, VendoredRosInterfacesHaveRosNamesAndWireFormat) {
  EXPECT_STREQ(pronk::msgs::MsgTraits<sensor_msgs::msg::JointState>::kDdsName,
               "sensor_msgs::msg::dds_::JointState_");
  EXPECT_STREQ(pronk::msgs::MsgTraits<pronk_msgs::msg::JointState>::kDdsName,
               "pronk_msgs::msg::dds_::JointState_");
  EXPECT_STREQ(pronk::msgs::MsgTraits<diagnostic_msgs::msg::KeyValue>::kRosName,
               "diagnostic_msgs/msg/KeyValue");
  for (const char* n :
       {"std_msgs/msg/Header", "std_msgs/msg/String", "geometry_msgs/msg/TransformStamped",
        "tf2_msgs/msg/TFMessage", "diagnostic_msgs/msg/DiagnosticArray",
        "rmw_dds_common/msg/ParticipantEntitiesInfo"}) {
    EXPECT_NE(pronk::msgs::findType(n), nullptr) << n;
  }
  // std_msgs/String "hi": CDR little-endian header, uint32 length 3 (with NUL), "hi\0".
  std_msgs::msg::String str;
  str.data("hi");
  EXPECT_EQ(pronk::msgs::toCdr(str), (std::vector<uint8_t>{0, 1, 0, 0, 3, 0, 0, 0, 'h', 'i', 0}));
  // Jazzy Gid: 16 bytes, no length prefix.
  rmw_dds_common::msg::Gid gid;
  EXPECT_EQ(pronk::msgs::toCdr(gid).size(), 4u + 16u);
  tf2_msgs::msg::TFMessage tf;
  tf.transforms().resize(1);
  tf.transforms()[0].header().frame_id("odom");
  tf.transforms()[0].child_frame_id("trunk");
  tf.transforms()[0].transform().translation().z(0.3);
  tf.transforms()[0].transform().rotation().w(1.0);
  EXPECT_TRUE(pronk::msgs::fromCdr<tf2_msgs::msg::TFMessage>(pronk::msgs::toCdr(tf)) == tf);
  // The definition text (rosbag2 / MCAP) carries the nested ROS types.
  const std::string def = pronk::msgs::findType("tf2_msgs/msg/TFMessage")->definition;
  EXPECT_NE(def.find("MSG: geometry_msgs/TransformStamped"), std::string::npos);
  EXPECT_NE(def.find("MSG: std_msgs/Header"), std::string::npos);
}

TEST(Messages, CdrRoundTripAndYaml) {
  pronk_msgs::msg::JointState js;
  js.stamp(toTimeMsg(3'000'000'001LL));
  js.seq(42);
  js.position()[0] = 0.5;
  js.position()[11] = -1.25;
  js.temperature()[3] = 40.5f;
  js.status()[2] = pronk_msgs::msg::JointState_Constants::STATUS_OVER_TEMPERATURE;
  const std::vector<uint8_t> bytes = pronk::msgs::toCdr(js);
  ASSERT_GE(bytes.size(), 4u);
  EXPECT_EQ(bytes[0], 0);
  EXPECT_EQ(bytes[1], 1);  // CDR_LE
  EXPECT_TRUE(pronk::msgs::fromCdr<pronk_msgs::msg::JointState>(bytes) == js);

  std::ostringstream os;
  pronk::msgs::findType("pronk_msgs/msg/JointState")->print_yaml(bytes.data(), bytes.size(), os);
  const std::string y = os.str();
  EXPECT_NE(y.find("stamp:\n  sec: 3\n  nanosec: 1\n"), std::string::npos) << y;
  EXPECT_NE(y.find("seq: 42\n"), std::string::npos) << y;
  EXPECT_NE(y.find("position: [0.5, 0.0, 0.0"), std::string::npos) << y;
  EXPECT_NE(y.find("-1.25]"), std::string::npos) << y;
  EXPECT_NE(y.find("status: [0, 0, 1, 0"), std::string::npos) << y;
  // Parses as YAML with the same values.
  YAML::Node n = YAML::Load(y);
  EXPECT_DOUBLE_EQ(n["position"][11].as<double>(), -1.25);
  EXPECT_EQ(n["stamp"]["sec"].as<int>(), 3);

  // Truncated data is an error, not garbage.
  std::vector<uint8_t> cut(bytes.begin(), bytes.begin() + 20);
  EXPECT_THROW(
      pronk::msgs::findType("pronk_msgs/msg/JointState")->print_yaml(cut.data(), cut.size(), os),
      std::runtime_error);

  pronk_msgs::msg::Diagnostics d;
  d.component_name("sim");
  d.level(pronk_msgs::msg::Diagnostics_Constants::LEVEL_WARN);
  pronk_msgs::msg::KeyValue kv;
  kv.key("rate_hz");
  kv.value("998.5");
  d.values().push_back(kv);
  const auto db = pronk::msgs::toCdr(d);
  std::ostringstream ds;
  pronk::msgs::findType("pronk_msgs::msg::dds_::Diagnostics_")
      ->print_yaml(db.data(), db.size(), ds);
  YAML::Node dn = YAML::Load(ds.str());
  EXPECT_EQ(dn["component_name"].as<std::string>(), "sim");
  EXPECT_EQ(dn["level"].as<int>(), 1);
  EXPECT_EQ(dn["values"][0]["key"].as<std::string>(), "rate_hz");
}

TEST(Messages, DefinitionTextIncludesDependencies) {
  const auto* t = pronk::msgs::findType("pronk_msgs/msg/Plan");
  ASSERT_NE(t, nullptr);
  EXPECT_NE(t->definition.find("PlanParams params"), std::string::npos);
  EXPECT_NE(t->definition.find("MSG: pronk_msgs/PlanParams"), std::string::npos);
  EXPECT_NE(t->definition.find("MSG: builtin_interfaces/Time"), std::string::npos);
  EXPECT_NE(t->definition.find(std::string(80, '=')), std::string::npos);
}

#include "pronk/services/convert.hpp"

namespace {
pronk::Plan smallPlan() {
  pronk::Plan p;
  p.case_name = "elastic";
  p.N = 4;
  p.n_td = 1;
  p.n_to = 3;
  p.h = 0.1;
  p.params.k_Nm_per_rad = {10, 20, 30, 40};
  p.params.theta0_rad = {0.7, -1.5, 0.7, -1.5};
  for (int k = 0; k <= p.N; ++k) {
    p.t.push_back(0.1 * k);
    p.x.push_back({0.1 * k, 0.3, 0.01 * k, 1.0, -0.1 * k, 0.2});
    p.joint_angles.push_back(k >= 1 && k <= 3
                                 ? std::optional<pronk::SagittalInput>({0.5, -1.0, 0.6, -1.1})
                                 : std::nullopt);
  }
  for (int k = 0; k < p.N; ++k) p.u.push_back({1.0 * k, -2.0, 3.0, -4.0 * k});
  p.cot = 0.4;
  p.energy_J = 12.5;
  p.solver.status = "converged";
  p.solver.iterations = 17;
  return p;
}
}  // namespace

TEST(Convert, PlanRoundTripAndBoundaryChecks) {
  const pronk::Plan p = smallPlan();
  const pronk_msgs::msg::Plan m = toMsg(p);
  EXPECT_EQ(m.x().size(), 5u * 6u);
  EXPECT_EQ(m.u().size(), 4u * 4u);
  EXPECT_FALSE(m.joint_angles_valid()[0]);
  EXPECT_TRUE(m.joint_angles_valid()[2]);
  const pronk::Plan q = fromMsg(m);
  EXPECT_EQ(pronk::planToJson(q), pronk::planToJson(p));

  auto expectError = [](pronk_msgs::msg::Plan bad, const std::string& field) {
    try {
      fromMsg(bad);
      ADD_FAILURE() << "accepted bad " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  pronk_msgs::msg::Plan bad = m;
  bad.x()[7] = std::nan("");
  expectError(bad, "Plan.x[7]");
  bad = m;
  bad.u().pop_back();
  expectError(bad, "Plan.u");
  bad = m;
  bad.params().m_kg(INFINITY);
  expectError(bad, "Plan.params.m_kg");
  bad = m;
  bad.t_s()[2] = bad.t_s()[1];
  expectError(bad, "plan.t");  // Plan::validate: must increase
  bad = m;
  bad.n_nodes(0);
  expectError(bad, "Plan.n_nodes");
}

TEST(Convert, FeedforwardRoundTripEvaluatesIdentically) {
  pronk::FeedforwardProfile p;
  p.t_touchdown_s = 0.05;
  p.t_takeoff_s = 0.2;
  p.variance_s2 = 4e-4;
  p.means_s = pronk::FeedforwardProfile::evenlySpacedMeans(0.05, 0.2, 8);
  for (std::size_t i = 0; i < p.means_s.size(); ++i)
    p.weights.push_back(0.1 * static_cast<double>(i) - 0.3);
  p.nominal_dt_s = 0.01;
  for (int k = 0; k < 30; ++k) p.nominal_Nm.push_back({0.1 * k, -0.2 * k, 1.0, -1.0});
  const pronk::FeedforwardProfile q = fromMsg(toMsg(p));
  for (double t = 0.0; t < 0.35; t += 0.0037) {
    const auto a = p.evaluate(t);
    const auto b = q.evaluate(t);
    for (int i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(a[i], b[i]) << "t=" << t;
  }
  auto m = toMsg(p);
  m.weights().pop_back();
  EXPECT_THROW(fromMsg(m), std::invalid_argument);
  m = toMsg(p);
  m.nominal_torque().pop_back();
  EXPECT_THROW(fromMsg(m), std::invalid_argument);
  m = toMsg(p);
  m.means_s()[3] = std::nan("");
  try {
    fromMsg(m);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("FeedforwardProfile.means_s[3]"), std::string::npos)
        << e.what();
  }
  m = toMsg(p);
  m.variance_s2(-1.0);
  EXPECT_THROW(fromMsg(m), std::invalid_argument);
}

#include "pronk/services/discovery_info.hpp"

// ros_discovery_info CDR: the hand-written encoder matches the fastddsgen type of the vendored
// (Jazzy, 16-byte Gid) rmw_dds_common message byte for byte, and the Humble layout differs.
TEST(DiscoveryInfo, EncodingMatchesGeneratedTypeAndGidSizeIsASetting) {
  ParticipantEntities info;
  info.gid.assign(16, 0);
  info.gid[0] = 1;
  info.gid[15] = 0xc1;
  NodeEntities n;
  n.node_namespace = "/pronk";
  n.node_name = "sim";
  n.writer_gids.push_back(std::vector<uint8_t>(16, 7));
  n.reader_gids.push_back(std::vector<uint8_t>(16, 9));
  n.reader_gids.push_back(std::vector<uint8_t>(16, 10));
  info.nodes.push_back(n);
  const std::vector<uint8_t> mine = encodeParticipantEntities(info, kGidSizeJazzy);

  rmw_dds_common::msg::ParticipantEntitiesInfo gen;
  std::copy(info.gid.begin(), info.gid.end(), gen.gid().data().begin());
  gen.node_entities_info_seq().resize(1);
  auto& g = gen.node_entities_info_seq()[0];
  g.node_namespace("/pronk");
  g.node_name("sim");
  g.writer_gid_seq().resize(1);
  g.writer_gid_seq()[0].data().fill(7);
  g.reader_gid_seq().resize(2);
  g.reader_gid_seq()[0].data().fill(9);
  g.reader_gid_seq()[1].data().fill(10);
  std::vector<uint8_t> theirs = pronk::msgs::toCdr(gen);
  // fastcdr may pad the payload to a multiple of 4; the message bytes must be identical.
  ASSERT_GE(theirs.size(), mine.size());
  EXPECT_TRUE(std::equal(mine.begin(), mine.end(), theirs.begin()));

  auto back = decodeParticipantEntities(theirs, kGidSizeJazzy);
  ASSERT_TRUE(back.has_value());
  ASSERT_EQ(back->nodes.size(), 1u);
  EXPECT_EQ(back->nodes[0].node_namespace, "/pronk");
  EXPECT_EQ(back->nodes[0].node_name, "sim");
  EXPECT_EQ(back->nodes[0].reader_gids.size(), 2u);
  EXPECT_EQ(back->nodes[0].writer_gids[0], std::vector<uint8_t>(16, 7));

  // Humble: 24-byte gids, zero padded; decodable only with the right size.
  ParticipantEntities h = info;
  for (auto* g24 :
       {&h.gid, &h.nodes[0].writer_gids[0], &h.nodes[0].reader_gids[0], &h.nodes[0].reader_gids[1]})
    g24->resize(24, 0);
  const std::vector<uint8_t> humble = encodeParticipantEntities(h, kGidSizeHumble);
  EXPECT_EQ(humble.size(), mine.size() + 8 + 3 * 8);
  EXPECT_FALSE(decodeParticipantEntities(humble, kGidSizeJazzy).has_value());
  std::size_t size = 0;
  auto any = decodeParticipantEntitiesAnyGid(humble, &size);
  ASSERT_TRUE(any.has_value());
  EXPECT_EQ(size, kGidSizeHumble);
  EXPECT_EQ(any->nodes[0].node_name, "sim");
  EXPECT_THROW(encodeParticipantEntities(info, kGidSizeHumble), std::invalid_argument);

  // Truncated or garbage bytes are rejected, not read past the end.
  for (std::size_t cut = 0; cut + 4 < mine.size(); ++cut) {
    std::vector<uint8_t> t(mine.begin(), mine.begin() + static_cast<std::ptrdiff_t>(cut));
    EXPECT_FALSE(decodeParticipantEntities(t, kGidSizeJazzy).has_value()) << cut;
  }

  EXPECT_EQ(gidSizeForDistro("humble"), 24u);
  EXPECT_EQ(gidSizeForDistro("jazzy"), 16u);
  EXPECT_THROW(gidSizeForDistro("foxy"), std::invalid_argument);
  // Fast DDS GUID_t text, as in EndpointInfo::guid
  EXPECT_EQ(gidToGuidString(info.gid), "01.00.00.00.00.00.00.00.00.00.00.00|0.0.0.c1");
}

#include "pronk/services/discovery_range.hpp"
#include "pronk/services/ros_args.hpp"

// rcl's --ros-args syntax: sections, remap rules, special rules, errors naming the argument.
TEST(RosArgs, ParsesSectionsAndKeepsProgramArguments) {
  std::vector<std::string> rest;
  const RosArgs a = parseRosArgs({"pronk-sim",
                                  "--config",
                                  "x.yaml",
                                  "--ros-args",
                                  "-r",
                                  "__ns:=/robot2",
                                  "-r",
                                  "sim:__node:=plant",
                                  "--remap",
                                  "joint_states:=/raw",
                                  "-r",
                                  "learner:~/status:=st",
                                  "--params-file",
                                  "p.yaml",
                                  "-p",
                                  "rate_hz:=500",
                                  "--log-level",
                                  "debug",
                                  "--",
                                  "--fast",
                                  "--ros-args",
                                  "-e",
                                  "/pronk/sim"},
                                 &rest);
  EXPECT_EQ(rest, (std::vector<std::string>{"pronk-sim", "--config", "x.yaml", "--fast"}));
  ASSERT_EQ(a.namespaces.size(), 1u);
  EXPECT_EQ(a.namespaces[0].to, "/robot2");
  ASSERT_EQ(a.node_names.size(), 1u);
  EXPECT_EQ(a.node_names[0].node, "sim");
  EXPECT_EQ(a.node_names[0].to, "plant");
  ASSERT_EQ(a.remaps.size(), 2u);
  EXPECT_EQ(a.params_files, std::vector<std::string>{"p.yaml"});
  ASSERT_EQ(a.params.size(), 1u);
  EXPECT_EQ(a.params[0].second, "500");
  EXPECT_EQ(*a.log_level, "debug");
  EXPECT_EQ(*a.enclave, "/pronk/sim");

  EXPECT_EQ(remappedNodeName(a, "sim"), "plant");
  EXPECT_EQ(remappedNodeName(a, "learner"), "learner");
  EXPECT_EQ(remappedNamespace(a, "learner", "/pronk"), "/robot2");
  // Relative rule expanded against the node: matches /robot2/joint_states, not /pronk/...
  EXPECT_EQ(remapName(a, "/robot2/joint_states", "plant", "/robot2"), "/raw");
  EXPECT_EQ(remapName(a, "/pronk/joint_states", "plant", "/robot2"), "/pronk/joint_states");
  // Node-specific rule with ~ and a relative target.
  EXPECT_EQ(remapName(a, "/robot2/learner/status", "learner", "/robot2"), "/robot2/st");
  EXPECT_EQ(remapName(a, "/robot2/plant/status", "plant", "/robot2"), "/robot2/plant/status");

  for (const std::vector<std::string>& bad :
       std::vector<std::vector<std::string>>{{"x", "--ros-args", "-r"},
                                             {"x", "--ros-args", "-r", "a=b"},
                                             {"x", "--ros-args", "-r", "a:="},
                                             {"x", "--ros-args", "-r", "__ns:=relative"},
                                             {"x", "--ros-args", "-r", "__node:=9bad"},
                                             {"x", "--ros-args", "-r", "__foo:=x"},
                                             {"x", "--ros-args", "-r", "a//b:=c"},
                                             {"x", "--ros-args", "--log-level", "loud"},
                                             {"x", "--ros-args", "--bogus"}}) {
    EXPECT_THROW(parseRosArgs(bad, nullptr), std::invalid_argument) << bad.back();
  }
  try {
    parseRosArgs({"x", "--ros-args", "--bogus"}, nullptr);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--bogus"), std::string::npos);
  }
}

TEST(RosArgs, InitStripsRosArgumentsFromArgv) {
  std::vector<std::string> store = {"prog", "--config",        "c.yaml", "--ros-args",
                                    "-r",   "__node:=renamed", "--",     "tail"};
  std::vector<char*> argv;
  for (auto& s : store) argv.push_back(s.data());
  argv.push_back(nullptr);
  int argc = static_cast<int>(store.size());
  init(argc, argv.data(), "/pronk");
  ASSERT_EQ(argc, 4);
  EXPECT_STREQ(argv[1], "--config");
  EXPECT_STREQ(argv[2], "c.yaml");
  EXPECT_STREQ(argv[3], "tail");
  EXPECT_EQ(argv[4], nullptr);
  EXPECT_EQ(processDefaultNamespace(), "/pronk");
  EXPECT_EQ(remappedNodeName(globalRosArgs(), "anything"), "renamed");
  setGlobalRosArgs(RosArgs{}, "/");  // leave the process as other tests expect it
  EXPECT_EQ(processDefaultNamespace(), "/");
}

TEST(DiscoveryRange, ParsesRosValues) {
  EXPECT_EQ(*parseDiscoveryRange("LOCALHOST"), DiscoveryRange::kLocalhost);
  EXPECT_EQ(*parseDiscoveryRange("SUBNET"), DiscoveryRange::kSubnet);
  EXPECT_EQ(*parseDiscoveryRange("SYSTEM_DEFAULT"), DiscoveryRange::kSubnet);
  EXPECT_EQ(*parseDiscoveryRange("OFF"), DiscoveryRange::kOff);
  EXPECT_FALSE(parseDiscoveryRange("").has_value());
  EXPECT_THROW(parseDiscoveryRange("localhost"), std::invalid_argument);
}
