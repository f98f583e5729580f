#include "pronk/common/plant.hpp"

#include <cmath>

namespace pronk {

bool isTimeOrigin(std::uint8_t value) { return value <= 3; }

const char* timeOriginName(TimeOrigin o) {
  switch (o) {
    case TimeOrigin::kStamp:
      return "stamp";
    case TimeOrigin::kNextTouchdown:
      return "next_touchdown";
    case TimeOrigin::kNextApex:
      return "next_apex";
    case TimeOrigin::kEpisodeStart:
      return "episode_start";
  }
  return "unknown";
}

GaitEvents GaitEventDetector::update(double t_s, bool any_contact, double zd_m_s) {
  GaitEvents e;
  e.t_s = t_s;
  if (primed_) {
    e.touchdown = any_contact && !prev_contact_;
    e.takeoff = !any_contact && prev_contact_;
    e.apex = !any_contact && prev_zd_m_s_ > 0.0 && zd_m_s <= 0.0;
  }
  primed_ = true;
  prev_contact_ = any_contact;
  prev_zd_m_s_ = zd_m_s;
  return e;
}

ProfileScheduler::ProfileScheduler(const Options& options) : options_(options) {}

static bool stampOrigin(TimeOrigin o) {
  return o == TimeOrigin::kStamp || o == TimeOrigin::kEpisodeStart;
}

FeedforwardReject ProfileScheduler::offer(ProfileStart profile, TimeOrigin origin, double origin_s,
                                          double now_s, std::string* detail) {
  if (stampOrigin(origin)) {
    const double ahead = origin_s - now_s;
    if (!(ahead <= options_.max_start_delay_s)) {
      if (detail) *detail = "time origin " + std::to_string(ahead) + " s ahead";
      return FeedforwardReject::kStartTime;
    }
    if (ahead + profile.window_end_s < 0.0) {
      if (detail) *detail = "window already over";
      return FeedforwardReject::kStartTime;
    }
    profile.start_s = origin_s;
  }
  pending_ = Pending{std::move(profile), origin, now_s};
  return FeedforwardReject::kNone;
}

ProfileScheduler::Outcome ProfileScheduler::poll(double now_s, const GaitEvents& events,
                                                 bool may_start, ProfileStart* out) {
  if (!pending_) return Outcome::kNone;
  if (now_s - pending_->received_s > options_.max_start_delay_s) {
    if (out) *out = std::move(pending_->start);
    pending_.reset();
    return Outcome::kExpired;
  }
  if (!may_start) return Outcome::kNone;
  const TimeOrigin o = pending_->origin;
  bool start = false;
  if (stampOrigin(o)) {
    // 1e-9 s: a start on the sample grid is not missed by rounding of the stamp conversion.
    start = options_.plant_holds_future_start || now_s >= pending_->start.start_s - 1e-9;
  } else if ((o == TimeOrigin::kNextTouchdown && events.touchdown) ||
             (o == TimeOrigin::kNextApex && events.apex)) {
    pending_->start.start_s = events.t_s;
    start = true;
  }
  if (!start) return Outcome::kNone;
  if (out) *out = std::move(pending_->start);
  pending_.reset();
  return Outcome::kStart;
}

bool isCommandMode(std::uint8_t value) { return value <= 2; }

JointCommand foldMode(const JointCommand& c) {
  JointCommand f = c;
  if (c.mode == CommandMode::kPd) return f;
  for (int i = 0; i < kNumJoints; ++i) {
    f.kp_Nm_per_rad[i] = 0.0;
    f.tau_Nm[i] = 0.0;
    if (c.mode == CommandMode::kPassive) f.kd_Nms_per_rad[i] = 0.0;
  }
  return f;
}

std::string nonFiniteField(const JointCommand& c) {
  const std::pair<const char*, const std::array<double, kNumJoints>*> fields[] = {
      {"q_ref", &c.q_rad},
      {"qd_ref", &c.qd_rad_s},
      {"kp", &c.kp_Nm_per_rad},
      {"kd", &c.kd_Nms_per_rad},
      {"tau_ff", &c.tau_Nm}};
  for (const auto& [name, a] : fields)
    for (int i = 0; i < kNumJoints; ++i)
      if (!std::isfinite((*a)[i])) return std::string(name) + "[" + std::to_string(i) + "]";
  return {};
}

bool PlantBaseState::anyContact() const {
  for (bool c : foot_contact)
    if (c) return true;
  return false;
}

PlantBaseState baseStateFromPose(const std::array<double, 7>& p, const std::array<double, 6>& tw) {
  PlantBaseState b;
  b.position_m = {p[0], p[1], p[2]};
  b.orientation_xyzw = {p[4], p[5], p[6], p[3]};
  b.linear_velocity_m_s = {tw[0], tw[1], tw[2]};
  const double w = p[3], x = p[4], y = p[5], z = p[6];
  const double R[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                          {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                          {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
  for (int a = 0; a < 3; ++a) {
    double s = 0.0;
    for (int r = 0; r < 3; ++r) s += R[r][a] * tw[3 + r];
    b.angular_velocity_trunk_rad_s[a] = s;
  }
  return b;
}

}  // namespace pronk
