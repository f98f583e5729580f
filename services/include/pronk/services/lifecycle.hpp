// Managed node with the ROS 2 lifecycle (unconfigured, inactive, active, finalized).
// Transitions are callable remotely through lifecycle_msgs services
//   <node>/change_state (lifecycle_msgs/srv/ChangeState) and <node>/get_state (GetState),
// e.g. `ros2 service call /sim/change_state lifecycle_msgs/srv/ChangeState "{transition: {id:
// 1}}"`.
//
// Physical meaning (ros2_control): UNCONFIGURED = no resources; INACTIVE = configured,
// communication up, states published, commands ignored; ACTIVE = commands executed;
// FINALIZED = shut down, waiting for process exit.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "pronk/services/node.hpp"

namespace pronk::services {

enum class LifecycleState : uint8_t {
  kUnconfigured = 1,
  kInactive = 2,
  kActive = 3,
  kFinalized = 4,  // lifecycle_msgs/State ids
};
enum class Transition : uint8_t {
  kConfigure = 1,
  kCleanup = 2,
  kActivate = 3,
  kDeactivate = 4,
  kUnconfiguredShutdown = 5,
  kInactiveShutdown = 6,
  kActiveShutdown = 7,  // lifecycle_msgs/Transition ids
};
enum class CallbackReturn { kSuccess, kFailure, kError };

const char* toString(LifecycleState s);  //!< "unconfigured", ...
const char* toString(Transition t);      //!< "configure", ...
/// Parses "configure", "cleanup", "activate", "deactivate", "shutdown"; throws
/// std::invalid_argument.
Transition parseTransition(const std::string& label, LifecycleState from);

/// The pure state machine (no DDS), unit-testable. Returns the target state of `t` from `s`,
/// or std::nullopt when `t` is not valid in `s`.
std::optional<LifecycleState> transitionTarget(LifecycleState s, Transition t);

class LifecycleNode : public Node {
 public:
  explicit LifecycleNode(const std::string& name, const NodeOptions& options = {});
  ~LifecycleNode() override;

  LifecycleState state() const;
  /// Runs a transition locally (same logic as the change_state service). Returns true on success.
  /// On kFailure the node stays in its state; on kError or an exception on_error() runs and the
  /// node goes to UNCONFIGURED (on_error success) or FINALIZED.
  bool trigger(Transition t);
  bool configure() { return trigger(Transition::kConfigure); }
  bool activate() { return trigger(Transition::kActivate); }
  bool deactivate() { return trigger(Transition::kDeactivate); }
  bool cleanup() { return trigger(Transition::kCleanup); }
  /// Shutdown from whatever primary state the node is in (no-op when finalized).
  bool shutdown();

 protected:
  virtual CallbackReturn onConfigure() { return CallbackReturn::kSuccess; }
  virtual CallbackReturn onActivate() { return CallbackReturn::kSuccess; }
  virtual CallbackReturn onDeactivate() { return CallbackReturn::kSuccess; }
  virtual CallbackReturn onCleanup() { return CallbackReturn::kSuccess; }
  virtual CallbackReturn onShutdown() { return CallbackReturn::kSuccess; }
  virtual CallbackReturn onError() { return CallbackReturn::kSuccess; }

 private:
  struct Services;
  mutable std::mutex mutex_;
  LifecycleState state_ = LifecycleState::kUnconfigured;
  std::unique_ptr<Services> services_;
};

}  // namespace pronk::services
