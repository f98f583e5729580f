#include "solver_worker.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <sstream>

#include "plan_overrides.hpp"
#include "pronk/planner/planner.hpp"
#include "pronk/services/runtime.hpp"

namespace pronk::planner::node {
namespace {

bool writeAll(int fd, const std::string& s) {
  std::size_t off = 0;
  while (off < s.size()) {
    const ssize_t n = ::write(fd, s.data() + off, s.size() - off);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    off += static_cast<std::size_t>(n);
  }
  return true;
}

// The worker pipe carries the configuration as exact hex floats (no YAML, no degree text).
std::string hexd(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}

std::string serializeConfig(const PlannerConfig& c) {
  std::ostringstream os;
  auto d = [&os](double v) { os << hexd(v) << ' '; };
  const ModelParams& m = c.model;
  os << c.case_name.size() << ' ' << c.case_name << ' ';
  for (double v : {m.m_kg, m.J_kgm2, m.g_mps2, m.l_thigh_m, m.l_calf_m, m.l_trunk_m, m.l_virt_m,
                   m.theta_virt_rad})
    d(v);
  for (double v : m.k_Nm_per_rad) d(v);
  for (double v : m.theta0_rad) d(v);
  os << c.N << ' ' << c.n_td << ' ' << c.n_to << ' ';
  const BoundsConfig& b = c.bounds;
  for (const Bounds* x :
       {&b.h_s, &b.x_m, &b.z_m, &b.pitch_rad, &b.xd_mps, &b.zd_mps, &b.pitch_rate_radps}) {
    d(x->lo);
    d(x->hi);
  }
  for (double v : b.tau_max_Nm) d(v);
  const SolverConfig& sc = c.solver;
  d(sc.tol);
  d(sc.constr_viol_tol);
  os << sc.max_iter << ' ' << sc.print_level << ' ' << sc.hessian << ' ' << sc.mu_strategy << ' ';
  d(sc.h_init_s);
  d(sc.feasibility_tol);
  return os.str();
}

PlannerConfig deserializeConfig(const std::string& text) {
  std::istringstream is(text);
  auto tok = [&is]() {
    std::string t;
    if (!(is >> t)) throw std::runtime_error("worker: truncated configuration");
    return t;
  };
  auto d = [&tok]() { return std::strtod(tok().c_str(), nullptr); };
  auto i = [&tok]() { return std::stoi(tok()); };
  PlannerConfig c;
  const std::size_t len = std::stoul(tok());
  is.get();
  c.case_name.resize(len);
  is.read(c.case_name.data(), static_cast<std::streamsize>(len));
  ModelParams& m = c.model;
  for (double* v : {&m.m_kg, &m.J_kgm2, &m.g_mps2, &m.l_thigh_m, &m.l_calf_m, &m.l_trunk_m,
                    &m.l_virt_m, &m.theta_virt_rad})
    *v = d();
  for (double& v : m.k_Nm_per_rad) v = d();
  for (double& v : m.theta0_rad) v = d();
  c.N = i();
  c.n_td = i();
  c.n_to = i();
  BoundsConfig& b = c.bounds;
  for (Bounds* x :
       {&b.h_s, &b.x_m, &b.z_m, &b.pitch_rad, &b.xd_mps, &b.zd_mps, &b.pitch_rate_radps}) {
    x->lo = d();
    x->hi = d();
  }
  for (double& v : b.tau_max_Nm) v = d();
  SolverConfig& sc = c.solver;
  sc.tol = d();
  sc.constr_viol_tol = d();
  sc.max_iter = i();
  sc.print_level = i();
  sc.hessian = tok();
  sc.mu_strategy = tok();
  sc.h_init_s = d();
  sc.feasibility_tol = d();
  c.validate();
  return c;
}

bool readExact(int fd, std::string& out, std::size_t n) {
  out.resize(n);
  std::size_t off = 0;
  while (off < n) {
    const ssize_t r = ::read(fd, out.data() + off, n - off);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    off += static_cast<std::size_t>(r);
  }
  return true;
}

bool readLine(int fd, std::string& line) {
  line.clear();
  char c = 0;
  for (;;) {
    const ssize_t r = ::read(fd, &c, 1);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    if (c == '\n') return true;
    line += c;
  }
}

/// The worker process: one Ipopt solve at a time (Ipopt 3.11 + MUMPS is not thread-safe), the
/// primal-dual end points of its last `max_states` converged solves kept by cache id so that a
/// re-plan warm-starts from the full solver state. Request: "SOLVE id warm_id cfg_len plan_len\n"
/// + serialised config + warm plan JSON (used when the worker lacks warm_id's state). Reply:
/// "<len>\n" + "OK <start>\n<plan JSON>" or "FAIL <status> <message>".
[[noreturn]] void workerLoop(int in, int out, std::size_t max_states) {
  std::map<std::uint64_t, SolveResult> states;
  std::string line;
  while (readLine(in, line)) {
    std::istringstream hs(line);
    std::string cmd;
    std::uint64_t id = 0, warm_id = 0;
    std::size_t cfg_len = 0, plan_len = 0;
    hs >> cmd >> id >> warm_id >> cfg_len >> plan_len;
    std::string cfg_text, plan_text, payload;
    if (cmd != "SOLVE" || !readExact(in, cfg_text, cfg_len) ||
        !readExact(in, plan_text, plan_len)) {
      break;
    }
    try {
      const PlannerConfig cfg = deserializeConfig(cfg_text);
      SolveResult r;
      std::string start = "cold";
      const auto it = warm_id ? states.find(warm_id) : states.end();
      if (it != states.end()) {
        r = solvePlan(cfg, it->second);
        start = "primal-dual";
      } else if (!plan_text.empty()) {
        const Plan warm = planFromJson(plan_text);
        r = solvePlan(cfg, &warm);
        start = "primal";
      } else {
        r = solvePlan(cfg);
      }
      if (r.success) {
        payload = "OK " + start + "\n" + planToJson(r.plan, -1);
        states[id] = std::move(r);
        while (states.size() > max_states) states.erase(states.begin());
      } else {
        std::string st = r.plan.solver.status.empty()
                             ? "ipopt_status_" + std::to_string(r.ipopt_status)
                             : r.plan.solver.status;
        std::replace(st.begin(), st.end(), ' ', '_');
        payload = "FAIL " + st + " not converged to a feasible point (ipopt status " +
                  std::to_string(r.ipopt_status) + ", constraint violation " +
                  fmt(r.plan.solver.constraint_violation) + ")";
      }
    } catch (const std::exception& e) {
      payload = std::string("FAIL error ") + e.what();
    }
    std::replace(payload.begin(),
                 payload.begin() + std::min<std::size_t>(payload.find('\n'), payload.size()), '\r',
                 ' ');
    if (!writeAll(out, std::to_string(payload.size()) + "\n" + payload)) break;
  }
  ::_exit(0);
}

}  // namespace

ChildOutcome SolverWorker::solve(const PlannerConfig& cfg, std::uint64_t id, std::uint64_t warm_id,
                                 const Plan* warm_plan, double timeout_s) {
  ChildOutcome out;
  if (pid_ < 0 && !start(out)) return out;
  const std::string cfg_text = serializeConfig(cfg);
  const std::string plan_text = warm_plan ? planToJson(*warm_plan, -1) : std::string();
  const std::string msg = "SOLVE " + std::to_string(id) + " " + std::to_string(warm_id) + " " +
                          std::to_string(cfg_text.size()) + " " + std::to_string(plan_text.size()) +
                          "\n" + cfg_text + plan_text;
  if (!writeAll(to_, msg)) {
    stop();
    out.status = "crashed";
    out.message = "solver worker is gone";
    return out;
  }
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(timeout_s));
  std::string data;
  std::size_t need = std::string::npos, body = 0;
  for (;;) {
    if (services::shutdownRequested()) {
      stop();
      out.status = "shutdown";
      out.message = "planner is shutting down";
      return out;
    }
    if (std::chrono::steady_clock::now() > deadline) {
      stop();
      out.status = "timeout";
      out.message = "solve exceeded solve_timeout_s = " + fmt(timeout_s) + " s; worker killed";
      return out;
    }
    pollfd p{from_, POLLIN, 0};
    const int pr = ::poll(&p, 1, 100);
    if (pr < 0 && errno != EINTR) break;
    if (pr <= 0) continue;
    char buf[65536];
    const ssize_t n = ::read(from_, buf, sizeof buf);
    if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
    if (n <= 0) break;
    data.append(buf, static_cast<std::size_t>(n));
    if (need == std::string::npos) {
      const auto nl = data.find('\n');
      if (nl == std::string::npos) continue;
      need = std::stoul(data.substr(0, nl));
      body = nl + 1;
    }
    if (data.size() - body >= need) break;
  }
  if (need == std::string::npos || data.size() - body < need) {
    int wstatus = 0;
    const pid_t dead = pid_;
    stop(&wstatus);
    out.status = "crashed";
    out.message = dead > 0 && WIFSIGNALED(wstatus)
                      ? "solver worker killed by signal " + std::to_string(WTERMSIG(wstatus))
                      : "solver worker exited without a result";
    return out;
  }
  const std::string payload = data.substr(body, need);
  const auto nl = payload.find('\n');
  const std::string head = payload.substr(0, nl);
  if (head.rfind("OK ", 0) == 0) {
    try {
      out.plan = planFromJson(payload.substr(nl + 1));
      out.ok = true;
      out.status = out.plan.solver.status;
      out.start = head.substr(3);
    } catch (const std::exception& e) {
      out.status = "crashed";
      out.message = std::string("unreadable plan from solver worker: ") + e.what();
    }
    return out;
  }
  // "FAIL <status> <message>"
  const std::string rest = head.size() > 5 ? head.substr(5) : "unknown";
  const auto sp = rest.find(' ');
  out.status = rest.substr(0, sp);
  out.message = sp == std::string::npos ? "" : rest.substr(sp + 1);
  return out;
}

