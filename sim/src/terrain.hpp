// Internal: terrain height fields for the foot contact.
//   flat : h = 0
//   rough: seeded grid of heights uniform in [-A, A] with spacing `scale_m`,
//          interpolated with C1 Catmull-Rom bicubic patches (smooth normals, so
//          the implicit integrator sees a smooth contact force). Outside the
//          grid the border values continue; the first grid cell row at x <= 0.3
//          is blended to 0 so the robot starts on level ground.
#pragma once

#include <cstdint>
#include <vector>

#include "pronk/sim/episode.hpp"

namespace pronk::sim::detail {

class Terrain {
 public:
  explicit Terrain(const TerrainConfig& cfg);
  /// Height h and gradient (dh/dx, dh/dy) at (x, y).
  double height(double x, double y, double* dhdx = nullptr, double* dhdy = nullptr) const;
  bool flat() const { return flat_; }

 private:
  double node(long i, long j) const;
  bool flat_ = true;
  double x0_ = 0.0, y0_ = 0.0, scale_ = 1.0;
  long nx_ = 0, ny_ = 0;
  std::vector<double> h_;
};

}  // namespace pronk::sim::detail
