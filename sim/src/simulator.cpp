// CVODE driver for the Simbody plant (see docs/sim.md).
//
// ODE state: y = [Simbody Y = (q: 7 free + 12 pins, u: 6 + 12), E_abs, W_motor, W_passive].
// rhs: the recipe of Simbody's own integrators (set t and Y, realize to
// Acceleration, read YDot) plus three power quadratures reported by the force
// element. Root functions: the four foot clearances (touchdown/take-off).
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_linearsolver.h>
#include <sunmatrix/sunmatrix_dense.h>

// The sim sources are compiled with -UNDEBUG (Simbody layout, see CMakeLists.txt):
// keep Eigen's run-time asserts off as in every other translation unit.
#define EIGEN_NO_DEBUG
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "energy_audit.hpp"
#include "fixed_step.hpp"
#include "model.hpp"
#include "pronk/common/config.hpp"
#include "pronk/sim/episode.hpp"
#include "tree_dynamics.hpp"

namespace pronk::sim {

using namespace SimTK;
using detail::Model;

const char* toString(Status s) {
  switch (s) {
    case Status::kOk:
      return "ok";
    case Status::kFell:
      return "fell";
    case Status::kNonFinite:
      return "non_finite";
    case Status::kIntegratorFailure:
      return "integrator_failure";
    case Status::kInvalidRequest:
      return "invalid_request";
  }
  return "unknown";
}

namespace {
constexpr int kNumQuadratures = 3;

/// Dense direct SUNLinearSolver backed by Eigen's partial-pivoting LU (vectorised;
/// the n = 40 Newton matrix is factored/solved ~5x faster than SUNDIALS' scalar
/// denseGETRF/GETRS, which were ~12 % of the run time). Same algorithm (LU with
/// row pivoting) as SUNLinSol_Dense; CVODE forms M = I - gamma J in the dense A.
struct EigenLuContent {
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  int n = 0;
  sunindextype last_flag = 0;
};

SUNLinearSolver newEigenDenseSolver(int n, SUNContext ctx) {
  SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
  if (!S) return nullptr;
  auto* c = new EigenLuContent;
  c->n = n;
  c->lu = Eigen::PartialPivLU<Eigen::MatrixXd>(n);
  S->content = c;
  S->ops->gettype = [](SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; };
  S->ops->getid = [](SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; };
  S->ops->initialize = [](SUNLinearSolver) { return static_cast<int>(SUNLS_SUCCESS); };
  S->ops->setup = [](SUNLinearSolver LS, SUNMatrix A) {
    auto* c = static_cast<EigenLuContent*>(LS->content);
    c->lu.compute(Eigen::Map<const Eigen::MatrixXd>(SUNDenseMatrix_Data(A), c->n, c->n));
    const auto d = c->lu.matrixLU().diagonal();
    for (int i = 0; i < c->n; ++i) {
      if (d[i] == 0.0 || !std::isfinite(d[i])) {
        c->last_flag = i + 1;
        return static_cast<int>(SUNLS_LUFACT_FAIL);  // recoverable: CVODE retries with smaller h
      }
    }
    c->last_flag = 0;
    return static_cast<int>(SUNLS_SUCCESS);
  };
  S->ops->solve = [](SUNLinearSolver LS, SUNMatrix, N_Vector x, N_Vector b, realtype) {
    auto* c = static_cast<EigenLuContent*>(LS->content);
    Eigen::Map<Eigen::VectorXd> xv(N_VGetArrayPointer(x), c->n);
    xv = c->lu.solve(Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(b), c->n));
    return static_cast<int>(SUNLS_SUCCESS);
  };
  S->ops->lastflag = [](SUNLinearSolver LS) {
    return static_cast<EigenLuContent*>(LS->content)->last_flag;
  };
  S->ops->free = [](SUNLinearSolver LS) {
    if (!LS) return static_cast<int>(SUNLS_SUCCESS);
    delete static_cast<EigenLuContent*>(LS->content);
    LS->content = nullptr;
    SUNLinSolFreeEmpty(LS);
    return static_cast<int>(SUNLS_SUCCESS);
  };
  return S;
}

/// Times (offset + profile time) where the feedforward jumps: the nominal ZOH edges and
/// the stance-window edges of the Gaussian basis, inside (offset, t_end].
std::vector<double> feedforwardBreakpoints(const FeedforwardProfile& ff, double offset,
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

std::string fmt(double v) {
  std::ostringstream o;
  o.precision(6);
  o << v;
  return o.str();
}
}  // namespace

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

namespace {

std::string validateRequest(const EpisodeRequest& r, int n_states) {
  auto finite = [](const auto& arr) {
    for (double v : arr)
      if (!std::isfinite(v)) return false;
    return true;
  };
  if (!(r.duration_s > 0.0) || !std::isfinite(r.duration_s) || r.duration_s > 1e4)
    return "duration_s: must be in (0, 1e4]";
  if (r.continue_from.empty()) {
    if (!finite(r.initial)) return "initial: not finite";
  } else {
    if (static_cast<int>(r.continue_from.size()) != n_states)
      return "continue_from: expected " + std::to_string(n_states) + " values, got " +
             std::to_string(r.continue_from.size());
    if (!finite(r.continue_from)) return "continue_from: not finite";
  }
  if (!finite(r.kp)) return "kp: not finite";
  if (!finite(r.kd)) return "kd: not finite";
  if (!finite(r.q_ref)) return "q_ref: not finite";
  if (!finite(r.qd_ref)) return "qd_ref: not finite";
  for (int i = 0; i < kNumJoints; ++i) {
    if (r.kp[i] < 0.0 || r.kp[i] > 1e4) return "kp[" + std::to_string(i) + "]: must be in [0, 1e4]";
    if (r.kd[i] < 0.0 || r.kd[i] > 1e3) return "kd[" + std::to_string(i) + "]: must be in [0, 1e3]";
  }
  double prev = 0.0;
  for (std::size_t i = 0; i < r.output_times_s.size(); ++i) {
    const double v = r.output_times_s[i];
    if (!std::isfinite(v) || v < prev || v > r.duration_s + 1e-12)
      return "output_times_s[" + std::to_string(i) + "]: must be ascending in [0, duration_s]";
    prev = v;
  }
  if (!(r.sample_rate_hz >= 0.0) || r.sample_rate_hz > 1e5)
    return "sample_rate_hz: must be in [0, 1e5]";
  try {
    r.feedforward.validate();
  } catch (const std::exception& e) {
    return e.what();
  }
  return {};
}

}  // namespace

EpisodeResult Simulator::Impl::run(const EpisodeRequest& req) {
  EpisodeResult res;
  const std::string bad = validateRequest(req, ny_mb);
  if (!bad.empty()) {
    res.status = Status::kInvalidRequest;
    res.reason = bad;
    return res;
  }
  stream_open = false;
  State& s = model.state();
  if (req.continue_from.empty()) {
    model.setSagittal(s, req.initial);
  } else {
    Vector& Y = s.updY();
    for (int i = 0; i < ny_mb; ++i) Y[i] = req.continue_from[static_cast<std::size_t>(i)];
  }
  normalizeModelState();
  detail::Controls& c = model.controls();
  c = detail::Controls{};
  c.kp = req.kp;
  c.kd = req.kd;
  c.q_ref = req.q_ref;
  c.qd_ref = req.qd_ref;
  c.feedforward = &req.feedforward;
  c.ff_time_origin_s = 0.0;
  const double rate = model.cfg().control.rate_hz;
  openSession(0.0);
  if (fixed) {
    stepper.setBreakpoints(feedforwardBreakpoints(req.feedforward, 0.0, req.duration_s));
    const IntegratorConfig& ic = model.cfg().integrator;
    const FeedforwardProfile& ff = req.feedforward;
    if (ff.t_takeoff_s > ff.t_touchdown_s && ic.stance_step_s < ic.fixed_step_s)
      stepper.setFineWindow(std::max(0.0, ff.t_touchdown_s - ic.stance_margin_s),
                            ff.t_takeoff_s + ic.stance_margin_s, ic.stance_step_s);
    audit.begin(stepper.current(), ff.t_touchdown_s, ff.t_takeoff_s);
    stepper.setObserver(&audit);
  }
  if (rate > 0.0) {
    c.zoh = true;
    updateHold(0.0);
  }

  const double T = req.duration_s;
  const double dt_sample = req.sample_rate_hz > 0.0 ? 1.0 / req.sample_rate_hz : 0.0;
  const double dt_check = dt_sample > 0.0 ? std::min(dt_sample, 2e-3) : 2e-3;
  const double dt_tick = rate > 0.0 ? 1.0 / rate : 0.0;
  long k_sample = 0, k_check = 0, k_tick = 0;
  std::size_t k_out = 0;
  int n_contact = 0;
  for (bool b : in_contact) n_contact += b ? 1 : 0;

  const double x0 = sagittalNow(0.0)[0];
  if (dt_sample > 0.0) {
    res.trajectory.reserve(static_cast<std::size_t>(T / dt_sample) + 3);
    res.trajectory.push_back(sample(0.0));
    k_sample = 1;
  }
  std::string fall_reason;
  double fall_time = -1.0;

  auto nextOf = [&](double dt, long k) {
    return dt > 0.0 ? std::min(T, dt * static_cast<double>(k)) : T;
  };
  setStopTime(rate > 0.0 ? std::min(T, dt_tick) : T);
  if (rate > 0.0) k_tick = 1;
  k_check = 1;

  // Outputs exactly at t = 0.
  while (k_out < req.output_times_s.size() && req.output_times_s[k_out] <= 0.0) {
    res.outputs.push_back(sagittalNow(0.0));
    ++k_out;
  }

  int flag = CV_SUCCESS;
  while (t < T) {
    double tout = T;
    if (dt_sample > 0.0) tout = std::min(tout, nextOf(dt_sample, k_sample));
    tout = std::min(tout, nextOf(dt_check, k_check));
    if (k_out < req.output_times_s.size()) tout = std::min(tout, req.output_times_s[k_out]);
    if (rate > 0.0) tout = std::min(tout, nextOf(dt_tick, k_tick));
    double tret = t;
    if (tout > t) {
      flag = integrate(tout, &tret);
      if (flag < 0) break;
    } else {
      flag = CV_SUCCESS;  // several targets at the same instant
      tret = tout;
    }
    t = tret;
    if (flag == CV_ROOT_RETURN) {
      int found[kNumLegs] = {0, 0, 0, 0};
      rootInfo(found);
      for (int leg = 0; leg < kNumLegs; ++leg) {
        if (found[leg] == 0) continue;
        const bool touch = found[leg] < 0;
        if (touch == in_contact[leg]) continue;
        in_contact[leg] = touch;
        res.foot_events.push_back({t, static_cast<double>(leg), touch ? 1.0 : -1.0});
        const int before = n_contact;
        n_contact += touch ? 1 : -1;
        if (before == 0 && n_contact > 0) res.touchdown_times_s.push_back(t);
        if (before > 0 && n_contact == 0) res.takeoff_times_s.push_back(t);
      }
      continue;  // same tout again
    }
    // Reached tout (CV_SUCCESS or CV_TSTOP_RETURN).
    if (t >= tout) t = tout;
    if (rate > 0.0 && t >= nextOf(dt_tick, k_tick)) {
      ++k_tick;
      updateHold(t);
      setStopTime(nextOf(dt_tick, k_tick));
    }
    while (k_out < req.output_times_s.size() && req.output_times_s[k_out] <= t) {
      res.outputs.push_back(sagittalNow(t));
      ++k_out;
    }
    if (dt_sample > 0.0 && t >= nextOf(dt_sample, k_sample)) {
      res.trajectory.push_back(sample(t));
      ++k_sample;
    }
    if (t >= nextOf(dt_check, k_check)) ++k_check;
    if (fall_time < 0.0) {
      fall_reason = checkFallNow(t);
      if (!fall_reason.empty()) {
        fall_time = t;
        if (req.stop_on_fall) break;
      }
    }
  }

  // Finalise.
  const double* yp = N_VGetArrayPointer(y);
  res.t_end_s = t;
  if (flag < 0) {
    res.status = saw_nonfinite ? Status::kNonFinite : Status::kIntegratorFailure;
    res.reason = std::string("CVODE flag ") + std::to_string(flag) + " at t = " + fmt(t) + " s" +
                 (last_error.empty() ? "" : ": " + last_error);
  } else if (fall_time >= 0.0) {
    res.status = Status::kFell;
    res.reason = fall_reason;
  }
  bool finite = true;
  for (int i = 0; i < n; ++i) finite = finite && std::isfinite(yp[i]);
  if (!finite) {
    res.status = Status::kNonFinite;
    if (res.reason.empty()) res.reason = "non-finite state at t = " + fmt(t) + " s";
  }
  if (finite) {
    res.final_state = sagittalNow(t);
    res.final_full_state.assign(yp, yp + ny_mb);
    if (dt_sample > 0.0 && (res.trajectory.empty() || res.trajectory.back().t_s < t - 1e-9))
      res.trajectory.push_back(sample(t));
  }
  res.energy_J = yp[ny_mb];
  res.motor_work_J = yp[ny_mb + 1];
  res.passive_work_J = yp[ny_mb + 2];
  res.distance_m = res.final_state[0] - x0;
  const double mgd = model.totalMass() * model.cfg().gravity_mps2 * res.distance_m;
  res.cot = (res.distance_m > 0.0 && mgd > 0.0) ? res.energy_J / mgd : 0.0;
  if (fixed) {
    res.energy_audit = audit.result();
    stepper.setObserver(nullptr);
    // One analytic stiff-part Jacobian per step (part of each end-of-step evaluation).
    res.rhs_evals = stepper.evaluations();
    res.jacobian_evals = stepper.steps();
    res.steps = stepper.steps();
  } else {
    long nfe = 0, nje = 0, nfe_ls = 0, nst = 0;
    CVodeGetNumRhsEvals(cv, &nfe);
    CVodeGetNumLinRhsEvals(cv, &nfe_ls);
    CVodeGetNumJacEvals(cv, &nje);
    CVodeGetNumSteps(cv, &nst);
    res.rhs_evals = nfe + nfe_ls + jac_rhs;
    res.jacobian_evals = nje;
    res.steps = nst;
  }
  res.clamped_torque_evals = clamped_evals;
  c.feedforward = nullptr;
  closeSession();
  return res;
}

// ---------------------------------------------------------------------------

Simulator::Simulator(const SimConfig& config) {
  validateSimConfig(config);
  impl_ = std::make_unique<Impl>(config);
}
Simulator::~Simulator() = default;

EpisodeResult Simulator::run(const EpisodeRequest& request) {
  try {
    return impl_->run(request);
  } catch (const std::exception& e) {  // never crash the caller on a physics failure
    impl_->closeSession();
    impl_->model.controls().feedforward = nullptr;
    EpisodeResult res;
    res.status = Status::kIntegratorFailure;
    res.reason = std::string("exception: ") + e.what();
    return res;
  }
}

void Simulator::reset(const SagittalState& initial) {
  for (double v : initial)
    if (!std::isfinite(v)) throw std::invalid_argument("initial: not finite");
  impl_->model.setSagittal(impl_->model.state(), initial);
  impl_->normalizeModelState();
  detail::Controls& c = impl_->model.controls();
  c = detail::Controls{};
  impl_->stream_has_ff = false;
  impl_->openSession(0.0);
  impl_->stream_open = true;
}

void Simulator::resetFull(const std::vector<double>& full) {
  if (static_cast<int>(full.size()) != impl_->ny_mb)
    throw std::invalid_argument("full_state: expected " + std::to_string(impl_->ny_mb) + " values");
  for (double v : full)
    if (!std::isfinite(v)) throw std::invalid_argument("full_state: not finite");
  Vector& Y = impl_->model.state().updY();
  for (int i = 0; i < impl_->ny_mb; ++i) Y[i] = full[static_cast<std::size_t>(i)];
  impl_->normalizeModelState();
  impl_->model.controls() = detail::Controls{};
  impl_->stream_has_ff = false;
  impl_->openSession(0.0);
  impl_->stream_open = true;
}

void Simulator::setFeedforward(const FeedforwardProfile& profile) {
  setFeedforward(profile, impl_->t);
}

void Simulator::setFeedforward(const FeedforwardProfile& profile, double start_s) {
  if (!std::isfinite(start_s)) throw std::invalid_argument("start_s: not finite");
  profile.validate();
  impl_->stream_ff = profile;
  impl_->stream_has_ff = true;
  impl_->model.controls().feedforward = &impl_->stream_ff;
  impl_->model.controls().ff_time_origin_s = start_s;
  if (impl_->fixed && impl_->stream_open) {
    impl_->stepper.refresh();
    // Breakpoints at or before the current time are skipped by the stepper.
    impl_->stepper.setBreakpoints(feedforwardBreakpoints(profile, start_s, impl_->t + 3600.0));
  }
}

bool Simulator::step(double dt_s, const JointCommand& cmd) {
  Impl& im = *impl_;
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) throw std::invalid_argument("dt_s: must be > 0");
  auto check = [](const JointArray& a, const char* name) {
    for (int i = 0; i < kNumJoints; ++i)
      if (!std::isfinite(a[i]))
        throw std::invalid_argument(std::string(name) + "[" + std::to_string(i) + "]: not finite");
  };
  check(cmd.q_ref, "q_ref");
  check(cmd.qd_ref, "qd_ref");
  check(cmd.kp, "kp");
  check(cmd.kd, "kd");
  check(cmd.tau_ff, "tau_ff");
  if (!im.stream_open) reset(SagittalState{0.0, 0.35, 0.0, 0.0, 0.0, 0.0});
  detail::Controls& c = im.model.controls();
  const JointConfig& jc = im.model.cfg().joints;
  bool clamped = false;
  auto clampTo = [&clamped](double v, double lo, double hi) {
    const double r = std::clamp(v, lo, hi);
    if (r != v) clamped = true;
    return r;
  };
  for (int i = 0; i < kNumJoints; ++i) {
    const int type = i % kJointsPerLeg;
    c.q_ref[i] = clampTo(cmd.q_ref[i], jc.q_min_rad[type], jc.q_max_rad[type]);
    c.qd_ref[i] = clampTo(cmd.qd_ref[i], -30.1, 30.1);
    c.kp[i] = clampTo(cmd.kp[i], 0.0, 500.0);
    c.kd[i] = clampTo(cmd.kd[i], 0.0, 50.0);
    c.tau_const[i] = clampTo(cmd.tau_ff[i], -jc.torque_limit_Nm[type], jc.torque_limit_Nm[type]);
  }
  if (clamped) ++im.clamped_commands;
  const double t_end = im.t + dt_s;
  if (im.fixed) im.stepper.refresh();  // new command from here on
  im.setStopTime(t_end);
  while (im.t < t_end) {
    double tret = im.t;
    const int flag = im.integrate(t_end, &tret);
    if (flag < 0) {
      im.stream_open = false;
      return false;
    }
    im.t = tret;
    if (flag == CV_ROOT_RETURN) {
      int found[kNumLegs] = {0, 0, 0, 0};
      im.rootInfo(found);
      for (int leg = 0; leg < kNumLegs; ++leg)
        if (found[leg] != 0) im.in_contact[leg] = found[leg] < 0;
    }
  }
  im.t = t_end;
  if (!im.checkFallNow(im.t).empty()) {
    im.stream_open = false;
    return false;
  }
  return true;
}

