#include "pronk/planner/sweep.hpp"

#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "pronk/common/progress.hpp"
#include "pronk/planner/nlp.hpp"

namespace pronk::planner {
namespace {

double cpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

int dirIndex(int dir) { return dir > 0 ? 1 : 0; }

// One search over all angles: the best plan per angle and, for each, whether the continuation
// step from it to each neighbour was already tried (each is tried once).
class Search {
 public:
  Search(const PlannerConfig& base, const std::vector<double>& theta, bool progress, int lookahead)
      : lookahead_(lookahead),
        base_(base),
        theta_(theta),
        n_(static_cast<int>(theta.size())),
        best_(n_),
        have_(n_, 0),
        tried_(n_, {0, 0}),
        its_(n_, 0),
        wall_(n_, 0.0),
        seen_(n_, 0),
        print_(progress),
        progress_(n_) {}

  // A cold seed, then every continuation it sets off (before the next seed: later seeds then
  // only solve where they are needed).
  void seed(int s) {
    if (s < 0 || s >= n_) throw std::invalid_argument("searchSweep: seed index out of range");
    std::vector<Step> work;
    SolveResult r = solvePlan(config(s));
    std::shared_ptr<const SolveResult> loser;
    if (lookahead_ > 0 && r.success) loser = std::make_shared<const SolveResult>(r);
    if (offer(s, std::move(r), true, 0)) {
      work.push_back({s - 1, -1, lookahead_, nullptr});
      work.push_back({s + 1, +1, lookahead_, nullptr});
    } else if (loser) {
      // Higher than the best here, but maybe another branch that is lower next door.
      work.push_back({s - 1, -1, lookahead_ - 1, loser});
      work.push_back({s + 1, +1, lookahead_ - 1, loser});
    }
    propagate(work);
  }

  // Angles no seed or chain reached (every attempt failed): one cold try each.
  void coldWhereMissing() {
    for (int i = 0; i < n_; ++i) {
      if (!have_[i] && its_[i] == 0) offer(i, solvePlan(config(i)), true, 0);
    }
  }

  // Per angle the lower-CoT converged plan of this search and `o` (ties: this one), with its
  // tried flags; iterations, wall time and counts add up.
  void merge(Search&& o) {
    for (int i = 0; i < n_; ++i) {
      its_[i] += o.its_[i];
      wall_[i] += o.wall_[i];
      const bool better = o.have_[i] && (!have_[i] || o.best_[i].plan.cot < best_[i].plan.cot);
      if (better || (!have_[i] && !o.have_[i] && !best_[i].success && o.its_[i] > 0)) {
        best_[i] = std::move(o.best_[i]);
        tried_[i] = o.tried_[i];
        have_[i] = o.have_[i];
      }
    }
    SweepCounts& c = counts_;
    const SweepCounts& d = o.counts_;
    c.cold_solves += d.cold_solves;
    c.cold_iterations += d.cold_iterations;
    c.kept_steps += d.kept_steps;
    c.kept_iterations += d.kept_iterations;
    c.dropped_steps += d.dropped_steps;
    c.dropped_iterations += d.dropped_iterations;
    c.failed_steps += d.failed_steps;
    c.worker_cpu_s += d.worker_cpu_s;
  }

  SweepCounts& counts() { return counts_; }

  SweepOutcome outcome() && {
    SweepOutcome out;
    out.counts = counts_;
    for (int i = 0; i < n_; ++i) out.points.push_back({std::move(best_[i]), its_[i], wall_[i]});
    return out;
  }

  // Binary image of the search for the parent process (doubles bit for bit; the plan is
  // rebuilt from the primal point, as solveOnce builds it).
  void write(std::FILE* f) const {
    for (int i = 0; i < n_; ++i) {
      const SolveResult& r = best_[i];
      put(f, have_[i]);
      put(f, static_cast<char>(r.success));
      put(f, r.ipopt_status);
      putString(f, r.plan.solver.status);
      put(f, r.plan.solver.iterations);
      put(f, r.plan.solver.wall_s);
      put(f, r.plan.solver.constraint_violation);
      putVector(f, r.state.x);
      putVector(f, r.state.z_L);
      putVector(f, r.state.z_U);
      putVector(f, r.state.lambda);
      put(f, its_[i]);
      put(f, wall_[i]);
      put(f, tried_[i]);
    }
    put(f, counts_);
  }

