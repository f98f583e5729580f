// pronk-plan: solve one minimum-CoT pronking stride, or sweep theta_virt.
//
//   pronk-plan --config FILE.yaml [--theta-virt DEG] --out plan.json
//   pronk-plan --sweep A:B:STEP --config FILE.yaml --out DIR [--jobs J] [--warm-start best|yes|no]
//
// Exit codes: 0 converged and feasible (every point for a sweep); 1 solver
// did not converge (no plan file written for that point); 2 bad input.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "pronk/common/archive_yaml.hpp"
#include "pronk/common/cli.hpp"
#include "pronk/common/config.hpp"
#include "pronk/common/data_dir.hpp"
#include "pronk/common/plan.hpp"
#include "pronk/common/progress.hpp"
#include "pronk/planner/config.hpp"
#include "pronk/planner/planner.hpp"
#include "pronk/planner/sweep.hpp"

namespace {

using pronk::planner::PlannerConfig;

constexpr double kDegToRad = M_PI / 180.0;

std::string summary(const pronk::planner::SolveResult& r, double theta_deg) {
  char buf[512];
  std::snprintf(buf, sizeof(buf),
                "status=%s cot=%.6f iterations=%d wall_s=%.3f case=%s theta_deg=%g "
                "avg_speed_mps=%.4f constraint_violation=%.2e",
                r.plan.solver.status.c_str(), r.plan.cot, r.plan.solver.iterations,
                r.plan.solver.wall_s, r.plan.case_name.c_str(), theta_deg, r.plan.avg_speed_mps,
                r.plan.solver.constraint_violation);
  return buf;
}

struct SweepRow {
  double theta_deg = 0;
  double avg_speed_mps = NAN;
  double cot = NAN;
  std::string status;
  int iterations = 0;
  double wall_s = 0;
};

std::string planFileName(double theta_deg) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "plan_theta_%05.2f.json", theta_deg);
  return buf;
}

// One sweep task, run in its own process: the angles in the given order,
// either each from the cold guess or as a continuation chain (first point
// cold, each next one warm-started from the previous converged primal-dual
// point, which follows one branch of local minima; cold retry on failure).
struct SweepTask {
  std::vector<double> thetas;
  bool chain = false;
  std::vector<int> seeds;  // non-empty: solveSweep over all thetas from these cold seeds
};

struct SolveTally {
  std::vector<int> iterations;
  std::vector<double> wall_s;
  std::vector<double> theta_deg;  // progress: a line when a point is first solved
  std::vector<bool> seen;
  long seen_count = 0;
  pronk::Progress progress{0};
};

void printProgress(const pronk::Progress& p, long done, double theta_deg, const std::string& st) {
  std::printf("sweep %s theta_deg=%g %s\n", p.tag(done).c_str(), theta_deg, st.c_str());
  std::fflush(stdout);
}

void tally(const pronk::planner::SweepSolve& s, void* user) {
  auto* t = static_cast<SolveTally*>(user);
  t->iterations[s.index] += s.result->plan.solver.iterations;
  t->wall_s[s.index] += s.result->plan.solver.wall_s;
  if (!t->seen.empty() && !t->seen[s.index]) {
    t->seen[s.index] = true;
    printProgress(t->progress, ++t->seen_count, t->theta_deg[s.index],
                  s.result->plan.solver.status);
  }
}

int runTask(const PlannerConfig& base, const SweepTask& task, const std::string& dir,
            const std::string& part_file) {
  std::ofstream out(part_file);
  if (!task.seeds.empty()) {
    std::vector<double> rad;
    for (double th : task.thetas) rad.push_back(th * M_PI / 180.0);
    SolveTally t{std::vector<int>(rad.size(), 0), std::vector<double>(rad.size(), 0.0)};
    t.theta_deg = task.thetas;
    t.seen.assign(rad.size(), false);
    t.progress = pronk::Progress(static_cast<long>(rad.size()));
    const std::vector<pronk::planner::SolveResult> best =
        pronk::planner::solveSweep(base, rad, task.seeds, tally, &t);
    for (std::size_t i = 0; i < best.size(); ++i) {
      const double th = task.thetas[i];
      const pronk::planner::SolveResult& r = best[i];
      if (r.success) {
        pronk::writePlanFile(r.plan, (std::filesystem::path(dir) / planFileName(th)).string());
      }
      char buf[256];
      std::snprintf(buf, sizeof(buf), "%g,%.6f,%.6f,%s,%d,%.4f\n", th, r.plan.avg_speed_mps,
                    r.plan.cot, r.success ? "converged" : r.plan.solver.status.c_str(),
                    t.iterations[i], t.wall_s[i]);
      out << buf;
      std::cout << summary(r, th) << "\n";
    }
    out.flush();
    std::cout.flush();
    return 0;
  }
  std::optional<pronk::planner::SolveResult> previous;
  const pronk::Progress progress(static_cast<long>(task.thetas.size()));
  long done = 0;
  for (double th : task.thetas) {
    PlannerConfig cfg = base;
    cfg.model.theta_virt_rad = th * M_PI / 180.0;
    const pronk::planner::SolveResult r = (task.chain && previous)
                                              ? pronk::planner::solvePlan(cfg, *previous)
                                              : pronk::planner::solvePlan(cfg);
    if (r.success) {
      pronk::writePlanFile(r.plan, (std::filesystem::path(dir) / planFileName(th)).string());
      previous = r;
    }
    char buf[256];
    std::snprintf(buf, sizeof(buf), "%g,%.6f,%.6f,%s,%d,%.4f\n", th, r.plan.avg_speed_mps,
                  r.plan.cot, r.plan.solver.status.c_str(), r.plan.solver.iterations,
                  r.plan.solver.wall_s);
    out << buf << std::flush;
    std::cout << summary(r, th) << "\n" << std::flush;
    printProgress(progress, ++done, th, r.plan.solver.status);
  }
  return 0;
}

