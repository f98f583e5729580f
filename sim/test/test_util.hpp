#pragma once
#include <cmath>
#include <string>

#include "../bench/synthetic.hpp"
#include "pronk/sim/episode.hpp"

namespace pronk::sim::testing {

inline SimConfig defaultConfig() {
  return loadSimConfig(PRONK_SIM_SOURCE_DIR "/config/default.yaml");
}

/// Default config without any dissipation (for conservation tests).
inline SimConfig losslessConfig() {
  SimConfig c = defaultConfig();
  c.joints.damping_Nms_per_rad = 0.0;
  c.joints.friction_Nm = 0.0;
  c.joints.stop_damping_s = 0.0;
  return c;
}

inline JointArray restPosture() {
  JointArray q{};
  for (int leg = 0; leg < kNumLegs; ++leg) {
    q[jointIndex(leg, kHip)] = kRestHipRad;
    q[jointIndex(leg, kThigh)] = kRestThighRad;
    q[jointIndex(leg, kCalf)] = kRestCalfRad;
  }
  return q;
}

/// Full state with the trunk high in the air and the given joint offsets / rates.
inline std::vector<double> airborneState(Simulator& sim, double z, const JointArray& dq,
                                         const JointArray& qd) {
  EpisodeRequest r;
  r.initial = {0.0, z, 0.0, 0.3, 0.5, 0.8};
  r.duration_s = 1e-4;
  r.sample_rate_hz = 0;
  EpisodeResult res = sim.run(r);
  std::vector<double> y = res.final_full_state;
  for (int i = 0; i < kNumJoints; ++i) {
    y[7 + i] += dq[i];
    y[25 + i] = qd[i];
  }
  return y;
}

}  // namespace pronk::sim::testing
