#include "model.hpp"

#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "pronk/common/config.hpp"

namespace pronk::sim::detail {

using namespace SimTK;

namespace {

Transform toTransform(const urdf::Pose& p) {
  double qx, qy, qz, qw;
  p.rotation.getQuaternion(qx, qy, qz, qw);
  return Transform(Rotation(Quaternion(qw, qx, qy, qz)),
                   Vec3(p.position.x, p.position.y, p.position.z));
}

/// Mass properties of a URDF link expressed about the link frame origin (Simbody's convention).
struct Lumped {
  double m = 0.0;
  Vec3 first_moment = Vec3(0.0);  // sum m_i c_i
  Mat33 I_origin = Mat33(0.0);    // about the link origin, link frame
  void add(double m_i, const Vec3& com, const Mat33& I_com) {
    m += m_i;
    first_moment += m_i * com;
    I_origin += I_com + Inertia::pointMassAt(com, m_i).toMat33();
  }
  MassProperties props() const {
    const Vec3 com = m > 0 ? first_moment / m : Vec3(0);
    return MassProperties(m, com, Inertia(I_origin));
  }
};

void addLinkInertial(const urdf::Link& link, const Transform& X_PL, Lumped& acc,
                     const std::string& file) {
  if (!link.inertial) return;
  const auto& in = *link.inertial;
  if (!(in.mass > 0.0) || !std::isfinite(in.mass)) {
    throw ConfigError(file + ": link " + link.name + ": inertial.mass must be > 0");
  }
  const Transform X_LC = toTransform(in.origin);
  const Transform X_PC = X_PL * X_LC;
  Mat33 Ic;
  Ic(0, 0) = in.ixx;
  Ic(1, 1) = in.iyy;
  Ic(2, 2) = in.izz;
  Ic(0, 1) = Ic(1, 0) = in.ixy;
  Ic(0, 2) = Ic(2, 0) = in.ixz;
  Ic(1, 2) = Ic(2, 1) = in.iyz;
  const Mat33 R = X_PC.R().asMat33();
  acc.add(in.mass, X_PC.p(), R * Ic * ~R);
}

/// Adds `link` and all links welded to it by fixed joints to `acc`; returns
/// the moving child joints found below (with their transform from the lump frame).
void lumpFixed(const urdf::Link& link, const Transform& X_PL, Lumped& acc,
               std::vector<std::pair<urdf::JointConstSharedPtr, Transform>>& moving,
               std::map<std::string, Transform>& fixed_frames, const std::string& file) {
  addLinkInertial(link, X_PL, acc, file);
  fixed_frames[link.name] = X_PL;
  for (const auto& j : link.child_joints) {
    const Transform X_PJ = X_PL * toTransform(j->parent_to_joint_origin_transform);
    if (j->type == urdf::Joint::FIXED) {
      auto child = link.child_links.end();
      for (auto it = link.child_links.begin(); it != link.child_links.end(); ++it)
        if ((*it)->name == j->child_link_name) child = it;
      if (child == link.child_links.end())
        throw ConfigError(file + ": joint " + j->name + ": child link not found");
      lumpFixed(**child, X_PJ, acc, moving, fixed_frames, file);
    } else {
      moving.emplace_back(j, X_PJ);
    }
  }
}

constexpr const char* kLegNames[kNumLegs] = {"FR", "FL", "RR", "RL"};
constexpr const char* kJointSuffix[kJointsPerLeg] = {"_hip_joint", "_thigh_joint", "_calf_joint"};

// ---------------------------------------------------------------------------
// One force element for everything that is not gravity.
// ---------------------------------------------------------------------------
class PlantForce : public Force::Custom::Implementation {
 public:
  explicit PlantForce(const Model& model) : model_(model) {}

