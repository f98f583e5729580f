// DdsContinuousPlant against a synthetic plant stream with known answers (run in a network
// namespace, ctest `test_dds_continuous_plant`): a fake plant node publishes /pronk/base_state
// and /pronk/joint_states in its own clock (stamps from 100 s on, 2 ms apart, at ~2x real time):
// 2 s of standstill, then ballistic hops (0.1 s of ground contact, flight with zd(0) = 1 m/s, so
// zd is linear and the apex is exact: t = 0.1 + 1/g after each lift-off), x = 0.5 m/s t, every
// joint 1 N m at 2 rad/s (24 W). Checks: standstill detection; stride ends at the apexes (to 1 us,
// also the stamp of the next stride's feedforward profile = the apex in the plant clock,
// TIME_ORIGIN_STAMP); outputs by interpolation; end state = apex height; duration, distance,
// energy; touchdown time; a state jump (a plant resetting a fallen robot) ends the stride as a
// fall; resetTo throws; a stride whose apex comes before min_end_s ends at min_end_s.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <thread>
#include <vector>

#include "../node/dds_continuous_plant.hpp"

namespace {

using namespace std::chrono_literals;
using pronk::learner::DdsContinuousOptions;
using pronk::learner::DdsContinuousPlant;

constexpr double kG = 9.81, kV0 = 1.0, kZ0 = 0.28, kXd = 0.5, kStand = 2.0, kGround = 0.1;
constexpr double kFlight = 2.0 * kV0 / kG;
constexpr double kCycle = kGround + kFlight;
constexpr double kT0 = 100.0;  // plant clock of the first sample [s]
constexpr double kDt = 0.002;

struct State {
  double x, z, xd, zd;
  bool contact;
};

State at(double t) {
  if (t < kStand) return {0.0, kZ0, 0.0, 0.0, true};
  const double x = kXd * (t - kStand);
  const double tc = std::fmod(t - kStand, kCycle);
  if (tc < kGround) return {x, kZ0, kXd, 0.0, true};
  const double tau = tc - kGround;
  return {x, kZ0 + kV0 * tau - 0.5 * kG * tau * tau, kXd, kV0 - kG * tau, false};
}

double apex(int k) { return kStand + k * kCycle + kGround + kV0 / kG; }

class FakePlant {
 public:
  explicit FakePlant(pronk::services::Node& node) {
    bs_ = node.createPublisher<pronk_msgs::msg::BaseState>("/pronk/base_state",
                                                           pronk::services::Qos::SensorData());
    js_ = node.createPublisher<pronk_msgs::msg::JointState>("/pronk/joint_states",
                                                            pronk::services::Qos::SensorData());
    ff_ = node.createSubscription<pronk_msgs::msg::FeedforwardProfile>(
        "/pronk/feedforward", pronk::services::Qos::Latched(),
        [this](const pronk_msgs::msg::FeedforwardProfile& m) {
          std::lock_guard<std::mutex> lock(mu_);
          stamps_.push_back(double(pronk::services::toNs(m.stamp())) * 1e-9 - kT0);
          origins_.push_back(m.time_origin());
        });
    cmd_ = node.createSubscription<pronk_msgs::msg::JointCommand>(
        "/pronk/joint_command", pronk::services::Qos::Default(),
        [this](const pronk_msgs::msg::JointCommand& m) {
          std::lock_guard<std::mutex> lock(mu_);
          commands_.push_back({m.q_ref(), contact_now_.load()});
        });
  }
  struct Received {
    std::array<double, 12> q_ref;
    bool contact;  // the fake robot's feet when the command arrived
  };
  std::vector<Received> commands() {
    std::lock_guard<std::mutex> lock(mu_);
    return commands_;
  }
  void start(double jump_at) {
    thread_ = std::thread([this, jump_at] {
      for (int i = 0; !stop_; ++i) {
        const double t = i * kDt;
        State s = at(t);
        if (t >= jump_at) s.x -= 1.0;  // the plant put the robot back at the start
        contact_now_ = s.contact;
        pronk_msgs::msg::BaseState b;
        b.stamp(pronk::services::toTimeMsg(std::llround((kT0 + t) * 1e9)));
        b.position({s.x, 0.0, s.z});
        b.orientation({0.0, 0.0, 0.0, 1.0});
        b.foot_contact({s.contact, s.contact, s.contact, s.contact});
        b.sagittal_state({s.x, s.z, 0.0, s.xd, s.zd, 0.0});
        pronk_msgs::msg::JointState j;
        j.stamp(b.stamp());
        for (int k = 0; k < 12; ++k) {
          j.effort()[k] = 1.0;
          j.velocity()[k] = 2.0;
        }
        js_->publish(j);
        bs_->publish(b);
        std::this_thread::sleep_for(1ms);  // ~2x real time
      }
    });
  }
  ~FakePlant() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  std::vector<double> stamps() {
    std::lock_guard<std::mutex> lock(mu_);
    return stamps_;
  }
  std::vector<int> origins() {
    std::lock_guard<std::mutex> lock(mu_);
    return {origins_.begin(), origins_.end()};
  }

