// pronk-planner: the stride planner as a DDS service (docs/planner.md, "DDS service").
//
//   pronk-planner [--params FILE] [--config-dir DIR] [--default-case NAME]
//                 [--timeout-s S] [--preload CASE[,CASE...]] [--service NAME] [--reference TOPIC]
//
// Serves pronk_msgs/srv/PlanRequest on /pronk/plan and latches the latest converged plan on
// /pronk/reference. Solves run in one forked worker process that is kept between requests
// (Ipopt 3.11 + MUMPS is not thread-safe, and the worker can be killed on timeout and is then
// forked again); solves are serialised (one at a time).
// Converged plans are cached by (case, overrides, theta_virt); a new request warm-starts from
// the cached plan of the same case with the nearest theta_virt (from the worker's primal-dual
// solver state when it still holds it, else from the plan).
// Parameters (ROS-style file, node name "planner"; PRONK_PARAMS_FILE when --params is absent):
//   planner: {ros__parameters: {config_dir: DIR, default_case: elastic, solve_timeout_s: 120.0,
//             max_cache_entries: 64, preload: "elastic,stiff"}}
// Command-line options override the file. Exit codes: 0 clean shutdown (SIGINT/SIGTERM),
// 1 runtime failure, 2 bad arguments or parameters.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "pronk/common/config.hpp"
#include "pronk/common/data_dir.hpp"
#include "pronk/common/plan.hpp"
#include "pronk/msgs/all.hpp"
#include "pronk/planner/config.hpp"
#include "pronk/planner/planner.hpp"
#include "pronk/runtime/convert.hpp"
#include "pronk/runtime/ros_args.hpp"
#include "pronk/runtime/runtime.hpp"

