// Test publisher: JointState on /pronk/joint_states (sensor-data QoS) at RATE Hz until SIGTERM,
// and a latched EStop on /pronk/estop. Usage: dds_talker [RATE_HZ]
#include <cstdio>
#include <cstdlib>

#include "pronk/runtime/runtime.hpp"

int main(int argc, char** argv) {
  pronk::rt::installSignalHandlers();
  const double rate = argc > 1 ? std::atof(argv[1]) : 100.0;
  if (!(rate > 0.0 && rate <= 10000.0)) {
    std::fprintf(stderr, "dds_talker: RATE_HZ must be in (0, 10000]\n");
    return 2;
  }
  try {
    pronk::rt::Node node("dds_talker");
    auto pub = node.createPublisher<pronk_msgs::msg::JointState>("/pronk/joint_states",
                                                                 pronk::rt::Qos::SensorData());
    auto estop =
        node.createPublisher<pronk_msgs::msg::EStop>("/pronk/estop", pronk::rt::Qos::Latched());
    pronk_msgs::msg::EStop e;
    e.stamp(pronk::rt::now());
    e.engaged(false);
    e.source("dds_talker");
    estop->publish(e);
    pronk_msgs::msg::JointState js;
    const auto period = std::chrono::nanoseconds(static_cast<int64_t>(1e9 / rate));
    auto next = std::chrono::steady_clock::now();
    while (!pronk::rt::shutdownRequested()) {
      js.stamp(pronk::rt::now());
      js.seq(js.seq() + 1);
      for (int i = 0; i < 12; ++i)
        js.position()[i] = 0.01 * i + 1e-3 * static_cast<double>(js.seq() % 100);
      pub->publish(js);
      next += period;
      std::this_thread::sleep_until(next);
    }
  } catch (const std::invalid_argument& ex) {
    std::fprintf(stderr, "dds_talker: error: %s\n", ex.what());
    return 2;
  }
  return 0;
}