JointStateOut Simulator::currentState() const {
  Impl& im = *impl_;
  JointStateOut out;
  if (!im.stream_open) return out;
  im.loadState(N_VGetArrayPointer(im.y), im.t, Stage::Dynamics);
  const State& s = im.model.state();
  out.t_s = im.t;
  im.model.jointStates(s, out.q, out.qd);
  out.tau_motor = im.model.report().tau_motor;
  const Transform& X = im.model.trunk().getBodyTransform(s);
  const Quaternion qt = X.R().convertRotationToQuaternion();
  out.base_pose = {X.p()[0], X.p()[1], X.p()[2], qt[0], qt[1], qt[2], qt[3]};
  const SpatialVec& V = im.model.trunk().getBodyVelocity(s);
  out.base_twist = {V[1][0], V[1][1], V[1][2], V[0][0], V[0][1], V[0][2]};
  out.sagittal = im.model.sagittal(s);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    out.contact[leg] = im.model.report().gap_m[leg] < 0.0;
    out.foot_force_z_N[leg] = im.model.report().force_z_N[leg];
  }
  const JointConfig& jc = im.model.cfg().joints;
  for (int i = 0; i < kNumJoints; ++i)
    out.spring_torque_Nm[i] = -jc.spring_k_Nm_per_rad[i] * (out.q[i] - jc.spring_rest_rad[i]);
  return out;
}