namespace pronk::planner {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kThetaMaxRad = 60.0 * kDeg;  // same range as model.theta_virt_deg

using Request = pronk_msgs::srv::PlanRequest_Request;
using Response = pronk_msgs::srv::PlanRequest_Response;

[[noreturn]] void usage(const std::string& msg, int code = 2) {
  std::fprintf(code == 0 ? stdout : stderr,
               "%s%s"
               "usage: pronk-planner [--params FILE] [--config-dir DIR] [--default-case NAME]\n"
               "                     [--timeout-s S] [--preload CASE[,CASE...]] [--service NAME]\n"
               "                     [--reference TOPIC]\n",
               msg.empty() ? "" : "pronk-planner: ", msg.empty() ? "" : (msg + "\n").c_str());
  std::exit(code);
}

struct NodeParams {
  std::string config_dir = pronk::dataPath("planner/config");
  std::string default_case = "elastic";
  double solve_timeout_s = 120.0;
  int max_cache_entries = 64;
  std::string preload;  // comma-separated case names
  std::string service = "/pronk/plan";
  std::string reference_topic = "/pronk/reference";
};

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

bool validCaseName(const std::string& name) {
  if (name.empty() || name.size() > 64) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
}

std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// ---------------------------------------------------------------------------------------------
// Override keys: every numeric leaf of the planner YAML schema (config.hpp), as
// "section.key" or "section.key[i]"; the section may be omitted when the key is unique, and
// matching is case-insensitive (PlanRequest.srv writes "k_nm_per_rad[0]").

struct LeafKey {
  std::string section;
  std::string key;
  int size;  // 0 = scalar, n = list of n numbers
  bool integer;
};

const std::vector<LeafKey>& schema() {
  static const std::vector<LeafKey> keys = {
      {"model", "m_kg", 0, false},
      {"model", "J_kgm2", 0, false},
      {"model", "g_mps2", 0, false},
      {"model", "l_thigh_m", 0, false},
      {"model", "l_calf_m", 0, false},
      {"model", "l_trunk_m", 0, false},
      {"model", "l_virt_m", 0, false},
      {"model", "theta_virt_deg", 0, false},
      {"model", "k_Nm_per_rad", 4, false},
      {"model", "theta0_deg", 4, false},
      {"grid", "N", 0, true},
      {"grid", "n_td", 0, true},
      {"grid", "n_to", 0, true},
      {"bounds", "h_s", 2, false},
      {"bounds", "x_m", 2, false},
      {"bounds", "z_m", 2, false},
      {"bounds", "pitch_rad", 2, false},
      {"bounds", "xd_mps", 2, false},
      {"bounds", "zd_mps", 2, false},
      {"bounds", "pitch_rate_radps", 2, false},
      {"bounds", "tau_max_Nm", 4, false},
      {"solver", "tol", 0, false},
      {"solver", "constr_viol_tol", 0, false},
      {"solver", "max_iter", 0, true},
      {"solver", "h_init_s", 0, false},
      {"solver", "feasibility_tol", 0, false},
  };
  return keys;
}

struct ResolvedKey {
  const LeafKey* leaf = nullptr;
  int index = -1;  // -1 for scalars
  std::string canonical() const {
    return leaf->section + "." + leaf->key + (index >= 0 ? "[" + std::to_string(index) + "]" : "");
  }
};

/// Throws std::invalid_argument naming the key when it is not an override key.
ResolvedKey resolveKey(const std::string& name) {
  std::string s = name;
  int index = -1;
  const auto lb = s.find('[');
  if (lb != std::string::npos) {
    if (s.back() != ']' || lb + 2 > s.size() - 1) {
      throw std::invalid_argument("override '" + name + "': malformed index");
    }
    const std::string idx = s.substr(lb + 1, s.size() - lb - 2);
    if (idx.empty() || !std::all_of(idx.begin(), idx.end(), ::isdigit) || idx.size() > 3) {
      throw std::invalid_argument("override '" + name + "': malformed index");
    }
    index = std::stoi(idx);
    s = s.substr(0, lb);
  }
  std::string section;
  const auto dot = s.find('.');
  if (dot != std::string::npos) {
    section = lower(s.substr(0, dot));
    s = s.substr(dot + 1);
  }
  const LeafKey* found = nullptr;
  for (const LeafKey& k : schema()) {
    if (lower(k.key) == lower(s) && (section.empty() || section == k.section)) {
      if (found)
        throw std::invalid_argument("override '" + name + "': ambiguous, give the section");
      found = &k;
    }
  }
  if (!found) throw std::invalid_argument("override '" + name + "': unknown override key");
  if (found->size == 0 && index >= 0) {
    throw std::invalid_argument("override '" + name + "': " + found->key + " is not a list");
  }
  if (found->size > 0 && (index < 0 || index >= found->size)) {
    throw std::invalid_argument("override '" + name + "': index must be in [0, " +
                                std::to_string(found->size - 1) + "]");
  }
  return {found, index};
}

/// The complete YAML tree of a configuration (every schema key present), so that an override
/// of a key the case file leaves at its default is applied the same way as any other.
YAML::Node toYaml(const PlannerConfig& c) {
  YAML::Node root;
  root["case"] = c.case_name;
  YAML::Node m = root["model"];
  m["m_kg"] = fmt(c.model.m_kg);
  m["J_kgm2"] = fmt(c.model.J_kgm2);
  m["g_mps2"] = fmt(c.model.g_mps2);
  m["l_thigh_m"] = fmt(c.model.l_thigh_m);
  m["l_calf_m"] = fmt(c.model.l_calf_m);
  m["l_trunk_m"] = fmt(c.model.l_trunk_m);
  m["l_virt_m"] = fmt(c.model.l_virt_m);
  m["theta_virt_deg"] = fmt(c.model.theta_virt_rad / kDeg);
  for (int i = 0; i < 4; ++i) {
    m["k_Nm_per_rad"].push_back(fmt(c.model.k_Nm_per_rad[i]));
    m["theta0_deg"].push_back(fmt(c.model.theta0_rad[i] / kDeg));
  }
  YAML::Node g = root["grid"];
  g["N"] = c.N;
  g["n_td"] = c.n_td;
  g["n_to"] = c.n_to;
  YAML::Node b = root["bounds"];
  auto pair = [&](const char* key, const Bounds& v) {
    b[key].push_back(fmt(v.lo));
    b[key].push_back(fmt(v.hi));
  };
  pair("h_s", c.bounds.h_s);
  pair("x_m", c.bounds.x_m);
  pair("z_m", c.bounds.z_m);
  pair("pitch_rad", c.bounds.pitch_rad);
  pair("xd_mps", c.bounds.xd_mps);
  pair("zd_mps", c.bounds.zd_mps);
  pair("pitch_rate_radps", c.bounds.pitch_rate_radps);
  for (int i = 0; i < 4; ++i) b["tau_max_Nm"].push_back(fmt(c.bounds.tau_max_Nm[i]));
  YAML::Node s = root["solver"];
  s["tol"] = fmt(c.solver.tol);
  s["constr_viol_tol"] = fmt(c.solver.constr_viol_tol);
  s["max_iter"] = c.solver.max_iter;
  s["print_level"] = c.solver.print_level;
  s["hessian"] = c.solver.hessian;
  s["mu_strategy"] = c.solver.mu_strategy;
  s["h_init_s"] = fmt(c.solver.h_init_s);
  s["feasibility_tol"] = fmt(c.solver.feasibility_tol);
  return root;
}

// ---------------------------------------------------------------------------------------------
// Solving in a child process.

struct ChildOutcome {
  bool ok = false;
  std::string status;  // converged | <solver status> | timeout | crashed | shutdown
  std::string message;
  std::string start;  // cold | primal | primal-dual (how the worker started the solve)
  Plan plan;
};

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

/// Parent side of the worker: forked at the first solve and kept (its solver states make
/// re-plans cheap); killed (SIGKILL) on timeout or shutdown and forked again when needed.
class SolverWorker {
 public:
  explicit SolverWorker(std::size_t max_states) : max_states_(max_states) {}
  ~SolverWorker() { stop(); }

