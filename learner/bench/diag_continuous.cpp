// diag_continuous: the continuous learner on flat and rough terrain in one go, with config
// overrides, and where its error sits (mean |E| per state over the first / last 10 strides)
// -- the measurements behind docs/learner.md "Continuous learning that learns".
//
//   diag_continuous --plan plan.json [--config learner.yaml] [--sim-config FILE]
//                   [--iterations 110] [--runs flat,1,2,3,4,5] [--threads 2]
//                   [--torque-scale 1] [--set key=value ...] [--verbose] [--series]
// Keys of --set: q, s, s2, bound, w (six comma-separated values), nominal (0/1), posture
// (none|flight|descent), limit (none|clip|project), a (excitation amplitude).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "pronk/common/plan.hpp"
#include "pronk/learner/config.hpp"
#include "pronk/learner/learning.hpp"
#include "pronk/learner/sim_plant.hpp"

using namespace pronk;
using namespace pronk::learner;

namespace {

std::vector<std::string> split(const std::string& s, char c) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, c)) out.push_back(item);
  return out;
}

void applySet(FilcConfig& cfg, const std::string& kv) {
  const auto eq = kv.find('=');
  if (eq == std::string::npos) throw std::invalid_argument("--set needs key=value: " + kv);
  const std::string k = kv.substr(0, eq), v = kv.substr(eq + 1);
  if (k == "q")
    cfg.q = std::stod(v);
  else if (k == "s")
    cfg.s = std::stod(v);
  else if (k == "s2")
    cfg.variance_s2 = std::stod(v);
  else if (k == "bound")
    cfg.weight_bound = std::stod(v);
  else if (k == "a")
    cfg.excitation_amplitude = std::stod(v);
  else if (k == "leak")
    cfg.weight_leak = std::stod(v);
  else if (k == "sync")
    cfg.sync_touchdown = v == "1";
  else if (k == "posture")
    cfg.flight_posture = v == "flight"    ? FilcConfig::FlightPosture::kFlight
                         : v == "descent" ? FilcConfig::FlightPosture::kDescent
                                          : FilcConfig::FlightPosture::kNone;
  else if (k == "nominal")
    cfg.add_nominal = v == "1";
  else if (k == "limit")
    cfg.feedforward_limit = v == "clip"      ? FilcConfig::FeedforwardLimit::kClip
                            : v == "project" ? FilcConfig::FeedforwardLimit::kProject
                                             : FilcConfig::FeedforwardLimit::kNone;
  else if (k == "w") {
    const auto p = split(v, ',');
    if (p.size() != 6) throw std::invalid_argument("w needs 6 values");
    for (int i = 0; i < 6; ++i) cfg.w_scale[static_cast<std::size_t>(i)] = std::stod(p[i]);
  } else
    throw std::invalid_argument("unknown --set key " + k);
}

double windowMean(const std::vector<IterationRecord>& h, std::size_t from, std::size_t to) {
  double s = 0;
  for (std::size_t i = from; i < to; ++i) s += h[i].mae;
  return s / static_cast<double>(to - from);
}

}  // namespace

