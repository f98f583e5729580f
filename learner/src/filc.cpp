// Size (~660 lines): the fILC algebra in the order of docs/learner.md (problem, lifted model H,
// gain, updater, weights file); short sections that share the JSON helpers at the top.
#include "pronk/learner/filc.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace pronk::learner {
namespace {

using nlohmann::json;

[[noreturn]] void bad(const std::string& field, const std::string& why) {
  throw std::invalid_argument(field + ": " + why);
}

std::string readText(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void writeTextAtomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw std::runtime_error("cannot write " + tmp);
    out << text;
    if (!out) throw std::runtime_error("write failed: " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot rename to " + path);
}

const json& need(const json& j, const std::string& key, const std::string& ctx) {
  auto it = j.find(key);
  if (it == j.end()) throw std::invalid_argument(ctx + "." + key + ": missing");
  return *it;
}

double finiteNumber(const json& j, const std::string& name) {
  if (!j.is_number()) throw std::invalid_argument(name + ": expected a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) throw std::invalid_argument(name + ": not finite");
  return v;
}

Eigen::VectorXd vectorFrom(const json& j, const std::string& name) {
  if (!j.is_array()) throw std::invalid_argument(name + ": expected a list");
  Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i)
    v(static_cast<Eigen::Index>(i)) = finiteNumber(j[i], name);
  return v;
}

json vectorTo(const Eigen::VectorXd& v) {
  return json(std::vector<double>(v.data(), v.data() + v.size()));
}

}  // namespace

void FilcConfig::validate() const {
  if (instance_nodes.empty()) bad("instance_nodes", "must not be empty");
  for (std::size_t i = 0; i < instance_nodes.size(); ++i) {
    if (instance_nodes[i] < 1) bad("instance_nodes", "nodes must be >= 1");
    if (i > 0 && instance_nodes[i] <= instance_nodes[i - 1])
      bad("instance_nodes", "must increase strictly");
  }
  if (!(variance_s2 > 0.0) || !std::isfinite(variance_s2)) bad("variance_s2", "must be > 0");
  if (!(q > 0.0) || !std::isfinite(q)) bad("q", "must be > 0");
  if (!(s >= 0.0) || !std::isfinite(s)) bad("s", "must be >= 0");
  if (!(input_weight >= 0.0) || !std::isfinite(input_weight))
    bad("input_weight", "must be finite and >= 0");
  for (double w : w_scale)
    if (!(w >= 0.0) || !std::isfinite(w)) bad("w_scale", "entries must be finite and >= 0");
  if (!(excitation_amplitude > 0.0) || !std::isfinite(excitation_amplitude)) {
    bad("excitation_amplitude", "must be > 0");
  }
  if (!(weight_bound > 0.0)) bad("weight_bound", "must be > 0");
  if (divergence_iterations < 1) bad("divergence_iterations", "must be >= 1");
  if (!(step_shrink > 0.0 && step_shrink < 1.0)) bad("step_shrink", "must be in (0, 1)");
  if (output_point != "com" && output_point != "trunk_origin")
    bad("output_point", "must be com or trunk_origin");
  if (reidentify_every < 0) bad("reidentify_every", "must be >= 0");
  if (!(weight_leak >= 0.0 && weight_leak < 1.0)) bad("weight_leak", "must be in [0, 1)");
  if (reidentify_after_rejections < 0) bad("reidentify_after_rejections", "must be >= 0");
}

FilcProblem::FilcProblem(const Plan& plan, const FilcConfig& config)
    : plan_(plan), config_(config) {
  plan_.validate();
  config_.validate();
  const int N = plan_.N;
  const int total = config_.double_stride ? 2 * N : N;
  // Reference over the (possibly doubled) stride: the second stride repeats the
  // first, shifted by the stride distance in x (App. B).
  ref_t_.resize(static_cast<std::size_t>(total + 1));
  ref_x_.resize(static_cast<std::size_t>(total + 1));
  const double dx = plan_.x.back()[0] - plan_.x.front()[0];
  for (int k = 0; k <= total; ++k) {
    const int kk = k <= N ? k : k - N;
    const auto uk = static_cast<std::size_t>(kk);
    ref_t_[static_cast<std::size_t>(k)] = (k <= N ? 0.0 : plan_.t.back()) + plan_.t[uk];
    SagittalState xs = plan_.x[uk];
    if (k > N) xs[0] += dx;
    ref_x_[static_cast<std::size_t>(k)] = xs;
  }
  if (config_.flight_posture != FilcConfig::FlightPosture::kNone) {
    const auto& td = plan_.joint_angles.at(static_cast<std::size_t>(plan_.n_td));
    if (!td) bad("flight_posture", "the plan has no joint angles at its touchdown node");
    flight_q_ = *td;
  }
  nodes_ = config_.instance_nodes;
  for (int n : nodes_) {
    if (n > total)
      bad("instance_nodes",
          "node " + std::to_string(n) + " beyond the last node " + std::to_string(total));
    times_.push_back(ref_t_[static_cast<std::size_t>(n)]);
  }
  ybar_.resize(numOutputs());
  for (int k = 0; k < numInstances(); ++k)
    for (int s = 0; s < kNumOutputs; ++s)
      ybar_(kNumOutputs * k + s) = ref_x_[static_cast<std::size_t>(nodes_[k])][s];

  // Basis (Eq. 26-27): m o Gaussians, means evenly spaced in stance, equal variance.
  base_.variance_s2 = config_.variance_s2;
  base_.t_touchdown_s = plan_.touchdownTime();
  base_.t_takeoff_s = plan_.takeoffTime();
  const int cols = numColumns();
  if (!config_.double_stride) {
    base_.means_s =
        FeedforwardProfile::evenlySpacedMeans(base_.t_touchdown_s, base_.t_takeoff_s, cols);
  } else {
    // Two stance windows; half of the columns in each. The profile's single
    // window spans both stances (the intermediate flight sees only Gaussian tails).
    const int half = cols / 2;
    auto a = FeedforwardProfile::evenlySpacedMeans(base_.t_touchdown_s, base_.t_takeoff_s, half);
    auto b =
        FeedforwardProfile::evenlySpacedMeans(base_.t_touchdown_s + plan_.strideTime(),
                                              base_.t_takeoff_s + plan_.strideTime(), cols - half);
    base_.means_s = a;
    base_.means_s.insert(base_.means_s.end(), b.begin(), b.end());
    base_.t_takeoff_s += plan_.strideTime();
  }
  base_.weights.assign(static_cast<std::size_t>(cols), 0.0);
  if (config_.add_nominal) {
    base_.nominal_dt_s = plan_.h;
    base_.nominal_Nm.assign(plan_.u.begin(), plan_.u.end());
    if (config_.double_stride)
      base_.nominal_Nm.insert(base_.nominal_Nm.end(), plan_.u.begin(), plan_.u.end());
  }
}

Eigen::VectorXd FilcProblem::wDiagonal() const {
  Eigen::VectorXd w(numOutputs());
  for (int k = 0; k < numInstances(); ++k)
    for (int s = 0; s < kNumOutputs; ++s)
      w(kNumOutputs * k + s) = config_.w_scale[static_cast<std::size_t>(s)];
  return w;
}

FeedforwardProfile FilcProblem::profile(const Eigen::VectorXd& alpha) const {
  if (alpha.size() != numColumns()) {
    bad("weights", "expected " + std::to_string(numColumns()) + " entries, got " +
                       std::to_string(alpha.size()));
  }
  FeedforwardProfile p = base_;
  for (int i = 0; i < numColumns(); ++i) p.weights[static_cast<std::size_t>(i)] = alpha(i);
  return p;
}

FeedforwardProfile FilcProblem::openLoopProfile() const {
  FeedforwardProfile p = base_;
  std::fill(p.weights.begin(), p.weights.end(), 0.0);
  p.nominal_dt_s = plan_.h;
  p.nominal_Nm.assign(plan_.u.begin(), plan_.u.end());
  if (config_.double_stride)
    p.nominal_Nm.insert(p.nominal_Nm.end(), plan_.u.begin(), plan_.u.end());
  return p;
}

Eigen::VectorXd FilcProblem::stack(const std::vector<SagittalState>& outputs) const {
  if (static_cast<int>(outputs.size()) != numInstances()) {
    throw std::runtime_error("plant returned " + std::to_string(outputs.size()) +
                             " outputs, expected " + std::to_string(numInstances()));
  }
  Eigen::VectorXd y(numOutputs());
  for (int k = 0; k < numInstances(); ++k)
    for (int s = 0; s < kNumOutputs; ++s)
      y(kNumOutputs * k + s) = outputs[static_cast<std::size_t>(k)][s];
  return y;
}

double meanAbsoluteError(const Eigen::VectorXd& error) {
  if (error.size() == 0) return 0.0;
  return error.cwiseAbs().sum() / static_cast<double>(error.size());
}

// ---------------------------------------------------------------- lifted model

void LiftedModel::checkCompatible(const FilcProblem& p) const {
  const int n = p.numOutputs();
  if (H.rows() != n || H.cols() != p.numColumns()) {
    bad("H", "is " + std::to_string(H.rows()) + "x" + std::to_string(H.cols()) +
                 ", problem needs " + std::to_string(n) + "x" + std::to_string(p.numColumns()));
  }
  if (d.size() != n) bad("d", "expected " + std::to_string(n) + " entries");
  if (!H.allFinite() || !d.allFinite()) bad("H", "not finite");
  if (std::abs(variance_s2 - p.config().variance_s2) > 1e-12 * std::max(1.0, variance_s2)) {
    bad("H.variance_s2", "model identified with sigma^2 = " + std::to_string(variance_s2) +
                             ", config uses " + std::to_string(p.config().variance_s2));
  }
  if (instance_nodes != p.nodes())
    bad("H.instance_nodes", "differ from the config's instance nodes");
}

EpisodeSpec FilcProblem::episodeSpec(const FeedforwardProfile& profile,
                                     bool record_trajectory) const {
  EpisodeSpec spec;
  spec.x0 = initialState();
  spec.profile = profile;
  spec.output_times_s = outputTimes();
  spec.duration_s = duration();
  spec.record_trajectory = record_trajectory;
  spec.flight_q_rad = flight_q_;
  spec.flight_until_touchdown = flightPostureUntilTouchdown();
  return spec;
}

LiftedModel identifyLiftedModel(const FilcProblem& problem, EpisodicPlant& plant) {
  return identifyLiftedModel(problem, plant, Eigen::VectorXd::Zero(problem.numColumns()));
}

LiftedModel identifyLiftedModel(const FilcProblem& problem, EpisodicPlant& plant,
                                const Eigen::VectorXd& alpha0) {
  if (alpha0.size() != problem.numColumns()) bad("alpha0", "wrong length");
  const auto t0 = std::chrono::steady_clock::now();
  const int n = problem.numColumns();
  const double a = problem.config().excitation_amplitude;
  const bool central = problem.config().central_differences;
  std::vector<EpisodeSpec> specs;
  auto spec = [&](const Eigen::VectorXd& alpha) {
    return problem.episodeSpec(problem.profile(alpha));
  };
  const Eigen::VectorXd zero = alpha0;
  specs.push_back(spec(zero));
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd e = zero;
    e(i) += a;
    specs.push_back(spec(e));
    if (central) {
      e(i) = zero(i) - a;
      specs.push_back(spec(e));
    }
  }
  const std::vector<PlantResult> results = plant.runBatch(specs);
  if (results.size() != specs.size())
    throw std::runtime_error("plant batch returned the wrong number of results");
  for (std::size_t k = 0; k < results.size(); ++k) {
    if (!results[k].ok) {
      throw std::runtime_error("H identification: excitation episode " + std::to_string(k) +
                               " failed: " + results[k].status);
    }
  }
  LiftedModel m;
  m.d = problem.stack(results[0].outputs);
  m.H.resize(problem.numOutputs(), n);
  for (int i = 0; i < n; ++i) {
    if (central) {
      const auto& rp = results[static_cast<std::size_t>(1 + 2 * i)];
      const auto& rm = results[static_cast<std::size_t>(2 + 2 * i)];
      m.H.col(i) = (problem.stack(rp.outputs) - problem.stack(rm.outputs)) / (2.0 * a);
    } else {
      m.H.col(i) = (problem.stack(results[static_cast<std::size_t>(1 + i)].outputs) - m.d) / a;
    }
  }
  m.excitation_amplitude = a;
  m.variance_s2 = problem.config().variance_s2;
  m.instance_nodes = problem.nodes();
  m.output_times_s = problem.outputTimes();
  m.t_touchdown_s = problem.plan().touchdownTime();
  m.t_takeoff_s = problem.plan().takeoffTime();
  m.add_nominal = problem.config().add_nominal;
  m.episodes = static_cast<int>(specs.size());
  m.d_run = std::make_shared<const PlantResult>(results[0]);
  m.d_weights = alpha0;
  m.source = std::string(central ? "central" : "forward") + "-difference excitation, plan case '" +
             problem.plan().case_name + "'";
  m.identification_wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!m.H.allFinite()) throw std::runtime_error("H identification produced non-finite entries");
  return m;
}