// The default sweep (`--warm-start best`): pronk::planner::searchSweep with the config's
// `sweep` section (cold seeds dealt over workers, continuation, lowest CoT per angle; worker
// processes when jobs >= 2). Writes the plan files; rows as sweep.csv reports them.
std::vector<SweepRow> searchBest(const PlannerConfig& base, const std::vector<double>& thetas,
                                 const std::string& dir, int jobs) {
  std::vector<double> rad;
  for (double th : thetas) rad.push_back(th * M_PI / 180.0);
  pronk::planner::SweepOptions options = pronk::planner::sweepOptions(base.sweep, rad);
  options.fork = jobs > 1;
  options.processes = jobs;
  options.progress = true;
  const pronk::planner::SweepOutcome out = pronk::planner::searchSweep(base, rad, options);
  std::vector<SweepRow> rows;
  for (std::size_t i = 0; i < thetas.size(); ++i) {
    const pronk::planner::SolveResult& r = out.points[i].best;
    if (r.success) {
      pronk::writePlanFile(r.plan, (std::filesystem::path(dir) / planFileName(thetas[i])).string());
    }
    rows.push_back({thetas[i], r.plan.avg_speed_mps, r.plan.cot,
                    r.success ? "converged" : r.plan.solver.status, out.points[i].iterations,
                    out.points[i].wall_s});
    std::cout << summary(r, thetas[i]) << "\n";
  }
  const pronk::planner::SweepCounts& c = out.counts;
  std::printf(
      "sweep search: iterations=%d cold=%d/%d kept=%d/%d not_kept=%d/%d (failed %d) "
      "(steps/iterations) cpu_s workers=%.2f\n",
      c.iterations(), c.cold_solves, c.cold_iterations, c.kept_steps, c.kept_iterations,
      c.dropped_steps, c.dropped_iterations, c.failed_steps, c.worker_cpu_s);
  return rows;
}

std::vector<SweepRow> readRows(const std::string& part) {
  std::vector<SweepRow> rows;
  std::ifstream in(part);
  std::string line;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    SweepRow r;
    std::string f;
    std::getline(ss, f, ',');
    r.theta_deg = std::stod(f);
    std::getline(ss, f, ',');
    r.avg_speed_mps = std::stod(f);
    std::getline(ss, f, ',');
    r.cot = std::stod(f);
    std::getline(ss, r.status, ',');
    std::getline(ss, f, ',');
    r.iterations = std::stoi(f);
    std::getline(ss, f, ',');
    r.wall_s = std::stod(f);
    rows.push_back(r);
  }
  return rows;
}

