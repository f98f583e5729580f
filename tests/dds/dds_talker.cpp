// Test publisher: JointState on /pronk/joint_states (sensor-data QoS) at RATE Hz until SIGTERM,
// a latched EStop on /pronk/estop, and sensor_msgs/JointState on /joint_states (ROS 2 tools'
// topic, 12 URDF joint names) at the same rate. Usage: dds_talker [RATE_HZ]
#include <cstdio>
#include <cstdlib>

#include "pronk/common/cli.hpp"
#include "pronk/services/ros_args.hpp"
#include "pronk/services/runtime.hpp"

int main(int argc, char** argv) {
  pronk::services::installSignalHandlers();
  try {
    pronk::services::init(argc, argv, "/");  // --ros-args; this test node stays in "/" by default
  } catch (const std::invalid_argument& ex) {
    std::fprintf(stderr, "dds_talker: error: %s\n", ex.what());
    return 2;
  }
  CLI::App app{"Publishes test JointStates and a latched EStop until SIGTERM.", "dds_talker"};
  double rate = 100.0;
  app.add_option("rate_hz", rate, "publication rate [Hz]")->check(pronk::cli::positiveUpTo(10000));
  if (auto rc = pronk::cli::parse(app, argc, argv)) return *rc;
  try {
    pronk::services::Node node("dds_talker");
    auto pub = node.createPublisher<pronk_msgs::msg::JointState>(
        "/pronk/joint_states", pronk::services::Qos::SensorData());
    auto estop = node.createPublisher<pronk_msgs::msg::EStop>("/pronk/estop",
                                                              pronk::services::Qos::Latched());
    pronk_msgs::msg::EStop e;
    e.stamp(pronk::services::now());
    e.engaged(false);
    e.source("dds_talker");
    estop->publish(e);
    auto ros_js = node.createPublisher<sensor_msgs::msg::JointState>(
        "/joint_states", pronk::services::Qos::SensorData());
    sensor_msgs::msg::JointState sj;
    for (const char* leg : {"FR", "FL", "RR", "RL"})
      for (const char* j : {"hip", "thigh", "calf"})
        sj.name().push_back(std::string(leg) + "_" + j + "_joint");
    sj.header().frame_id("");
    sj.position().resize(12);
    pronk_msgs::msg::JointState js;
    const auto period = std::chrono::nanoseconds(static_cast<int64_t>(1e9 / rate));
    auto next = std::chrono::steady_clock::now();
    while (!pronk::services::shutdownRequested()) {
      js.stamp(pronk::services::now());
      js.seq(js.seq() + 1);
      for (int i = 0; i < 12; ++i)
        js.position()[i] = 0.01 * i + 1e-3 * static_cast<double>(js.seq() % 100);
      pub->publish(js);
      sj.header().stamp(js.stamp());
      for (int i = 0; i < 12; ++i) sj.position()[static_cast<std::size_t>(i)] = js.position()[i];
      ros_js->publish(sj);
      next += period;
      std::this_thread::sleep_until(next);
    }
  } catch (const std::invalid_argument& ex) {
    std::fprintf(stderr, "dds_talker: error: %s\n", ex.what());
    return 2;
  }
  return 0;
}
