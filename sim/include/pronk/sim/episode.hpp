// pronk::sim public API (FROZEN: the learner and the DDS node code against it).
//
// Full-order plant of the compliant quadruped (Go1 geometry, 2022 inertial set,
// 12.013 kg) built in Simbody from a URDF and integrated with SUNDIALS CVODE
// (BDF, dense direct linear solver, difference-quotient Jacobian, root finding
// for foot touchdown / take-off). See docs/sim.md.
//
// Conventions are those of pronk/common/robot_layout.hpp: world x forward,
// y left, z up; pitch about +y (positive = nose down); joints in Unitree order
// FR, FL, RR, RL x (hip, thigh, calf). The sagittal state of the 3D robot is
//   [x, z, pitch, xd, zd, pitch_rate]
// of the TRUNK ORIGIN (the point midway between the four hip joints, at hip
// height) -- or of the whole-body centre of mass with SimConfig::outputs.point =
// kCenterOfMass (then also for EpisodeRequest::initial) --, pitch = rotation about world +y
// extracted from the trunk rotation (asin(-R_zx)), pitch_rate = world y component of the trunk
// angular velocity.
//
// Actuation per joint (continuous in time inside the ODE rhs by default):
//   tau_motor = clamp(kp (q_ref - q) + kd (qd_ref - qd) + tau_ff(t), +-limit)
//   tau_ff(t) = sagittalToJointTorques(feedforward.evaluate(t))   (robot_layout.hpp)
// t is the time since the episode start. Passive joint torques (parallel
// springs around the rest posture, viscous damping, smooth Coulomb friction,
// compliant joint stops) are added by the plant and are NOT part of tau_motor.
//
// Episodes:
//  * run(req) with req.continue_from empty resets the robot to req.initial
//    (sagittal state, y = 0, roll = yaw = 0, joints at the rest posture,
//    joint velocities 0) and simulates req.duration_s seconds.
//  * Continuous learning (no reset between strides): pass the previous
//    result's final_full_state as req.continue_from; req.initial is then
//    ignored. Time restarts at 0 for every episode (feedforward times and
//    output times are relative to the episode start), the robot state
//    (position, x included) continues exactly. continue_from can also be
//    stored and replayed later (it is the complete plant state).
//  * A Simulator is not thread-safe; use one Simulator per thread. Results are
//    bit-identical for identical (config, request) on the same binary.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pronk/common/archive.hpp"
#include "pronk/common/feedforward.hpp"
#include "pronk/common/plan.hpp"
#include "pronk/common/robot_layout.hpp"
#include "pronk/sim/energy_audit.hpp"

