// bench_sim_mujoco: the same robot, torques and initial state in pronk::sim and in
// MuJoCo (Debian libmujoco-dev 2.2), side by side, one core, CPU time.
//   bench_sim_mujoco [--config FILE] [--plan plan.json] [--reps N] [--mj-step S]
//                    [--only standing|stride]
// (--only: one scenario, e.g. for instruction counts under callgrind: runPronk / runMujoco.)
//
// MuJoCo loads sim/models/ego.urdf itself (its URDF compiler; a floating joint is
// prepended so the trunk is free, fixed joints are fused as in pronk), a floor plane
// is added to the compiled model's XML, and the pronk config is mapped onto it:
// parallel springs as joint stiffness / springref, viscous damping, no Coulomb
// friction, foot friction mu. MuJoCo keeps its own soft contact and joint limits
// (solref 0.02 s) and steps with its default semi-implicit Euler at --mj-step
// (default 1 ms, as the user's MuJoCo comparison). Torques: the same PD (config gains)
// + open-loop feedforward law and clamp as pronk, evaluated at every MuJoCo step.
#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#include "../bench/synthetic.hpp"
#include "pronk/common/cli.hpp"
#include "pronk/sim/episode.hpp"

using namespace pronk;
using namespace pronk::sim;

namespace {

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::stringstream b;
  b << in.rdbuf();
  return b.str();
}

void writeFile(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path);
}

/// MuJoCo model of the pronk robot from the URDF (see the header comment).
mjModel* loadMujoco(const SimConfig& cfg, double step_s) {
  const std::string urdf_file = cfg.model_file.empty() ? defaultModelFile() : cfg.model_file;
  std::string urdf = readFile(urdf_file);
  const std::string root = "<robot name=\"ego\">";
  const auto at = urdf.find(root);
  if (at == std::string::npos) throw std::runtime_error("unexpected URDF header in " + urdf_file);
  urdf.insert(at + root.size(),
              "<link name=\"mj_world\"/><joint name=\"mj_free\" type=\"floating\"><parent "
              "link=\"mj_world\"/><child link=\"trunk\"/></joint>");
  const std::string tmp_urdf = "/tmp/pronk_bench_mj_" + std::to_string(::getpid()) + ".urdf";
  const std::string tmp_xml = "/tmp/pronk_bench_mj_" + std::to_string(::getpid()) + ".xml";
  writeFile(tmp_urdf, urdf);
  char err[1000] = "";
  mjModel* m0 = mj_loadXML(tmp_urdf.c_str(), nullptr, err, sizeof(err));
  std::remove(tmp_urdf.c_str());
  if (!m0) throw std::runtime_error(std::string("MuJoCo URDF: ") + err);
  if (!mj_saveLastXML(tmp_xml.c_str(), m0, err, sizeof(err)))
    throw std::runtime_error(std::string("MuJoCo save: ") + err);
  mj_deleteModel(m0);
  std::string xml = readFile(tmp_xml);
  const auto wb = xml.find("<worldbody>");
  if (wb == std::string::npos) throw std::runtime_error("MuJoCo XML without worldbody");
  xml.insert(wb + 11, "<geom name=\"floor\" type=\"plane\" size=\"0 0 1\"/>");
  const auto mj = xml.find('>', xml.find("<mujoco"));
  xml.insert(mj + 1, "<option timestep=\"" + std::to_string(step_s) +
                         "\" integrator=\"Euler\" gravity=\"0 0 " +
                         std::to_string(-cfg.gravity_mps2) + "\"/>");
  writeFile(tmp_xml, xml);
  mjModel* m = mj_loadXML(tmp_xml.c_str(), nullptr, err, sizeof(err));
  std::remove(tmp_xml.c_str());
  if (!m) throw std::runtime_error(std::string("MuJoCo XML: ") + err);
  if (m->nq != 19 || m->nv != 18) throw std::runtime_error("MuJoCo model: expected nq 19, nv 18");
  for (int i = 0; i < kNumJoints; ++i) {
    const int j = i + 1;  // joint 0 = free
    m->jnt_stiffness[j] = cfg.joints.spring_k_Nm_per_rad[i];
    m->qpos_spring[m->jnt_qposadr[j]] = cfg.joints.spring_rest_rad[i];
    m->dof_damping[m->jnt_dofadr[j]] = cfg.joints.damping_Nms_per_rad;
    m->dof_frictionloss[m->jnt_dofadr[j]] = cfg.joints.friction_Nm;
  }
  for (int g = 0; g < m->ngeom; ++g) m->geom_friction[3 * g] = cfg.contact.friction_mu;
  return m;
}