int runSweep(const PlannerConfig& base, double a, double b, double step, const std::string& dir,
             int jobs, const std::string& warm_mode) {
  std::vector<double> thetas;
  for (int i = 0;; ++i) {
    const double th = a + i * step;
    if (th > b + 1e-9) break;
    thetas.push_back(th);  // a and b are in range (checked in main)
  }
  std::filesystem::create_directories(dir);
  std::vector<SweepTask> tasks;
  std::vector<SweepRow> searched;  // "best": the rows of searchSweep (no tasks)
  const auto t0 = std::chrono::steady_clock::now();
  if (warm_mode == "best") {
    searched = searchBest(base, thetas, dir, jobs);
  } else {
    const int chunks = std::max(1, std::min<int>(jobs, static_cast<int>(thetas.size())));
    for (int j = 0; j < chunks; ++j) {
      const std::size_t lo = thetas.size() * j / chunks, hi = thetas.size() * (j + 1) / chunks;
      tasks.push_back(
          {std::vector<double>(thetas.begin() + lo, thetas.begin() + hi), warm_mode == "yes", {}});
    }
  }
  if (!tasks.empty()) jobs = std::max(1, std::min<int>(jobs, static_cast<int>(tasks.size())));
  std::vector<std::string> parts, task_dirs;
  std::cout.flush();
  bool workers_ok = true;
  std::vector<pid_t> running;
  auto reap = [&]() {
    int st = 0;
    const pid_t pid = waitpid(-1, &st, 0);
    if (pid > 0) {
      running.erase(std::remove(running.begin(), running.end(), pid), running.end());
      workers_ok = workers_ok && WIFEXITED(st) && WEXITSTATUS(st) == 0;
    }
  };
  for (std::size_t j = 0; j < tasks.size(); ++j) {
    const std::string tdir =
        (std::filesystem::path(dir) / (".sweep_task_" + std::to_string(j))).string();
    std::filesystem::create_directories(tdir);
    task_dirs.push_back(tdir);
    parts.push_back((std::filesystem::path(tdir) / "rows.csv").string());
    while (static_cast<int>(running.size()) >= jobs) reap();
    const pid_t pid = fork();
    if (pid < 0) throw std::runtime_error("fork failed");
    if (pid == 0) {
      int rc = 1;
      try {
        rc = runTask(base, tasks[j], tdir, parts.back());
      } catch (const std::exception& e) {
        std::cerr << "pronk-plan sweep worker: " << e.what() << "\n";
      }
      std::cout.flush();
      _exit(rc);
    }
    running.push_back(pid);
  }
  while (!running.empty()) reap();
  const double total_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // Per angle: the converged plan with the lowest CoT over all tasks;
  // iterations and wall time summed over the tasks that solved the angle.
  std::map<double, SweepRow> best;
  std::map<double, std::size_t> best_task;
  for (std::size_t j = 0; j < parts.size(); ++j) {
    for (const SweepRow& r : readRows(parts[j])) {
      auto it = best.find(r.theta_deg);
      if (it == best.end()) {
        best[r.theta_deg] = r;
        best_task[r.theta_deg] = j;
        continue;
      }
      SweepRow& cur = it->second;
      const int iters = cur.iterations + r.iterations;
      const double wall = cur.wall_s + r.wall_s;
      const bool better = r.status == "converged" && (cur.status != "converged" || r.cot < cur.cot);
      if (better) {
        cur = r;
        best_task[r.theta_deg] = j;
      }
      cur.iterations = iters;
      cur.wall_s = wall;
    }
  }
  std::vector<SweepRow> rows = searched;
  for (const auto& [th, r] : best) {
    rows.push_back(r);
    if (r.status == "converged") {
      std::filesystem::rename(std::filesystem::path(task_dirs[best_task[th]]) / planFileName(th),
                              std::filesystem::path(dir) / planFileName(th));
    }
  }
  for (const std::string& t : task_dirs) std::filesystem::remove_all(t);
  std::sort(rows.begin(), rows.end(), [](auto& x, auto& y) { return x.theta_deg < y.theta_deg; });
  const std::string csv = (std::filesystem::path(dir) / "sweep.csv").string();
  {
    std::ofstream out(csv);
    out << "theta_deg,avg_speed_mps,cot,status,iterations,wall_s\n";
    for (const SweepRow& r : rows) {
      char buf[256];
      std::snprintf(buf, sizeof(buf), "%g,%.6f,%.6f,%s,%d,%.4f\n", r.theta_deg, r.avg_speed_mps,
                    r.cot, r.status.c_str(), r.iterations, r.wall_s);
      out << buf;
    }
  }
  // Linear fit of speed vs theta over converged points.
  double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  int n = 0, converged = 0;
  for (const SweepRow& r : rows) {
    if (r.status != "converged") continue;
    ++converged;
    ++n;
    sx += r.theta_deg;
    sy += r.avg_speed_mps;
    sxx += r.theta_deg * r.theta_deg;
    sxy += r.theta_deg * r.avg_speed_mps;
    syy += r.avg_speed_mps * r.avg_speed_mps;
  }
  double slope = NAN, icpt = NAN, r2 = NAN;
  if (n >= 2) {
    slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    icpt = (sy - slope * sx) / n;
    const double cov = sxy - sx * sy / n, vx = sxx - sx * sx / n, vy = syy - sy * sy / n;
    r2 = cov * cov / (vx * vy);
  }
  const std::string png = (std::filesystem::path(dir) / "sweep.png").string();
  const std::string cmd = "/usr/bin/python3 '" + pronk::dataPath("planner/scripts/plot_sweep.py") +
                          "' '" + csv + "' '" + png + "'";
  const int plot_rc = std::system(cmd.c_str());
  std::printf(
      "sweep: points=%zu converged=%d total_wall_s=%.2f jobs=%d fit avg_speed_mps = %.5f * "
      "theta_deg + %.5f R2=%.4f csv=%s png=%s\n",
      rows.size(), converged, total_s, jobs, slope, icpt, r2, csv.c_str(),
      plot_rc == 0 ? png.c_str() : "(plot failed)");
  if (plot_rc != 0) std::cerr << "pronk-plan: plot script failed: " << cmd << "\n";
  const bool all = converged == static_cast<int>(thetas.size()) && rows.size() == thetas.size();
  return (all && workers_ok && plot_rc == 0) ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  namespace cli = pronk::cli;
  using pronk::planner::kThetaVirtMaxDeg;
  using pronk::planner::kThetaVirtMinDeg;
  CLI::App app{
      "Solves one minimum-CoT pronking stride (--out plan.json), or sweeps theta_virt "
      "(--sweep, --out DIR). Exit 0 converged and feasible (every point of a sweep), 1 "
      "not converged (no plan file for that point), 2 bad input.",
      "pronk-plan"};
  std::string config_path, out_path, sweep;
  std::optional<double> theta_deg;
  int jobs = 2;
  std::string warm_mode = "best";
  app.add_option("--config", config_path, "planner case FILE.yaml")->required();
  app.add_option("--out", out_path, "plan.json, or the folder of a sweep")->required();
  auto* theta = app.add_option("--theta-virt", theta_deg,
                               "virtual touchdown leg angle [deg] (default: the case's)")
                    ->check(cli::inRange(kThetaVirtMinDeg, kThetaVirtMaxDeg));
  app.add_option("--sweep", sweep, "A:B:STEP theta_virt sweep [deg]")->excludes(theta);
  app.add_option("--jobs", jobs, "sweep: parallel solver processes")
      ->check(cli::intRange(1, 64))
      ->capture_default_str();
  app.add_option("--warm-start", warm_mode, "sweep: warm starts between neighbours")
      ->check(CLI::IsMember({"best", "yes", "no"}))
      ->capture_default_str();
  std::vector<std::string> sets;
  cli::addSetOption(app, sets, "the case (e.g. solver.max_iter=500)");
  if (auto rc = cli::parse(app, argc, argv)) return *rc;
  try {
    std::vector<double> parts;
    if (!sweep.empty()) {  // checked before the config loads: a usage error stays a usage error
      std::stringstream ss(sweep);
      std::string f;
      while (std::getline(ss, f, ':')) {
        char* end = nullptr;
        const double v = std::strtod(f.c_str(), &end);
        parts.push_back(f.empty() || *end != '\0' ? std::nan("") : v);
      }
      if (parts.size() != 3 || !(parts[2] > 0 && std::isfinite(parts[2])) ||
          !(parts[0] >= kThetaVirtMinDeg && parts[0] <= parts[1] && parts[1] <= kThetaVirtMaxDeg)) {
        std::ostringstream os;
        os << "--sweep: expected A:B:STEP with " << kThetaVirtMinDeg
           << " <= A <= B <= " << kThetaVirtMaxDeg << " and STEP > 0, got '" << sweep << "'";
        return cli::report(app, os.str());
      }
    }
    PlannerConfig cfg = pronk::planner::loadPlannerConfig(config_path, sets);
    namespace fs = std::filesystem;
    const std::string origin = pronk::cfg::provenance(config_path, sets);
    if (!sweep.empty()) {
      // The resolved case beside the sweep's outputs (theta_virt: every point of the sweep).
      fs::create_directories(out_path);
      pronk::cfg::writeResolved((fs::path(out_path) / "config.resolved.yaml").string(), cfg,
                                origin + "\nmodel.theta_virt_deg: the sweep's " + sweep);
      return runSweep(cfg, parts[0], parts[1], parts[2], out_path, jobs, warm_mode);
    }
    if (theta_deg) cfg.model.theta_virt_rad = *theta_deg * kDegToRad;
    // The resolved case beside the plan: plan.json -> plan.resolved.yaml.
    const fs::path resolved = fs::path(out_path).replace_extension(".resolved.yaml");
    const pronk::planner::SolveResult r = pronk::planner::solvePlan(cfg);
    std::cout << summary(r, cfg.model.theta_virt_rad / kDegToRad) << "\n";
    if (!r.success) {
      std::cerr << "pronk-plan: no plan written (solver status " << r.plan.solver.status << ")\n";
      return 1;
    }
    pronk::writePlanFile(r.plan, out_path);
    pronk::cfg::writeResolved(
        resolved.string(), cfg,
        origin + (theta_deg ? "\n  --theta-virt " + std::to_string(*theta_deg) : std::string()));
    return 0;
  } catch (const pronk::ConfigError& e) {
    return cli::report(app, e.what());
  } catch (const std::exception& e) {
    std::cerr << "pronk-plan: error: " << e.what() << "\n";
    return 1;
  }
}