  void calcForce(const State& s, Vector_<SpatialVec>& body_forces, Vector_<Vec3>&,
                 Vector& mobility_forces) const override {
    ForceReport& rep = model_.report();
    JointArray q, qd, tau;
    model_.jointStates(s, q, qd);
    model_.jointTorques(s.getTime(), q, qd, tau, rep, nullptr, nullptr);
    for (int i = 0; i < kNumJoints; ++i) mobility_forces[model_.uIndex(i)] += tau[i];
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const MobilizedBody& body = model_.footBody(leg);
      const Vec3 p = body.findStationLocationInGround(s, model_.footStation(leg));
      ContactGeom g;
      model_.contactGeometry(&p[0], g);
      rep.gap_m[leg] = g.gap;
      rep.force_z_N[leg] = 0.0;
      if (g.gap >= 0.0) continue;
      const Vec3 pc(g.point[0], g.point[1], g.point[2]);
      const Vec3 r_B = ~body.getBodyRotation(s) * (pc - body.getBodyOriginLocation(s));
      const Vec3 v = body.findStationVelocityInGround(s, r_B);
      Vec3 f;
      model_.contactForce(g, &v[0], &f[0], nullptr, nullptr);
      body.applyForceToBodyPoint(s, r_B, f, body_forces);
      rep.p_passive_W += dot(f, v);
      addContactPower(model_.cfg().contact, g, &v[0], &f[0], rep);
      rep.force_z_N[leg] = f[2];
    }
  }

  Real calcPotentialEnergy(const State& s) const override {
    const JointConfig& jc = model_.cfg().joints;
    JointArray q, qd;
    model_.jointStates(s, q, qd);
    double pe = 0.0;
    for (int i = 0; i < kNumJoints; ++i) {
      const int type = i % kJointsPerLeg;
      const double e = q[i] - jc.spring_rest_rad[i];
      pe += 0.5 * jc.spring_k_Nm_per_rad[i] * e * e;
      const double lo = jc.q_min_rad[type], hi = jc.q_max_rad[type];
      const double d = q[i] < lo ? lo - q[i] : (q[i] > hi ? q[i] - hi : 0.0);
      pe += 0.5 * jc.stop_stiffness_Nm_per_rad * d * d;
    }
    return pe;
  }

 private:
  const Model& model_;
};

}  // namespace

