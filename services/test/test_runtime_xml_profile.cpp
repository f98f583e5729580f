// FASTRTPS_DEFAULT_PROFILES_FILE is honoured by pronk::services::Context (issue #16): an XML
// default participant profile that disables shared memory and keeps only UDPv4 on 127.0.0.1 must be
// the participant's transport set, and user data between two processes must then really go over
// UDP.
//
// Behaviour check: inside a private network namespace (tests/netns_run.sh) the kernel's
// Udp InDatagrams counter (/proc/net/snmp) counts only this test's traffic. 1000 reliable samples
// between two processes raise it by >= 1000 over UDP; over shared memory (Fast DDS's built-in
// transports, no XML) by far less (discovery and heartbeats only).
//
// Run: test_runtime_xml_profile --gtest_filter=XmlProfile.UdpOnly* (writes and loads its own XML)
//      test_runtime_xml_profile --gtest_filter=XmlProfile.BuiltinDefault* (no XML: SHM + UDP)
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fstream>
#include <sstream>
#include <string>

#include "pronk/services/runtime.hpp"
#include "pronk/testing/udp_counters.hpp"

using namespace std::chrono_literals;
using pronk_msgs::msg::JointState;

namespace {

const char* g_self = nullptr;
constexpr int kSamples = 1000;

const char* kUdpOnlyXml = R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>udp_lo_only</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="udp_only" is_default_profile="true">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports><transport_id>udp_lo_only</transport_id></userTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
)";

long udpInDatagrams() { return pronk::testing::udpCounter("InDatagrams"); }

pronk::services::Qos qos() { return pronk::services::Qos::Default().keepLast(kSamples); }

// Child process: receives kSamples JointStates, exit code 0 when all arrived.
int runReceiver() {
  pronk::services::Node node("xml_profile_receiver");
  std::mutex m;
  std::condition_variable cv;
  int n = 0;
  auto sub =
      node.createSubscription<JointState>("/xml_profile/data", qos(), [&](const JointState&) {
        std::lock_guard<std::mutex> lock(m);
        ++n;
        cv.notify_all();
      });
  std::unique_lock<std::mutex> lock(m);
  cv.wait_for(lock, 30s, [&] { return n >= kSamples; });
  return n >= kSamples ? 0 : 1;
}

// Sends kSamples to a forked receiver; returns the rise of Udp InDatagrams meanwhile.
long udpDatagramsForBurst() {
  const long before = udpInDatagrams();
  EXPECT_GE(before, 0) << "cannot read /proc/net/snmp";
  const pid_t pid = fork();
  if (pid == 0) {
    execl(g_self, g_self, "--receiver", static_cast<char*>(nullptr));
    _exit(127);
  }
  {
    pronk::services::Node node("xml_profile_sender");
    auto pub = node.createPublisher<JointState>("/xml_profile/data", qos());
    EXPECT_TRUE(pub->waitForSubscriptions(1, 20s));
    std::this_thread::sleep_for(200ms);  // the receiver's reader matches our writer too
    JointState js;
    for (int i = 1; i <= kSamples; ++i) {
      js.seq(static_cast<uint64_t>(i));
      EXPECT_TRUE(pub->publish(js));
      std::this_thread::sleep_for(200us);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
        << "receiver did not get all " << kSamples << " samples";
  }
  return udpInDatagrams() - before;
}

TEST(XmlProfile, UdpOnlyProfileSetsParticipantTransportsAndCarriesData) {
  const std::string path = "/tmp/pronk_xml_profile_" + std::to_string(getpid()) + ".xml";
  {
    std::ofstream f(path);
    f << kUdpOnlyXml;
  }
  ASSERT_EQ(setenv("FASTRTPS_DEFAULT_PROFILES_FILE", path.c_str(), 1), 0);
  const long rise = []() -> long {
    pronk::services::Node node("xml_profile_probe");
    const auto& t = node.context().participant()->get_qos().transport();
    EXPECT_FALSE(t.use_builtin_transports) << "XML <useBuiltinTransports>false ignored";
    EXPECT_EQ(t.user_transports.size(), 1u) << "XML userTransports ignored (SHM still on?)";
    if (t.user_transports.size() == 1) {
      auto udp = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(
          t.user_transports[0]);
      EXPECT_TRUE(udp != nullptr) << "the only transport is not UDPv4";
      if (udp) {
        EXPECT_EQ(udp->interfaceWhiteList, std::vector<std::string>{"127.0.0.1"});
      }
    }
    return udpDatagramsForBurst();
  }();
  std::remove(path.c_str());
  EXPECT_GE(rise, kSamples) << "user data did not go over UDP";
}

TEST(XmlProfile, BuiltinDefaultUsesSharedMemoryBetweenProcesses) {
  ASSERT_EQ(std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE"), nullptr);
  pronk::services::Node node("xml_profile_probe");
  EXPECT_TRUE(node.context().participant()->get_qos().transport().use_builtin_transports);
  const long rise = udpDatagramsForBurst();
  EXPECT_LT(rise, kSamples / 2) << "user data went over UDP although SHM is available";
}

}  // namespace

int main(int argc, char** argv) {
  g_self = argv[0];
  if (argc >= 2 && std::strcmp(argv[1], "--receiver") == 0) return runReceiver();
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
