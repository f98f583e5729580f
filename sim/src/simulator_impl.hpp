// Internals of Simulator (simulator.cpp: the public API; episode_runner.cpp: run();
// eigen_lu_solver.cpp: CVODE's linear solver): the model, both integrators' state, the CVODE
// session with its callbacks and the fall checks, and the streaming state.
#pragma once

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_linearsolver.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "energy_audit.hpp"
#include "fixed_step.hpp"
#include "model.hpp"
#include "pronk/common/config.hpp"
#include "pronk/sim/episode.hpp"
#include "tree_dynamics.hpp"

namespace pronk::sim {

using namespace SimTK;
using detail::Model;

namespace detail {
constexpr int kNumQuadratures = 3;
/// Dense direct SUNLinearSolver on Eigen's partial-pivoting LU (eigen_lu_solver.cpp).
SUNLinearSolver newEigenDenseSolver(int n, SUNContext ctx);
/// Times (offset + profile time) where the feedforward jumps: the nominal ZOH edges and
/// the stance-window edges of the Gaussian basis, inside (offset, t_end].
inline std::vector<double> feedforwardBreakpoints(const FeedforwardProfile& ff, double offset,
                                                  double t_end) {
  std::vector<double> b;
  if (ff.nominal_dt_s > 0.0)
    for (std::size_t k = 1; k <= ff.nominal_Nm.size(); ++k) {
      const double tk = offset + ff.nominal_dt_s * static_cast<double>(k);
      if (tk > t_end) break;
      b.push_back(tk);
    }
  if (!ff.weights.empty())
    for (double tw : {ff.t_touchdown_s, ff.t_takeoff_s})
      if (offset + tw > offset && offset + tw <= t_end) b.push_back(offset + tw);
  return b;
}

inline std::string fmt(double v) {
  std::ostringstream o;
  o.precision(6);
  o << v;
  return o.str();
}
}  // namespace detail

using detail::feedforwardBreakpoints;
using detail::fmt;
using detail::kNumQuadratures;
using detail::newEigenDenseSolver;

struct Simulator::Impl {
  explicit Impl(const SimConfig& cfg)
      : model(cfg),
        tree(model),
        stepper(tree),
        audit(model.cfg(), model.totalMass()),
        fixed(cfg.integrator.method == IntegratorConfig::Method::kFixedStep) {
    if (SUNContext_Create(nullptr, &ctx) != 0) throw std::runtime_error("SUNContext_Create failed");
    ny_mb = model.state().getNY();
    n = ny_mb + kNumQuadratures;
  }
  ~Impl() {
    closeSession();
    SUNContext_Free(&ctx);
  }

  Model model;
  detail::TreeDynamics tree;
  detail::FixedStepper stepper;
  detail::EnergyAccumulator audit;  ///< energy audit of run() (fixed-step path)
  bool fixed = true;                ///< integrator.method fixed_step (else CVODE BDF)
  detail::TreeEval scratch;
  SUNContext ctx = nullptr;
  int ny_mb = 0, n = 0;

  // --- one CVODE integration session ---
  void* cv = nullptr;
  N_Vector y = nullptr;
  N_Vector atol = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  double t = 0.0;
  long clamped_evals = 0;
  long jac_calls = 0;
  long jac_rhs = 0;  ///< realizations inside jac() (counted in rhs_evals)
  bool saw_nonfinite = false;
  std::string last_error;
  std::array<bool, kNumLegs> in_contact{};

  // streaming
  bool stream_open = false;
  FeedforwardProfile stream_ff;
  bool stream_has_ff = false;
  long clamped_commands = 0;

  void closeSession() {
    if (cv) CVodeFree(&cv);
    if (LS) SUNLinSolFree(LS);
    if (A) SUNMatDestroy(A);
    if (y) N_VDestroy(y);
    if (atol) N_VDestroy(atol);
    cv = nullptr;
    LS = nullptr;
    A = nullptr;
    y = nullptr;
    atol = nullptr;
  }

