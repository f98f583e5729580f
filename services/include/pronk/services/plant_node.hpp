// The part both plant nodes share (pronk-sim-node realtime's SimPlantNode and pronk-hw-bridge's
// HwBridgeNode; docs/architecture.md "Plant contract"): the lifecycle transitions each must
// implement, the merged /pronk/estop state per source, and the rate-limited warnings.
#pragma once

#include <chrono>
#include <cstddef>
#include <map>
#include <mutex>
#include <string>

#include "pronk/common/plant.hpp"
#include "pronk/services/lifecycle.hpp"

namespace pronk_msgs::msg {
class EStop;
}

namespace pronk::services {

class PlantNode : public LifecycleNode {
 public:
  using LifecycleNode::LifecycleNode;

 protected:
  // configure = plant up and topics created with the motors (or the sim's law) in standby;
  // activate = execute fresh commands; deactivate = damping; cleanup = plant and topics gone.
  CallbackReturn onConfigure() override = 0;
  CallbackReturn onActivate() override = 0;
  CallbackReturn onDeactivate() override = 0;
  CallbackReturn onCleanup() override = 0;
  CallbackReturn onShutdown() override = 0;
  CallbackReturn onError() override = 0;

  /// Warns at most once per second per key; the next line says how many were suppressed.
  void warnLimited(const std::string& key, const std::string& msg);
  /// Logs a rejected /pronk/feedforward (rate-limited per reason); the caller counts it.
  void warnFeedforwardRejected(FeedforwardReject reason, const std::string& what);

  /// The e-stop is engaged while any source's latest /pronk/estop sample is engaged.
  struct EstopState {
    bool engaged = false;  ///< merged state after this sample
    bool was = false;      ///< merged state before it
  };
  /// Records m's source state and logs an engage or release edge (release_note appended).
  EstopState recordEstop(const pronk_msgs::msg::EStop& m, const std::string& release_note = "");
  void clearEstopSources();
  /// Sources heard from (one per matched publisher when every latched sample has arrived).
  std::size_t estopSourceCount() const;
  /// "'a', 'b'" for the sources now engaged, empty if none.
  std::string estopEngagedBy() const;

 private:
  mutable std::mutex estop_mu_;
  std::map<std::string, bool> estop_sources_;

  struct RateLimit {
    std::chrono::steady_clock::time_point last{};
    std::uint64_t suppressed = 0;
    bool logged = false;
  };
  std::mutex log_mu_;
  std::map<std::string, RateLimit> log_limits_;
};

}  // namespace pronk::services
