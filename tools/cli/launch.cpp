// pronk-launch FILE.yaml: start a set of processes, prefix and forward their output, stop them
// all on Ctrl-C (SIGINT/SIGTERM), exit non-zero if a required process dies.
//
// Launch file (strict: unknown keys are errors):
//   grace_period_s: 5.0            # optional, SIGTERM -> SIGKILL delay, (0, 60]
//   processes:
//     - name: sim                  # required, [A-Za-z0-9_-]+, unique
//       executable: pronk-sim      # required; absolute, relative to the launch file (contains
//       '/'),
//                                  # else looked up next to pronk-launch (build/bin), then in PATH
//       args: ["--rate", "1000"]   # optional list of strings
//       env: {PRONK_LOCALHOST_ONLY: "1"}   # optional map of strings
//       parameters: sim_params.yaml # optional, relative to the launch file; exported as
//                                  # PRONK_PARAMS_FILE (absolute path) to the process
//       required: true             # optional (default true): when it exits, everything stops
//
// Exit codes: 0 all required processes exited 0 (or stopped by a signal we forwarded after the
// user's Ctrl-C: 130 for SIGINT, 143 for SIGTERM); 1 a required process died (non-zero exit or
// killed); 2 bad launch file or executable not found (nothing is started).
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

struct ProcessSpec {
  std::string name;
  std::string executable;  // resolved absolute path
  std::vector<std::string> args;
  std::vector<std::pair<std::string, std::string>> env;
  std::string parameters;  // absolute path or empty
  bool required = true;
};

struct LaunchSpec {
  double grace_period_s = 5.0;
  std::vector<ProcessSpec> processes;
};

struct LaunchError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string dirOf(const std::string& p) {
  const auto i = p.find_last_of('/');
  return i == std::string::npos ? "." : p.substr(0, i);
}

std::string selfDir() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n <= 0) return ".";
  buf[n] = '\0';
  return dirOf(buf);
}

bool isExecutable(const std::string& p) {
  struct stat st {};
  return stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && access(p.c_str(), X_OK) == 0;
}

std::string absolute(const std::string& base_dir, const std::string& p) {
  if (!p.empty() && p[0] == '/') return p;
  std::string b = base_dir;
  if (b.empty() || b[0] != '/') {
    char cwd[4096];
    if (getcwd(cwd, sizeof(cwd)) != nullptr) b = std::string(cwd) + "/" + b;
  }
  return b + "/" + p;
}

std::string resolveExecutable(const std::string& exe, const std::string& launch_dir,
                              const std::string& key) {
  if (exe.find('/') != std::string::npos) {
    const std::string p = absolute(launch_dir, exe);
    if (isExecutable(p)) return p;
    throw LaunchError(key + ": '" + exe + "' is not an executable file (" + p + ")");
  }
  const std::string local = selfDir() + "/" + exe;
  if (isExecutable(local)) return local;
  if (const char* path = std::getenv("PATH")) {
    std::string s = path;
    std::size_t start = 0;
    while (start <= s.size()) {
      const std::size_t end = s.find(':', start);
      const std::string dir =
          s.substr(start, end == std::string::npos ? std::string::npos : end - start);
      if (!dir.empty() && isExecutable(dir + "/" + exe)) return dir + "/" + exe;
      if (end == std::string::npos) break;
      start = end + 1;
    }
  }
  throw LaunchError(key + ": executable '" + exe + "' not found next to pronk-launch (" +
                    selfDir() + ") nor in PATH");
}

std::string scalarString(const YAML::Node& n, const std::string& key) {
  if (!n.IsScalar()) throw LaunchError(key + ": expected a string");
  return n.as<std::string>();
}

void checkKeys(const YAML::Node& map, const std::set<std::string>& allowed,
               const std::string& prefix) {
  for (const auto& kv : map) {
    const std::string k = kv.first.as<std::string>();
    if (!allowed.count(k)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw LaunchError(prefix + k + ": unknown key (allowed: " + list + ")");
    }
  }
}