int main(int argc, char** argv) {
  std::string plan_file,
      cfg_file = std::string(PRONK_SOURCE_DIR) + "/learner/config/continuous.yaml";
  std::string sim_file, runs = "flat,1,2,3,4,5";
  int iterations = 110, threads = 2;
  double torque_scale = 1.0, amplitude = 0.02;
  bool verbose = false, from_apex = false, series = false;
  std::vector<std::string> sets;
  for (int i = 1; i < argc; ++i) {
    const std::string f = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(f + " needs a value");
      return argv[++i];
    };
    if (f == "--plan")
      plan_file = next();
    else if (f == "--config")
      cfg_file = next();
    else if (f == "--sim-config")
      sim_file = next();
    else if (f == "--iterations")
      iterations = std::stoi(next());
    else if (f == "--runs")
      runs = next();
    else if (f == "--threads")
      threads = std::stoi(next());
    else if (f == "--torque-scale")
      torque_scale = std::stod(next());
    else if (f == "--amplitude")
      amplitude = std::stod(next());
    else if (f == "--set")
      sets.push_back(next());
    else if (f == "--verbose")
      verbose = true;
    else if (f == "--series")
      series = true;
    else if (f == "--from-apex")
      from_apex = true;
    else {
      std::fprintf(stderr, "unknown %s\n", f.c_str());
      return 2;
    }
  }
  const Plan plan = readPlanFile(plan_file);
  FilcConfig cfg = loadFilcConfig(cfg_file);
  for (const auto& kv : sets) applySet(cfg, kv);
  cfg.validate();
  if (sim_file.empty()) sim_file = std::string(PRONK_SOURCE_DIR) + "/" + cfg.sim_config;
  sim::SimConfig sc = sim::loadSimConfig(sim_file);
  sc.outputs.point = cfg.output_point == "com" ? sim::OutputConfig::Point::kCenterOfMass
                                               : sim::OutputConfig::Point::kTrunkOrigin;
  for (double& l : sc.joints.torque_limit_Nm) l *= torque_scale;
  const FilcProblem problem(plan, cfg);
  LiftedModel model;
  {
    auto ep = makeSimEpisodicPlant(sc, threads);
    model = identifyLiftedModel(problem, *ep);
  }
  const ConvergenceReport conv =
      convergenceReport(learningGain(problem, model), model.H, problem.wDiagonal());
  std::printf("H: cond %.3g, learned radius %.9f\n", conv.h_condition, conv.learned_radius);
  const std::vector<std::string> names = split(runs, ',');
  std::vector<ContinuousOutcome> outs(names.size());
  std::mutex mu;
  std::size_t next_run = 0;
  auto worker = [&] {
    for (;;) {
      std::size_t r;
      {
        std::lock_guard<std::mutex> lk(mu);
        if (next_run >= names.size()) return;
        r = next_run++;
      }
      sim::SimConfig c = sc;
      if (names[r] == "flat") {
        c.terrain.type = sim::TerrainConfig::Type::kFlat;
      } else {
        c.terrain.type = sim::TerrainConfig::Type::kRough;
        c.terrain.seed = std::stoi(names[r]);
        c.terrain.amplitude_m = amplitude;
      }
      SimContinuousPlant plant(c);
      ContinuousOptions opt;
      opt.iterations = iterations;
      opt.record_trajectory = false;
      opt.from_standstill = !from_apex;
      opt.actuator_limit_Nm = sagittalTorqueLimits(sc.joints.torque_limit_Nm);
      outs[r] = runContinuous(problem, model, plant, opt);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::max(1, threads); ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();

  const char* st[6] = {"x", "z", "pit", "xd", "zd", "pitd"};
  double worst_ratio = 0;
  int falls = 0;
  for (std::size_t r = 0; r < names.size(); ++r) {
    const auto& h = outs[r].history;
    const std::size_t n = h.size();
    const bool fell = outs[r].falls > 0;
    falls += fell ? 1 : 0;
    const std::size_t ok = fell ? n - 1 : n;
    double f10 = ok >= 10 ? windowMean(h, 0, 10) : NAN;
    double l10 = ok >= 20 ? windowMean(h, ok - 10, ok) : NAN;
    double best10 = 1e9;
    for (std::size_t i = 0; i + 10 <= ok; ++i) best10 = std::min(best10, windowMean(h, i, i + 10));
    double peak[4] = {0, 0, 0, 0};
    int apex = 0;
    for (std::size_t i = 0; i < ok; ++i) {
      for (int k = 0; k < 4; ++k) peak[k] = std::max(peak[k], h[i].ff_peak_Nm[k]);
      if (h[i].stride_time_s < 1.5 * problem.duration() - 1e-6) ++apex;
    }
    worst_ratio = std::max(worst_ratio, l10 / f10);
    std::printf(
        "%-5s strides %3zu %s dist %6.2f m  first10 %.3f last10 %.3f ratio %.3f best10 %.3f "
        "apex %3d  peak %.1f/%.1f/%.1f/%.1f\n",
        names[r].c_str(), n, fell ? "FELL" : "ok  ", outs[r].distance_m, f10, l10, l10 / f10,
        best10, apex, peak[0], peak[1], peak[2], peak[3]);
    if (series) {  // per stride: MAE / weighted MAE (the divergence stop watches the latter)
      std::printf("   series mae/wmae/clamped/projected:");
      for (std::size_t i = 0; i < n; ++i)
        std::printf(" %.3f/%.3f/c%d/p%d", h[i].mae, h[i].weighted_mae, h[i].clamped,
                    h[i].ff_projected);
      std::printf("\n");
    }
    if (verbose && ok >= 20) {
      for (int w = 0; w < 2; ++w) {
        const std::size_t a = w == 0 ? 0 : ok - 10, b = w == 0 ? 10 : ok;
        std::printf("   %s mean E:", w == 0 ? "first10" : "last10 ");
        for (int k = 0; k < problem.numInstances(); ++k) {
          std::printf(" | n%d", problem.nodes()[static_cast<std::size_t>(k)]);
          for (int s = 0; s < 6; ++s) {
            double m = 0;
            for (std::size_t i = a; i < b; ++i) m += h[i].error(6 * k + s);
            std::printf(" %s %+.2f", st[s], m / 10.0);
          }
        }
        std::printf("\n");
      }
    }
  }
  std::printf("SUMMARY falls %d/%zu worst ratio %.3f\n", falls, names.size(), worst_ratio);
  return 0;
}
