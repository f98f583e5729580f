#include "pronk/planner/sweep.hpp"

#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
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

template <typename T>
void put(std::FILE* f, const T& v) {
  if (std::fwrite(&v, sizeof(T), 1, f) != 1) throw std::runtime_error("searchSweep: write");
}
void putString(std::FILE* f, const std::string& s) {
  put(f, s.size());
  if (!s.empty() && std::fwrite(s.data(), 1, s.size(), f) != s.size()) {
    throw std::runtime_error("searchSweep: write");
  }
}
void putVector(std::FILE* f, const std::vector<double>& v) {
  put(f, v.size());
  if (!v.empty() && std::fwrite(v.data(), sizeof(double), v.size(), f) != v.size()) {
    throw std::runtime_error("searchSweep: write");
  }
}
template <typename T>
void get(std::FILE* f, T& v) {
  if (std::fread(&v, sizeof(T), 1, f) != 1) throw std::runtime_error("searchSweep: read");
}
std::string getString(std::FILE* f) {
  std::size_t n = 0;
  get(f, n);
  std::string s(n, '\0');
  if (n > 0 && std::fread(s.data(), 1, n, f) != n) throw std::runtime_error("searchSweep: read");
  return s;
}
std::vector<double> getVector(std::FILE* f) {
  std::size_t n = 0;
  get(f, n);
  std::vector<double> v(n);
  if (n > 0 && std::fread(v.data(), sizeof(double), n, f) != n) {
    throw std::runtime_error("searchSweep: read");
  }
  return v;
}

// One solve's result for the parent process: doubles bit for bit; the plan is rebuilt from
// the primal point, as solveOnce builds it.
void putResult(std::FILE* f, const SolveResult& r) {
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
}

SolveResult getResult(std::FILE* f, const PlannerConfig& config) {
  SolveResult r;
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
  const PronkNlp nlp(config);
  if (static_cast<int>(r.state.x.size()) == nlp.numVariables()) {
    r.plan = nlp.extractPlan(r.state.x.data());
  } else {
    r.plan.case_name = config.case_name;
  }
  r.plan.solver = info;
  r.timing.total_s = info.wall_s;
  return r;
}

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

// SweepOptions::trace: one line per solve run, appended (O_APPEND: whole lines from any process).
void traceSolve(const std::string& file, const std::string& key, double theta_rad,
                const SolveResult& r) {
  if (file.empty()) return;
  std::unique_ptr<std::FILE, FileCloser> f(std::fopen(file.c_str(), "a"));
  if (!f) throw std::runtime_error("searchSweep: cannot append to " + file);
  std::fprintf(f.get(), "%s,%.6g,%d,%.9g,%.9g,%d\n", key.c_str(), theta_rad * 180.0 / M_PI,
               r.success ? 1 : 0, r.plan.cot, r.plan.avg_speed_mps, r.plan.solver.iterations);
}

// The solves of a sweep, shared by its searches. A cold solve at an angle and a continuation
// step from a given plan to an angle are deterministic (same inputs, same bits), so the
// searches of different seed groups that ask for the same one share it, whichever process ran
// it first. Keys are the plan's path: "c<i>" for the cold solve at angle i, "<key of the start
// plan>><j>" for a step. With a folder (forked processes) each solve is also a file there,
// written under a temporary name and renamed, so a process sees only complete ones; two
// processes that happen to run the same solve at once write the same bits.
class SolveCache {
 public:
  SolveCache() = default;
  SolveCache(const SolveCache&) = delete;
  SolveCache& operator=(const SolveCache&) = delete;
  ~SolveCache() {
    if (owner_ != getpid() || dir_.empty()) return;
    for (const auto& e : std::filesystem::directory_iterator(dir_, ec_)) {
      std::filesystem::remove(e.path(), ec_);
    }
    std::filesystem::remove(dir_, ec_);
  }

