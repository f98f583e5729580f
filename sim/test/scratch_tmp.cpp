#include <gtest/gtest.h>
#include "test_util.hpp"
namespace pronk::sim {
TEST(Scratch, ContactPower) {
  for (int variant = 2; variant < 8; ++variant) { if (variant==4||variant==6) continue;
    SimConfig c = testing::losslessConfig();
    c.contact.dissipation_s_per_m = (variant == 1 || variant == 3) ? 2.0 : 0.0;
    c.contact.friction_mu = variant >= 2 ? 0.8 : 0.0;
    if (variant == 4) c.contact.foot_radius_m = 0.002;
    if (variant == 5) c.integrator.rtol = 1e-6;
    if (variant == 6) c.contact.friction_vel_mps = 0.1;
    if (variant == 7) c.integrator.max_step_s = 1e-4;
    Simulator sim(c);
    EpisodeRequest r;
    r.initial = {0.0, 0.40, 0.0, 0.5, 0.0, 0.0};
    r.duration_s = 1e-4;
    r.continue_from = sim.run(r).final_full_state;
    const double e0 = sim.mechanicalEnergy(r.continue_from);
    r.duration_s = 0.3;
    EpisodeResult res = sim.run(r);
    printf("variant %d rhs %ld status %s dE %.6f motor %.6f passive %.6f  mismatch %.6f\n", variant, res.rhs_evals, toString(res.status), sim.mechanicalEnergy(res.final_full_state) - e0, res.motor_work_J, res.passive_work_J, sim.mechanicalEnergy(res.final_full_state) - e0 - res.motor_work_J - res.passive_work_J);
  }
}
}