LaunchSpec parseLaunchFile(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw LaunchError(path + ": cannot read file");
  } catch (const YAML::Exception& e) {
    throw LaunchError(path + ": invalid YAML: " + e.what());
  }
  if (!root.IsMap()) throw LaunchError(path + ": top level must be a mapping with key 'processes'");
  checkKeys(root, {"processes", "grace_period_s"}, "");
  LaunchSpec spec;
  const std::string dir = dirOf(path);
  if (root["grace_period_s"]) {
    try {
      spec.grace_period_s = root["grace_period_s"].as<double>();
    } catch (const YAML::Exception&) {
      throw LaunchError("grace_period_s: expected a number");
    }
    if (!(spec.grace_period_s > 0.0 && spec.grace_period_s <= 60.0)) {
      throw LaunchError("grace_period_s: must be in (0, 60]");
    }
  }
  const YAML::Node procs = root["processes"];
  if (!procs) throw LaunchError("processes: missing required key");
  if (!procs.IsSequence() || procs.size() == 0)
    throw LaunchError("processes: expected a non-empty list");
  std::set<std::string> names;
  for (std::size_t i = 0; i < procs.size(); ++i) {
    const std::string pre = "processes[" + std::to_string(i) + "].";
    const YAML::Node p = procs[i];
    if (!p.IsMap()) throw LaunchError("processes[" + std::to_string(i) + "]: expected a mapping");
    checkKeys(p, {"name", "executable", "args", "env", "parameters", "required"}, pre);
    ProcessSpec ps;
    if (!p["name"]) throw LaunchError(pre + "name: missing required key");
    ps.name = scalarString(p["name"], pre + "name");
    if (ps.name.empty() ||
        ps.name.find_first_not_of(
            "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") !=
            std::string::npos) {
      throw LaunchError(pre + "name: '" + ps.name + "' must be non-empty [A-Za-z0-9_-]");
    }
    if (!names.insert(ps.name).second)
      throw LaunchError(pre + "name: duplicate name '" + ps.name + "'");
    if (!p["executable"]) throw LaunchError(pre + "executable: missing required key");
    const std::string exe = scalarString(p["executable"], pre + "executable");
    if (exe.empty()) throw LaunchError(pre + "executable: empty");
    ps.executable = resolveExecutable(exe, dir, pre + "executable");
    if (p["args"]) {
      if (!p["args"].IsSequence()) throw LaunchError(pre + "args: expected a list of strings");
      for (std::size_t j = 0; j < p["args"].size(); ++j) {
        ps.args.push_back(scalarString(p["args"][j], pre + "args[" + std::to_string(j) + "]"));
      }
    }
    if (p["env"]) {
      if (!p["env"].IsMap()) throw LaunchError(pre + "env: expected a mapping of strings");
      for (const auto& kv : p["env"]) {
        const std::string k = kv.first.as<std::string>();
        if (k.empty() || k.find('=') != std::string::npos)
          throw LaunchError(pre + "env." + k + ": invalid name");
        ps.env.emplace_back(k, scalarString(kv.second, pre + "env." + k));
      }
    }
    if (p["parameters"]) {
      const std::string f = absolute(dir, scalarString(p["parameters"], pre + "parameters"));
      if (access(f.c_str(), R_OK) != 0)
        throw LaunchError(pre + "parameters: cannot read '" + f + "'");
      ps.parameters = f;
    }
    if (p["required"]) {
      try {
        ps.required = p["required"].as<bool>();
      } catch (const YAML::Exception&) {
        throw LaunchError(pre + "required: expected true or false");
      }
    }
    spec.processes.push_back(std::move(ps));
  }
  return spec;
}

// ------------------------------------------------------------------ running

int g_sig_pipe[2] = {-1, -1};
volatile sig_atomic_t g_signal = 0;

extern "C" void onSignal(int sig) {
  if (g_signal == 0) g_signal = sig;
  const char c = static_cast<char>(sig);
  [[maybe_unused]] ssize_t n = write(g_sig_pipe[1], &c, 1);
}