  /// Share solves between processes through a new temporary folder (removed by this process).
  void shareBetweenProcesses() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "pronk_sweep_XXXXXX").string();
    if (mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("searchSweep: mkdtemp failed");
    dir_ = tmpl;
    owner_ = getpid();
  }

  const SolveResult* find(const std::string& key, const PlannerConfig& config) {
    const auto it = map_.find(key);
    if (it != map_.end()) return &it->second;
    if (dir_.empty()) return nullptr;
    std::unique_ptr<std::FILE, FileCloser> f(std::fopen(path(key).c_str(), "rb"));
    if (!f) return nullptr;
    if (getString(f.get()) != key) return nullptr;  // another key with the same hash
    return &map_.emplace(key, getResult(f.get(), config)).first->second;
  }

  void put(const std::string& key, const SolveResult& r) {
    map_.emplace(key, r);
    if (dir_.empty()) return;
    const std::string final_path = path(key);
    if (std::filesystem::exists(final_path, ec_)) return;
    const std::string tmp = final_path + ".tmp" + std::to_string(getpid());
    std::unique_ptr<std::FILE, FileCloser> f(std::fopen(tmp.c_str(), "wb"));
    if (!f) throw std::runtime_error("searchSweep: cannot write " + tmp);
    putString(f.get(), key);
    putResult(f.get(), r);
    if (std::fclose(f.release()) != 0) throw std::runtime_error("searchSweep: cannot write " + tmp);
    std::filesystem::rename(tmp, final_path);
  }

 private:
  std::string path(const std::string& key) const {
    char name[32];
    std::snprintf(name, sizeof(name), "%016zx", std::hash<std::string>{}(key));
    return dir_ + "/" + name;
  }

  std::map<std::string, SolveResult> map_;
  std::string dir_;
  pid_t owner_ = 0;
  std::error_code ec_;
};

