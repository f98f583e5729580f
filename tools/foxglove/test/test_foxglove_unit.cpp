// pronk::foxglove units: binary frame layout, JSON operations, ros2msg schema text built
// independently from the .msg files in idl/, and the WebSocket server on loopback (subprotocol
// check, serverInfo/advertise order, subscribe -> Message Data with the subscription id,
// unsubscribe, client publishing refused without the capability).
#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <websocketpp/client.hpp>
#include <websocketpp/config/asio_no_tls_client.hpp>

#include "pronk/foxglove/protocol.hpp"
#include "pronk/foxglove/schema.hpp"
#include "pronk/foxglove/server.hpp"
#include "pronk/msgs/type_registry.hpp"

using namespace pronk::foxglove;
using namespace std::chrono_literals;

namespace {
std::string readFile(const std::string& p) {
  std::ifstream f(p);
  EXPECT_TRUE(f.good()) << p;
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}
const std::string kSep = "\n" + std::string(80, '=') + "\n";
}  // namespace

TEST(FoxgloveProtocol, MessageDataFrameIsLittleEndianWithSubscriptionIdAndTimestamp) {
  const uint8_t payload[] = {0x00, 0x01, 0x00, 0x00, 0xAB};
  const auto f = messageDataFrame(0x04030201u, 0x0807060504030201ull, payload, sizeof payload);
  ASSERT_EQ(f.size(), 13u + 5u);
  EXPECT_EQ(f[0], 0x01);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(f[1 + i], i + 1);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(f[5 + i], i + 1);
  EXPECT_EQ(f[13], 0x00);
  EXPECT_EQ(f[14], 0x01);  // CDR_LE encapsulation header forwarded unchanged
  EXPECT_EQ(f[17], 0xAB);
  const auto t = timeFrame(1000000001ull);
  ASSERT_EQ(t.size(), 9u);
  EXPECT_EQ(t[0], 0x02);
  EXPECT_EQ(t[1], 0x01);
  EXPECT_EQ(t[4], 0x3B);  // 1000000001 = 0x3B9ACA01
}

TEST(FoxgloveProtocol, ClientMessageParsingRejectsShortAndUnknownFrames) {
  const uint8_t ok[] = {0x01, 7, 0, 0, 0, 0x00, 0x01, 0x00, 0x00};
  ClientMessage m;
  std::string err;
  ASSERT_TRUE(parseClientMessage(ok, sizeof ok, m, err));
  EXPECT_EQ(m.channel_id, 7u);
  EXPECT_EQ(m.size, 4u);
  EXPECT_FALSE(parseClientMessage(ok, 4, m, err));
  EXPECT_NE(err.find("shorter"), std::string::npos);
  const uint8_t svc[] = {0x02, 1, 0, 0, 0, 1, 0, 0, 0};
  EXPECT_FALSE(parseClientMessage(svc, sizeof svc, m, err));
  EXPECT_NE(err.find("opcode 2"), std::string::npos);
}

TEST(FoxgloveProtocol, AdvertiseAndServerInfoCarryTheSpecFields) {
  Channel c;
  c.id = 3;
  c.topic = "/pronk/estop";
  c.schema_name = "pronk_msgs/msg/EStop";
  c.schema = "bool engaged\n";
  const auto j = nlohmann::json::parse(advertiseJson({c}));
  EXPECT_EQ(j["op"], "advertise");
  EXPECT_EQ(j["channels"][0]["id"], 3);
  EXPECT_EQ(j["channels"][0]["encoding"], "cdr");
  EXPECT_EQ(j["channels"][0]["schemaEncoding"], "ros2msg");
  EXPECT_EQ(j["channels"][0]["schema"], "bool engaged\n");
  ServerInfo si;
  si.name = "pronk";
  si.capabilities = {"time"};
  const auto s = nlohmann::json::parse(serverInfoJson(si));
  EXPECT_EQ(s["op"], "serverInfo");
  EXPECT_EQ(s["capabilities"], nlohmann::json::array({"time"}));
  EXPECT_TRUE(s["supportedEncodings"].is_array());
  const auto st = nlohmann::json::parse(statusJson(kStatusError, "x"));
  EXPECT_EQ(st["level"], 2);
}

// The schema is the root .msg verbatim, then each dependency after 80 '=' and "MSG: pkg/Type".
TEST(FoxgloveSchema, JointStateIsItsMsgFileThenBuiltinTime) {
  const std::string expected = readFile(PRONK_IDL_DIR "/pronk_msgs/msg/JointState.msg") + kSep +
                               "MSG: builtin_interfaces/Time\n" +
                               readFile(PRONK_IDL_DIR "/builtin_interfaces/msg/Time.msg");
  const Schema s = schemaFor("pronk_msgs::msg::dds_::JointState_");
  EXPECT_EQ(s.name, "pronk_msgs/msg/JointState");
  EXPECT_EQ(s.encoding, "ros2msg");
  EXPECT_EQ(s.text, expected);
  EXPECT_EQ(schemaFor("pronk_msgs/msg/JointState").text, expected);
}