struct MjRun {
  double cpu_s = 0, wall_s = 0;
  long steps = 0;
  std::vector<SagittalState> outputs;
  bool fell = false;
};

SagittalState mjSagittal(const mjData* d) {
  const double* q = d->qpos + 3;  // w x y z
  // R_zx = 2 (x z - w y)
  const double rzx = 2.0 * (q[1] * q[3] - q[0] * q[2]);
  const double pitch = std::asin(std::clamp(-rzx, -1.0, 1.0));
  double w_world[3];
  mju_rotVecQuat(w_world, d->qvel + 3, q);  // body-frame angular velocity -> world
  return {d->qpos[0], d->qpos[2], pitch, d->qvel[0], d->qvel[2], w_world[1]};
}

MjRun runMujoco(const mjModel* m, mjData* d, const SimConfig& cfg, const EpisodeRequest& r) {
  MjRun out;
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  mj_resetData(m, d);
  const SagittalState& x = r.initial;
  d->qpos[0] = x[0];
  d->qpos[1] = 0.0;
  d->qpos[2] = x[1];
  d->qpos[3] = std::cos(0.5 * x[2]);
  d->qpos[4] = 0.0;
  d->qpos[5] = std::sin(0.5 * x[2]);
  d->qpos[6] = 0.0;
  for (int i = 0; i < kNumJoints; ++i) d->qpos[7 + i] = cfg.joints.spring_rest_rad[i];
  d->qvel[0] = x[3];
  d->qvel[2] = x[4];
  d->qvel[4] = x[5];  // rotation about y keeps the y axis: body = world y rate
  std::size_t k_out = 0;
  const double h = m->opt.timestep;
  const long n = static_cast<long>(std::llround(r.duration_s / h));
  for (long k = 0; k < n; ++k) {
    const double t = d->time;
    while (k_out < r.output_times_s.size() && r.output_times_s[k_out] <= t + 0.5 * h) {
      out.outputs.push_back(mjSagittal(d));
      ++k_out;
    }
    const JointArray ff = sagittalToJointTorques(r.feedforward.evaluate(t));
    for (int i = 0; i < kNumJoints; ++i) {
      const double lim = cfg.joints.torque_limit_Nm[i % kJointsPerLeg];
      const double raw = r.kp[i] * (r.q_ref[i] - d->qpos[7 + i]) +
                         r.kd[i] * (r.qd_ref[i] - d->qvel[6 + i]) + ff[i];
      d->qfrc_applied[6 + i] = std::clamp(raw, -lim, lim);
    }
    mj_step(m, d);
    ++out.steps;
    if (d->qpos[2] < cfg.fall.min_trunk_height_m) out.fell = true;
  }
  while (k_out < r.output_times_s.size()) {
    out.outputs.push_back(mjSagittal(d));
    ++k_out;
  }
  out.cpu_s = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

struct PronkRun {
  double cpu_s = 0, wall_s = 0;
  EpisodeResult res;
};

PronkRun runPronk(Simulator& sim, const EpisodeRequest& r) {
  PronkRun out;
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  out.res = sim.run(r);
  out.cpu_s = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

template <class R>
R medianByCpu(std::vector<R> v) {
  std::sort(v.begin(), v.end(), [](const R& a, const R& b) { return a.cpu_s < b.cpu_s; });
  return v[v.size() / 2];
}

void compare(const char* name, Simulator& sim, const mjModel* m, mjData* d, const SimConfig& cfg,
             const EpisodeRequest& r, int reps) {
  std::vector<PronkRun> pr;
  std::vector<MjRun> mr;
  for (int i = 0; i < reps; ++i) {  // interleaved: both see the same machine load
    pr.push_back(runPronk(sim, r));
    mr.push_back(runMujoco(m, d, cfg, r));
  }
  const PronkRun p = medianByCpu(pr);
  const MjRun q = medianByCpu(mr);
  const double T = r.duration_s;
  const double rtf_p = T / std::max(p.cpu_s, 1e-9), rtf_m = T / std::max(q.cpu_s, 1e-9);
  std::printf("%-24s sim %.3f s\n", name, T);
  std::printf(
      "  pronk   CPU-time RTF %7.1f  (wall RTF %6.1f)  status %s  steps %ld  rhs %ld  Jacobians "
      "%ld\n",
      rtf_p, T / p.wall_s, toString(p.res.status), p.res.steps, p.res.rhs_evals,
      p.res.jacobian_evals);
  std::printf("  mujoco  CPU-time RTF %7.1f  (wall RTF %6.1f)  steps %ld (Euler %.2g s)%s\n", rtf_m,
              T / q.wall_s, q.steps, m->opt.timestep, q.fell ? "  FELL" : "");
  std::printf("  ratio pronk / mujoco (CPU-time RTF): %.2f\n", rtf_p / rtf_m);
  if (!r.output_times_s.empty() && p.res.outputs.size() == q.outputs.size()) {
    for (std::size_t i = 0; i < q.outputs.size(); ++i) {
      const auto& a = p.res.outputs[i];
      const auto& b = q.outputs[i];
      std::printf("    t %.4f pronk [% .4f % .4f % .4f % .4f % .4f % .4f]\n", r.output_times_s[i],
                  a[0], a[1], a[2], a[3], a[4], a[5]);
      std::printf("           mujoco [% .4f % .4f % .4f % .4f % .4f % .4f]\n", b[0], b[1], b[2],
                  b[3], b[4], b[5]);
    }
    std::printf("  Eq. 29 MAE pronk vs mujoco outputs: %.3g (different contact models)\n",
                meanAbsoluteError(p.res.outputs, q.outputs));
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string config_file = std::string(PRONK_SIM_SOURCE_DIR) + "/config/default.yaml";
  std::string plan_file =
      std::string(PRONK_SIM_SOURCE_DIR) + "/../planner/examples/elastic_plan.json";
  int reps = 5;
  std::string only;
  double mj_step = 1e-3;
  CLI::App app{"Peer benchmark: pronk::sim against MuJoCo on the same robot and stride.",
               "bench_sim_mujoco"};
  app.add_option("--config", config_file, "sim config YAML")->check(CLI::ExistingFile);
  app.add_option("--plan", plan_file, "plan.json, or 'synthetic'");
  app.add_option("--reps", reps, "repetitions per case")->check(pronk::cli::intRange(1, 1000));
  app.add_option("--mj-step", mj_step, "MuJoCo time step [s]")
      ->check(pronk::cli::positiveUpTo(0.1));
  app.add_option("--only", only, "run one case only")->check(CLI::IsMember({"standing", "stride"}));
  if (auto rc = pronk::cli::parse(app, argc, argv)) return *rc;
  try {
    const SimConfig cfg = loadSimConfig(config_file);
    Simulator sim(cfg);
    mjModel* m = loadMujoco(cfg, mj_step);
    mjData* d = mj_makeData(m);
    std::printf("bench_sim_mujoco: config %s, plan %s, MuJoCo %s, median of %d by CPU time\n",
                config_file.c_str(), plan_file.c_str(), mj_versionString(), reps);
    EpisodeRequest stand;
    stand.initial = {0.0, 0.321, 0.0, 0.0, 0.0, 0.0};
    stand.duration_s = 2.0;
    stand.kp = cfg.kp_default;
    stand.kd = cfg.kd_default;
    stand.sample_rate_hz = 0.0;
    if (only != "stride") compare("passive standing 2 s", sim, m, d, cfg, stand, reps);
    const Plan plan = plan_file == "synthetic" ? syntheticPronkPlan() : readPlanFile(plan_file);
    EpisodeRequest stride =
        Simulator::requestFromPlan(plan, {75, 100, plan.N}, plan.strideTime() - plan.t[0]);
    stride.kp = cfg.kp_default;
    stride.kd = cfg.kd_default;
    stride.sample_rate_hz = 0.0;
    if (only != "standing") compare("open-loop stride", sim, m, d, cfg, stride, reps);
    mj_deleteData(d);
    mj_deleteModel(m);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_sim_mujoco: %s\n", e.what());
    return 2;
  }
  return 0;
}