  static int rhs(realtype t, N_Vector yv, N_Vector ydot, void* ud) {
    auto* im = static_cast<Impl*>(ud);
    const double* yp = N_VGetArrayPointer(yv);
    double* dp = N_VGetArrayPointer(ydot);
    for (int i = 0; i < im->n; ++i) {
      if (!std::isfinite(yp[i])) {
        im->saw_nonfinite = true;
        return 1;
      }
    }
    try {
      State& s = im->model.state();
      s.updTime() = t;
      Vector& Y = s.updY();
      for (int i = 0; i < im->ny_mb; ++i) Y[i] = yp[i];
      im->model.system().realize(s, Stage::Acceleration);
      const Vector& yd = s.getYDot();
      for (int i = 0; i < im->ny_mb; ++i) dp[i] = yd[i];
      const detail::ForceReport& rep = im->model.report();
      dp[im->ny_mb] = rep.p_motor_abs_W;
      dp[im->ny_mb + 1] = rep.p_motor_W;
      dp[im->ny_mb + 2] = rep.p_passive_W;
      if (rep.any_clamped) ++im->clamped_evals;
    } catch (const std::exception& e) {
      im->last_error = e.what();
      return 1;
    }
    for (int i = 0; i < im->n; ++i) {
      if (!std::isfinite(dp[i])) {
        im->saw_nonfinite = true;
        return 1;
      }
    }
    return 0;
  }

  /// Difference-quotient Jacobian with the structure of the problem (docs/sim.md,
  /// "Jacobian"): the same increments as CVODE's internal dense DQ Jacobian
  /// (cvLsDenseDQJac), but (1) the three quadrature columns are exactly zero (no
  /// rhs depends on the accumulated energies), and (2) the 18 generalized-speed
  /// columns perturb only U, so Simbody keeps its Position-stage cache (kinematics,
  /// articulated-body inertias) and recomputes only Velocity..Acceleration.
  static int jac(realtype t, N_Vector yv, N_Vector fy, SUNMatrix J, void* ud, N_Vector ewt_v,
                 N_Vector, N_Vector) {
    auto* im = static_cast<Impl*>(ud);
    ++im->jac_calls;
    const double* yp = N_VGetArrayPointer(yv);
    const double* fp = N_VGetArrayPointer(fy);
    if (CVodeGetErrWeights(im->cv, ewt_v) != CV_SUCCESS) return -1;
    const double* ewt = N_VGetArrayPointer(ewt_v);
    double h = 0.0;
    CVodeGetCurrentStep(im->cv, &h);
    const double uround = std::numeric_limits<double>::epsilon();
    const double srur = std::sqrt(uround);
    const double fnorm = N_VWrmsNorm(fy, ewt_v);
    const double min_inc = fnorm != 0.0 ? 1000.0 * std::abs(h) * uround * im->n * fnorm : 1.0;
    SUNMatZero(J);
    try {
      State& s = im->model.state();
      const int nq = s.getNQ();
      s.updTime() = t;
      Vector& Y = s.updY();
      for (int i = 0; i < im->ny_mb; ++i) Y[i] = yp[i];
      auto column = [&](int j, double inc) -> int {
        ++im->jac_rhs;
        im->model.system().realize(s, Stage::Acceleration);
        const Vector& yd = s.getYDot();
        const detail::ForceReport& rep = im->model.report();
        double* col = SUNDenseMatrix_Column(J, j);
        const double inv = 1.0 / inc;
        for (int i = 0; i < im->ny_mb; ++i) col[i] = (yd[i] - fp[i]) * inv;
        col[im->ny_mb] = (rep.p_motor_abs_W - fp[im->ny_mb]) * inv;
        col[im->ny_mb + 1] = (rep.p_motor_W - fp[im->ny_mb + 1]) * inv;
        col[im->ny_mb + 2] = (rep.p_passive_W - fp[im->ny_mb + 2]) * inv;
        for (int i = 0; i < im->n; ++i)
          if (!std::isfinite(col[i])) return 1;
        return 0;
      };
      for (int j = 0; j < im->ny_mb; ++j) {
        const double inc = std::max(srur * std::abs(yp[j]), min_inc / ewt[j]);
        int rc = 0;
        if (j < nq) {
          s.updQ()[j] = yp[j] + inc;
          rc = column(j, inc);
          s.updQ()[j] = yp[j];
        } else {
          s.updU()[j - nq] = yp[j] + inc;
          rc = column(j, inc);
          s.updU()[j - nq] = yp[j];
        }
        if (rc != 0) {
          im->saw_nonfinite = true;
          return 1;
        }
      }
    } catch (const std::exception& e) {
      im->last_error = e.what();
      return 1;
    }
    return 0;
  }