namespace pronk::sim {

using JointArray = std::array<double, kNumJoints>;

// ---------------------------------------------------------------------------
// Configuration (YAML: sim/config/default.yaml documents every key).
// ---------------------------------------------------------------------------

struct JointConfig {
  /// Parallel spring stiffness per joint (Unitree order). Default: 0 on hips,
  /// 50 Nm/rad on thighs and calves (thesis simulation value). Presets for the
  /// real E-Go: thigh 16, calf 6 (sim/config/ego_real.yaml).
  JointArray spring_k_Nm_per_rad{0, 50, 50, 0, 50, 50, 0, 50, 50, 0, 50, 50};
  /// Spring rest angles; default the shared rest posture (0, pi/4, -pi/2).
  JointArray spring_rest_rad{kRestHipRad,   kRestThighRad, kRestCalfRad,  kRestHipRad,
                             kRestThighRad, kRestCalfRad,  kRestHipRad,   kRestThighRad,
                             kRestCalfRad,  kRestHipRad,   kRestThighRad, kRestCalfRad};
  double damping_Nms_per_rad =
      0.1;                   ///< viscous, all joints (URDF 0.01 leaves the stance rocking undamped)
  double friction_Nm = 0.0;  ///< smooth Coulomb friction torque, all joints
  double friction_vel_rad_per_s = 0.05;    ///< tanh regularisation velocity of the friction
  double stop_stiffness_Nm_per_rad = 500;  ///< compliant joint stops at the limits below
  double stop_damping_s = 0.05;            ///< Hunt-Crossley style: f = k d (1 + c d_dot)
  /// Joint limits (Go1 2022 URDF): hip +-1.0472, thigh -0.663..2.967, calf -2.723..-0.838.
  std::array<double, 3> q_min_rad{-1.0471975512, -0.663225, -2.722714};  ///< hip, thigh, calf
  std::array<double, 3> q_max_rad{1.0471975512, 2.967060, -0.837758};
  /// Motor torque limits: hip, thigh, calf (Nm).
  std::array<double, 3> torque_limit_Nm{23.7, 23.7, 35.55};
};

struct ContactConfig {
  double foot_radius_m = 0.02;
  /// Smooth Hunt-Crossley normal force fn = k d^1.5 (1 + c d_dot), d = penetration.
  double stiffness_N_per_m1p5 = 2.0e5;
  double dissipation_s_per_m = 2.0;
  double friction_mu = 0.8;        ///< regularised Coulomb friction
  double friction_vel_mps = 0.05;  ///< friction transition velocity (regularisation v_s)
};

struct TerrainConfig {
  enum class Type { kFlat, kRough };
  Type type = Type::kFlat;
  std::uint32_t seed = 1;     ///< rough only: seeded height field
  double amplitude_m = 0.02;  ///< rough only: heights uniform in [-amplitude, +amplitude]
  double scale_m = 0.2;       ///< rough only: grid spacing of the height field (bicubic)
  double extent_m = 20.0;     ///< rough only: field covers [-2, extent] x [-extent/2, extent/2]
};

struct IntegratorConfig {
  /// kFixedStep (default, YAML `fixed_step`): deterministic linearly implicit ROS2 on a
  /// uniform grid of fixed_step_s with an analytic stiff-part Jacobian and the plant's own
  /// recursive dynamics (smooth input-output map, fast). kCvodeBdf (`cvode_bdf`): CVODE
  /// BDF with error control on Simbody realizations (rtol/atol/max_step below).
  enum class Method { kFixedStep, kCvodeBdf };
  Method method = Method::kFixedStep;
  double fixed_step_s = 1e-3;  ///< kFixedStep: step of the uniform grid
  /// kFixedStep: the Rosenbrock-W scheme (YAML `fixed_step_scheme`): kRos2 (`ros2`, two
  /// stages, order 2) or kRos34pw2 (`ros34pw2`, four stages, order 3, smaller error).
  enum class Scheme { kRos2, kRos34pw2 };
  Scheme scheme = Scheme::kRos2;
  /// kFixedStep, episodes with a stance window (feedforward t_touchdown_s < t_takeoff_s):
  /// step inside [t_touchdown - margin, t_takeoff + margin] (the planned contact phase,
  /// where the impacts and the stiff friction are). Timing only, so still input-independent.
  double stance_step_s = 5e-4;
  double stance_margin_s = 0.05;
  // kCvodeBdf only:
  double rtol = 1e-5;
  double atol_position_m = 1e-6;  ///< base position and joint angles (rad)
  double atol_quaternion = 1e-6;
  double atol_velocity = 1e-4;  ///< m/s, rad/s
  double atol_energy_J = 1e-4;  ///< energy quadratures
  double max_step_s = 2e-3;
  int max_steps = 200000;  ///< per episode
};

struct ControlConfig {
  /// 0 = continuous-time PD + feedforward inside the ODE (default, cheapest);
  /// > 0 = zero-order hold at this rate (the integrator stops at every tick).
  double rate_hz = 0.0;
};

struct FallConfig {
  double min_trunk_height_m = 0.08;  ///< trunk origin below this -> fall
  double max_abs_pitch_rad = 1.2;
  double max_abs_roll_rad = 1.2;
};

/// Which point the sagittal state [x, z, xd, zd] describes (pitch and pitch rate are
/// always the trunk's). Applies to EpisodeResult outputs / final_state / trajectory
/// samples / distance, JointStateOut::sagittal, and to EpisodeRequest::initial and
/// reset(): with kCenterOfMass the trunk is placed so that the WHOLE-BODY centre of
/// mass (joints at the rest posture, joint rates 0) has the requested x, z, xd, zd.
/// Fall checks always use the trunk origin. YAML: `outputs: {point: trunk_origin|com}`.
struct OutputConfig {
  enum class Point { kTrunkOrigin, kCenterOfMass };
  Point point = Point::kTrunkOrigin;
};

struct SimConfig {
  std::string model_file;  ///< URDF; empty = sim/models/ego.urdf (installed path)
  double gravity_mps2 = 9.81;
  JointConfig joints;
  ContactConfig contact;
  TerrainConfig terrain;
  IntegratorConfig integrator;
  ControlConfig control;
  FallConfig fall;
  OutputConfig outputs;  ///< sagittal point: trunk origin (default) or whole-body CoM
  /// Default episode gains (used by CLI/node when the request gives none).
  JointArray kp_default{};  ///< thesis simulation: 0 (springs only); E-Go HW: 60
  JointArray kd_default{};