  /// Solves cfg (cache id `id`), warm-started from `warm_id`'s solver state or `warm_plan`.
  ChildOutcome solve(const PlannerConfig& cfg, std::uint64_t id, std::uint64_t warm_id,
                     const Plan* warm_plan, double timeout_s) {
    ChildOutcome out;
    if (pid_ < 0 && !start(out)) return out;
    const std::string cfg_text = serializeConfig(cfg);
    const std::string plan_text = warm_plan ? planToJson(*warm_plan, -1) : std::string();
    const std::string msg = "SOLVE " + std::to_string(id) + " " + std::to_string(warm_id) + " " +
                            std::to_string(cfg_text.size()) + " " +
                            std::to_string(plan_text.size()) + "\n" + cfg_text + plan_text;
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
      if (rt::shutdownRequested()) {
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

  void stop(int* wstatus = nullptr) {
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

 private:
  bool start(ChildOutcome& out) {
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

  std::size_t max_states_;
  pid_t pid_ = -1;
  int to_ = -1, from_ = -1;
};

// ---------------------------------------------------------------------------------------------

struct CacheEntry {
  std::string case_name;
  std::string overrides;  // canonical "key=value;..." (sorted, last value of a key wins)
  double theta_rad = 0.0;
  Plan plan;
  std::uint64_t last_used = 0;
  std::uint64_t id = 0;  // key of the worker's solver state
};

class PlannerService {
 public:
  PlannerService(const NodeParams& p, rt::Node& node)
      : params_(p),
        node_(node),
        reference_pub_(
            node.createPublisher<pronk_msgs::msg::Plan>(p.reference_topic, rt::Qos::Latched())),
        worker_(static_cast<std::size_t>(p.max_cache_entries)) {}

  /// Handles one request (serialised by a mutex; also used for --preload from main).
  void handle(const Request& req, Response& res) {
    std::lock_guard<std::mutex> lock(mu_);
    const auto t0 = std::chrono::steady_clock::now();
    res.ok(false);
    if (rt::shutdownRequested()) {
      res.status("shutdown");
      res.message("planner is shutting down");
      return;
    }
    PlannerConfig cfg;
    std::string overrides;
    try {
      cfg = buildConfig(req, overrides);
    } catch (const std::exception& e) {
      res.status("invalid_request");
      res.message(e.what());
      node_.logger().warn(std::string("rejected /pronk/plan request: ") + e.what());
      return;
    }
    const double theta = cfg.model.theta_virt_rad;
    // Cache lookup (exact key).
    for (CacheEntry& e : cache_) {
      if (e.case_name == cfg.case_name && e.overrides == overrides && e.theta_rad == theta) {
        e.last_used = ++clock_;
        reply(e.plan, res,
              "served from cache (solved earlier in " + fmt(e.plan.solver.wall_s) + " s)");
        node_.logger().info("plan " + describe(cfg.case_name, overrides, theta) + ": cache hit");
        return;
      }
    }
    // Warm start: nearest theta in the same case; same overrides preferred.
    const CacheEntry* warm = nullptr;
    for (const CacheEntry& e : cache_) {
      if (e.case_name != cfg.case_name || e.plan.N != cfg.N || e.plan.n_td != cfg.n_td ||
          e.plan.n_to != cfg.n_to) {
        continue;
      }
      if (!warm) {
        warm = &e;
        continue;
      }
      const bool same = e.overrides == overrides, wsame = warm->overrides == overrides;
      if ((same && !wsame) ||
          (same == wsame && std::abs(e.theta_rad - theta) < std::abs(warm->theta_rad - theta))) {
        warm = &e;
      }
    }
    const std::string start =
        warm ? "warm start from theta_virt " + fmt(warm->theta_rad / kDeg) + " deg" : "cold start";
    node_.logger().info("solving " + describe(cfg.case_name, overrides, theta) + " (" + start +
                        ")");
    const std::uint64_t id = ++next_id_;
    ChildOutcome r = worker_.solve(cfg, id, warm ? warm->id : 0, warm ? &warm->plan : nullptr,
                                   params_.solve_timeout_s);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!r.ok) {
      res.status(r.status);
      res.message(r.message + " (" + start + ", " + fmt(wall) + " s)");
      node_.logger().warn("plan " + describe(cfg.case_name, overrides, theta) +
                          " failed: " + r.status + ": " + r.message);
      return;
    }
    CacheEntry entry{cfg.case_name, overrides, theta, std::move(r.plan), ++clock_, id};
    insert(std::move(entry));
    const Plan& plan = cache_.back().plan;
    reply(plan, res,
          "solved (" + start + (warm ? " [" + r.start + "]" : "") + ", " +
              std::to_string(plan.solver.iterations) + " iterations, " + fmt(wall) + " s)");
    node_.logger().info("plan " + describe(cfg.case_name, overrides, theta) + ": cot " +
                        fmt(plan.cot) + ", " + std::to_string(plan.solver.iterations) +
                        " iterations, " + fmt(wall) + " s");
  }

  /// Waits for an in-flight solve (which aborts promptly once shutdown is requested), then
  /// stops the solver worker.
  void drain() {
    std::lock_guard<std::mutex> lock(mu_);
    worker_.stop();
  }

 private:
  /// Request -> validated config; throws with a message naming the offending field.
  PlannerConfig buildConfig(const Request& req, std::string& canonical_overrides) const {
    const std::string case_name = req.case_name().empty() ? params_.default_case : req.case_name();
    if (!validCaseName(case_name)) {
      throw std::invalid_argument("case_name: unknown case '" + case_name + "'");
    }
    const std::string file = params_.config_dir + "/" + case_name + ".yaml";
    if (::access(file.c_str(), R_OK) != 0) {
      throw std::invalid_argument("case_name: unknown case '" + case_name + "' (no " + file + ")");
    }
    if (req.override_names().size() != req.override_values().size()) {
      throw std::invalid_argument(
          "override_values: length " + std::to_string(req.override_values().size()) +
          " differs from override_names length " + std::to_string(req.override_names().size()));
    }
    if (req.set_theta_virt()) {
      const double th = req.theta_virt_rad();
      if (!std::isfinite(th)) throw std::invalid_argument("theta_virt_rad: non-finite value");
      if (th < 0.0 || th > kThetaMaxRad) {
        throw std::invalid_argument("theta_virt_rad: must be in [0, " + fmt(kThetaMaxRad) +
                                    "] rad, got " + fmt(th));
      }
    }
    std::map<std::string, std::pair<ResolvedKey, double>> ov;
    for (std::size_t i = 0; i < req.override_names().size(); ++i) {
      const ResolvedKey k = resolveKey(req.override_names()[i]);
      const double v = req.override_values()[i];
      if (!std::isfinite(v)) {
        throw std::invalid_argument("override '" + k.canonical() + "': non-finite value");
      }
      if (k.leaf->integer && v != std::floor(v)) {
        throw std::invalid_argument("override '" + k.canonical() + "': must be an integer");
      }
      ov[k.canonical()] = {k, v};
    }
    PlannerConfig base;
    try {
      base = loadPlannerConfig(file);
    } catch (const std::exception& e) {
      throw std::invalid_argument("case_name: case '" + case_name + "' does not load: " + e.what());
    }
    canonical_overrides.clear();
    PlannerConfig c = base;
    if (!ov.empty()) {
      // Overrides go through the strict loader (every range check of the files applies).
      YAML::Node root = toYaml(base);
      for (const auto& [name, kv] : ov) {
        const auto& [k, v] = kv;
        YAML::Node leaf = root[k.leaf->section][k.leaf->key];
        const std::string text =
            k.leaf->integer ? std::to_string(static_cast<long long>(v)) : fmt(v);
        if (k.index >= 0)
          leaf[k.index] = text;
        else
          root[k.leaf->section][k.leaf->key] = text;
        canonical_overrides += name + "=" + fmt(v) + ";";
      }
      std::stringstream ss;
      ss << root;
      c = parsePlannerConfig(ss.str(), case_name + " + overrides");  // ConfigError
    }
    // theta_virt is set numerically (range checked above), never through YAML text.
    if (req.set_theta_virt()) c.model.theta_virt_rad = req.theta_virt_rad();
    return c;
  }

  void reply(const Plan& plan, Response& res, const std::string& message) {
    res.ok(true);
    res.status(plan.solver.status);
    res.message(message);
    res.plan(rt::toMsg(plan));
    res.plan().stamp(rt::now());
    reference_pub_->publish(res.plan());
  }

  void insert(CacheEntry e) {
    if (static_cast<int>(cache_.size()) >= params_.max_cache_entries) {
      auto lru = std::min_element(cache_.begin(), cache_.end(), [](const auto& a, const auto& b) {
        return a.last_used < b.last_used;
      });
      cache_.erase(lru);
    }
    cache_.push_back(std::move(e));
  }

  static std::string describe(const std::string& c, const std::string& ov, double theta) {
    return "'" + c + "'" + (ov.empty() ? "" : " [" + ov + "]") + " theta_virt " +
           fmt(theta / kDeg) + " deg";
  }

  NodeParams params_;
  rt::Node& node_;
  std::shared_ptr<rt::Publisher<pronk_msgs::msg::Plan>> reference_pub_;
  std::mutex mu_;
  SolverWorker worker_;
  std::vector<CacheEntry> cache_;
  std::uint64_t clock_ = 0;
  std::uint64_t next_id_ = 0;
};

double number(const std::string& key, const char* v) {
  char* end = nullptr;
  const double d = std::strtod(v, &end);
  if (!end || end == v || *end != '\0' || !std::isfinite(d)) {
    usage(key + ": not a number: '" + v + "'");
  }
  return d;
}

void loadParams(const std::string& file, NodeParams& p) {
  StrictMap m(rt::loadNodeParameters(file, "planner"), "planner.ros__parameters");
  m.optionalString("config_dir", p.config_dir);
  m.optionalString("default_case", p.default_case);
  m.optionalDouble("solve_timeout_s", p.solve_timeout_s, {0.1, 3600.0});
  m.optionalInt("max_cache_entries", p.max_cache_entries, {1, 100000});
  m.optionalString("preload", p.preload);
  m.optionalString("service", p.service);
  m.optionalString("reference_topic", p.reference_topic);
  m.finish();
}

int run(int argc, char** argv) {
  NodeParams p;
  std::string params_file;
  if (const char* env = std::getenv("PRONK_PARAMS_FILE")) params_file = env;
  // First pass: the parameter file (command-line options override it).
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--params") {
      if (i + 1 >= argc) usage("--params: missing value");
      params_file = argv[i + 1];
    }
  }
  try {
    if (!params_file.empty()) loadParams(params_file, p);
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "pronk-planner: %s\n", e.what());
    return 2;
  }
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") usage("", 0);
    if (i + 1 >= argc) usage(a + ": missing value");
    const char* v = argv[++i];
    if (a == "--params") continue;
    if (a == "--config-dir")
      p.config_dir = v;
    else if (a == "--default-case")
      p.default_case = v;
    else if (a == "--timeout-s")
      p.solve_timeout_s = number(a, v);
    else if (a == "--preload")
      p.preload = v;
    else if (a == "--service")
      p.service = v;
    else if (a == "--reference")
      p.reference_topic = v;
    else
      usage("unknown argument '" + a + "'");
  }
  if (!(p.solve_timeout_s >= 0.1 && p.solve_timeout_s <= 3600.0)) {
    usage("--timeout-s / solve_timeout_s: must be in [0.1, 3600]");
  }
  if (!validCaseName(p.default_case) ||
      ::access((p.config_dir + "/" + p.default_case + ".yaml").c_str(), R_OK) != 0) {
    usage("default_case: no readable " + p.config_dir + "/" + p.default_case + ".yaml");
  }
  const std::vector<std::string> preload = splitList(p.preload);
  for (const std::string& c : preload) {
    if (!validCaseName(c) || ::access((p.config_dir + "/" + c + ".yaml").c_str(), R_OK) != 0) {
      usage("preload: unknown case '" + c + "' (no " + p.config_dir + "/" + c + ".yaml)");
    }
  }