  static int roots(realtype t, N_Vector yv, realtype* g, void* ud) {
    auto* im = static_cast<Impl*>(ud);
    const double* yp = N_VGetArrayPointer(yv);
    try {
      // Closed-form foot kinematics from q: no Simbody realization (docs/sim.md).
      std::array<double, kNumLegs> gaps{};
      im->model.footGaps(yp, gaps);
      for (int leg = 0; leg < kNumLegs; ++leg) g[leg] = gaps[leg];
    } catch (const std::exception& e) {
      im->last_error = e.what();
      return -1;
    }
    return 0;
  }

  static void errHandler(int code, const char* module, const char* function, char* msg, void* ud) {
    auto* im = static_cast<Impl*>(ud);
    im->last_error = std::string(function ? function : "") + ": " + (msg ? msg : "");
  }

  /// Loads Y (Simbody part) into the model state and realizes `stage`.
  /// If the model state already holds exactly (time, yp), its cache is kept up to
  /// Velocity (the samples, fall checks and outputs at one instant share one
  /// kinematics realization); force-dependent stages are always recomputed because
  /// the controls may have changed.
  void loadState(const double* yp, double time, Stage stage) {
    State& s = model.state();
    bool same = s.getTime() == time;
    if (same) {
      const Vector& Yc = s.getY();
      for (int i = 0; i < ny_mb && same; ++i) same = Yc[i] == yp[i];
    }
    if (same) {
      if (s.getSystemStage() >= Stage::Dynamics) s.invalidateAllCacheAtOrAbove(Stage::Dynamics);
    } else {
      s.updTime() = time;
      Vector& Y = s.updY();
      for (int i = 0; i < ny_mb; ++i) Y[i] = yp[i];
    }
    model.system().realize(s, stage);
  }