void saveLiftedModel(const LiftedModel& m, const std::string& path) {
  json j;
  j["format"] = "pronk.ilc_model/1";
  j["rows"] = m.H.rows();
  j["cols"] = m.H.cols();
  json rows = json::array();
  for (Eigen::Index r = 0; r < m.H.rows(); ++r) {
    Eigen::VectorXd row = m.H.row(r).transpose();
    rows.push_back(vectorTo(row));
  }
  j["H"] = rows;
  j["d"] = vectorTo(m.d);
  j["layout"] =
      "Y[6 k + s] = state s (x, z, pitch, xd, zd, pitch_rate) at instance k; column i drives "
      "sagittal input i mod 4";
  j["excitation_amplitude_Nms"] = m.excitation_amplitude;
  j["variance_s2"] = m.variance_s2;
  j["instance_nodes"] = m.instance_nodes;
  j["output_times_s"] = m.output_times_s;
  j["t_touchdown_s"] = m.t_touchdown_s;
  j["t_takeoff_s"] = m.t_takeoff_s;
  j["add_nominal"] = m.add_nominal;
  j["source"] = m.source;
  j["episodes"] = m.episodes;
  j["identification_wall_s"] = m.identification_wall_s;
  // Round-trip exact doubles: nlohmann prints the shortest representation that round-trips.
  writeTextAtomic(path, j.dump(1) + "\n");
}