  void read(std::FILE* f) {
    for (int i = 0; i < n_; ++i) {
      SolveResult& r = best_[i];
      get(f, have_[i]);
      char success = 0;
      get(f, success);
      r.success = success != 0;
      get(f, r.ipopt_status);
      SolverInfo info;
      info.status = getString(f);
      get(f, info.iterations);
      get(f, info.wall_s);
      get(f, info.constraint_violation);
      r.state.x = getVector(f);
      r.state.z_L = getVector(f);
      r.state.z_U = getVector(f);
      r.state.lambda = getVector(f);
      get(f, its_[i]);
      get(f, wall_[i]);
      get(f, tried_[i]);
      const PronkNlp nlp(config(i));
      if (static_cast<int>(r.state.x.size()) == nlp.numVariables()) {
        r.plan = nlp.extractPlan(r.state.x.data());
      } else {
        r.plan.case_name = base_.case_name;
      }
      r.plan.solver = info;
      r.timing.total_s = info.wall_s;
    }
    get(f, counts_);
  }

 private:
  PlannerConfig config(int i) const {
    PlannerConfig c = base_;
    c.model.theta_virt_rad = theta_[i];
    return c;
  }

  // A continuation step to angle j (direction dir) from `from`, or from the best plan at
  // j - dir when `from` is null; `slack` more steps may follow from a result that did not
  // become the best (lookahead across a stretch where another branch is lower).
  struct Step {
    int j, dir, slack;
    std::shared_ptr<const SolveResult> from;
  };

  void propagate(std::vector<Step>& work) {
    while (!work.empty()) {
      Step st = std::move(work.back());
      work.pop_back();
      const int i = st.j - st.dir;
      if (st.j < 0 || st.j >= n_) continue;
      if (!st.from) {
        if (!have_[i] || tried_[i][dirIndex(st.dir)]) continue;
        tried_[i][dirIndex(st.dir)] = 1;
        st.from = std::make_shared<const SolveResult>(best_[i]);
      }
      SolveResult r = solvePlan(config(st.j), *st.from);
      std::shared_ptr<const SolveResult> loser;
      if (st.slack > 0 && r.success) loser = std::make_shared<const SolveResult>(r);
      if (offer(st.j, std::move(r), false, st.dir)) {
        work.push_back({st.j + st.dir, st.dir, lookahead_, nullptr});
      } else if (loser) {
        work.push_back({st.j + st.dir, st.dir, st.slack - 1, loser});
      }
    }
  }

  // Accept r at i if it converged and is lower than the best there by a relative margin:
  // continuing a chain for a 0.01 % gain costs iterations and does not change Fig. 4.
  bool offer(int i, SolveResult&& r, bool cold, int from_dir) {
    constexpr double kImproveMargin = 1e-3;
    const bool better =
        r.success && (!have_[i] || r.plan.cot < best_[i].plan.cot * (1.0 - kImproveMargin));
    const int it = r.plan.solver.iterations;
    its_[i] += it;
    wall_[i] += r.plan.solver.wall_s;
    if (cold) {
      ++counts_.cold_solves;
      counts_.cold_iterations += it;
    } else if (better) {
      ++counts_.kept_steps;
      counts_.kept_iterations += it;
    } else {
      ++counts_.dropped_steps;
      counts_.dropped_iterations += it;
      if (!r.success) ++counts_.failed_steps;
    }
    if (print_ && !seen_[i]) {
      seen_[i] = 1;
      std::printf("sweep %s theta_deg=%g %s\n", progress_.tag(++seen_count_).c_str(),
                  theta_[i] * 180.0 / M_PI, r.plan.solver.status.c_str());
      std::fflush(stdout);
    }
    if (better) {
      best_[i] = std::move(r);
      have_[i] = 1;
      tried_[i] = {0, 0};
      // The step back would start from the plan this one came from.
      if (from_dir != 0) tried_[i][dirIndex(-from_dir)] = 1;
    } else if (!have_[i] && !best_[i].success) {
      best_[i] = std::move(r);  // keep the failure for the report
    }
    return better;
  }