 private:
  std::shared_ptr<pronk::services::Publisher<pronk_msgs::msg::BaseState>> bs_;
  std::shared_ptr<pronk::services::Publisher<pronk_msgs::msg::JointState>> js_;
  std::shared_ptr<pronk::services::Subscription<pronk_msgs::msg::FeedforwardProfile>> ff_;
  std::shared_ptr<pronk::services::Subscription<pronk_msgs::msg::JointCommand>> cmd_;
  std::atomic<bool> contact_now_{true};
  std::vector<Received> commands_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::mutex mu_;
  std::vector<double> stamps_;
  std::vector<int> origins_;
};

pronk::learner::StrideSpec spec() {
  pronk::learner::StrideSpec s;
  s.profile.variance_s2 = 1e-3;
  s.output_times_s = {0.05, 0.2};
  s.min_end_s = 0.05;
  s.max_end_s = 2.5;
  return s;
}

TEST(DdsContinuousPlant, StridesEndAtTheApexOfASyntheticStream) {
  pronk::services::Node plant_node("fake_plant");
  pronk::services::Node learner_node("learner_test");
  FakePlant fake(plant_node);
  DdsContinuousOptions o;
  o.settle_s = 0.5;
  o.command_rate_hz = 0.0;
  o.stand_timeout_s = 20.0;
  DdsContinuousPlant plant(learner_node, o);
  EXPECT_THROW(plant.resetTo({}), std::logic_error);
  std::this_thread::sleep_for(300ms);  // discovery before the first sample
  fake.start(/*jump_at=*/apex(1) + 0.1);
  plant.resetStanding();
  const double t_first = plant.nextStrideStart();  // plant time = stamp - first received stamp
  // Stride 0 from standstill ends at the first apex; strides 1, 2 one hop cycle each.
  std::vector<pronk::learner::StrideResult> r;
  std::vector<pronk::learner::StrideInfo> info;
  for (int j = 0; j < 3; ++j) {
    r.push_back(plant.runStride(spec()));
    info.push_back(plant.lastStride());
  }
  ASSERT_TRUE(r[0].ok) << r[0].status;
  ASSERT_TRUE(r[1].ok) << r[1].status;
  // The profiles' stamps are the stride starts in the plant clock: stride 1's = the first apex.
  std::this_thread::sleep_for(200ms);
  const auto st = fake.stamps();
  ASSERT_GE(st.size(), 3u);
  const double offset = st[0] - t_first;  // plant time -> fake clock
  EXPECT_GT(st[0], 0.5 - 1e-9);           // standstill for >= settle_s first
  EXPECT_LT(st[0], kStand);
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(st[k + 1], apex(k), 1e-6) << "stride " << k + 1 << " starts at apex " << k;
    EXPECT_NEAR(info[k].t_end_s + offset, apex(k), 1e-6);
    EXPECT_TRUE(info[k].ended_at_apex);
  }
  for (int o : fake.origins())
    EXPECT_EQ(o, pronk_msgs::msg::FeedforwardProfile_Constants::TIME_ORIGIN_STAMP);
  // Stride 1: apex to apex.
  const auto& s1 = r[1];
  EXPECT_NEAR(s1.duration_s, kCycle, 1e-6);
  EXPECT_NEAR(s1.distance_m, kXd * kCycle, 1e-6);
  EXPECT_NEAR(s1.final_state[1], kZ0 + kV0 * kV0 / (2 * kG), 1e-5);  // apex height
  EXPECT_NEAR(s1.final_state[4], 0.0, 1e-9);
  EXPECT_NEAR(s1.start_state[1], kZ0 + kV0 * kV0 / (2 * kG), 1e-5);
  ASSERT_EQ(s1.outputs.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const State e = at(apex(0) + spec().output_times_s[i]);
    EXPECT_NEAR(s1.outputs[i][1], e.z, 1e-5) << "output " << i;
    EXPECT_NEAR(s1.outputs[i][4], e.zd, 1e-6) << "output " << i;
    EXPECT_NEAR(s1.outputs[i][0], e.x, 1e-6) << "output " << i;
  }
  EXPECT_NEAR(s1.energy_J, 24.0 * kCycle, 24.0 * 2 * kDt);  // joint samples at the stride edges
  // Touchdown after the apex: fall time v0 / g, detected at the first contact sample.
  EXPECT_NEAR(info[1].t_touchdown_s, kV0 / kG, kDt + 1e-9);
  EXPECT_NEAR(info[1].t_takeoff_s, kV0 / kG + kGround, kDt + 1e-9);
  // Stride 2: the jump 0.1 s after apex 1 = a plant that reset a fallen robot.
  EXPECT_FALSE(r[2].ok);
  EXPECT_EQ(r[2].status.rfind("fell", 0), 0u) << r[2].status;
  EXPECT_EQ(plant.falls(), 1);  // strides 0 and 1 were no falls
}