Model::Model(const SimConfig& cfg)
    : cfg_(cfg),
      matter_(system_),
      forces_(system_),
      terrain_(std::make_unique<Terrain>(cfg.terrain)) {
  const std::string file = cfg.model_file.empty() ? defaultModelFile() : cfg.model_file;
  std::ifstream in(file);
  if (!in) throw ConfigError("model_file: cannot open '" + file + "'");
  std::stringstream buf;
  buf << in.rdbuf();
  urdf::ModelInterfaceSharedPtr urdf_model = urdf::parseURDF(buf.str());
  if (!urdf_model) throw ConfigError("model_file: '" + file + "' is not a valid URDF");
  const urdf::LinkConstSharedPtr root = urdf_model->getRoot();
  if (!root) throw ConfigError("model_file: '" + file + "' has no root link");

  Force::Gravity(forces_, matter_, -ZAxis, cfg.gravity_mps2);

  // Trunk: the root link plus everything fixed to it, on a Free mobilizer.
  std::vector<std::pair<urdf::JointConstSharedPtr, Transform>> moving;
  std::map<std::string, Transform> frames;
  Lumped trunk_mass;
  lumpFixed(*root, Transform(), trunk_mass, moving, frames, file);
  trunk_ = MobilizedBody::Free(matter_.Ground(), Transform(), Body::Rigid(trunk_mass.props()),
                               Transform());
  total_mass_ = trunk_mass.m;

  // Recursively add the moving joints; record the 12 named leg joints.
  std::map<std::string, int> wanted;
  for (int leg = 0; leg < kNumLegs; ++leg)
    for (int j = 0; j < kJointsPerLeg; ++j)
      wanted[std::string(kLegNames[leg]) + kJointSuffix[j]] = jointIndex(leg, j);
  std::array<bool, kNumJoints> found{};
  std::array<bool, kNumLegs> foot_found{};

  struct Pending {
    urdf::JointConstSharedPtr joint;
    Transform X_PJ;
    MobilizedBody parent;
  };
  std::vector<Pending> todo;
  for (auto& [j, X] : moving) todo.push_back({j, X, trunk_});
  // Depth-first in URDF order; legs are added in the order they appear.
  // Build in Unitree joint order for a predictable u layout: sort the top
  // level by wanted index.
  std::stable_sort(todo.begin(), todo.end(), [&](const Pending& a, const Pending& b) {
    auto ia = wanted.count(a.joint->name) ? wanted[a.joint->name] : 99;
    auto ib = wanted.count(b.joint->name) ? wanted[b.joint->name] : 99;
    return ia < ib;
  });
  while (!todo.empty()) {
    Pending p = todo.front();
    todo.erase(todo.begin());
    const urdf::Joint& j = *p.joint;
    if (j.type != urdf::Joint::REVOLUTE && j.type != urdf::Joint::CONTINUOUS) {
      throw ConfigError("model_file: joint " + j.name +
                        ": only revolute, continuous and fixed joints are supported");
    }
    const urdf::LinkConstSharedPtr child = urdf_model->getLink(j.child_link_name);
    if (!child) throw ConfigError("model_file: joint " + j.name + ": child link missing");
    Vec3 axis(j.axis.x, j.axis.y, j.axis.z);
    if (!(axis.norm() > 0.5))
      throw ConfigError("model_file: joint " + j.name + ": axis must be non-zero");
    const Rotation R_JF(UnitVec3(axis), ZAxis);  // pin z axis along the URDF axis
    std::vector<std::pair<urdf::JointConstSharedPtr, Transform>> below;
    std::map<std::string, Transform> child_frames;
    Lumped mass;
    lumpFixed(*child, Transform(), mass, below, child_frames, file);
    if (!(mass.m > 0.0)) throw ConfigError("model_file: link " + child->name + ": needs mass > 0");
    total_mass_ += mass.m;
    MobilizedBody::Pin pin(p.parent, Transform(p.X_PJ.R() * R_JF, p.X_PJ.p()),
                           Body::Rigid(mass.props()), Transform(R_JF, Vec3(0)));
    auto it = wanted.find(j.name);
    if (it != wanted.end()) {
      joints_[it->second] = pin;
      found[it->second] = true;
      X_PF_[it->second] = Transform(p.X_PJ.R() * R_JF, p.X_PJ.p());
      X_MB_[it->second] = ~Transform(R_JF, Vec3(0));
      if (it->second % kJointsPerLeg == kCalf) {
        const int leg = it->second / kJointsPerLeg;
        const std::string foot_name = std::string(kLegNames[leg]) + "_foot";
        auto f = child_frames.find(foot_name);
        if (f == child_frames.end())
          throw ConfigError("model_file: link " + foot_name + " must be fixed to " + child->name);
        foot_station_[leg] = f->second.p();
        foot_found[leg] = true;
      }
    }
    std::vector<Pending> next;
    for (auto& [cj, X] : below) next.push_back({cj, X, pin});
    todo.insert(todo.begin(), next.begin(), next.end());
  }
  for (int i = 0; i < kNumJoints; ++i)
    if (!found[i])
      throw ConfigError("model_file: missing revolute joint " + jointNames()[i] + "_joint");

  Force::Custom(forces_, new PlantForce(*this));
  state_ = system_.realizeTopology();
  system_.realizeModel(state_);
  for (int i = 0; i < kNumJoints; ++i) {
    q_index_[i] = joints_[i].getFirstQIndex(state_);
    u_index_[i] = joints_[i].getFirstUIndex(state_);
    // Documented full-state layout (episode.hpp): joint i at q[7 + i], u[6 + i].
    if (q_index_[i] != 7 + i || u_index_[i] != 6 + i)
      throw ConfigError(
          "model_file: joints must form a tree of 12 pins below the trunk in Unitree order");
  }
  // Closed-form foot kinematics (footGaps) needs trunk -> hip -> thigh -> calf chains.
  closed_form_chain_ = true;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const MobilizedBody* parent = &trunk_;
    for (int j = 0; j < kJointsPerLeg; ++j) {
      const MobilizedBody& b = joints_[jointIndex(leg, j)];
      if (b.getParentMobilizedBody().getMobilizedBodyIndex() != parent->getMobilizedBodyIndex())
        closed_form_chain_ = false;
      parent = &b;
    }
  }
}

void Model::jointStates(const State& s, JointArray& q, JointArray& qd) const {
  const Vector& Q = s.getQ();
  const Vector& U = s.getU();
  for (int i = 0; i < kNumJoints; ++i) {
    q[i] = Q[q_index_[i]];
    qd[i] = U[u_index_[i]];
  }
}