void SolverWorker::stop(int* wstatus) {
  if (to_ >= 0) ::close(to_);
  if (from_ >= 0) ::close(from_);
  to_ = from_ = -1;
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);
    int st = 0;
    while (::waitpid(pid_, &st, 0) < 0 && errno == EINTR) {
    }
    if (wstatus) *wstatus = st;
  }
  pid_ = -1;
}

bool SolverWorker::start(ChildOutcome& out) {
  int down[2], up[2];
  if (::pipe2(down, O_CLOEXEC) != 0) {
    out.status = "crashed";
    out.message = std::string("pipe: ") + std::strerror(errno);
    return false;
  }
  if (::pipe2(up, O_CLOEXEC) != 0) {
    ::close(down[0]);
    ::close(down[1]);
    out.status = "crashed";
    out.message = std::string("pipe: ") + std::strerror(errno);
    return false;
  }
  const pid_t pid = ::fork();
  if (pid < 0) {
    for (int fd : {down[0], down[1], up[0], up[1]}) ::close(fd);
    out.status = "crashed";
    out.message = std::string("fork: ") + std::strerror(errno);
    return false;
  }
  if (pid == 0) {
    // Worker: only the planner library runs here (no DDS). Die with the parent.
    ::close(down[1]);
    ::close(up[0]);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    ::signal(SIGPIPE, SIG_IGN);
    workerLoop(down[0], up[1], max_states_);
  }
  ::close(down[0]);
  ::close(up[1]);
  pid_ = pid;
  to_ = down[1];
  from_ = up[0];
  return true;
}

}  // namespace pronk::planner::node
