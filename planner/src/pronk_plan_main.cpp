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
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "pronk/common/config.hpp"
#include "pronk/common/plan.hpp"
#include "pronk/planner/config.hpp"
#include "pronk/planner/planner.hpp"

#ifndef PRONK_PLANNER_SCRIPT_DIR
#define PRONK_PLANNER_SCRIPT_DIR "."
#endif

namespace {

using pronk::planner::PlannerConfig;

constexpr double kThetaMinDeg = 1.0;
constexpr double kThetaMaxDeg = 45.0;

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void usage(std::ostream& os) {
  os << "usage: pronk-plan --config FILE.yaml [--theta-virt DEG] --out plan.json\n"
        "       pronk-plan --sweep A:B:STEP --config FILE.yaml --out DIR [--jobs J] [--warm-start "
        "best|yes|no]\n";
}

double parseDouble(const std::string& flag, const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end != '\0') throw UsageError(flag + ": not a number: '" + s + "'");
  if (!std::isfinite(v)) throw UsageError(flag + ": must be finite, got '" + s + "'");
  return v;
}

double checkTheta(const std::string& flag, double deg) {
  if (deg < kThetaMinDeg || deg > kThetaMaxDeg) {
    std::ostringstream os;
    os << flag << ": theta_virt must be in [" << kThetaMinDeg << ", " << kThetaMaxDeg
       << "] deg, got " << deg;
    throw UsageError(os.str());
  }
  return deg;
}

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

// Child process: solves its chunk in order, each point warm-started from the
// previous converged one; cold retry on failure.
int runChunk(const PlannerConfig& base, const std::vector<double>& thetas, const std::string& dir,
             const std::string& part_file, const std::string& warm_mode) {
  std::ofstream out(part_file);
  std::optional<pronk::Plan> previous;
  for (double th : thetas) {
    PlannerConfig cfg = base;
    cfg.model.theta_virt_rad = th * M_PI / 180.0;
    const bool use_warm = warm_mode != "no" && previous.has_value();
    pronk::planner::SolveResult r = pronk::planner::solvePlan(cfg, use_warm ? &*previous : nullptr);
    double wall = r.plan.solver.wall_s;
    int iters = r.plan.solver.iterations;
    if (use_warm && warm_mode == "best") {
      // Also solve from the cold guess and keep the lower-CoT converged
      // plan: the NLP has several local minima and either start can land on
      // the worse one (docs/planner.md).
      pronk::planner::SolveResult cold = pronk::planner::solvePlan(cfg, nullptr);
      wall += cold.plan.solver.wall_s;
      iters += cold.plan.solver.iterations;
      if (cold.success && (!r.success || cold.plan.cot < r.plan.cot)) r = cold;
    }
    r.plan.solver.wall_s = wall;
    r.plan.solver.iterations = iters;
    if (r.success) {
      pronk::writePlanFile(r.plan, (std::filesystem::path(dir) / planFileName(th)).string());
      previous = r.plan;
    }
    char buf[256];
    std::snprintf(buf, sizeof(buf), "%g,%.6f,%.6f,%s,%d,%.4f\n", th, r.plan.avg_speed_mps,
                  r.plan.cot, r.plan.solver.status.c_str(), iters, wall);
    out << buf << std::flush;
    std::cout << summary(r, th) << "\n" << std::flush;
  }
  return 0;
}