  /// Starts a session from the current model state (its Y) at time t0.
  void openSession(double t0) {
    closeSession();
    const IntegratorConfig& ic = model.cfg().integrator;
    y = N_VNew_Serial(n, ctx);
    atol = N_VNew_Serial(n, ctx);
    double* yp = N_VGetArrayPointer(y);
    double* ap = N_VGetArrayPointer(atol);
    const Vector& Y = model.state().getY();
    for (int i = 0; i < ny_mb; ++i) yp[i] = Y[i];
    for (int i = ny_mb; i < n; ++i) yp[i] = 0.0;
    const int nq = model.state().getNQ();
    for (int i = 0; i < n; ++i) {
      if (i < 4)
        ap[i] = ic.atol_quaternion;
      else if (i < nq)
        ap[i] = ic.atol_position_m;
      else if (i < ny_mb)
        ap[i] = ic.atol_velocity;
      else
        ap[i] = ic.atol_energy_J;
    }
    if (fixed) {
      stepper.setObserver(nullptr);  // run() attaches the energy audit
      stepper.init(t0, yp, ic.fixed_step_s,
                   ic.scheme == IntegratorConfig::Scheme::kRos34pw2
                       ? detail::FixedStepper::Scheme::kRos34pw2
                       : detail::FixedStepper::Scheme::kRos2);
      t = t0;
      clamped_evals = 0;
      jac_calls = 0;
      jac_rhs = 0;
      saw_nonfinite = false;
      last_error.clear();
      const detail::TreeEval& e = stepper.current();
      for (int leg = 0; leg < kNumLegs; ++leg) in_contact[leg] = e.rep.gap_m[leg] < 0.0;
      return;
    }
    cv = CVodeCreate(CV_BDF, ctx);
    CVodeSetErrHandlerFn(cv, &Impl::errHandler, this);
    CVodeInit(cv, &Impl::rhs, t0, y);
    CVodeSVtolerances(cv, ic.rtol, atol);
    CVodeSetUserData(cv, this);
    A = SUNDenseMatrix(n, n, ctx);
    LS = newEigenDenseSolver(n, ctx);
    if (!A || !LS || CVodeSetLinearSolver(cv, LS, A) != CVLS_SUCCESS)
      throw std::runtime_error("CVODE dense linear solver setup failed");
    // Structured DQ Jacobian (docs/sim.md, "Performance"). CVODE's default Jacobian
    // reuse (msbj 51) and BDF order 5 are kept: msbj 100 or order <= 3 are 6-11 %
    // cheaper but leave the convergence band or break the lossless energy test.
    CVodeSetJacFn(cv, &Impl::jac);
    CVodeSetMaxNumSteps(cv, ic.max_steps);
    CVodeSetMaxStep(cv, ic.max_step_s);
    CVodeSetInitStep(cv, 1e-5);  // fixed, so outputs do not depend on the sampling grid
    CVodeSetMaxHnilWarns(cv, -1);
    CVodeRootInit(cv, kNumLegs, &Impl::roots);
    CVodeSetNoInactiveRootWarn(cv);
    t = t0;
    clamped_evals = 0;
    jac_calls = 0;
    jac_rhs = 0;
    saw_nonfinite = false;
    last_error.clear();
    loadState(yp, t0, Stage::Position);
    for (int leg = 0; leg < kNumLegs; ++leg)
      in_contact[leg] = model.footGap(model.state(), leg) < 0.0;
  }

  /// Normalises the quaternion of the Free mobilizer in the model state.
  void normalizeModelState() {
    model.system().realize(model.state(), Stage::Time);
    model.matter().normalizeQuaternions(model.state());
  }

  /// Returns an empty string if the state at the last loadState is acceptable.
  std::string checkFall(double time) {
    const State& s = model.state();
    const Transform& X = model.trunk().getBodyTransform(s);
    return fallReason(X.R().asMat33(), X.p()[2], time);
  }
  std::string fallReason(const Mat33& R, double z, double time) const {
    const FallConfig& fc = model.cfg().fall;
    const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
    const double roll = std::atan2(R(2, 1), R(2, 2));
    if (z < fc.min_trunk_height_m)
      return "trunk height " + fmt(z) + " m below fall.min_trunk_height_m at t = " + fmt(time) +
             " s";
    if (std::abs(pitch) > fc.max_abs_pitch_rad)
      return "|pitch| " + fmt(std::abs(pitch)) +
             " rad over fall.max_abs_pitch_rad at t = " + fmt(time) + " s";
    if (std::abs(roll) > fc.max_abs_roll_rad)
      return "|roll| " + fmt(std::abs(roll)) +
             " rad over fall.max_abs_roll_rad at t = " + fmt(time) + " s";
    return {};
  }