std::vector<double> Simulator::fullState() const {
  if (!impl_->stream_open) {
    const Vector& Y = impl_->model.state().getY();
    return std::vector<double>(&Y[0], &Y[0] + impl_->ny_mb);
  }
  const double* yp = N_VGetArrayPointer(impl_->y);
  return std::vector<double>(yp, yp + impl_->ny_mb);
}

long Simulator::clampedCommandCount() const { return impl_->clamped_commands; }
double Simulator::totalMass() const { return impl_->model.totalMass(); }
int Simulator::numStates() const { return impl_->ny_mb; }
const SimConfig& Simulator::config() const { return impl_->model.cfg(); }
double Simulator::terrainHeight(double x, double y) const {
  return impl_->model.terrain().height(x, y);
}

std::array<std::array<double, 3>, kNumLegs> Simulator::hipPositions(const SagittalState& x) const {
  Impl& im = *impl_;
  im.stream_open = false;
  State& s = im.model.state();
  im.model.setSagittal(s, x);
  im.model.system().realize(s, Stage::Position);
  std::array<std::array<double, 3>, kNumLegs> out{};
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const Vec3 p = im.model.jointBody(jointIndex(leg, kHip)).getBodyOriginLocation(s);
    out[leg] = {p[0], p[1], p[2]};
  }
  return out;
}

