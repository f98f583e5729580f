// The planner's loss terms (pronk/planner/losses.hpp): each block is a small function of a
// few NLP variables, differentiated by one second-order forward pass (hyperdual.hpp).
#include "pronk/planner/losses.hpp"

#include <stdexcept>

#include "hyperdual.hpp"

namespace pronk::planner {

bool LossModelConfig::enabled() const {
  if (takeoff_spring != 0.0 || touchdown_spring != 0.0) return true;
  for (double b : joint_damping_Nms_per_rad) {
    if (b != 0.0) return true;
  }
  return false;
}

namespace {

// Spring block: v = [x, z, pitch, p, xN]; weight * V(theta(q, p)) / (m g xN).
template <typename T>
T springBlock(const ModelParams& mp, double weight, const T* v) {
  const Vec3<T> q(v[0], v[1], v[2]);
  Vec4<T> theta;
  stanceKinematicsDirect<T>(mp, q, v[3], theta, nullptr);
  T V(0.0);
  for (int i = 0; i < 4; ++i) {
    const T d = theta(i) - mp.theta0_rad[i];
    V += (0.5 * mp.k_Nm_per_rad[i]) * d * d;
  }
  return (weight / (mp.m_kg * mp.g_mps2)) * V / v[4];
}

// Damping block (left rectangle, as the thesis' energy sum): v = [x_n(6), h, p, xN];
// h sum_i b_i thetadot_i^2 / (m g xN).
template <typename T>
T dampingBlock(const ModelParams& mp, const std::array<double, 4>& b, const T* v) {
  Vec6<T> s;
  for (int i = 0; i < 6; ++i) s(i) = v[i];
  Vec4<T> theta;
  Eigen::Matrix<T, 4, 3> Jh;
  const Vec3<T> q = s.template head<3>();
  stanceKinematicsDirect<T>(mp, q, v[7], theta, &Jh);
  const Vec4<T> thd = Jh * Vec3<T>(s.template tail<3>());
  T P(0.0);
  for (int i = 0; i < 4; ++i) P += b[i] * thd(i) * thd(i);
  return (1.0 / (mp.m_kg * mp.g_mps2)) * v[6] * P / v[8];
}

}  // namespace

LossTerms::LossTerms(const ModelParams& model, const LossModelConfig& cfg, Layout layout)
    : model_(model), cfg_(cfg), layout_(std::move(layout)), enabled_(cfg.enabled()) {
  if (!enabled_) return;
  const int xN = layout_.x.at(layout_.N)[0];
  auto spring = [&](Kind kind, int n) {
    kinds_.push_back(kind);
    nodes_.push_back(n);
    const auto& xi = layout_.x.at(n);
    blocks_.push_back({xi[0], xi[1], xi[2], layout_.p, xN});
  };
  if (cfg_.takeoff_spring != 0.0) spring(Kind::kTakeoff, layout_.n_to);
  if (cfg_.touchdown_spring != 0.0) spring(Kind::kTouchdown, layout_.n_td);
  bool damping = false;
  for (double b : cfg_.joint_damping_Nms_per_rad) damping = damping || b != 0.0;
  if (damping) {
    for (int n = layout_.n_td; n < layout_.n_to; ++n) {
      kinds_.push_back(Kind::kDamping);
      nodes_.push_back(n);
      const auto& xi = layout_.x.at(n);
      blocks_.push_back({xi[0], xi[1], xi[2], xi[3], xi[4], xi[5], layout_.h, layout_.p, xN});
    }
  }
}

double LossTerms::blockValue(const double* v, std::size_t b, std::vector<double>* grad) const {
  const std::vector<int>& idx = blocks_[b];
  if (kinds_[b] == Kind::kDamping) {
    using HD = hd::HyperDual<9>;
    std::array<HD, 9> a;
    for (int i = 0; i < 9; ++i) a[i] = HD::variable(v[idx[i]], i);
    const HD r = dampingBlock<HD>(model_, cfg_.joint_damping_Nms_per_rad, a.data());
    if (grad) {
      for (int i = 0; i < 9; ++i) (*grad)[idx[i]] += r.g[i];
    }
    return r.v;
  }
  const double w = kinds_[b] == Kind::kTakeoff ? cfg_.takeoff_spring : cfg_.touchdown_spring;
  using HD = hd::HyperDual<5>;
  std::array<HD, 5> a;
  for (int i = 0; i < 5; ++i) a[i] = HD::variable(v[idx[i]], i);
  const HD r = springBlock<HD>(model_, w, a.data());
  if (grad) {
    for (int i = 0; i < 5; ++i) (*grad)[idx[i]] += r.g[i];
  }
  return r.v;
}

void LossTerms::blockHessian(const double* v, std::size_t b, std::vector<double>& H) const {
  const std::vector<int>& idx = blocks_[b];
  auto copy = [&H](const auto& r) { H.assign(r.H.begin(), r.H.end()); };
  if (kinds_[b] == Kind::kDamping) {
    using HD = hd::HyperDual<9>;
    std::array<HD, 9> a;
    for (int i = 0; i < 9; ++i) a[i] = HD::variable(v[idx[i]], i);
    copy(dampingBlock<HD>(model_, cfg_.joint_damping_Nms_per_rad, a.data()));
    return;
  }
  const double w = kinds_[b] == Kind::kTakeoff ? cfg_.takeoff_spring : cfg_.touchdown_spring;
  using HD = hd::HyperDual<5>;
  std::array<HD, 5> a;
  for (int i = 0; i < 5; ++i) a[i] = HD::variable(v[idx[i]], i);
  copy(springBlock<HD>(model_, w, a.data()));
}

double LossTerms::objective(const double* v) const {
  double f = 0.0;
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    const std::vector<int>& idx = blocks_[b];
    std::array<double, 9> a{};
    for (std::size_t i = 0; i < idx.size(); ++i) a[i] = v[idx[i]];
    if (kinds_[b] == Kind::kDamping) {
      f += dampingBlock<double>(model_, cfg_.joint_damping_Nms_per_rad, a.data());
    } else {
      const double w = kinds_[b] == Kind::kTakeoff ? cfg_.takeoff_spring : cfg_.touchdown_spring;
      f += springBlock<double>(model_, w, a.data());
    }
  }
  return f;
}

void LossTerms::addGradient(const double* v, double* grad) const {
  if (!enabled_) return;
  std::size_t n_max = 0;
  for (const auto& idx : blocks_) {
    for (int i : idx) n_max = std::max(n_max, static_cast<std::size_t>(i) + 1);
  }
  std::vector<double> g(n_max, 0.0);
  for (std::size_t b = 0; b < blocks_.size(); ++b) blockValue(v, b, &g);
  for (std::size_t i = 0; i < n_max; ++i) grad[i] += g[i];
}

LossBreakdown LossTerms::breakdown(const double* v) const {
  LossBreakdown out;
  const double c = model_.m_kg * model_.g_mps2;
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    const double xN = v[blocks_[b].back()];
    const double e = blockValue(v, b, nullptr) * c * xN;
    switch (kinds_[b]) {
      case Kind::kTakeoff:
        out.takeoff_spring_J += e;
        break;
      case Kind::kTouchdown:
        out.touchdown_spring_J += e;
        break;
      case Kind::kDamping:
        out.damping_J += e;
        break;
    }
  }
  return out;
}

}  // namespace pronk::planner