void Model::motorTorques(double t, const JointArray& q, const JointArray& qd, JointArray& tau,
                         bool& clamped, JointArray* tau_ff) const {
  clamped = false;
  if (controls_.zoh) {
    tau = controls_.tau_hold;
    if (tau_ff) *tau_ff = controls_.ff_hold;
    return;
  }
  JointArray ff = controls_.tau_const;
  if (controls_.feedforward) {
    const auto u = controls_.feedforward->evaluate(t - controls_.ff_time_origin_s);
    const JointArray f3 = sagittalToJointTorques(u);
    for (int i = 0; i < kNumJoints; ++i) ff[i] += f3[i];
  }
  if (tau_ff) *tau_ff = ff;
  for (int i = 0; i < kNumJoints; ++i) {
    const double lim = cfg_.joints.torque_limit_Nm[i % kJointsPerLeg];
    const int leg = i / kJointsPerLeg;
    const bool flight =
        controls_.use_flight_q_ref && controls_.flight_legs[leg] && controls_.airborne[leg];
    const double q_ref = flight ? controls_.q_ref_flight[i] : controls_.q_ref[i];
    const double raw =
        controls_.kp[i] * (q_ref - q[i]) + controls_.kd[i] * (controls_.qd_ref[i] - qd[i]) + ff[i];
    const double c = std::clamp(raw, -lim, lim);
    if (c != raw) clamped = true;
    tau[i] = c;
  }
}

void Model::jointTorques(double t, const JointArray& q, const JointArray& qd, JointArray& tau,
                         ForceReport& rep, JointArray* dtau_dq, JointArray* dtau_dqd) const {
  const JointConfig& jc = cfg_.joints;
  bool clamped = false;
  ForceReport::Split& sp = rep.split;
  sp = ForceReport::Split{};  // contact parts are added after this call
  motorTorques(t, q, qd, rep.tau_motor, clamped, &sp.ff);
  rep.any_clamped = clamped;
  double p_motor = 0.0, p_abs = 0.0, p_passive = 0.0;
  const double ks = jc.stop_stiffness_Nm_per_rad, cs = jc.stop_damping_s;
  for (int i = 0; i < kNumJoints; ++i) {
    const int type = i % kJointsPerLeg;
    // Passive: spring (conservative, energy in calcPotentialEnergy) ...
    const double spring = -jc.spring_k_Nm_per_rad[i] * (q[i] - jc.spring_rest_rad[i]);
    // ... damping, smooth Coulomb friction, compliant stops (non-conservative parts).
    // tanh only when friction is on (default off; it was ~2 % of the fixed-step stride).
    const double th = jc.friction_Nm != 0.0 ? std::tanh(qd[i] / jc.friction_vel_rad_per_s) : 0.0;
    double diss = -jc.damping_Nms_per_rad * qd[i] - jc.friction_Nm * th;
    // Springs, PD and stops in the implicit part: measured more accurate in stance (elastic
    // plan, Eq. 29 MAE vs 10x finer, before the ZOH-edge fix: 2.9e-3 vs 1.4e-2 with springs
    // explicit); in flight it adds numerical damping (free-fall drift 0.14 J vs 8e-3 J at 1 ms).
    double kq = -jc.spring_k_Nm_per_rad[i];
    double kqd =
        -jc.damping_Nms_per_rad - jc.friction_Nm * (1.0 - th * th) / jc.friction_vel_rad_per_s;
    double stop_elastic = 0.0;
    const double lo = jc.q_min_rad[type], hi = jc.q_max_rad[type];
    if (q[i] < lo) {
      const double d = lo - q[i];
      stop_elastic = ks * d;
      const double damp = -ks * d * cs * qd[i];
      if (damp > -stop_elastic) {  // else the stop would pull: total stop torque 0
        diss += damp;
        kq += -ks + ks * cs * qd[i];
        kqd += -ks * d * cs;
      } else {
        diss += -stop_elastic;
      }
    } else if (q[i] > hi) {
      const double d = q[i] - hi;
      stop_elastic = -ks * d;
      const double damp = -ks * d * cs * qd[i];
      if (damp < -stop_elastic) {
        diss += damp;
        kq += -ks - ks * cs * qd[i];
        kqd += -ks * d * cs;
      } else {
        diss += -stop_elastic;
      }
    }
    const double tm = rep.tau_motor[i];
    tau[i] = spring + stop_elastic + diss + tm;
    if (dtau_dq) {
      // Motor partials (0 when saturated or held).
      const double lim = jc.torque_limit_Nm[type];
      const bool active = !controls_.zoh && std::abs(tm) < lim;
      (*dtau_dq)[i] = kq - (active ? controls_.kp[i] : 0.0);
      (*dtau_dqd)[i] = kqd - (active ? controls_.kd[i] : 0.0);
    }
    p_motor += tm * qd[i];
    p_abs += std::abs(tm * qd[i]);
    p_passive += diss * qd[i];
    // Energy audit split (diss = damping + friction + stop dissipation).
    const double p_damp = -jc.damping_Nms_per_rad * qd[i] * qd[i];
    const double p_fric = -jc.friction_Nm * th * qd[i];
    sp.motor[i] = tm * qd[i];
    sp.ff[i] *= qd[i];
    sp.spring[i] = spring * qd[i];
    sp.damping += p_damp;
    sp.friction += p_fric;
    sp.stop_elastic += stop_elastic * qd[i];
    sp.stop_diss += diss * qd[i] - p_damp - p_fric;
  }
  rep.p_motor_W = p_motor;
  rep.p_motor_abs_W = p_abs;
  rep.p_passive_W = p_passive;
}

