// Discovery-range probe: waits up to TIMEOUT_S for one latched EStop on /pronk/estop (dds_talker
// publishes it) and prints whether this process's context is loopback-only.
// Usage: dds_listen TIMEOUT_S. Exit 0 = received, 1 = nothing within the timeout, 2 = bad setup.
#include <cstdio>
#include <cstdlib>

#include "pronk/common/cli.hpp"
#include "pronk/services/runtime.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Waits for one latched EStop on /pronk/estop (discovery-range probe).",
               "dds_listen"};
  double timeout_s = 5.0;
  app.add_option("timeout_s", timeout_s, "how long to wait [s]")
      ->check(pronk::cli::positiveUpTo(3600));
  if (auto rc = pronk::cli::parse(app, argc, argv)) return *rc;
  try {
    pronk::services::Node node("dds_listen");
    std::printf("dds_listen: localhost_only %d\n", node.context().localhostOnly() ? 1 : 0);
    auto sub = node.createSubscription<pronk_msgs::msg::EStop>(
        "/pronk/estop", pronk::services::Qos::Latched(), nullptr);
    pronk_msgs::msg::EStop e;
    const auto deadline = std::chrono::steady_clock::now() +
                          std::chrono::milliseconds(static_cast<int>(1e3 * timeout_s));
    while (std::chrono::steady_clock::now() < deadline) {
      if (sub->waitForData(std::chrono::milliseconds(50)) && sub->take(e)) {
        std::printf("dds_listen: estop from %s\n", e.source().c_str());
        return 0;
      }
    }
    std::printf("dds_listen: nothing within %.1f s\n", timeout_s);
    return 1;
  } catch (const std::invalid_argument& ex) {
    std::fprintf(stderr, "dds_listen: error: %s\n", ex.what());
    return 2;
  }
}