TEST(FoxgloveSchema, NestedDependenciesAppearOnceEach) {
  const Schema s = schemaFor("pronk_msgs/msg/Plan");
  ASSERT_FALSE(s.text.empty());
  for (const char* dep : {"MSG: pronk_msgs/PlanParams\n", "MSG: pronk_msgs/SolverInfo\n",
                          "MSG: builtin_interfaces/Time\n"}) {
    const auto first = s.text.find(dep);
    ASSERT_NE(first, std::string::npos) << dep;
    EXPECT_EQ(s.text.find(dep, first + 1), std::string::npos) << dep << " twice";
    EXPECT_EQ(s.text.compare(first - kSep.size(), kSep.size(), kSep), 0) << dep;
  }
  EXPECT_EQ(s.text.rfind(readFile(PRONK_IDL_DIR "/pronk_msgs/msg/Plan.msg"), 0), 0u);
}

TEST(FoxgloveSchema, EveryRegisteredMessageHasASchemaAndUnknownTypesGetNone) {
  for (const auto& t : pronk::msgs::allTypes()) {
    if (t.ros_name.find("/msg/") == std::string::npos) continue;
    // Empty text only for a message without fields (std_msgs/Empty, vendored from ROS 2).
    EXPECT_EQ(schemaFor(t.dds_name).text.empty(), t.definition.empty()) << t.ros_name;
  }
  // geometry_msgs/Twist is vendored now (idl/geometry_msgs): a type nobody registers instead.
  const Schema u = schemaFor("nonexistent_msgs::msg::dds_::Nope_");
  EXPECT_EQ(u.name, "nonexistent_msgs/msg/Nope");
  EXPECT_TRUE(u.text.empty());
  EXPECT_TRUE(u.encoding.empty());
}

// ---------------------------------------------------------------- server on loopback

namespace {
using WsClient = websocketpp::client<websocketpp::config::asio_client>;

struct TestClient {
  WsClient ws;
  std::thread io;
  websocketpp::connection_hdl hdl;
  std::mutex mu;
  std::condition_variable cv;
  std::vector<nlohmann::json> texts;
  std::vector<std::string> binaries;
  bool open = false, failed = false;

  explicit TestClient(uint16_t port, bool subprotocol = true) {
    ws.clear_access_channels(websocketpp::log::alevel::all);
    ws.clear_error_channels(websocketpp::log::elevel::all);
    ws.init_asio();
    websocketpp::lib::error_code ec;
    auto con = ws.get_connection("ws://127.0.0.1:" + std::to_string(port), ec);
    if (subprotocol) con->add_subprotocol(kSubprotocol);
    con->set_open_handler([this](websocketpp::connection_hdl) { set(open); });
    con->set_fail_handler([this](websocketpp::connection_hdl) { set(failed); });
    con->set_message_handler([this](websocketpp::connection_hdl, WsClient::message_ptr m) {
      std::lock_guard<std::mutex> lock(mu);
      if (m->get_opcode() == websocketpp::frame::opcode::text)
        texts.push_back(nlohmann::json::parse(m->get_payload()));
      else
        binaries.push_back(m->get_payload());
      cv.notify_all();
    });
    hdl = con->get_handle();
    ws.connect(con);
    io = std::thread([this] { ws.run(); });
  }
  ~TestClient() {
    websocketpp::lib::error_code ec;
    ws.close(hdl, websocketpp::close::status::normal, "", ec);
    std::this_thread::sleep_for(50ms);
    ws.stop();
    io.join();
  }
  void set(bool& flag) {
    std::lock_guard<std::mutex> lock(mu);
    flag = true;
    cv.notify_all();
  }
  template <typename Pred>
  bool waitFor(Pred p, std::chrono::milliseconds t = 3000ms) {
    std::unique_lock<std::mutex> lock(mu);
    return cv.wait_for(lock, t, p);
  }
  void send(const nlohmann::json& j) { ws.send(hdl, j.dump(), websocketpp::frame::opcode::text); }
};

template <typename Pred>
bool eventually(Pred p) {
  for (int i = 0; i < 300 && !p(); ++i) std::this_thread::sleep_for(10ms);
  return p();
}

ServerOptions loopback() {
  ServerOptions o;
  o.port = 0;
  o.log = [](const std::string&) {};
  return o;
}
}  // namespace

TEST(FoxgloveServer, RejectsClientsWithoutTheSubprotocol) {
  Server server(loopback());
  TestClient c(server.port(), /*subprotocol=*/false);
  EXPECT_TRUE(c.waitFor([&] { return c.failed || c.open; }));
  EXPECT_TRUE(c.failed);
  EXPECT_FALSE(c.open);
}