  template <typename T>
  static void put(std::FILE* f, const T& v) {
    if (std::fwrite(&v, sizeof(T), 1, f) != 1) throw std::runtime_error("searchSweep: write");
  }
  static void putString(std::FILE* f, const std::string& s) {
    put(f, s.size());
    if (!s.empty() && std::fwrite(s.data(), 1, s.size(), f) != s.size()) {
      throw std::runtime_error("searchSweep: write");
    }
  }
  static void putVector(std::FILE* f, const std::vector<double>& v) {
    put(f, v.size());
    if (!v.empty() && std::fwrite(v.data(), sizeof(double), v.size(), f) != v.size()) {
      throw std::runtime_error("searchSweep: write");
    }
  }
  template <typename T>
  static void get(std::FILE* f, T& v) {
    if (std::fread(&v, sizeof(T), 1, f) != 1) throw std::runtime_error("searchSweep: read");
  }
  static std::string getString(std::FILE* f) {
    std::size_t n = 0;
    get(f, n);
    std::string s(n, '\0');
    if (n > 0 && std::fread(s.data(), 1, n, f) != n) throw std::runtime_error("searchSweep: read");
    return s;
  }
  static std::vector<double> getVector(std::FILE* f) {
    std::size_t n = 0;
    get(f, n);
    std::vector<double> v(n);
    if (n > 0 && std::fread(v.data(), sizeof(double), n, f) != n) {
      throw std::runtime_error("searchSweep: read");
    }
    return v;
  }

  int lookahead_;
  const PlannerConfig& base_;
  const std::vector<double>& theta_;
  int n_;
  std::vector<SolveResult> best_;
  std::vector<char> have_;
  std::vector<std::array<char, 2>> tried_;
  std::vector<int> its_;
  std::vector<double> wall_;
  SweepCounts counts_;
  std::vector<char> seen_;
  long seen_count_ = 0;
  bool print_;
  Progress progress_;
};

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

}  // namespace

SweepOutcome searchSweep(const PlannerConfig& base, const std::vector<double>& theta_rad,
                         const SweepOptions& options) {
  const int n = static_cast<int>(theta_rad.size());
  if (n == 0) return {};
  if (options.seed_every.size() != options.workers.size() || options.seed_every.empty()) {
    throw std::invalid_argument("searchSweep: seed_every and workers must have equal length");
  }
  std::vector<std::vector<int>> groups;
  for (std::size_t k = 0; k < options.seed_every.size(); ++k) {
    if (options.seed_every[k] < 1 || options.workers[k] < 1) {
      throw std::invalid_argument("searchSweep: seed_every and workers must be >= 1");
    }
    std::vector<int> seeds;
    for (int i = 0; i < n; i += options.seed_every[k]) seeds.push_back(i);
    if (seeds.back() != n - 1) seeds.push_back(n - 1);
    const int w = std::min<int>(options.workers[k], static_cast<int>(seeds.size()));
    const std::size_t first = groups.size();
    groups.resize(first + w);
    for (std::size_t j = 0; j < seeds.size(); ++j) groups[first + j % w].push_back(seeds[j]);
  }

  auto runGroup = [&](const std::vector<int>& g) {
    Search s(base, theta_rad, options.progress, options.lookahead);
    const double c0 = cpuSeconds();
    for (int seed : g) s.seed(seed);
    s.coldWhereMissing();
    s.counts().worker_cpu_s = cpuSeconds() - c0;
    return s;
  };

  Search all(base, theta_rad, false, options.lookahead);
  if (!options.fork || groups.size() == 1) {
    for (const auto& g : groups) all.merge(runGroup(g));
  } else {
    std::vector<std::unique_ptr<std::FILE, FileCloser>> files;
    std::vector<pid_t> pids;
    std::fflush(stdout);
    std::cout.flush();
    for (const auto& g : groups) {
      files.emplace_back(std::tmpfile());
      if (!files.back()) throw std::runtime_error("searchSweep: tmpfile failed");
      const pid_t pid = fork();
      if (pid < 0) throw std::runtime_error("searchSweep: fork failed");
      if (pid == 0) {
        int rc = 1;
        try {
          runGroup(g).write(files.back().get());
          rc = std::fflush(files.back().get()) == 0 ? 0 : 1;
        } catch (const std::exception& e) {
          std::cerr << "searchSweep worker: " << e.what() << "\n";
        }
        std::fflush(stdout);
        _exit(rc);
      }
      pids.push_back(pid);
    }
    bool ok = true;
    for (pid_t pid : pids) {
      int st = 0;
      ok = waitpid(pid, &st, 0) == pid && WIFEXITED(st) && WEXITSTATUS(st) == 0 && ok;
    }
    if (!ok) throw std::runtime_error("searchSweep: a worker process failed");
    for (auto& f : files) {
      std::rewind(f.get());
      Search s(base, theta_rad, false, options.lookahead);
      s.read(f.get());
      all.merge(std::move(s));
    }
  }
  SweepOutcome out = std::move(all).outcome();
  return out;
}

}  // namespace pronk::planner
