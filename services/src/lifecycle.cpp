#include "pronk/services/lifecycle.hpp"

#include <stdexcept>

#include "pronk/msgs/all.hpp"

namespace pronk::services {

const char* toString(LifecycleState s) {
  switch (s) {
    case LifecycleState::kUnconfigured:
      return "unconfigured";
    case LifecycleState::kInactive:
      return "inactive";
    case LifecycleState::kActive:
      return "active";
    case LifecycleState::kFinalized:
      return "finalized";
  }
  return "unknown";
}

const char* toString(Transition t) {
  switch (t) {
    case Transition::kConfigure:
      return "configure";
    case Transition::kCleanup:
      return "cleanup";
    case Transition::kActivate:
      return "activate";
    case Transition::kDeactivate:
      return "deactivate";
    case Transition::kUnconfiguredShutdown:
    case Transition::kInactiveShutdown:
    case Transition::kActiveShutdown:
      return "shutdown";
  }
  return "unknown";
}

Transition parseTransition(const std::string& label, LifecycleState from) {
  if (label == "configure") return Transition::kConfigure;
  if (label == "cleanup") return Transition::kCleanup;
  if (label == "activate") return Transition::kActivate;
  if (label == "deactivate") return Transition::kDeactivate;
  if (label == "shutdown") {
    switch (from) {
      case LifecycleState::kUnconfigured:
        return Transition::kUnconfiguredShutdown;
      case LifecycleState::kInactive:
        return Transition::kInactiveShutdown;
      default:
        return Transition::kActiveShutdown;
    }
  }
  throw std::invalid_argument("unknown lifecycle transition '" + label +
                              "' (configure, cleanup, activate, deactivate, shutdown)");
}

std::optional<LifecycleState> transitionTarget(LifecycleState s, Transition t) {
  using S = LifecycleState;
  using T = Transition;
  switch (s) {
    case S::kUnconfigured:
      if (t == T::kConfigure) return S::kInactive;
      if (t == T::kUnconfiguredShutdown) return S::kFinalized;
      break;
    case S::kInactive:
      if (t == T::kActivate) return S::kActive;
      if (t == T::kCleanup) return S::kUnconfigured;
      if (t == T::kInactiveShutdown) return S::kFinalized;
      break;
    case S::kActive:
      if (t == T::kDeactivate) return S::kInactive;
      if (t == T::kActiveShutdown) return S::kFinalized;
      break;
    case S::kFinalized:
      break;
  }
  return std::nullopt;
}

struct LifecycleNode::Services {
  std::shared_ptr<Service<pronk::srv::ChangeState>> change_state;
  std::shared_ptr<Service<pronk::srv::GetState>> get_state;
};

LifecycleNode::LifecycleNode(const std::string& name, const NodeOptions& options)
    : Node(name, options), services_(std::make_unique<Services>()) {
  services_->change_state = createService<pronk::srv::ChangeState>(
      "~/change_state", [this](const lifecycle_msgs::srv::ChangeState_Request& req,
                               lifecycle_msgs::srv::ChangeState_Response& res) {
        const LifecycleState from = state();
        Transition t;
        const uint8_t id = req.transition().id();
        if (id == 0 && !req.transition().label().empty()) {
          try {
            t = parseTransition(req.transition().label(), from);
          } catch (const std::invalid_argument& e) {
            logger().warn(e.what());
            res.success(false);
            return;
          }
        } else if (id >= 1 && id <= 7) {
          t = static_cast<Transition>(id);
        } else {
          logger().warn("change_state: unsupported transition id " + std::to_string(id));
          res.success(false);
          return;
        }
        res.success(trigger(t));
      });
  services_->get_state = createService<pronk::srv::GetState>(
      "~/get_state", [this](const lifecycle_msgs::srv::GetState_Request&,
                            lifecycle_msgs::srv::GetState_Response& res) {
        const LifecycleState s = state();
        res.current_state().id(static_cast<uint8_t>(s));
        res.current_state().label(toString(s));
      });
}

LifecycleNode::~LifecycleNode() { services_.reset(); }

LifecycleState LifecycleNode::state() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return state_;
}

bool LifecycleNode::trigger(Transition t) {
  const LifecycleState from = state();
  const auto target = transitionTarget(from, t);
  if (!target) {
    logger().warn(std::string("transition '") + toString(t) + "' is not valid in state " +
                  toString(from));
    return false;
  }
  CallbackReturn r = CallbackReturn::kError;
  try {
    switch (t) {
      case Transition::kConfigure:
        r = onConfigure();
        break;
      case Transition::kCleanup:
        r = onCleanup();
        break;
      case Transition::kActivate:
        r = onActivate();
        break;
      case Transition::kDeactivate:
        r = onDeactivate();
        break;
      default:
        r = onShutdown();
        break;
    }
  } catch (const std::exception& e) {
    logger().error(std::string(toString(t)) + " threw: " + e.what());
    r = CallbackReturn::kError;
  }
  if (r == CallbackReturn::kSuccess) {
    std::lock_guard<std::mutex> lock(mutex_);
    state_ = *target;
    logger().info(std::string("lifecycle: ") + toString(from) + " -> " + toString(*target));
    return true;
  }
  if (r == CallbackReturn::kFailure) {
    logger().warn(std::string("lifecycle: ") + toString(t) + " failed, staying " + toString(from));
    return false;
  }
  CallbackReturn e = CallbackReturn::kError;
  try {
    e = onError();
  } catch (const std::exception& ex) {
    logger().error(std::string("onError threw: ") + ex.what());
  }
  std::lock_guard<std::mutex> lock(mutex_);
  state_ =
      e == CallbackReturn::kSuccess ? LifecycleState::kUnconfigured : LifecycleState::kFinalized;
  logger().error(std::string("lifecycle: error during ") + toString(t) + ", now " +
                 toString(state_));
  return false;
}

bool LifecycleNode::shutdown() {
  switch (state()) {
    case LifecycleState::kUnconfigured:
      return trigger(Transition::kUnconfiguredShutdown);
    case LifecycleState::kInactive:
      return trigger(Transition::kInactiveShutdown);
    case LifecycleState::kActive:
      return trigger(Transition::kActiveShutdown);
    default:
      return true;
  }
}

}  // namespace pronk::services
