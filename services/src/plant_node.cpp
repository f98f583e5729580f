#include "pronk/services/plant_node.hpp"

#include "pronk/msgs/all.hpp"

namespace pronk::services {

void PlantNode::warnLimited(const std::string& key, const std::string& msg) {
  const auto now = std::chrono::steady_clock::now();
  std::string line = msg;
  {
    std::lock_guard<std::mutex> lock(log_mu_);
    RateLimit& r = log_limits_[key];
    if (r.logged && now - r.last < std::chrono::seconds(1)) {
      ++r.suppressed;
      return;
    }
    if (r.suppressed > 0) line += " (" + std::to_string(r.suppressed) + " similar suppressed)";
    r.logged = true;
    r.last = now;
    r.suppressed = 0;
  }
  logger().warn(line);
}

void PlantNode::warnFeedforwardRejected(FeedforwardReject reason, const std::string& what) {
  warnLimited(
      std::string("feedforward.") + feedforwardRejectName(reason),
      std::string("rejected /pronk/feedforward (") + feedforwardRejectName(reason) + "): " + what);
}

PlantNode::EstopState PlantNode::recordEstop(const pronk_msgs::msg::EStop& m,
                                             const std::string& release_note) {
  EstopState s;
  {
    std::lock_guard<std::mutex> lock(estop_mu_);
    for (const auto& e : estop_sources_) s.was = s.was || e.second;
    estop_sources_[m.source()] = m.engaged();
    for (const auto& e : estop_sources_) s.engaged = s.engaged || e.second;
  }
  if (s.engaged && !s.was)
    logger().warn("e-stop engaged by '" + m.source() + "': " + m.reason());
  else if (!s.engaged && s.was)
    logger().info("e-stop released by '" + m.source() + "'" + release_note);
  return s;
}

void PlantNode::clearEstopSources() {
  std::lock_guard<std::mutex> lock(estop_mu_);
  estop_sources_.clear();
}

std::size_t PlantNode::estopSourceCount() const {
  std::lock_guard<std::mutex> lock(estop_mu_);
  return estop_sources_.size();
}

std::string PlantNode::estopEngagedBy() const {
  std::lock_guard<std::mutex> lock(estop_mu_);
  std::string by;
  for (const auto& [src, on] : estop_sources_)
    if (on) by += (by.empty() ? "'" : ", '") + src + "'";
  return by;
}

}  // namespace pronk::services