int runSweep(const PlannerConfig& base, double a, double b, double step, const std::string& dir,
             int jobs, const std::string& warm_mode) {
  std::vector<double> thetas;
  for (int i = 0;; ++i) {
    const double th = a + i * step;
    if (th > b + 1e-9) break;
    thetas.push_back(checkTheta("--sweep", th));
  }
  std::filesystem::create_directories(dir);
  jobs = std::max(1, std::min<int>(jobs, static_cast<int>(thetas.size())));
  std::vector<pid_t> pids;
  std::vector<std::string> parts;
  const auto t0 = std::chrono::steady_clock::now();
  std::cout.flush();
  for (int j = 0; j < jobs; ++j) {
    const std::size_t lo = thetas.size() * j / jobs, hi = thetas.size() * (j + 1) / jobs;
    std::vector<double> chunk(thetas.begin() + lo, thetas.begin() + hi);
    const std::string part =
        (std::filesystem::path(dir) / (".sweep_part_" + std::to_string(j))).string();
    parts.push_back(part);
    const pid_t pid = fork();
    if (pid < 0) throw std::runtime_error("fork failed");
    if (pid == 0) {
      int rc = 1;
      try {
        rc = runChunk(base, chunk, dir, part, warm_mode);
      } catch (const std::exception& e) {
        std::cerr << "pronk-plan sweep worker: " << e.what() << "\n";
      }
      std::cout.flush();
      _exit(rc);
    }
    pids.push_back(pid);
  }
  bool workers_ok = true;
  for (pid_t pid : pids) {
    int st = 0;
    waitpid(pid, &st, 0);
    workers_ok = workers_ok && WIFEXITED(st) && WEXITSTATUS(st) == 0;
  }
  const double total_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::vector<SweepRow> rows;
  for (const std::string& part : parts) {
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
    std::filesystem::remove(part);
  }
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
  const std::string cmd = "/usr/bin/python3 '" + std::string(PRONK_PLANNER_SCRIPT_DIR) +
                          "/plot_sweep.py' '" + csv + "' '" + png + "'";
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
  std::string config_path, out_path, sweep;
  std::optional<double> theta_deg;
  int jobs = 2;
  std::string warm_mode = "best";
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw UsageError(a + ": missing value");
        return argv[++i];
      };
      if (a == "--config")
        config_path = value();
      else if (a == "--out")
        out_path = value();
      else if (a == "--theta-virt")
        theta_deg = checkTheta(a, parseDouble(a, value()));
      else if (a == "--sweep")
        sweep = value();
      else if (a == "--jobs") {
        const double j = parseDouble(a, value());
        if (j < 1 || j > 64 || j != std::floor(j))
          throw UsageError("--jobs: must be an integer in [1, 64]");
        jobs = static_cast<int>(j);
      } else if (a == "--warm-start") {
        warm_mode = value();
        if (warm_mode != "yes" && warm_mode != "no" && warm_mode != "best") {
          throw UsageError("--warm-start: expected yes, no or best, got '" + warm_mode + "'");
        }
      } else if (a == "-h" || a == "--help") {
        usage(std::cout);
        return 0;
      } else
        throw UsageError("unknown argument '" + a + "'");
    }
    if (config_path.empty()) throw UsageError("--config is required");
    if (out_path.empty()) throw UsageError("--out is required");
    if (!sweep.empty() && theta_deg) throw UsageError("--sweep and --theta-virt are exclusive");

    PlannerConfig cfg = pronk::planner::loadPlannerConfig(config_path);
    if (!sweep.empty()) {
      std::vector<double> parts;
      std::stringstream ss(sweep);
      std::string f;
      while (std::getline(ss, f, ':')) parts.push_back(parseDouble("--sweep", f));
      if (parts.size() != 3 || !(parts[2] > 0) || parts[1] < parts[0]) {
        throw UsageError("--sweep: expected A:B:STEP with A <= B and STEP > 0, got '" + sweep +
                         "'");
      }
      checkTheta("--sweep", parts[0]);
      checkTheta("--sweep", parts[1]);
      return runSweep(cfg, parts[0], parts[1], parts[2], out_path, jobs, warm_mode);
    }
    if (theta_deg)
      cfg.model.theta_virt_rad = *theta_deg * M_PI / 180.0;
    else
      checkTheta("model.theta_virt_deg", cfg.model.theta_virt_rad * 180.0 / M_PI);
    const pronk::planner::SolveResult r = pronk::planner::solvePlan(cfg);
    std::cout << summary(r, cfg.model.theta_virt_rad * 180.0 / M_PI) << "\n";
    if (!r.success) {
      std::cerr << "pronk-plan: no plan written (solver status " << r.plan.solver.status << ")\n";
      return 1;
    }
    pronk::writePlanFile(r.plan, out_path);
    return 0;
  } catch (const UsageError& e) {
    std::cerr << "pronk-plan: " << e.what() << "\n";
    usage(std::cerr);
    return 2;
  } catch (const pronk::ConfigError& e) {
    std::cerr << "pronk-plan: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "pronk-plan: error: " << e.what() << "\n";
    return 1;
  }
}
