// Internal: Simbody model of the robot built from a URDF, with one custom
// force element carrying all joint forces (springs, damping, friction, stops,
// motors) and the foot-terrain contact. Not part of the public API.
#pragma once

#include <Simbody.h>

#include <array>
#include <memory>
#include <vector>

#include "pronk/common/feedforward.hpp"
#include "pronk/sim/episode.hpp"
#include "terrain.hpp"

namespace pronk::sim::detail {

/// Controller inputs read by the force element (owned by the model, set by the driver).
struct Controls {
  JointArray kp{}, kd{}, q_ref{}, qd_ref{}, tau_const{};  ///< tau_const: extra constant torque
  const FeedforwardProfile* feedforward = nullptr;        ///< may be null
  double ff_time_origin_s = 0.0;                          ///< ff evaluated at t - origin
  bool zoh = false;                                       ///< use tau_hold instead of the PD law
  JointArray tau_hold{};
  /// Flight posture: a leg flagged airborne tracks q_ref_flight (EpisodeRequest::flight_q_ref).
  bool use_flight_q_ref = false;
  JointArray q_ref_flight{};
  std::array<bool, kNumLegs> airborne{};
  std::array<bool, kNumLegs> flight_legs{};  ///< legs that may use q_ref_flight
  JointArray ff_hold{};                      ///< feedforward part of tau_hold (energy audit split)
};

/// Quantities computed in the last force evaluation (power, torques, contact).
struct ForceReport {
  JointArray tau_motor{};
  double p_motor_W = 0.0;      ///< sum tau qd
  double p_motor_abs_W = 0.0;  ///< sum |tau qd|
  double p_passive_W = 0.0;    ///< damping + friction + stop dissipation + contact
  bool any_clamped = false;
  std::array<double, kNumLegs> gap_m{};  ///< foot sphere clearance above terrain
  std::array<double, kNumLegs> force_z_N{};
  /// Power per term for the energy audit (W; energy_audit.hpp). Joint parts are set by
  /// jointTorques, contact parts added by addContactPower in each contact loop.
  struct Split {
    JointArray motor{}, ff{}, spring{};
    double damping = 0.0, friction = 0.0, stop_elastic = 0.0, stop_diss = 0.0;
    double contact_elastic = 0.0, contact_damping = 0.0, contact_friction = 0.0;
    double contact_pe = 0.0;  ///< Hunt-Crossley elastic energy 0.4 k d^2.5 (J, not W)
  } split;
};

/// Foot contact at one evaluation (shared by the Simbody force element and the
/// fixed-step dynamics, so both integrate exactly the same force law).
struct ContactGeom {
  double gap = 0.0;               ///< sphere clearance along the normal (< 0: touching)
  std::array<double, 3> n{};      ///< terrain normal (unit)
  std::array<double, 3> point{};  ///< contact point (sphere surface point along -n), world
};

/// Adds one foot's contact power (elastic, damping, friction parts of F.v; they sum to F.v
/// exactly) and elastic energy to rep.split (energy_audit.cpp).
void addContactPower(const ContactConfig& cc, const ContactGeom& g, const double* v,
                     const double* f, ForceReport& rep);

class Model {
 public:
  Model(const SimConfig& cfg);

  const SimConfig& cfg() const { return cfg_; }
  SimTK::MultibodySystem& system() { return system_; }
  const SimTK::MultibodySystem& system() const { return system_; }
  const SimTK::SimbodyMatterSubsystem& matter() const { return matter_; }
  const SimTK::MobilizedBody& trunk() const { return trunk_; }
  const SimTK::MobilizedBody& jointBody(int i) const { return joints_[i]; }
  const SimTK::MobilizedBody& footBody(int leg) const { return joints_[jointIndex(leg, kCalf)]; }
  const SimTK::Vec3& footStation(int leg) const { return foot_station_[leg]; }
  const Terrain& terrain() const { return *terrain_; }
  SimTK::State& state() { return state_; }
  const SimTK::State& state() const { return state_; }
  double totalMass() const { return total_mass_; }

  Controls& controls() { return controls_; }
  const Controls& controls() const { return controls_; }
  ForceReport& report() const { return report_; }

  /// Joint motor torque law (PD + ff, clamped) for time t; counts saturation in report.
  void motorTorques(double t, const JointArray& q, const JointArray& qd, JointArray& tau,
                    bool& clamped, JointArray* tau_ff = nullptr) const;
  /// Joint torques on the 12 pins: motor law + spring, damping, friction, stops. Fills
  /// rep.tau_motor, rep.any_clamped and the joint parts of the three powers. Optional
  /// diagonal partials of the total joint torque w.r.t. q and qd (stiff-part Jacobian).
  void jointTorques(double t, const JointArray& q, const JointArray& qd, JointArray& tau,
                    ForceReport& rep, JointArray* dtau_dq, JointArray* dtau_dqd) const;
  /// Contact geometry for the foot sphere centre p (world).
  void contactGeometry(const double* p, ContactGeom& g) const;
  /// Contact force (world) for the contact point velocity v; zero if not touching.
  /// Optional 3x3 row-major partials dF/dv and dF/dp (normal fixed). secant_friction:
  /// the friction part of dF/dv is the secant -mu fn P / s (the law's own damping, also
  /// along the sliding direction, where the tangent is ~0) instead of the tangent; a
  /// Rosenbrock-W step keeps its order with any Jacobian, and ROS34PW2 was measured far
  /// more accurate at 1 ms with it (docs/sim.md "Integration").
  void contactForce(const ContactGeom& g, const double* v, double* f, double* dfdv, double* dfdp,
                    bool secant_friction = false) const;
  /// Sets the state to the sagittal pose (joints at spring rest, zero joint velocity).
  void setSagittal(SimTK::State& s, const SagittalState& x) const;
  SagittalState sagittal(const SimTK::State& s) const;  ///< needs Stage::Velocity
  void jointStates(const SimTK::State& s, JointArray& q, JointArray& qd) const;
  /// Foot clearance (sphere surface above terrain along the normal); needs Stage::Position.
  double footGap(const SimTK::State& s, int leg) const;
  /// The four foot clearances from the generalized coordinates alone (closed-form
  /// chain trunk -> hip -> thigh -> calf with the mobilizer frames), without a
  /// Simbody realization; equals footGap() (test SimModel.ClosedFormFootGapMatchesSimbody).
  /// Falls back to a Position realization of `scratch` if the legs are not plain chains.
  void footGaps(const double* q, std::array<double, kNumLegs>& gaps) const;
  bool closedFormFootKinematics() const { return closed_form_chain_; }

  int qIndex(int joint) const { return q_index_[joint]; }
  int uIndex(int joint) const { return u_index_[joint]; }

 private:
  SimConfig cfg_;
  SimTK::MultibodySystem system_;
  SimTK::SimbodyMatterSubsystem matter_;
  SimTK::GeneralForceSubsystem forces_;
  SimTK::MobilizedBody trunk_;
  std::array<SimTK::MobilizedBody, kNumJoints> joints_;
  std::array<SimTK::Vec3, kNumLegs> foot_station_;  ///< foot sphere centre in calf frame
  std::array<int, kNumJoints> q_index_{}, u_index_{};
  std::array<SimTK::Transform, kNumJoints> X_PF_{}, X_MB_{};  ///< pin frames (X_MB = ~X_BM)
  bool closed_form_chain_ = false;
  std::unique_ptr<Terrain> terrain_;
  SimTK::State state_;
  double total_mass_ = 0.0;
  Controls controls_;
  mutable ForceReport report_;
};

}  // namespace pronk::sim::detail
