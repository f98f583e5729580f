#include "terrain.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace pronk::sim::detail {

Terrain::Terrain(const TerrainConfig& cfg) {
  flat_ = cfg.type == TerrainConfig::Type::kFlat || cfg.amplitude_m == 0.0;
  if (flat_) return;
  scale_ = cfg.scale_m;
  x0_ = -2.0;
  y0_ = -0.5 * cfg.extent_m;
  nx_ = static_cast<long>(std::ceil((cfg.extent_m - x0_) / scale_)) + 1;
  ny_ = static_cast<long>(std::ceil(cfg.extent_m / scale_)) + 1;
  h_.resize(static_cast<std::size_t>(nx_ * ny_));
  // mt19937 output is specified by the standard -> identical fields everywhere.
  std::mt19937 gen(cfg.seed);
  for (long i = 0; i < nx_; ++i) {
    const double x = x0_ + scale_ * static_cast<double>(i);
    // Level start area: full amplitude from x >= 0.3 m, zero for x <= 0.
    const double w = std::clamp(x / 0.3, 0.0, 1.0);
    for (long j = 0; j < ny_; ++j) {
      const double u = static_cast<double>(gen()) / 4294967296.0;  // [0, 1)
      h_[static_cast<std::size_t>(i * ny_ + j)] = w * cfg.amplitude_m * (2.0 * u - 1.0);
    }
  }
}

double Terrain::node(long i, long j) const {
  i = std::clamp(i, 0L, nx_ - 1);
  j = std::clamp(j, 0L, ny_ - 1);
  return h_[static_cast<std::size_t>(i * ny_ + j)];
}

namespace {
// Catmull-Rom weights and their derivatives for parameter s in [0, 1).
void crWeights(double s, double w[4], double dw[4]) {
  const double s2 = s * s, s3 = s2 * s;
  w[0] = 0.5 * (-s3 + 2 * s2 - s);
  w[1] = 0.5 * (3 * s3 - 5 * s2 + 2);
  w[2] = 0.5 * (-3 * s3 + 4 * s2 + s);
  w[3] = 0.5 * (s3 - s2);
  dw[0] = 0.5 * (-3 * s2 + 4 * s - 1);
  dw[1] = 0.5 * (9 * s2 - 10 * s);
  dw[2] = 0.5 * (-9 * s2 + 8 * s + 1);
  dw[3] = 0.5 * (3 * s2 - 2 * s);
}
}  // namespace

double Terrain::height(double x, double y, double* dhdx, double* dhdy) const {
  if (flat_) {
    if (dhdx) *dhdx = 0.0;
    if (dhdy) *dhdy = 0.0;
    return 0.0;
  }
  const double gx = (x - x0_) / scale_, gy = (y - y0_) / scale_;
  const double fx = std::floor(gx), fy = std::floor(gy);
  const long i = static_cast<long>(fx), j = static_cast<long>(fy);
  double wx[4], dwx[4], wy[4], dwy[4];
  crWeights(gx - fx, wx, dwx);
  crWeights(gy - fy, wy, dwy);
  double h = 0.0, hx = 0.0, hy = 0.0;
  for (int a = 0; a < 4; ++a) {
    for (int b = 0; b < 4; ++b) {
      const double v = node(i - 1 + a, j - 1 + b);
      h += wx[a] * wy[b] * v;
      hx += dwx[a] * wy[b] * v;
      hy += wx[a] * dwy[b] * v;
    }
  }
  if (dhdx) *dhdx = hx / scale_;
  if (dhdy) *dhdy = hy / scale_;
  return h;
}

}  // namespace pronk::sim::detail