void Model::contactGeometry(const double* p, ContactGeom& g) const {
  double hx = 0.0, hy = 0.0;
  const double h = terrain_->height(p[0], p[1], &hx, &hy);
  const double inv_norm = 1.0 / std::sqrt(1.0 + hx * hx + hy * hy);
  g.n = {-hx * inv_norm, -hy * inv_norm, inv_norm};
  const double r = cfg_.contact.foot_radius_m;
  g.gap = (p[2] - h) * inv_norm - r;
  for (int k = 0; k < 3; ++k) g.point[k] = p[k] - r * g.n[k];
}

void Model::contactForce(const ContactGeom& g, const double* v, double* f, double* dfdv,
                         double* dfdp, bool secant_friction) const {
  const ContactConfig& cc = cfg_.contact;
  f[0] = f[1] = f[2] = 0.0;
  if (dfdv)
    for (int k = 0; k < 9; ++k) dfdv[k] = dfdp[k] = 0.0;
  if (g.gap >= 0.0) return;
  const double* n = g.n.data();
  const double d = -g.gap;
  const double vn = v[0] * n[0] + v[1] * n[1] + v[2] * n[2];
  const double kd15 = cc.stiffness_N_per_m1p5 * d * std::sqrt(d);
  const double fn = kd15 * (1.0 - cc.dissipation_s_per_m * vn);
  if (fn <= 0.0) return;
  const double vt[3] = {v[0] - vn * n[0], v[1] - vn * n[1], v[2] - vn * n[2]};
  const double vt2 = vt[0] * vt[0] + vt[1] * vt[1] + vt[2] * vt[2];
  const double s = std::sqrt(vt2 + cc.friction_vel_mps * cc.friction_vel_mps);
  const double mu = cc.friction_mu;
  for (int k = 0; k < 3; ++k) f[k] = fn * n[k] - mu * fn / s * vt[k];
  if (!dfdv) return;
  // fn(d, vn): dfn/dv = -k d^1.5 c n; dfn/dp = -1.5 k d^0.5 (1 - c vn) n (d = -gap, dgap/dp = n).
  const double a_v = -kd15 * cc.dissipation_s_per_m;
  const double a_p =
      -1.5 * cc.stiffness_N_per_m1p5 * std::sqrt(d) * (1.0 - cc.dissipation_s_per_m * vn);
  const double s3 = s * s * s;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const double P = (i == j ? 1.0 : 0.0) - n[i] * n[j];
      // F = fn n - mu fn vt / s
      const double coef_n = n[i] - mu * vt[i] / s;  // multiplies dfn
      const double tang = secant_friction ? P / s : P / s - vt[i] * vt[j] / s3;
      dfdv[3 * i + j] = coef_n * a_v * n[j] - mu * fn * tang;
      dfdp[3 * i + j] = coef_n * a_p * n[j];
    }
  }
}