// One search over all angles: the best plan per angle and, for each, whether the continuation
// step from it to each neighbour was already tried (each is tried once).
class Search {
 public:
  Search(const PlannerConfig& base, const std::vector<double>& theta, bool progress,
         const SweepOptions& options, SolveCache* cache = nullptr)
      : cache_(cache),
        lookahead_(options.lookahead),
        margin_(options.chains.empty() ? 1e-3 : 0.0),
        trace_(options.trace),
        step_max_iter_(options.step_max_iter),
        base_(base),
        theta_(theta),
        n_(static_cast<int>(theta.size())),
        best_(n_),
        key_(n_),
        have_(n_, 0),
        asked_(n_, 0),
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
    const std::string key = coldKey(s);
    bool fresh = false;
    SolveResult r = solve(key, s, fresh, [&] { return solvePlan(config(s)); });
    std::shared_ptr<const SolveResult> loser;
    if (lookahead_ > 0 && r.success) loser = std::make_shared<const SolveResult>(r);
    if (offer(s, std::move(r), true, 0, key, fresh)) {
      work.push_back({s - 1, -1, lookahead_, nullptr, {}});
      work.push_back({s + 1, +1, lookahead_, nullptr, {}});
    } else if (loser) {
      // Higher than the best here, but maybe another branch that is lower next door.
      work.push_back({s - 1, -1, lookahead_ - 1, loser, key});
      work.push_back({s + 1, +1, lookahead_ - 1, loser, key});
    }
    propagate(work);
  }

  // A cold solve at s, then continuation steps up to angle up_to and down to down_to, each
  // from the chain's previous plan whether or not that became the best at its angle (a chain
  // follows its branch through stretches where another one is lower); a failed step ends
  // that side.
  void chain(int s, int up_to, int down_to) {
    const std::string key = coldKey(s);
    bool fresh = false;
    const SolveResult start = solve(key, s, fresh, [&] { return solvePlan(config(s)); });
    offer(s, SolveResult(start), true, 0, key, fresh);
    if (!start.success) return;
    for (const int dir : {+1, -1}) {
      const int end = dir > 0 ? up_to : down_to;
      SolveResult from = start;
      std::string from_key = key;
      for (int j = s + dir; dir * (end - j) >= 0; j += dir) {
        const std::string k = from_key + ">" + std::to_string(j);
        SolveResult r = solve(k, j, fresh, [&] { return step(j, from); });
        const bool ok = r.success;
        offer(j, SolveResult(r), false, dir, k, fresh);
        if (!ok) break;
        from = std::move(r);
        from_key = k;
      }
    }
  }

  static std::string coldKey(int i) { return "c" + std::to_string(i); }

  // A cold solve run outside the groups (searchSweep's first phase): its iterations count here.
  void account(int i, const SolveResult& r) {
    its_[i] += r.plan.solver.iterations;
    wall_[i] += r.plan.solver.wall_s;
    ++counts_.cold_solves;
    counts_.cold_iterations += r.plan.solver.iterations;
  }

  // Angles no seed or chain reached (every attempt failed): one cold try each.
  void coldWhereMissing() {
    for (int i = 0; i < n_; ++i) {
      if (have_[i] || asked_[i]) continue;
      const std::string key = coldKey(i);
      bool fresh = false;
      SolveResult r = solve(key, i, fresh, [&] { return solvePlan(config(i)); });
      offer(i, std::move(r), true, 0, key, fresh);
    }
  }

  // Per angle the lower-CoT converged plan of this search and `o` (ties: this one), with its
  // tried flags; iterations, wall time and counts add up.
  void merge(Search&& o) {
    for (int i = 0; i < n_; ++i) {
      its_[i] += o.its_[i];
      wall_[i] += o.wall_[i];
      const bool better = o.have_[i] && (!have_[i] || o.best_[i].plan.cot < best_[i].plan.cot);
      if (better || (!have_[i] && !o.have_[i] && !best_[i].success && o.asked_[i])) {
        best_[i] = std::move(o.best_[i]);
        key_[i] = std::move(o.key_[i]);
        tried_[i] = o.tried_[i];
        have_[i] = o.have_[i];
      }
      asked_[i] = asked_[i] || o.asked_[i];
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
    c.shared_solves += d.shared_solves;
    c.critical_cpu_s += d.critical_cpu_s;
    c.worker_cpu_s += d.worker_cpu_s;
  }

  SweepCounts& counts() { return counts_; }

  SweepOutcome outcome() && {
    SweepOutcome out;
    out.counts = counts_;
    for (int i = 0; i < n_; ++i) {
      out.points.push_back({std::move(best_[i]), its_[i], wall_[i], key_[i]});
    }
    return out;
  }

  // Binary image of the search for the parent process.
  void write(std::FILE* f) const {
    for (int i = 0; i < n_; ++i) {
      put(f, have_[i]);
      putResult(f, best_[i]);
      put(f, its_[i]);
      put(f, wall_[i]);
      put(f, tried_[i]);
      put(f, asked_[i]);
      putString(f, key_[i]);
    }
    put(f, counts_);
  }

  void read(std::FILE* f) {
    for (int i = 0; i < n_; ++i) {
      get(f, have_[i]);
      best_[i] = getResult(f, config(i));
      get(f, its_[i]);
      get(f, wall_[i]);
      get(f, tried_[i]);
      get(f, asked_[i]);
      key_[i] = getString(f);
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
    std::string from_key;
  };

  // The solve under `key` at angle `target`: from the cache if a search already ran it (fresh
  // false), else run() (and cached).
  template <typename Run>
  SolveResult solve(const std::string& key, int target, bool& fresh, Run run) {
    if (cache_ != nullptr) {
      if (const SolveResult* hit = cache_->find(key, config(target))) {
        fresh = false;
        return *hit;
      }
    }
    fresh = true;
    SolveResult r = run();
    traceSolve(trace_, key, theta_[target], r);
    if (cache_ != nullptr) cache_->put(key, r);
    return r;
  }

  SolveResult step(int j, const SolveResult& from) const {
    return step_max_iter_ > 0 ? solveStep(config(j), from, step_max_iter_)
                              : solvePlan(config(j), from);
  }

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
        st.from_key = key_[i];
      }
      const std::string key = st.from_key + ">" + std::to_string(st.j);
      bool fresh = false;
      SolveResult r = solve(key, st.j, fresh, [&] { return step(st.j, *st.from); });
      std::shared_ptr<const SolveResult> loser;
      if (st.slack > 0 && r.success) loser = std::make_shared<const SolveResult>(r);
      if (offer(st.j, std::move(r), false, st.dir, key, fresh)) {
        work.push_back({st.j + st.dir, st.dir, lookahead_, nullptr, {}});
      } else if (loser) {
        work.push_back({st.j + st.dir, st.dir, st.slack - 1, loser, key});
      }
    }
  }

  // Accept r at i if it converged and is lower than the best there by a relative margin:
  // continuing a chain for a 0.01 % gain costs iterations and does not change Fig. 4 (fixed
  // chains go on anyway, so there the lowest wins).
  // A solve shared from the cache (fresh false) counts no iterations: it ran once.
  bool offer(int i, SolveResult&& r, bool cold, int from_dir, const std::string& key, bool fresh) {
    const bool better =
        r.success && (!have_[i] || r.plan.cot < best_[i].plan.cot * (1.0 - margin_));
    const int it = fresh ? r.plan.solver.iterations : 0;
    asked_[i] = 1;
    its_[i] += it;
    if (fresh) wall_[i] += r.plan.solver.wall_s;
    if (!fresh) {
      ++counts_.shared_solves;
    } else if (cold) {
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
      key_[i] = key;
      have_[i] = 1;
      tried_[i] = {0, 0};
      // The step back would start from the plan this one came from.
      if (from_dir != 0) tried_[i][dirIndex(-from_dir)] = 1;
    } else if (!have_[i] && !best_[i].success) {
      best_[i] = std::move(r);  // keep the failure for the report
      key_[i] = key;
    }
    return better;
  }

  SolveCache* cache_;
  int lookahead_;
  double margin_;  // relative gain a continuation step needs to become the best (offer)
  std::string trace_;
  int step_max_iter_;
  const PlannerConfig& base_;
  const std::vector<double>& theta_;
  int n_;
  std::vector<SolveResult> best_;
  std::vector<std::string> key_;  // path of best_[i] (SolveCache)
  std::vector<char> have_;
  std::vector<char> asked_;  // a solve at i was offered
  std::vector<std::array<char, 2>> tried_;
  std::vector<int> its_;
  std::vector<double> wall_;
  SweepCounts counts_;
  std::vector<char> seen_;
  long seen_count_ = 0;
  bool print_;
  Progress progress_;
};

