#include <gtest/gtest.h>
#include <chrono>
#include <cstdio>
#include "pronk/sim/episode.hpp"
using namespace pronk; using namespace pronk::sim;
TEST(Scratch, Stand) {
  SimConfig cfg = loadSimConfig(PRONK_SIM_SOURCE_DIR "/config/default.yaml");
  Simulator sim(cfg);
  printf("mass %.6f nstates %d\n", sim.totalMass(), sim.numStates());
  auto hips = sim.hipPositions({0, 0.4, 0, 0, 0, 0});
  for (auto& h : hips) printf("hip %f %f %f\n", h[0], h[1], h[2]);
  JointArray q{0, M_PI/4, -M_PI/2, 0, M_PI/4, -M_PI/2, 0, M_PI/4, -M_PI/2, 0, M_PI/4, -M_PI/2};
  auto feet = sim.footPositions({0, 0.4, 0, 0, 0, 0}, q);
  for (auto& h : feet) printf("foot %f %f %f\n", h[0], h[1], h[2]);
  EpisodeRequest r; r.initial = {0, 0.33, 0, 0, 0, 0}; r.duration_s = 2.0; r.kp = cfg.kp_default; r.kd = cfg.kd_default;
  auto t0 = std::chrono::steady_clock::now();
  auto res = sim.run(r);
  double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  printf("status %s %s z %f pitch %f rhs %ld jac %ld steps %ld wall %f rtf %f\n", toString(res.status), res.reason.c_str(), res.final_state[1], res.final_state[2], res.rhs_evals, res.jacobian_evals, res.steps, wall, 2.0/wall);
  auto& s = res.trajectory.back(); printf("fz %f %f %f %f sum %f\n", s.foot_force_z_N[0], s.foot_force_z_N[1], s.foot_force_z_N[2], s.foot_force_z_N[3], s.foot_force_z_N[0]+s.foot_force_z_N[1]+s.foot_force_z_N[2]+s.foot_force_z_N[3]);
  for (int i=0;i<12;++i) printf("%.3f ", s.q[i]); printf("\n");
}