TEST(FoxgloveServer, ServerInfoThenAdvertiseThenSubscribedMessagesOnly) {
  Server server(loopback());
  Channel js;
  js.topic = "/pronk/joint_states";
  js.schema_name = "pronk_msgs/msg/JointState";
  const uint32_t a = server.addChannel(js);
  Channel bs = js;
  bs.topic = "/pronk/base_state";
  const uint32_t b = server.addChannel(bs);
  TestClient c(server.port());
  ASSERT_TRUE(c.waitFor([&] { return c.texts.size() >= 2; }));
  EXPECT_EQ(c.texts[0]["op"], "serverInfo");
  EXPECT_EQ(c.texts[0]["capabilities"], nlohmann::json::array());
  EXPECT_EQ(c.texts[1]["op"], "advertise");
  EXPECT_EQ(c.texts[1]["channels"].size(), 2u);

  c.send({{"op", "subscribe"}, {"subscriptions", {{{"id", 42}, {"channelId", a}}}}});
  ASSERT_TRUE(eventually([&] { return server.hasSubscribers(a); }));
  EXPECT_FALSE(server.hasSubscribers(b));
  auto payload = std::make_shared<const std::vector<uint8_t>>(std::vector<uint8_t>{0, 1, 0, 0, 9});
  server.publish(b, 5, payload);  // nobody subscribed: not sent
  server.publish(a, 123456789, payload);
  ASSERT_TRUE(c.waitFor([&] { return !c.binaries.empty(); }));
  std::this_thread::sleep_for(100ms);
  ASSERT_EQ(c.binaries.size(), 1u);
  const std::string& f = c.binaries[0];
  ASSERT_EQ(f.size(), 13u + 5u);
  EXPECT_EQ(uint8_t(f[0]), 0x01);
  EXPECT_EQ(uint8_t(f[1]), 42);  // subscription id, not the channel id
  EXPECT_EQ(uint8_t(f[5]), 123456789 & 0xFF);
  EXPECT_EQ(uint8_t(f[17]), 9);

  c.send({{"op", "unsubscribe"}, {"subscriptionIds", {42}}});
  EXPECT_TRUE(eventually([&] { return !server.hasSubscribers(a); }));
  server.publish(a, 1, payload);
  std::this_thread::sleep_for(100ms);
  EXPECT_EQ(c.binaries.size(), 1u);
  const auto st = server.stats();
  EXPECT_TRUE(st.empty());  // the subscription is gone
  EXPECT_EQ(server.totalSent(), 1u);
}

TEST(FoxgloveServer, ClientPublishAndUnknownChannelsGiveErrorStatus) {
  Server server(loopback());
  TestClient c(server.port());
  ASSERT_TRUE(c.waitFor([&] { return c.texts.size() >= 2; }));
  c.send({{"op", "subscribe"}, {"subscriptions", {{{"id", 1}, {"channelId", 77}}}}});
  c.send({{"op", "advertise"},
          {"channels",
           {{{"id", 1},
             {"topic", "/pronk/estop"},
             {"encoding", "cdr"},
             {"schemaName", "pronk_msgs/msg/EStop"}}}}});
  ASSERT_TRUE(c.waitFor([&] { return c.texts.size() >= 4; }));
  EXPECT_EQ(c.texts[2]["op"], "status");
  EXPECT_EQ(c.texts[2]["level"], kStatusError);
  EXPECT_NE(c.texts[2]["message"].get<std::string>().find("unknown channel 77"), std::string::npos);
  EXPECT_NE(c.texts[3]["message"].get<std::string>().find("client publishing is disabled"),
            std::string::npos);
}

TEST(FoxgloveServer, RemovedChannelIsUnadvertisedAndItsSubscriptionEnds) {
  Server server(loopback());
  Channel ch;
  ch.topic = "/x";
  const uint32_t id = server.addChannel(ch);
  TestClient c(server.port());
  ASSERT_TRUE(c.waitFor([&] { return c.texts.size() >= 2; }));
  c.send({{"op", "subscribe"}, {"subscriptions", {{{"id", 5}, {"channelId", id}}}}});
  ASSERT_TRUE(eventually([&] { return server.hasSubscribers(id); }));
  server.removeChannel(id);
  ASSERT_TRUE(c.waitFor([&] { return c.texts.size() >= 3; }));
  EXPECT_EQ(c.texts[2]["op"], "unadvertise");
  EXPECT_EQ(c.texts[2]["channelIds"], nlohmann::json::array({id}));
  EXPECT_FALSE(server.hasSubscribers(id));
}

TEST(FoxgloveServer, BadOptionsAndBusyPortsAreReported) {
  ServerOptions o = loopback();
  o.address = "localhost:1";
  EXPECT_THROW(Server s(o), std::invalid_argument);
  o = loopback();
  o.queue_size = 0;
  EXPECT_THROW(Server s(o), std::invalid_argument);
  Server first(loopback());
  o = loopback();
  o.port = first.port();
  try {
    Server second(o);
    ADD_FAILURE() << "second server on the same port";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(std::to_string(first.port())), std::string::npos);
  }
}
