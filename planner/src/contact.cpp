// Friction-cone rows of the planner (pronk/planner/contact.hpp), differentiated by one
// second-order forward pass per block (hyperdual.hpp).
#include "pronk/planner/contact.hpp"

#include <cstring>

#include "hyperdual.hpp"

namespace pronk::planner {
namespace {

// v = [x, z, pitch, u0..u3, p]; out = (mu Fz - Fx, mu Fz + Fx) of the hind, then front foot.
template <typename T>
std::array<T, 4> coneRows(const ModelParams& mp, double mu, const T* v) {
  const Vec3<T> q(v[0], v[1], v[2]);
  Vec4<T> theta;
  stanceKinematicsDirect<T>(mp, q, v[7], theta, nullptr);
  const Vec4<T> u(v[3], v[4], v[5], v[6]);
  std::array<T, 2> fx, fz;
  stanceFootForces<T>(mp, v[2], theta, u, fx, fz);
  return {mu * fz[0] - fx[0], mu * fz[0] + fx[0], mu * fz[1] - fx[1], mu * fz[1] + fx[1]};
}

}  // namespace

FrictionCone::FrictionCone(const ModelParams& model, const ContactModelConfig& cfg, Layout layout)
    : model_(model), cfg_(cfg) {
  if (!cfg_.enabled()) return;
  for (int n = layout.n_td; n < layout.n_to; ++n) {
    for (int end = 0; end < 2; ++end) {
      const auto& q = layout.q.at(n + end);
      const auto& u = layout.u.at(n);
      blocks_.push_back({q[0], q[1], q[2], u[0], u[1], u[2], u[3], layout.p});
    }
  }
}

void FrictionCone::constraints(const double* v, double* g) const {
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    std::array<double, 8> a;
    for (int i = 0; i < 8; ++i) a[i] = v[blocks_[b][i]];
    const std::array<double, 4> r = coneRows<double>(model_, cfg_.friction_mu, a.data());
    for (int k = 0; k < 4; ++k) g[4 * b + k] = r[k];
  }
}

void FrictionCone::jacobian(const double* v, double* values) const {
  using HD = hd::HyperDual<8>;
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    std::array<HD, 8> a;
    for (int i = 0; i < 8; ++i) a[i] = HD::variable(v[blocks_[b][i]], i);
    const std::array<HD, 4> r = coneRows<HD>(model_, cfg_.friction_mu, a.data());
    for (int k = 0; k < 4; ++k)
      std::memcpy(values + 32 * b + 8 * k, r[k].g.data(), 8 * sizeof(double));
  }
}

void FrictionCone::blockHessian(const double* v, std::size_t b, const double* lambda,
                                std::array<double, 36>& H) const {
  using HD = hd::HyperDual<8>;
  std::array<HD, 8> a;
  for (int i = 0; i < 8; ++i) a[i] = HD::variable(v[blocks_[b][i]], i);
  const std::array<HD, 4> r = coneRows<HD>(model_, cfg_.friction_mu, a.data());
  H.fill(0.0);
  for (int k = 0; k < 4; ++k) {
    for (int h = 0; h < 36; ++h) H[h] += lambda[k] * r[k].H[h];
  }
}

}  // namespace pronk::planner