LiftedModel loadLiftedModel(const std::string& path) {
  json j;
  try {
    j = json::parse(readText(path));
  } catch (const json::exception& e) {
    throw std::invalid_argument(path + ": not valid JSON: " + e.what());
  }
  const std::string ctx = path;
  if (need(j, "format", ctx) != "pronk.ilc_model/1")
    throw std::invalid_argument(ctx + ".format: expected pronk.ilc_model/1");
  const int rows = need(j, "rows", ctx).get<int>();
  const int cols = need(j, "cols", ctx).get<int>();
  if (rows <= 0 || cols <= 0) throw std::invalid_argument(ctx + ".rows/cols: must be > 0");
  const json& H = need(j, "H", ctx);
  if (!H.is_array() || static_cast<int>(H.size()) != rows)
    throw std::invalid_argument(ctx + ".H: expected " + std::to_string(rows) + " rows");
  LiftedModel m;
  m.H.resize(rows, cols);
  for (int r = 0; r < rows; ++r) {
    Eigen::VectorXd row = vectorFrom(H[static_cast<std::size_t>(r)], ctx + ".H");
    if (row.size() != cols)
      throw std::invalid_argument(ctx + ".H: row " + std::to_string(r) + " has the wrong length");
    m.H.row(r) = row.transpose();
  }
  m.d = vectorFrom(need(j, "d", ctx), ctx + ".d");
  if (m.d.size() != rows)
    throw std::invalid_argument(ctx + ".d: expected " + std::to_string(rows) + " entries");
  m.excitation_amplitude =
      finiteNumber(need(j, "excitation_amplitude_Nms", ctx), ctx + ".excitation_amplitude_Nms");
  m.variance_s2 = finiteNumber(need(j, "variance_s2", ctx), ctx + ".variance_s2");
  m.instance_nodes = need(j, "instance_nodes", ctx).get<std::vector<int>>();
  m.output_times_s = need(j, "output_times_s", ctx).get<std::vector<double>>();
  m.t_touchdown_s = finiteNumber(need(j, "t_touchdown_s", ctx), ctx + ".t_touchdown_s");
  m.t_takeoff_s = finiteNumber(need(j, "t_takeoff_s", ctx), ctx + ".t_takeoff_s");
  m.add_nominal = need(j, "add_nominal", ctx).get<bool>();
  m.source = j.value("source", std::string());
  m.episodes = j.value("episodes", 0);
  m.identification_wall_s = j.value("identification_wall_s", 0.0);
  if (static_cast<int>(m.instance_nodes.size()) * kNumOutputs != rows) {
    throw std::invalid_argument(ctx + ".instance_nodes: 6 x count must equal rows");
  }
  return m;
}

