#include "pronk/services/plant_msgs.hpp"

#include "pronk/services/convert.hpp"
#include "pronk/services/time.hpp"

namespace pronk::services {

JointCommand fromMsg(const pronk_msgs::msg::JointCommand& m) {
  JointCommand c;
  c.mode = static_cast<CommandMode>(m.mode());
  for (int j = 0; j < kNumJoints; ++j) {
    c.q_rad[j] = m.q_ref()[j];
    c.qd_rad_s[j] = m.qd_ref()[j];
    c.kp_Nm_per_rad[j] = m.kp()[j];
    c.kd_Nms_per_rad[j] = m.kd()[j];
    c.tau_Nm[j] = m.tau_ff()[j];
  }
  return c;
}

pronk_msgs::msg::JointCommand toMsg(const JointCommand& c) {
  pronk_msgs::msg::JointCommand m;
  m.mode(static_cast<std::uint8_t>(c.mode));
  for (int j = 0; j < kNumJoints; ++j) {
    m.q_ref()[j] = c.q_rad[j];
    m.qd_ref()[j] = c.qd_rad_s[j];
    m.kp()[j] = c.kp_Nm_per_rad[j];
    m.kd()[j] = c.kd_Nms_per_rad[j];
    m.tau_ff()[j] = c.tau_Nm[j];
  }
  return m;
}

FeedforwardDecode decodeFeedforward(const pronk_msgs::msg::FeedforwardProfile& m,
                                    const FeedforwardLimits& limits) {
  FeedforwardDecode d;
  const std::string id = "profile " + std::to_string(m.profile_id());
  auto reject = [&](FeedforwardReject r, const std::string& why) {
    d.reason = r;
    d.detail = id + ": " + why;
    return d;
  };
  const auto& nom = m.nominal_torque();
  if (nom.size() % kNumSagittalInputs != 0 || m.means_s().size() != m.weights().size())
    return reject(FeedforwardReject::kShape,
                  "nominal_torque length not a multiple of 4 or means/weights differ");
  if (m.weights().size() > static_cast<std::size_t>(limits.max_columns))
    return reject(FeedforwardReject::kColumns, std::to_string(m.weights().size()) + " columns > " +
                                                   std::to_string(limits.max_columns));
  if (nom.size() / kNumSagittalInputs > static_cast<std::size_t>(limits.max_samples))
    return reject(FeedforwardReject::kSamples, std::to_string(nom.size() / kNumSagittalInputs) +
                                                   " samples > " +
                                                   std::to_string(limits.max_samples));
  if (!isTimeOrigin(m.time_origin()))
    return reject(FeedforwardReject::kTimeOrigin,
                  "unknown time_origin " + std::to_string(int(m.time_origin())));
  d.origin = static_cast<TimeOrigin>(m.time_origin());
  d.stamp_ns = toNs(m.stamp());
  // Unchecked copy (not fromMsg(FeedforwardProfile), which throws on the first bad field):
  // checkFeedforward names the reason of every rejection.
  FeedforwardProfile& p = d.profile.profile;
  p = copyFeedforwardFields(m);
  d.profile.id = m.profile_id();
  const FeedforwardCheck c = checkFeedforward(p, limits);
  if (!c.ok()) return reject(c.reason, c.detail);
  d.profile.window_end_s = c.window_end_s;
  return d;
}

void toMsg(const PlantJointState& s, std::int64_t stamp_ns, std::uint64_t seq,
           pronk_msgs::msg::JointState* out) {
  out->stamp(toTimeMsg(stamp_ns));
  out->seq(seq);
  out->position(s.q_rad);
  out->velocity(s.qd_rad_s);
  out->effort(s.tau_Nm);
  out->spring_torque(s.spring_torque_Nm);
  out->temperature(s.temperature_C);
  out->status(s.status);
}

void toMsg(const PlantBaseState& s, std::int64_t stamp_ns, pronk_msgs::msg::BaseState* out) {
  out->stamp(toTimeMsg(stamp_ns));
  out->position(s.position_m);
  out->orientation(s.orientation_xyzw);
  out->linear_velocity(s.linear_velocity_m_s);
  out->angular_velocity(s.angular_velocity_trunk_rad_s);
  out->foot_contact(s.foot_contact);
  out->foot_force_z(s.foot_force_z_N);
  out->sagittal_state(s.sagittal);
}

PlantBaseState fromMsg(const pronk_msgs::msg::BaseState& m, std::int64_t* stamp_ns) {
  PlantBaseState s;
  s.position_m = m.position();
  s.orientation_xyzw = m.orientation();
  s.linear_velocity_m_s = m.linear_velocity();
  s.angular_velocity_trunk_rad_s = m.angular_velocity();
  s.foot_contact = m.foot_contact();
  s.foot_force_z_N = m.foot_force_z();
  s.sagittal = m.sagittal_state();
  if (stamp_ns) *stamp_ns = toNs(m.stamp());
  return s;
}

pronk_msgs::msg::KeyValue keyValue(const std::string& key, const std::string& value) {
  pronk_msgs::msg::KeyValue kv;
  kv.key(key);
  kv.value(value);
  return kv;
}

}  // namespace pronk::services