  /// The one field list of the sim YAML (sim/config/default.yaml documents every key):
  /// joints, contact, terrain and integrator are required sections, the rest optional.
  template <class A>
  void serialize(A& a) {
    a.field("model_file", model_file);
    a.field("gravity_mps2", gravity_mps2, cfg::in(0.0, 20.0));
    const cfg::Spec section = cfg::required();
    a.group(
        "joints",
        [&](auto& j) {
          JointConfig& c = joints;
          j.field("spring_k_Nm_per_rad", c.spring_k_Nm_per_rad, cfg::in(0.0, 1e4));
          j.field("spring_rest_rad", c.spring_rest_rad, cfg::in(-M_PI, M_PI));
          j.field("damping_Nms_per_rad", c.damping_Nms_per_rad, cfg::in(0.0, 100.0));
          j.field("friction_Nm", c.friction_Nm, cfg::in(0.0, 20.0));
          j.field("friction_vel_rad_per_s", c.friction_vel_rad_per_s, cfg::in(1e-4, 10.0));
          j.field("stop_stiffness_Nm_per_rad", c.stop_stiffness_Nm_per_rad, cfg::in(0.0, 1e5));
          j.field("stop_damping_s", c.stop_damping_s, cfg::in(0.0, 10.0));
          j.field("q_min_rad", c.q_min_rad, cfg::in(-2 * M_PI, 2 * M_PI));
          j.field("q_max_rad", c.q_max_rad, cfg::in(-2 * M_PI, 2 * M_PI));
          j.field("torque_limit_Nm", c.torque_limit_Nm, cfg::in(0.0, 1000.0));
        },
        section);
    a.group(
        "contact",
        [&](auto& k) {
          ContactConfig& c = contact;
          k.field("foot_radius_m", c.foot_radius_m, cfg::in(1e-3, 0.2));
          k.field("stiffness_N_per_m1p5", c.stiffness_N_per_m1p5, cfg::in(1e2, 1e9));
          k.field("dissipation_s_per_m", c.dissipation_s_per_m, cfg::in(0.0, 100.0));
          k.field("friction_mu", c.friction_mu, cfg::in(0.0, 5.0));
          k.field("friction_vel_mps", c.friction_vel_mps, cfg::in(1e-5, 1.0));
        },
        section);
    a.group(
        "terrain",
        [&](auto& t) {
          TerrainConfig& c = terrain;
          using T = TerrainConfig::Type;
          t.choice("type", c.type, {{"flat", T::kFlat}, {"rough", T::kRough}}, cfg::required());
          t.field("seed", c.seed, cfg::in(0.0, 2147483647.0));
          t.field("amplitude_m", c.amplitude_m, cfg::in(0.0, 0.2));
          t.field("scale_m", c.scale_m, cfg::in(0.02, 5.0));
          t.field("extent_m", c.extent_m, cfg::in(1.0, 200.0));
        },
        section);
    a.group(
        "integrator",
        [&](auto& i) {
          IntegratorConfig& c = integrator;
          using M = IntegratorConfig::Method;
          using S = IntegratorConfig::Scheme;
          i.choice("method", c.method,
                   {{"fixed_step", M::kFixedStep}, {"cvode_bdf", M::kCvodeBdf}});
          i.choice("fixed_step_scheme", c.scheme, {{"ros2", S::kRos2}, {"ros34pw2", S::kRos34pw2}});
          i.field("fixed_step_s", c.fixed_step_s, cfg::in(1e-6, 5e-3));
          i.field("stance_step_s", c.stance_step_s, cfg::in(1e-6, 5e-3));
          i.field("stance_margin_s", c.stance_margin_s, cfg::in(0.0, 1.0));
          i.field("rtol", c.rtol, cfg::in(1e-10, 1e-1));
          i.field("atol_position_m", c.atol_position_m, cfg::in(1e-12, 1e-1));
          i.field("atol_quaternion", c.atol_quaternion, cfg::in(1e-12, 1e-1));
          i.field("atol_velocity", c.atol_velocity, cfg::in(1e-12, 1.0));
          i.field("atol_energy_J", c.atol_energy_J, cfg::in(1e-12, 10.0));
          i.field("max_step_s", c.max_step_s, cfg::in(1e-6, 0.1));
          i.field("max_steps", c.max_steps, cfg::in(100.0, 1e8));
        },
        section);
    a.group("control",
            [&](auto& c) { c.field("rate_hz", control.rate_hz, cfg::in(0.0, 100000.0)); });
    a.group("fall", [&](auto& f) {
      f.field("min_trunk_height_m", fall.min_trunk_height_m, cfg::in(-10.0, 10.0));
      f.field("max_abs_pitch_rad", fall.max_abs_pitch_rad, cfg::in(0.01, M_PI));
      f.field("max_abs_roll_rad", fall.max_abs_roll_rad, cfg::in(0.01, M_PI));
    });
    a.group("outputs", [&](auto& o) {
      using P = OutputConfig::Point;
      o.choice("point", outputs.point,
               {{"trunk_origin", P::kTrunkOrigin}, {"com", P::kCenterOfMass}});
    });
    a.group("gains", [&](auto& g) {
      g.field("kp_Nm_per_rad", kp_default, cfg::in(0.0, 1e4));
      g.field("kd_Nms_per_rad", kd_default, cfg::in(0.0, 1e3));
    });
  }
};

/// Strict YAML loader (unknown/missing keys, bad ranges -> pronk::ConfigError naming the key);
/// `overrides` are `--set key.path=value` assignments read through the same field list.
SimConfig loadSimConfig(const std::string& yaml_file,
                        const std::vector<std::string>& overrides = {});
SimConfig simConfigFromYaml(const std::string& yaml_text);
/// The resolved config as YAML (every key); simConfigFromYaml reads it back exactly.
std::string simConfigYaml(const SimConfig& cfg);
/// Throws pronk::ConfigError naming the field on invalid values.
void validateSimConfig(const SimConfig& cfg);
/// Path of the model shipped with the sources (sim/models/ego.urdf).
std::string defaultModelFile();

// ---------------------------------------------------------------------------
// Episodes
// ---------------------------------------------------------------------------

enum class Status {
  kOk,                 ///< ran for duration_s
  kFell,               ///< trunk too low / |pitch| or |roll| over the limit
  kNonFinite,          ///< NaN/Inf in the state
  kIntegratorFailure,  ///< CVODE gave up (error test / convergence failures, too much work)
  kInvalidRequest      ///< request rejected before simulating (reason names the field)
};
const char* toString(Status s);

struct EpisodeRequest {
  SagittalState initial{0.0, 0.35, 0.0, 0.0, 0.0, 0.0};  ///< used when continue_from is empty
  std::vector<double> continue_from;  ///< a previous EpisodeResult::final_full_state, or empty
  FeedforwardProfile feedforward;     ///< times relative to the episode start
  JointArray kp{};                    ///< Nm/rad (default 0 = passive springs only)
  JointArray kd{};                    ///< Nms/rad
  JointArray q_ref{kRestHipRad,   kRestThighRad, kRestCalfRad,  kRestHipRad,
                   kRestThighRad, kRestCalfRad,  kRestHipRad,   kRestThighRad,
                   kRestCalfRad,  kRestHipRad,   kRestThighRad, kRestCalfRad};
  JointArray qd_ref{};
  /// Flight posture (issue #21): when true, a leg of `flight_legs` whose foot is off the ground
  /// (contact events) tracks flight_q_ref instead of q_ref; from its touchdown on it tracks q_ref
  /// again. flight_until_touchdown: a leg's first touchdown in the episode ends its flight
  /// reference for the rest of the episode (the posture only for the descent to touchdown).
  bool use_flight_q_ref = false;
  JointArray flight_q_ref{};
  std::array<bool, kNumLegs> flight_legs{true, true, true, true};
  bool flight_until_touchdown = false;
  double duration_s = 0.0;
  std::vector<double> output_times_s;  ///< ascending, in [0, duration_s]
  double sample_rate_hz = 500.0;       ///< trajectory samples; 0 = none
  bool stop_on_fall = true;            ///< false: keep integrating, only flag the fall
};

struct TrajectorySample {
  double t_s = 0.0;
  SagittalState sagittal{};
  double y_m = 0.0, roll_rad = 0.0, yaw_rad = 0.0;
  JointArray q{}, qd{}, tau_motor{};
  std::array<bool, kNumLegs> contact{};  ///< foot penetrating the terrain
  std::array<double, kNumLegs> foot_force_z_N{};
};

struct EpisodeResult {
  Status status = Status::kOk;
  std::string reason;                     ///< empty when kOk
  double t_end_s = 0.0;                   ///< simulated time reached
  std::vector<SagittalState> outputs;     ///< at request.output_times_s (only those reached)
  std::vector<double> touchdown_times_s;  ///< first foot making contact after all were off
  std::vector<double> takeoff_times_s;    ///< last foot leaving contact
  std::vector<std::array<double, 3>> foot_events;  ///< (t_s, leg, +1 touchdown / -1 take-off)
  std::vector<TrajectorySample> trajectory;        ///< at sample_rate_hz (+ t = 0 and t_end)
  double energy_J = 0.0;                           ///< sum_j integral |tau_motor_j qd_j| dt
  double motor_work_J = 0.0;                       ///< sum_j integral tau_motor_j qd_j dt (signed)
  double passive_work_J = 0.0;  ///< work of damping, friction, stops, contact (<= 0 mostly)
  double distance_m = 0.0;      ///< x(t_end) - x(0)
  double cot = 0.0;             ///< energy / (m g distance); 0 if distance <= 0
  long rhs_evals = 0, jacobian_evals = 0, steps = 0;
  long clamped_torque_evals = 0;  ///< rhs evaluations in which >= 1 motor torque saturated
  SagittalState final_state{};
  /// Pass as continue_from for the next stride. Layout (37 values, Simbody Y):
  ///   [0..3]  trunk quaternion (w, x, y, z), world
  ///   [4..6]  trunk origin position (m), world
  ///   [7..18] joint angles (rad), Unitree order
  ///   [19..21] trunk angular velocity (rad/s), world
  ///   [22..24] trunk origin velocity (m/s), world
  ///   [25..36] joint rates (rad/s), Unitree order
  std::vector<double> final_full_state;
  /// Where the energy went (per joint, phase, term; energy_audit.hpp, docs/energy.md).
  /// Fixed-step integrator only (available == false with cvode_bdf).
  EnergyAudit energy_audit;
};

/// Command for the streaming / real-time interface (hardware-bridge semantics).
struct JointCommand {
  JointArray q_ref{}, qd_ref{}, kp{}, kd{}, tau_ff{};
};

struct JointStateOut {
  double t_s = 0.0;
  JointArray q{}, qd{}, tau_motor{};
  std::array<double, 7> base_pose{};   ///< x, y, z, qw, qx, qy, qz (world)
  std::array<double, 6> base_twist{};  ///< world linear (3), world angular (3)
  SagittalState sagittal{};
  std::array<bool, kNumLegs> contact{};
  std::array<double, kNumLegs> foot_force_z_N{};
  JointArray spring_torque_Nm{};  ///< parallel spring torque per joint
};

class Simulator {
 public:
  /// Loads the model and validates the config; throws pronk::ConfigError naming the field.
  explicit Simulator(const SimConfig& config);
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  /// Reset + run (or continue, see continue_from). Never throws for physics
  /// failures (status says why); invalid requests give Status::kInvalidRequest.
  EpisodeResult run(const EpisodeRequest& request);