// ---------------------------------------------------------------- gain

Eigen::MatrixXd broydenUpdate(const Eigen::MatrixXd& H, const Eigen::VectorXd& da,
                              const Eigen::VectorXd& dY) {
  if (da.size() != H.cols()) bad("broyden.delta_alpha", "length must equal H cols");
  if (dY.size() != H.rows()) bad("broyden.delta_Y", "length must equal H rows");
  const double n2 = da.squaredNorm();
  if (!(n2 > 0.0) || !std::isfinite(n2) || !dY.allFinite()) return H;
  return H + ((dY - H * da) / n2) * da.transpose();
}

Eigen::MatrixXd learningGain(const Eigen::MatrixXd& H, const Eigen::VectorXd& q_diag,
                             const Eigen::VectorXd& s_diag) {
  if (q_diag.size() != H.rows()) bad("Q", "diagonal length must equal H rows");
  if (s_diag.size() != H.cols()) bad("S", "diagonal length must equal H cols");
  const Eigen::MatrixXd HtQ = H.transpose() * q_diag.asDiagonal();
  Eigen::MatrixXd A = HtQ * H;
  A.diagonal() += s_diag;
  // A is symmetric positive definite when Q > 0 and (S > 0 or H full column rank).
  Eigen::LDLT<Eigen::MatrixXd> ldlt(A);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) {
    throw std::runtime_error(
        "learningGain: H^T Q H + S is not positive definite (H rank deficient and S = 0?)");
  }
  return ldlt.solve(HtQ);
}