std::array<std::array<double, 3>, kNumLegs> Simulator::footPositions(const SagittalState& x,
                                                                     const JointArray& q) const {
  Impl& im = *impl_;
  im.stream_open = false;
  State& s = im.model.state();
  im.model.setSagittal(s, x);
  for (int i = 0; i < kNumJoints; ++i) s.updQ()[im.model.qIndex(i)] = q[i];
  im.model.system().realize(s, Stage::Position);
  std::array<std::array<double, 3>, kNumLegs> out{};
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const Vec3 p = im.model.footBody(leg).findStationLocationInGround(s, im.model.footStation(leg));
    out[leg] = {p[0], p[1], p[2]};
  }
  return out;
}

double Simulator::mechanicalEnergy(const std::vector<double>& full) const {
  Impl& im = *impl_;
  if (static_cast<int>(full.size()) != im.ny_mb)
    throw std::invalid_argument("full_state: wrong size");
  im.stream_open = false;
  State& s = im.model.state();
  Vector& Y = s.updY();
  for (int i = 0; i < im.ny_mb; ++i) Y[i] = full[static_cast<std::size_t>(i)];
  im.model.system().realize(s, Stage::Dynamics);
  return im.model.system().calcEnergy(s);
}

EpisodeRequest Simulator::requestFromPlan(const Plan& plan, const std::vector<int>& output_nodes,
                                          double duration_s) {
  plan.validate();
  EpisodeRequest r;
  r.initial = plan.x.at(0);
  r.duration_s = duration_s;
  FeedforwardProfile& ff = r.feedforward;
  ff.t_touchdown_s = plan.touchdownTime() - plan.t[0];
  ff.t_takeoff_s = plan.takeoffTime() - plan.t[0];
  bool uniform = true;
  for (std::size_t k = 0; k + 1 < plan.t.size(); ++k)
    uniform = uniform && std::abs((plan.t[k + 1] - plan.t[k]) - plan.h) < 1e-9;
  if (uniform && plan.h > 0.0) {
    ff.nominal_dt_s = plan.h;
    ff.nominal_Nm = plan.u;
  } else {
    // Non-uniform grid: resample the ZOH torques on a 0.25 ms grid.
    const double dt = 2.5e-4;
    ff.nominal_dt_s = dt;
    const double T = plan.t.back() - plan.t[0];
    std::size_t k = 0;
    for (double tt = 0.5 * dt; tt < T; tt += dt) {
      while (k + 1 < plan.u.size() && plan.t[k + 1] - plan.t[0] <= tt) ++k;
      ff.nominal_Nm.push_back(plan.u[k]);
    }
  }
  for (int node : output_nodes) {
    if (node < 0 || node >= static_cast<int>(plan.t.size()))
      throw std::invalid_argument("output node " + std::to_string(node) + " outside the plan");
    const double tt = plan.t[static_cast<std::size_t>(node)] - plan.t[0];
    if (tt <= duration_s + 1e-12) r.output_times_s.push_back(std::min(tt, duration_s));
  }
  return r;
}

double meanAbsoluteError(const std::vector<SagittalState>& reference,
                         const std::vector<SagittalState>& actual) {
  if (reference.size() != actual.size() || reference.empty())
    throw std::invalid_argument("meanAbsoluteError: sizes differ or are zero");
  double sum = 0.0;
  for (std::size_t i = 0; i < reference.size(); ++i)
    for (int k = 0; k < kNumSagittalStates; ++k) sum += std::abs(reference[i][k] - actual[i][k]);
  return sum / static_cast<double>(reference.size() * kNumSagittalStates);
}

}  // namespace pronk::sim