struct Child {
  ProcessSpec spec;
  pid_t pid = -1;
  int out_fd = -1, err_fd = -1;
  std::string out_buf, err_buf;
  bool running = false;
  bool reported = false;
  int status = 0;
};

void emit(const std::string& name, const std::string& line, bool is_err) {
  const std::string s = "[" + name + "] " + line + "\n";
  FILE* f = is_err ? stderr : stdout;
  std::fwrite(s.data(), 1, s.size(), f);
  std::fflush(f);
}

void drain(Child& c, int& fd, std::string& buf, bool is_err, bool final_flush) {
  if (fd >= 0) {
    char tmp[4096];
    for (;;) {
      const ssize_t n = read(fd, tmp, sizeof(tmp));
      if (n > 0) {
        buf.append(tmp, static_cast<std::size_t>(n));
        continue;
      }
      if (n == 0 || (n < 0 && errno != EAGAIN && errno != EINTR)) {
        close(fd);
        fd = -1;
      }
      break;
    }
  }
  std::size_t pos;
  while ((pos = buf.find('\n')) != std::string::npos) {
    emit(c.spec.name, buf.substr(0, pos), is_err);
    buf.erase(0, pos + 1);
  }
  if ((final_flush || fd < 0) && !buf.empty()) {
    emit(c.spec.name, buf, is_err);
    buf.clear();
  }
}

bool start(Child& c) {
  int out[2], err[2];
  if (pipe(out) != 0 || pipe(err) != 0) return false;
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) return false;
  if (pid == 0) {
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(1);
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    dup2(out[1], STDOUT_FILENO);
    dup2(err[1], STDERR_FILENO);
    close(out[0]);
    close(out[1]);
    close(err[0]);
    close(err[1]);
    for (const auto& kv : c.spec.env) setenv(kv.first.c_str(), kv.second.c_str(), 1);
    if (!c.spec.parameters.empty()) setenv("PRONK_PARAMS_FILE", c.spec.parameters.c_str(), 1);
    setenv("PRONK_PROCESS_NAME", c.spec.name.c_str(), 1);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(c.spec.executable.c_str()));
    for (auto& a : c.spec.args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(c.spec.executable.c_str(), argv.data());
    std::fprintf(stderr, "exec %s failed: %s\n", c.spec.executable.c_str(), std::strerror(errno));
    _exit(127);
  }
  setpgid(pid, pid);
  close(out[1]);
  close(err[1]);
  fcntl(out[0], F_SETFL, O_NONBLOCK);
  fcntl(err[0], F_SETFL, O_NONBLOCK);
  c.pid = pid;
  c.out_fd = out[0];
  c.err_fd = err[0];
  c.running = true;
  return true;
}

std::string describe(int status) {
  if (WIFEXITED(status)) return "exited with code " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return std::string("killed by signal ") + strsignal(WTERMSIG(status));
  return "stopped";
}

void logLaunch(const std::string& msg) {
  std::fprintf(stderr, "[launch] %s\n", msg.c_str());
  std::fflush(stderr);
}

/// Reaps exited children; returns true if any changed.
bool reap(std::vector<Child>& children) {
  bool any = false;
  for (;;) {
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid <= 0) break;
    for (auto& c : children) {
      if (c.pid == pid && c.running) {
        c.running = false;
        c.status = status;
        any = true;
      }
    }
  }
  return any;
}

void pump(std::vector<Child>& children, int timeout_ms) {
  std::vector<pollfd> fds;
  fds.push_back({g_sig_pipe[0], POLLIN, 0});
  for (auto& c : children) {
    if (c.out_fd >= 0) fds.push_back({c.out_fd, POLLIN, 0});
    if (c.err_fd >= 0) fds.push_back({c.err_fd, POLLIN, 0});
  }
  poll(fds.data(), fds.size(), timeout_ms);
  char tmp[16];
  while (read(g_sig_pipe[0], tmp, sizeof(tmp)) > 0) {
  }
  for (auto& c : children) {
    drain(c, c.out_fd, c.out_buf, false, false);
    drain(c, c.err_fd, c.err_buf, true, false);
  }
}