  rt::installSignalHandlers();
  rt::Node node("planner");
  PlannerService service(p, node);
  auto srv = node.createService<pronk::srv::PlanRequest>(
      p.service, [&service](const Request& req, Response& res) { service.handle(req, res); });
  node.logger().info("serving " + node.resolve(p.service) + ", latching " +
                     node.resolve(p.reference_topic) + " (config_dir " + p.config_dir +
                     ", timeout " + fmt(p.solve_timeout_s) + " s)");
  for (const std::string& c : preload) {
    if (rt::shutdownRequested()) break;
    Request req;
    req.case_name(c);
    Response res;
    service.handle(req, res);
    node.logger().info("preload '" + c + "': " + (res.ok() ? "ok" : "FAILED") + ", " +
                       res.status() + ", " + res.message());
  }
  rt::waitForShutdown();
  node.logger().info("shutting down");
  service.drain();
  return 0;
}

}  // namespace
}  // namespace pronk::planner

int main(int argc, char** argv) {
  if (!pronk::rt::initCommandLine(argc, argv, "pronk-planner")) return 2;  // --ros-args
  try {
    return pronk::planner::run(argc, argv);
  } catch (const std::invalid_argument& e) {  // bad ROS_DOMAIN_ID, bad names
    std::fprintf(stderr, "pronk-planner: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pronk-planner: %s\n", e.what());
    return 1;
  }
}