// work(p, file) for p in [0, count) in forked processes at once (Ipopt 3.11 + MUMPS is not
// thread-safe), then collect(p, file) here, in order, from what each wrote.
template <typename Work, typename Collect>
void forkEach(int count, Work work, Collect collect) {
  std::vector<std::unique_ptr<std::FILE, FileCloser>> files;
  std::vector<pid_t> pids;
  std::fflush(stdout);
  std::cout.flush();
  for (int p = 0; p < count; ++p) {
    files.emplace_back(std::tmpfile());
    if (!files.back()) throw std::runtime_error("searchSweep: tmpfile failed");
    const pid_t pid = fork();
    if (pid < 0) throw std::runtime_error("searchSweep: fork failed");
    if (pid == 0) {
      int rc = 1;
      try {
        work(p, files.back().get());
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
  for (int p = 0; p < count; ++p) {
    std::rewind(files[p].get());
    collect(p, files[p].get());
  }
}

}  // namespace

SweepOptions sweepOptions(const SweepConfig& sweep, const std::vector<double>& theta_rad) {
  SweepOptions o;
  o.seed_every = sweep.seed_every;
  o.workers = sweep.workers;
  o.lookahead = sweep.lookahead;
  if (sweep.search != "chains" || theta_rad.empty()) return o;
  const std::size_t m = sweep.seeds_deg.size();
  if (sweep.up_to_deg.size() != m || sweep.down_to_deg.size() != m ||
      sweep.seed_group.size() != m) {
    throw std::invalid_argument("sweepOptions: the chain lists must have equal length");
  }
  auto nearest = [&](double deg) {
    const double th = deg * M_PI / 180.0;
    int best = 0;
    for (int i = 1; i < static_cast<int>(theta_rad.size()); ++i) {
      if (std::abs(theta_rad[i] - th) < std::abs(theta_rad[best] - th)) best = i;
    }
    return best;
  };
  for (std::size_t k = 0; k < m; ++k) {
    const SweepOptions::Chain c{nearest(sweep.seeds_deg[k]), nearest(sweep.up_to_deg[k]),
                                nearest(sweep.down_to_deg[k])};
    const std::size_t g = static_cast<std::size_t>(sweep.seed_group[k]);
    if (o.chains.size() <= g) o.chains.resize(g + 1);
    o.chains[g].push_back(c);
  }
  // Group numbers need not be contiguous.
  o.chains.erase(
      std::remove_if(o.chains.begin(), o.chains.end(),
                     [](const std::vector<SweepOptions::Chain>& g) { return g.empty(); }),
      o.chains.end());
  return o;
}

SweepOutcome searchSweep(const PlannerConfig& base, const std::vector<double>& theta_rad,
                         const SweepOptions& options) {
  const int n = static_cast<int>(theta_rad.size());
  if (n == 0) return {};
  const bool chained = !options.chains.empty();
  if (!chained &&
      (options.seed_every.size() != options.workers.size() || options.seed_every.empty())) {
    throw std::invalid_argument("searchSweep: seed_every and workers must have equal length");
  }
  for (const auto& g : options.chains) {
    for (const SweepOptions::Chain& c : g) {
      if (c.down_to < 0 || c.down_to > c.seed || c.seed > c.up_to || c.up_to >= n) {
        throw std::invalid_argument("searchSweep: a chain needs 0 <= down_to <= seed <= up_to < n");
      }
    }
  }
  std::vector<std::vector<int>> groups;
  for (std::size_t k = 0; !chained && k < options.seed_every.size(); ++k) {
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

  auto config = [&](int i) {
    PlannerConfig c = base;
    c.model.theta_virt_rad = theta_rad[i];
    return c;
  };
  // Every group's seeds start with the cold solve at their angle: run each angle's once, dealt
  // over the processes, and let the groups share them (SolveCache).
  std::vector<int> cold;
  for (const auto& g : groups) cold.insert(cold.end(), g.begin(), g.end());
  std::sort(cold.begin(), cold.end());
  cold.erase(std::unique(cold.begin(), cold.end()), cold.end());
  const int procs = options.fork ? std::max(1, options.processes) : 1;

  SolveCache cache;
  if (options.share_solves && procs > 1) cache.shareBetweenProcesses();
  Search all(base, theta_rad, false, options);
  std::vector<SolveResult> cold_result(n);
  auto runCold = [&](int p, std::FILE* f) {
    const double c0 = cpuSeconds();
    for (std::size_t k = p; k < cold.size(); k += procs) {
      const SolveResult r = solvePlan(config(cold[k]));
      traceSolve(options.trace, Search::coldKey(cold[k]), theta_rad[cold[k]], r);
      if (options.progress) {
        std::printf("sweep cold seed theta_deg=%g %s iterations=%d\n",
                    theta_rad[cold[k]] * 180.0 / M_PI, r.plan.solver.status.c_str(),
                    r.plan.solver.iterations);
        std::fflush(stdout);
      }
      if (f != nullptr) {
        putResult(f, r);
      } else {
        cold_result[cold[k]] = r;
      }
    }
    const double cpu = cpuSeconds() - c0;
    if (f != nullptr) put(f, cpu);
    return cpu;
  };
  double cold_cpu = 0.0, cold_critical = 0.0;
  // Chain groups are made for one process each: they cold-solve their own seeds (no phase
  // barrier; a seed two groups list is still solved once, through the cache).
  if (options.share_solves && !chained) {
    if (procs == 1) {
      cold_cpu = cold_critical = runCold(0, nullptr);
    } else {
      forkEach(procs, runCold, [&](int p, std::FILE* f) {
        for (std::size_t k = p; k < cold.size(); k += procs) {
          cold_result[cold[k]] = getResult(f, config(cold[k]));
        }
        double cpu = 0.0;
        get(f, cpu);
        cold_cpu += cpu;
        cold_critical = std::max(cold_critical, cpu);
      });
    }
    for (int i : cold) {
      all.account(i, cold_result[i]);
      cache.put(Search::coldKey(i), cold_result[i]);
    }
  }

  // The seed groups, dealt over the processes; the groups of one process share its solves.
  auto runGroup = [&](int k) {
    auto s = std::make_unique<Search>(base, theta_rad, options.progress, options,
                                      options.share_solves ? &cache : nullptr);
    const double c0 = cpuSeconds();
    if (chained) {
      for (const SweepOptions::Chain& c : options.chains[k]) s->chain(c.seed, c.up_to, c.down_to);
    } else {
      for (int seed : groups[k]) s->seed(seed);
      s->coldWhereMissing();
    }
    s->counts().worker_cpu_s = cpuSeconds() - c0;
    return s;
  };
  const int ng = static_cast<int>(chained ? options.chains.size() : groups.size());
  std::vector<std::unique_ptr<Search>> done(ng);
  double group_critical = 0.0;
  if (procs == 1) {
    for (int k = 0; k < ng; ++k) {
      done[k] = runGroup(k);
      group_critical += done[k]->counts().worker_cpu_s;
    }
  } else {
    forkEach(
        std::min(procs, ng),
        [&](int p, std::FILE* f) {
          for (int k = p; k < ng; k += procs) runGroup(k)->write(f);
        },
        [&](int p, std::FILE* f) {
          double cpu = 0.0;
          for (int k = p; k < ng; k += procs) {
            done[k] = std::make_unique<Search>(base, theta_rad, false, options);
            done[k]->read(f);
            cpu += done[k]->counts().worker_cpu_s;
          }
          group_critical = std::max(group_critical, cpu);
        });
  }
  for (auto& s : done) all.merge(std::move(*s));
  all.counts().worker_cpu_s += cold_cpu;
  all.counts().critical_cpu_s = cold_critical + group_critical;
  if (chained) {
    // Angles no chain reaches (a grid the chains were not made for): a cold solve each, here.
    const double c0 = cpuSeconds();
    all.coldWhereMissing();
    const double cpu = cpuSeconds() - c0;
    all.counts().worker_cpu_s += cpu;
    all.counts().critical_cpu_s += cpu;
  }
  return std::move(all).outcome();
}

}  // namespace pronk::planner