void Model::setSagittal(State& s, const SagittalState& x) const {
  system_.realize(s, Stage::Instance);
  s.updQ() = 0;
  s.updU() = 0;
  trunk_.setQToFitTransform(s, Transform(Rotation(x[2], YAxis), Vec3(x[0], 0.0, x[1])));
  system_.realize(s, Stage::Position);
  trunk_.setUToFitVelocity(s, SpatialVec(Vec3(0.0, x[5], 0.0), Vec3(x[3], 0.0, x[4])));
  for (int i = 0; i < kNumJoints; ++i) s.updQ()[q_index_[i]] = cfg_.joints.spring_rest_rad[i];
  if (cfg_.outputs.point != OutputConfig::Point::kCenterOfMass) return;
  // Whole-body CoM at (x, z): with the joints fixed, a trunk translation moves the CoM
  // by the same amount, and (joint rates 0) a trunk linear-velocity change moves the CoM
  // velocity by the same amount, so one correction each is exact.
  system_.realize(s, Stage::Position);
  const Vec3 c = matter_.calcSystemMassCenterLocationInGround(s);
  const Vec3 p(2.0 * x[0] - c[0], 0.0, 2.0 * x[1] - c[2]);
  trunk_.setQToFitTransform(s, Transform(Rotation(x[2], YAxis), p));
  for (int i = 0; i < kNumJoints; ++i) s.updQ()[q_index_[i]] = cfg_.joints.spring_rest_rad[i];
  system_.realize(s, Stage::Position);
  trunk_.setUToFitVelocity(s, SpatialVec(Vec3(0.0, x[5], 0.0), Vec3(x[3], 0.0, x[4])));
  system_.realize(s, Stage::Velocity);
  const Vec3 vc = matter_.calcSystemMassCenterVelocityInGround(s);
  trunk_.setUToFitVelocity(
      s, SpatialVec(Vec3(0.0, x[5], 0.0), Vec3(2.0 * x[3] - vc[0], 0.0, 2.0 * x[4] - vc[2])));
}

SagittalState Model::sagittal(const State& s) const {
  const Transform& X = trunk_.getBodyTransform(s);
  const SpatialVec& V = trunk_.getBodyVelocity(s);
  const Mat33 R = X.R().asMat33();
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  if (cfg_.outputs.point == OutputConfig::Point::kCenterOfMass) {
    const Vec3 c = matter_.calcSystemMassCenterLocationInGround(s);
    const Vec3 vc = matter_.calcSystemMassCenterVelocityInGround(s);
    return {c[0], c[2], pitch, vc[0], vc[2], V[0][1]};
  }
  return {X.p()[0], X.p()[2], pitch, V[1][0], V[1][2], V[0][1]};
}

double Model::footGap(const State& s, int leg) const {
  const Vec3 p = footBody(leg).findStationLocationInGround(s, foot_station_[leg]);
  double hx = 0.0, hy = 0.0;
  const double h = terrain_->height(p[0], p[1], &hx, &hy);
  return (p[2] - h) / std::sqrt(1.0 + hx * hx + hy * hy) - cfg_.contact.foot_radius_m;
}

void Model::footGaps(const double* q, std::array<double, kNumLegs>& gaps) const {
  const double rf = cfg_.contact.foot_radius_m;
  if (!closed_form_chain_) {
    State& s = const_cast<State&>(state_);
    Vector& Q = s.updQ();
    for (int i = 0; i < s.getNQ(); ++i) Q[i] = q[i];
    system_.realize(s, Stage::Position);
    for (int leg = 0; leg < kNumLegs; ++leg) gaps[leg] = footGap(s, leg);
    return;
  }
  // Free mobilizer: q = [quaternion (normalised by Quaternion(Vec4)), position in ground].
  const Transform X_G0(Rotation(Quaternion(Vec4(q[0], q[1], q[2], q[3]))), Vec3(q[4], q[5], q[6]));
  for (int leg = 0; leg < kNumLegs; ++leg) {
    Transform X = X_G0;
    for (int j = 0; j < kJointsPerLeg; ++j) {
      const int i = jointIndex(leg, j);
      X = X * X_PF_[i] * Transform(Rotation(q[q_index_[i]], ZAxis), Vec3(0)) * X_MB_[i];
    }
    const Vec3 p = X * foot_station_[leg];
    double hx = 0.0, hy = 0.0;
    const double h = terrain_->height(p[0], p[1], &hx, &hy);
    gaps[leg] = (p[2] - h) / std::sqrt(1.0 + hx * hx + hy * hy) - rf;
  }
}

}  // namespace pronk::sim::detail