void stopAll(std::vector<Child>& children, double grace_s) {
  for (auto& c : children) {
    if (c.running && c.pid > 1) kill(-c.pid, SIGTERM);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(grace_s);
  for (;;) {
    reap(children);
    bool alive = false;
    for (auto& c : children) alive = alive || c.running;
    if (!alive) break;
    if (std::chrono::steady_clock::now() >= deadline) {
      for (auto& c : children) {
        if (c.running) {
          logLaunch(c.spec.name + " did not stop within " + std::to_string(grace_s) +
                    " s, sending SIGKILL");
          kill(-c.pid, SIGKILL);
        }
      }
      for (auto& c : children) {
        if (c.running) {
          waitpid(c.pid, &c.status, 0);
          c.running = false;
        }
      }
      break;
    }
    pump(children, 20);
  }
  // Make sure no grandchild of a process group survives.
  for (auto& c : children) {
    if (c.pid > 1) kill(-c.pid, SIGKILL);
  }
  for (auto& c : children) {
    drain(c, c.out_fd, c.out_buf, false, true);
    drain(c, c.err_fd, c.err_buf, true, true);
  }
}

int run(const LaunchSpec& spec) {
  if (pipe(g_sig_pipe) != 0) return 1;
  fcntl(g_sig_pipe[0], F_SETFL, O_NONBLOCK);
  fcntl(g_sig_pipe[1], F_SETFL, O_NONBLOCK);
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  signal(SIGPIPE, SIG_IGN);

  std::vector<Child> children;
  for (const auto& p : spec.processes) {
    Child c;
    c.spec = p;
    children.push_back(c);
  }
  for (auto& c : children) {
    if (!start(c)) {
      logLaunch("cannot start " + c.spec.name + ": " + std::strerror(errno));
      stopAll(children, spec.grace_period_s);
      return 1;
    }
    logLaunch("started " + c.spec.name + " (pid " + std::to_string(c.pid) +
              "): " + c.spec.executable);
  }
  int exit_code = 0;
  for (;;) {
    pump(children, 100);
    if (g_signal != 0) {
      logLaunch(std::string("received ") + strsignal(g_signal) + ", stopping all processes");
      stopAll(children, spec.grace_period_s);
      return 128 + g_signal;
    }
    if (reap(children)) {
      bool stop = false;
      for (auto& c : children) {
        if (c.running || c.reported) continue;
        c.reported = true;
        drain(c, c.out_fd, c.out_buf, false, true);
        drain(c, c.err_fd, c.err_buf, true, true);
        logLaunch(c.spec.name + " " + describe(c.status) + (c.spec.required ? " (required)" : ""));
        if (c.spec.required) {
          stop = true;
          if (!(WIFEXITED(c.status) && WEXITSTATUS(c.status) == 0)) exit_code = 1;
        }
      }
      bool alive = false;
      for (auto& c : children) alive = alive || c.running;
      if (stop || !alive) {
        if (alive) logLaunch("a required process ended, stopping the others");
        stopAll(children, spec.grace_period_s);
        return exit_code;
      }
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    std::fprintf(
        argc == 2 ? stdout : stderr,
        "usage: pronk launch FILE.yaml\n"
        "  Starts the processes of FILE.yaml (keys: grace_period_s, processes[].{name,\n"
        "  executable, args, env, parameters, required}), prefixes their output with\n"
        "  [name], stops all on Ctrl-C. Exit 1 if a required process fails, 2 on a bad file.\n");
    return argc == 2 ? 0 : 2;
  }
  LaunchSpec spec;
  try {
    spec = parseLaunchFile(argv[1]);
  } catch (const LaunchError& e) {
    std::fprintf(stderr, "pronk launch: error: %s: %s\n", argv[1], e.what());
    return 2;
  } catch (const YAML::Exception& e) {
    std::fprintf(stderr, "pronk launch: error: %s: %s\n", argv[1], e.what());
    return 2;
  }
  return run(spec);
}