  // --- streaming use (DDS real-time mode) ---
  /// Reset to a sagittal state (joints at rest, velocities zero), t = 0.
  void reset(const SagittalState& initial);
  /// Reset to a full state (e.g. EpisodeResult::final_full_state).
  void resetFull(const std::vector<double>& full_state);
  /// Advance dt_s holding `cmd` (the feedforward of the last setFeedforward is
  /// added, with times relative to its setFeedforward call). NaN in cmd ->
  /// std::invalid_argument; out-of-range gains/refs are clamped and counted.
  /// Returns false on fall / integrator failure (then reset).
  bool step(double dt_s, const JointCommand& cmd);
  /// The profile's t = 0 at the current time.
  void setFeedforward(const FeedforwardProfile& profile);
  /// The profile's t = 0 at Simulator time start_s (may lie in the past: the profile is entered
  /// part way, exactly, without resampling; or ahead: nothing acts before it).
  void setFeedforward(const FeedforwardProfile& profile, double start_s);
  JointStateOut currentState() const;
  std::vector<double> fullState() const;
  long clampedCommandCount() const;

  // --- model queries ---
  double totalMass() const;  ///< kg, from the URDF
  int numStates() const;     ///< length of final_full_state
  /// Hip joint positions in the world for a given sagittal state, joints at rest (FR, FL, RR, RL).
  std::array<std::array<double, 3>, kNumLegs> hipPositions(const SagittalState& s) const;
  /// Foot (sphere centre) positions for the given sagittal state and joint angles.
  std::array<std::array<double, 3>, kNumLegs> footPositions(const SagittalState& s,
                                                            const JointArray& q) const;
  /// Mechanical energy (kinetic + gravity + springs + stops) of a full state.
  double mechanicalEnergy(const std::vector<double>& full_state) const;
  /// Terrain height at (x, y) (0 for flat ground).
  double terrainHeight(double x_m, double y_m) const;
  const SimConfig& config() const;

  /// Build an EpisodeRequest that reproduces a plan open-loop (thesis "without
  /// learning"): initial = plan.x[0], nominal torques = plan.u on the plan grid
  /// (ZOH; the plan's h must be uniform), output times = plan.t at `output_nodes`.
  static EpisodeRequest requestFromPlan(const Plan& plan, const std::vector<int>& output_nodes,
                                        double duration_s);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Thesis Eq. 29: mean absolute error over all stacked outputs, i.e.
/// sum over instances i and the 6 outputs k of |Ybar_ik - Y_ik| divided by
/// m0 = 6 * number of instances (the length of the stacked output vector).
/// Throws std::invalid_argument if the sizes differ or are zero.
double meanAbsoluteError(const std::vector<SagittalState>& reference,
                         const std::vector<SagittalState>& actual);

}  // namespace pronk::sim