  TrajectorySample sample(double time) {
    TrajectorySample ts;
    ts.t_s = time;
    if (fixed) {
      const detail::TreeEval& e = evalAt(time);
      ts.sagittal = tree.sagittal(e);
      const Eigen::Matrix3d& R = e.trunk_R;
      ts.y_m = e.trunk_p[1];
      ts.roll_rad = std::atan2(R(2, 1), R(2, 2));
      ts.yaw_rad = std::atan2(R(1, 0), R(0, 0));
      for (int i = 0; i < kNumJoints; ++i) {
        ts.q[i] = e.y[7 + i];
        ts.qd[i] = e.y[detail::kTreeNq + 6 + i];
      }
      ts.tau_motor = e.rep.tau_motor;
      for (int leg = 0; leg < kNumLegs; ++leg) {
        ts.contact[leg] = e.rep.gap_m[leg] < 0.0;
        ts.foot_force_z_N[leg] = e.rep.force_z_N[leg];
      }
      return ts;
    }
    const double* yp = N_VGetArrayPointer(y);
    loadState(yp, time, Stage::Dynamics);
    const State& s = model.state();
    ts.sagittal = model.sagittal(s);
    const Transform& X = model.trunk().getBodyTransform(s);
    const Mat33 R = X.R().asMat33();
    ts.y_m = X.p()[1];
    ts.roll_rad = std::atan2(R(2, 1), R(2, 2));
    ts.yaw_rad = std::atan2(R(1, 0), R(0, 0));
    model.jointStates(s, ts.q, ts.qd);
    const detail::ForceReport& rep = model.report();
    ts.tau_motor = rep.tau_motor;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      ts.contact[leg] = rep.gap_m[leg] < 0.0;
      ts.foot_force_z_N[leg] = rep.force_z_N[leg];
    }
    return ts;
  }

  /// ZOH: recompute the held torques from the state in `y` at `time`.
  void updateHold(double time) {
    const double* yp = N_VGetArrayPointer(y);
    loadState(yp, time, Stage::Velocity);
    JointArray q, qd;
    model.jointStates(model.state(), q, qd);
    detail::Controls& c = model.controls();
    c.zoh = false;
    bool clamped = false;
    model.motorTorques(time, q, qd, c.tau_hold, clamped, &c.ff_hold);
    if (clamped) ++clamped_evals;
    c.zoh = true;
    if (fixed) stepper.refresh();  // the held torques changed at this stop
  }

  // --- integrator-independent driver calls (CVODE or the fixed-step ROS2) ---
  int integrate(double tout, double* tret) {
    if (!fixed) return CVode(cv, tout, y, tret, CV_NORMAL);
    const int f = stepper.advance(tout, N_VGetArrayPointer(y), tret);
    if (f == detail::FixedStepper::kFailure) {
      saw_nonfinite = stepper.sawNonFinite();
      last_error = "non-finite state in the fixed-step integrator";
      return -1;
    }
    return f == detail::FixedStepper::kRoot ? CV_ROOT_RETURN : CV_SUCCESS;
  }
  void setStopTime(double ts) {
    if (fixed)
      stepper.setStopTime(ts);
    else
      CVodeSetStopTime(cv, ts);
  }
  void rootInfo(int* found) {
    if (fixed)
      stepper.rootInfo(found);
    else
      CVodeGetRootInfo(cv, found);
  }
  /// Evaluation of the recursive dynamics at the current (t, y): the stepper's own if it
  /// is at that point, else a fresh one (fixed-step path only).
  const detail::TreeEval& evalAt(double time) {
    const double* yp = N_VGetArrayPointer(y);
    const detail::TreeEval& c = stepper.current();
    bool same = c.t == time;
    for (int i = 0; i < n && same; ++i) same = c.y[i] == yp[i];
    if (same) return c;
    tree.evaluate(time, yp, scratch, false);
    return scratch;
  }
  SagittalState sagittalNow(double time) {
    if (fixed) return tree.sagittal(evalAt(time));
    loadState(N_VGetArrayPointer(y), time, Stage::Velocity);
    return model.sagittal(model.state());
  }
  /// Fall check from the trunk pose in y (no realization needed).
  std::string checkFallNow(double time) {
    if (!fixed) {
      loadState(N_VGetArrayPointer(y), time, Stage::Velocity);
      return checkFall(time);
    }
    const double* q = N_VGetArrayPointer(y);
    const Rotation Rq(Quaternion(Vec4(q[0], q[1], q[2], q[3])));
    return fallReason(Rq.asMat33(), q[6], time);
  }

  EpisodeResult run(const EpisodeRequest& req);
};

}  // namespace pronk::sim
