// The plant contract shared by both plants (pronk-sim-node realtime and pronk-hw-bridge) and
// offered to the continuous learner: how a feedforward profile is scheduled against its time
// origin, how touchdown / apex are detected, the joint command every plant accepts, and the
// state samples every plant publishes. DDS-free: pronk::services converts these to messages
// (pronk/services/plant_msgs.hpp), the nodes only wire them to topics.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "pronk/common/feedforward.hpp"
#include "pronk/common/robot_layout.hpp"

namespace pronk {

/// Where t = 0 of a feedforward profile lies (values = FeedforwardProfile.msg TIME_ORIGIN_*).
enum class TimeOrigin : std::uint8_t {
  kStamp = 0,          ///< at the message stamp (a past stamp is honoured: t = now - stamp)
  kNextTouchdown = 1,  ///< at the first touchdown detected after receipt
  kNextApex = 2,       ///< at the first apex detected after receipt
  kEpisodeStart = 3,   ///< a streaming plant has no episode: the stamp, as kStamp
};
/// False for values outside the four origins.
bool isTimeOrigin(std::uint8_t value);
const char* timeOriginName(TimeOrigin o);  //!< "stamp", "next_touchdown", ...

/// Gait events of one state sample.
struct GaitEvents {
  double t_s = 0.0;        ///< plant time of the sample
  bool touchdown = false;  ///< some foot in contact now, none on the previous sample
  bool takeoff = false;    ///< no foot in contact now, some on the previous sample
  bool apex = false;       ///< no contact, vertical trunk velocity crossed zero downwards
};

/// Touchdown / apex edges from a stream of (any-foot contact, vertical trunk velocity) samples.
/// The first sample only primes the detector (no edge). No allocation.
class GaitEventDetector {
 public:
  GaitEvents update(double t_s, bool any_contact, double zd_m_s);
  void reset() { primed_ = false; }

 private:
  bool primed_ = false;
  bool prev_contact_ = false;
  double prev_zd_m_s_ = 0.0;
};

/// A profile with its start time in the plant clock (seconds).
struct ProfileStart {
  FeedforwardProfile profile;
  double start_s = 0.0;       ///< plant time of the profile's t = 0
  double window_end_s = 0.0;  ///< FeedforwardCheck::window_end_s (profile time)
  std::uint64_t id = 0;
};

/// The four time origins on one plant clock. A profile (already accepted by
/// checkFeedforward) is offered with its origin; poll() on every state sample says when it
/// starts. Stamp origins: at most max_start_delay_s ahead, window not over at receipt.
/// Event origins: wait at most max_start_delay_s for the event, then expire.
/// plant_holds_future_start: the plant executes a profile whose start lies ahead itself
/// (hw_bridge::Bridge), so a stamp profile is released at once; otherwise (sim) it is released on
/// the first sample at or after its start. A newer offer replaces a pending one.
class ProfileScheduler {
 public:
  struct Options {
    double max_start_delay_s = 1.0;
    bool plant_holds_future_start = false;
  };
  explicit ProfileScheduler(const Options& options);

  /// kNone, or kStartTime with *detail set; origin_s = plant time of the stamp (stamp origins,
  /// ignored for event origins), now_s = plant time of receipt.
  FeedforwardReject offer(ProfileStart profile, TimeOrigin origin, double origin_s, double now_s,
                          std::string* detail = nullptr);

  enum class Outcome { kNone, kStart, kExpired };
  /// Once per state sample: now_s = plant time now (expiry, stamp starts), events of the latest
  /// sample. may_start = false (the plant is not running fresh commands) keeps the profile
  /// pending. kStart fills *out (start_s = the stamp, or events.t_s at the event); kExpired
  /// moves the dropped profile to *out.
  Outcome poll(double now_s, const GaitEvents& events, bool may_start, ProfileStart* out);

  bool pending() const { return pending_.has_value(); }
  std::uint64_t pendingId() const { return pending_ ? pending_->start.id : 0; }
  void clear() { pending_.reset(); }
  const Options& options() const { return options_; }

 private:
  struct Pending {
    ProfileStart start;
    TimeOrigin origin = TimeOrigin::kStamp;
    double received_s = 0.0;
  };
  Options options_;
  std::optional<Pending> pending_;
};

/// Joint command mode (values = JointCommand.msg MODE_*).
enum class CommandMode : std::uint8_t {
  kPassive = 0,  ///< zero torque (no impedance, no spring compensation, no feedforward)
  kPd = 1,       ///< impedance law + feedforward + spring compensation
  kDamping = 2,  ///< kd only (damping mode), safe stop requested by the caller
};
bool isCommandMode(std::uint8_t value);

/// The joint command every plant accepts (joint frame, SI); same fields as
/// pronk_msgs/JointCommand. tau = kp (q_ref - q) + kd (qd_ref - qd) + tau_ff in kPd.
struct JointCommand {
  CommandMode mode = CommandMode::kPd;
  std::array<double, kNumJoints> q_rad{};
  std::array<double, kNumJoints> qd_rad_s{};
  std::array<double, kNumJoints> kp_Nm_per_rad{};
  std::array<double, kNumJoints> kd_Nms_per_rad{};
  std::array<double, kNumJoints> tau_Nm{};
};
/// The command with its mode folded into the gains: kPassive -> kp = kd = tau = 0, kDamping ->
/// kp = tau = 0 (kd kept), kPd unchanged. For plants whose law has no mode (the sim).
JointCommand foldMode(const JointCommand& c);
/// First non-finite field as "kp[3]", or empty when all are finite.
std::string nonFiniteField(const JointCommand& c);

/// One joint state sample of a plant (joint frame, SI). Status bits =
/// JointState.msg STATUS_*.
struct PlantJointState {
  std::array<double, kNumJoints> q_rad{};
  std::array<double, kNumJoints> qd_rad_s{};
  std::array<double, kNumJoints> tau_Nm{};
  std::array<double, kNumJoints> spring_torque_Nm{};  ///< 0 where not measured (hardware)
  std::array<float, kNumJoints> temperature_C{};      ///< 0 where not measured (sim)
  std::array<std::uint32_t, kNumJoints> status{};
};

/// One trunk state sample (world frame unless noted).
struct PlantBaseState {
  std::array<double, 3> position_m{};
  std::array<double, 4> orientation_xyzw{{0.0, 0.0, 0.0, 1.0}};
  std::array<double, 3> linear_velocity_m_s{};
  std::array<double, 3> angular_velocity_trunk_rad_s{};  ///< trunk frame
  std::array<bool, kNumLegs> foot_contact{};
  std::array<double, kNumLegs> foot_force_z_N{};
  std::array<double, kNumSagittalStates> sagittal{};  ///< x, z, pitch, xd, zd, pitchd
  bool anyContact() const;
};
/// From pose (x, y, z, qw, qx, qy, qz, world) and twist (v world, w world): the trunk-frame
/// angular velocity is R^T w.
PlantBaseState baseStateFromPose(const std::array<double, 7>& pose_wxyz,
                                 const std::array<double, 6>& twist_world);

}  // namespace pronk