Eigen::MatrixXd learningGain(const FilcProblem& problem, const LiftedModel& model) {
  model.checkCompatible(problem);
  return learningGain(model.H, Eigen::VectorXd::Constant(problem.numOutputs(), problem.config().q),
                      Eigen::VectorXd::Constant(problem.numColumns(), problem.config().s));
}

ConvergenceReport convergenceReport(const Eigen::MatrixXd& L, const Eigen::MatrixXd& H,
                                    const Eigen::VectorXd& w_diag) {
  return convergenceReport(L, H, w_diag, Eigen::MatrixXd());
}

ConvergenceReport convergenceReport(const Eigen::MatrixXd& L, const Eigen::MatrixXd& H,
                                    const Eigen::VectorXd& w_diag, const Eigen::MatrixXd& K) {
  const Eigen::Index n = L.rows();
  Eigen::MatrixXd M = Eigen::MatrixXd::Identity(n, n) - L * w_diag.asDiagonal() * H;
  if (K.size() != 0) {
    if (K.rows() != n || K.cols() != n) bad("K", "must be H cols x H cols");
    M -= K;
  }
  ConvergenceReport r;
  Eigen::EigenSolver<Eigen::MatrixXd> es(M, /*computeEigenvectors=*/false);
  if (es.info() != Eigen::Success)
    throw std::runtime_error("convergenceReport: eigen solver failed");
  Eigen::VectorXd mags = es.eigenvalues().cwiseAbs();
  r.spectral_radius = mags.maxCoeff();
  // Remove the eigenvalues forced to 1 by zero rows of W (one per zero entry).
  for (Eigen::Index i = 0; i < w_diag.size(); ++i)
    r.unlearned_directions += w_diag(i) == 0.0 ? 1 : 0;
  std::vector<std::pair<double, double>> ev;  // (distance to 1, magnitude)
  for (Eigen::Index i = 0; i < mags.size(); ++i)
    ev.emplace_back(std::abs(es.eigenvalues()(i) - 1.0), mags(i));
  std::sort(ev.begin(), ev.end());
  r.learned_radius = 0.0;
  for (std::size_t i = static_cast<std::size_t>(r.unlearned_directions); i < ev.size(); ++i) {
    r.learned_radius = std::max(r.learned_radius, ev[i].second);
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd_m(M);
  r.max_singular_value = svd_m.singularValues()(0);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd_h(H);
  const auto& sv = svd_h.singularValues();
  r.h_condition =
      sv(sv.size() - 1) > 0 ? sv(0) / sv(sv.size() - 1) : std::numeric_limits<double>::infinity();
  return r;
}

// ---------------------------------------------------------------- updater

std::string toString(LearnStatus s) {
  switch (s) {
    case LearnStatus::kRunning:
      return "running";
    case LearnStatus::kCompleted:
      return "completed";
    case LearnStatus::kDiverged:
      return "diverged";
    case LearnStatus::kNaN:
      return "nan";
    case LearnStatus::kPlantFailed:
      return "plant_failed";
  }
  return "unknown";
}

FilcUpdater::FilcUpdater(Eigen::MatrixXd L, Eigen::VectorXd reference, Eigen::VectorXd w_diag,
                         double weight_bound, int divergence_iterations)
    : L_(std::move(L)),
      ybar_(std::move(reference)),
      w_(std::move(w_diag)),
      bound_(weight_bound),
      divergence_k_(divergence_iterations),
      best_metric_(std::numeric_limits<double>::infinity()),
      best_mae_(std::numeric_limits<double>::infinity()),
      last_metric_(std::numeric_limits<double>::infinity()) {
  if (L_.cols() != ybar_.size() || w_.size() != ybar_.size())
    bad("FilcUpdater", "L, reference and W sizes differ");
  alpha_ = Eigen::VectorXd::Zero(L_.rows());
  best_alpha_ = alpha_;
}

void FilcUpdater::setGain(const Eigen::MatrixXd& L) {
  if (L.rows() != L_.rows() || L.cols() != L_.cols()) bad("L", "size differs");
  L_ = L;
}

void FilcUpdater::setInputCost(const Eigen::MatrixXd& K) {
  if (K.rows() != L_.rows() || K.cols() != L_.rows()) bad("K", "must be weights x weights");
  if (!K.allFinite()) bad("K", "not finite");
  if (K.isZero(0.0))
    K_.resize(0, 0);
  else
    K_ = K;
}

void FilcUpdater::setWeights(const Eigen::VectorXd& alpha) {
  if (alpha.size() != L_.rows())
    bad("weights", "expected " + std::to_string(L_.rows()) + " entries");
  if (!alpha.allFinite()) bad("weights", "not finite");
  alpha_ = alpha;
  best_alpha_ = alpha;
}

void FilcUpdater::setNextWeights(const Eigen::VectorXd& alpha) {
  if (alpha.size() != L_.rows())
    bad("weights", "expected " + std::to_string(L_.rows()) + " entries");
  if (!alpha.allFinite()) bad("weights", "not finite");
  alpha_ = alpha;
}

void FilcUpdater::enableStepControl(double shrink) {
  if (!(shrink > 0.0 && shrink < 1.0)) bad("step_shrink", "must be in (0, 1)");
  step_control_ = true;
  shrink_ = shrink;
  scale_ = 1.0;
}

Eigen::VectorXd FilcUpdater::clampStep(Eigen::VectorXd next, int* clamped) {
  for (Eigen::Index i = 0; i < next.size(); ++i) {
    if (next(i) > bound_) {
      next(i) = bound_;
      ++*clamped;
    } else if (next(i) < -bound_) {
      next(i) = -bound_;
      ++*clamped;
    }
  }
  return next;
}

FilcUpdater::Step FilcUpdater::observe(const Eigen::VectorXd& Y) {
  Step st;
  if (status_ != LearnStatus::kRunning) {
    st.status = status_;
    return st;
  }
  if (Y.size() != ybar_.size())
    bad("outputs", "expected " + std::to_string(ybar_.size()) + " entries");
  last_trial_ = alpha_;
  const Eigen::VectorXd E = ybar_ - Y;
  const Eigen::VectorXd WE = w_.asDiagonal() * E;
  st.mae = meanAbsoluteError(E);
  st.metric = meanAbsoluteError(WE);
  if (!E.allFinite()) {
    status_ = LearnStatus::kNaN;
    alpha_ = best_alpha_;
    st.status = status_;
    last_accepted_ = false;
    return st;
  }
  const bool improved = st.metric < best_metric_;
  if (improved) {
    best_metric_ = st.metric;
    best_mae_ = st.mae;
    best_alpha_ = alpha_;
    best_we_ = WE;
  }
  // Diverged: stop with the best weights.
  const auto stopDiverged = [&] {
    status_ = LearnStatus::kDiverged;
    alpha_ = best_alpha_;
    st.status = status_;
    return st;
  };
  Eigen::VectorXd next;
  if (!step_control_) {
    last_accepted_ = true;
    grow_count_ = st.metric > last_metric_ ? grow_count_ + 1 : 0;
    last_metric_ = st.metric;
    if (grow_count_ >= divergence_k_) return stopDiverged();
    next = alpha_ + L_ * WE;
    if (K_.size() != 0) next -= K_ * alpha_;
  } else {
    // Backtracking: continue only from the best weights; a worse trial shrinks the step.
    last_accepted_ = improved;
    if (improved) {
      grow_count_ = 0;
      scale_ = std::min(1.0, scale_ / shrink_);
    } else {
      ++grow_count_;
      scale_ *= shrink_;
    }
    last_metric_ = st.metric;
    if (grow_count_ >= divergence_k_) return stopDiverged();
    next = best_alpha_ + scale_ * (L_ * best_we_);
    if (K_.size() != 0) next -= scale_ * (K_ * best_alpha_);
  }
  if (!next.allFinite()) {
    status_ = LearnStatus::kNaN;
    alpha_ = best_alpha_;
    st.status = status_;
    return st;
  }
  next = clampStep(std::move(next), &st.clamped);
  clamp_count_ += st.clamped;
  alpha_ = next;
  st.status = status_;
  return st;
}

void FilcUpdater::replanFromBest(double scale) {
  if (!step_control_ || best_we_.size() != ybar_.size() || status_ != LearnStatus::kRunning) return;
  scale_ = scale;
  int clamped = 0;
  Eigen::VectorXd next = best_alpha_ + scale_ * (L_ * best_we_);
  if (K_.size() != 0) next -= scale_ * (K_ * best_alpha_);
  alpha_ = clampStep(std::move(next), &clamped);
  clamp_count_ += clamped;
}

void FilcUpdater::failPlant() {
  status_ = LearnStatus::kPlantFailed;
  alpha_ = best_alpha_;
}

// ---------------------------------------------------------------- weights file

WeightsFile weightsFileFor(const FilcProblem& problem, const Eigen::VectorXd& alpha,
                           const std::string& mode, const std::string& note) {
  WeightsFile w;
  w.alpha = alpha;
  w.variance_s2 = problem.config().variance_s2;
  w.instance_nodes = problem.nodes();
  w.t_touchdown_s = problem.plan().touchdownTime();
  w.t_takeoff_s = problem.plan().takeoffTime();
  w.add_nominal = problem.config().add_nominal;
  w.mode = mode;
  w.note = note;
  return w;
}

void saveWeights(const WeightsFile& w, const std::string& path) {
  json j;
  j["format"] = "pronk.ilc_weights/1";
  j["weights_Nms"] = vectorTo(w.alpha);
  j["variance_s2"] = w.variance_s2;
  j["instance_nodes"] = w.instance_nodes;
  j["t_touchdown_s"] = w.t_touchdown_s;
  j["t_takeoff_s"] = w.t_takeoff_s;
  j["add_nominal"] = w.add_nominal;
  j["mode"] = w.mode;
  j["note"] = w.note;
  j["layout"] =
      "column i drives sagittal input i mod 4 (hind_thigh, hind_calf, front_thigh, front_calf)";
  writeTextAtomic(path, j.dump(1) + "\n");
}

WeightsFile loadWeights(const std::string& path) {
  json j;
  try {
    j = json::parse(readText(path));
  } catch (const json::exception& e) {
    throw std::invalid_argument(path + ": not valid JSON: " + e.what());
  }
  const std::string ctx = path;
  if (need(j, "format", ctx) != "pronk.ilc_weights/1")
    throw std::invalid_argument(ctx + ".format: expected pronk.ilc_weights/1");
  WeightsFile w;
  w.alpha = vectorFrom(need(j, "weights_Nms", ctx), ctx + ".weights_Nms");
  w.variance_s2 = finiteNumber(need(j, "variance_s2", ctx), ctx + ".variance_s2");
  w.instance_nodes = need(j, "instance_nodes", ctx).get<std::vector<int>>();
  w.t_touchdown_s = finiteNumber(need(j, "t_touchdown_s", ctx), ctx + ".t_touchdown_s");
  w.t_takeoff_s = finiteNumber(need(j, "t_takeoff_s", ctx), ctx + ".t_takeoff_s");
  w.add_nominal = need(j, "add_nominal", ctx).get<bool>();
  w.mode = j.value("mode", std::string());
  w.note = j.value("note", std::string());
  if (w.alpha.size() != static_cast<Eigen::Index>(w.instance_nodes.size()) * kNumOutputs) {
    throw std::invalid_argument(ctx + ".weights_Nms: expected 6 x instance count entries");
  }
  return w;
}

}  // namespace pronk::learner