// The in-process plant's rule: when min_end_s comes after the apex (a low hop), the stride ends
// at min_end_s, in flight after its take-off, instead of running on to the next apex.
TEST(DdsContinuousPlant, AStrideWhoseApexComesBeforeMinEndEndsAtMinEnd) {
  pronk::services::Node plant_node("fake_plant");
  pronk::services::Node learner_node("learner_test");
  FakePlant fake(plant_node);
  DdsContinuousOptions o;
  o.settle_s = 0.5;
  o.command_rate_hz = 0.0;
  o.stand_timeout_s = 20.0;
  DdsContinuousPlant plant(learner_node, o);
  std::this_thread::sleep_for(300ms);  // discovery before the first sample
  fake.start(/*jump_at=*/1e9);
  plant.resetStanding();
  const double t_first = plant.nextStrideStart();
  const auto r0 = plant.runStride(spec());  // standstill -> apex 0
  ASSERT_TRUE(r0.ok) << r0.status;
  pronk::learner::StrideSpec late = spec();
  late.min_end_s = kCycle + 0.03;  // 0.03 s after apex 1, falling
  const auto r1 = plant.runStride(late);
  ASSERT_TRUE(r1.ok) << r1.status;
  const auto info = plant.lastStride();
  std::this_thread::sleep_for(200ms);
  const auto st = fake.stamps();
  ASSERT_GE(st.size(), 1u);
  const double offset = st[0] - t_first;
  EXPECT_TRUE(info.ended_at_apex);
  EXPECT_EQ(info.end_reason, "past apex at min_end_s");
  EXPECT_NEAR(info.t_end_s + offset, apex(1) + 0.03, kDt + 1e-9);  // not apex 2 (+0.30 s)
  EXPECT_NEAR(r1.duration_s, late.min_end_s, kDt + 1e-9);
  EXPECT_LT(r1.final_state[4], 0.0);  // falling
}

// Flight posture (StrideSpec::flight_q_rad): the hold command gives a leg whose foot is off the
// ground the flight angles and a leg on the ground the hold posture, hips always the hold
// reference; without the option every command is the hold posture.
TEST(DdsContinuousPlant, FlightPostureIsCommandedWhileTheFeetAreOffTheGround) {
  pronk::services::Node plant_node("fake_plant");
  pronk::services::Node learner_node("learner_test");
  FakePlant fake(plant_node);
  DdsContinuousOptions o;
  o.settle_s = 0.5;
  o.command_rate_hz = 50.0;
  o.stand_timeout_s = 20.0;
  o.hold_kp.fill(60.0);  // no springs: the PD reference is the posture itself
  for (int leg = 0; leg < 4; ++leg) {
    o.hold_q_ref[3 * leg] = 0.0;
    o.hold_q_ref[3 * leg + 1] = 0.785;
    o.hold_q_ref[3 * leg + 2] = -1.571;
  }
  DdsContinuousPlant plant(learner_node, o);
  std::this_thread::sleep_for(300ms);  // discovery before the first sample
  fake.start(/*jump_at=*/1e9);
  plant.resetStanding();
  ASSERT_TRUE(plant.runStride(spec()).ok);  // standstill -> apex 0, no flight posture
  const std::size_t n_before = fake.commands().size();
  pronk::learner::StrideSpec fp = spec();
  fp.flight_q_rad = pronk::SagittalInput{0.60, -1.60, 0.55, -1.50};  // hind, front
  for (int j = 0; j < 3; ++j) ASSERT_TRUE(plant.runStride(fp).ok);
  plant.stopCommands();
  const auto cmds = fake.commands();
  ASSERT_GT(n_before, 0u);
  int flight = 0, hold_in_contact = 0;
  for (std::size_t k = 0; k < cmds.size(); ++k) {
    const auto& q = cmds[k].q_ref;
    const bool legs_in_flight = std::abs(q[1] - 0.55) < 1e-12;  // FR thigh = front thigh
    for (int leg = 0; leg < 4; ++leg) {
      const bool front = leg < 2;
      EXPECT_EQ(q[3 * leg], 0.0) << "hip, command " << k;
      const double th = legs_in_flight ? (front ? 0.55 : 0.60) : 0.785;
      const double ca = legs_in_flight ? (front ? -1.50 : -1.60) : -1.571;
      EXPECT_NEAR(q[3 * leg + 1], th, 1e-12) << "leg " << leg << ", command " << k;
      EXPECT_NEAR(q[3 * leg + 2], ca, 1e-12) << "leg " << leg << ", command " << k;
    }
    if (k < n_before) {
      EXPECT_FALSE(legs_in_flight) << "command " << k << " before the option";
    }
    if (legs_in_flight) ++flight;
    if (!legs_in_flight && cmds[k].contact) ++hold_in_contact;
  }
  // Three hops with 0.2 s of flight each (fake clock, ~2x real time): several commands each.
  EXPECT_GE(flight, 3);
  EXPECT_GE(hold_in_contact, 3);
}

}  // namespace
