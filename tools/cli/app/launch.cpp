// pronk-launch FILE.yaml [name:=value ...]: start a set of processes, prefix and forward their
// output, stop them all on Ctrl-C (SIGINT/SIGTERM), exit non-zero if a required process dies.
// File formats (ROS 2 YAML launch subset, and the older `processes:` schema): launch_file.hpp.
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

#include "pronk/cli/launch_file.hpp"
#include "pronk/common/cli.hpp"

namespace {

using pronk::cli::launch::LaunchError;
using pronk::cli::launch::LaunchSpec;
using pronk::cli::launch::ProcessSpec;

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
    if (!c.spec.cwd.empty() && chdir(c.spec.cwd.c_str()) != 0) {
      std::fprintf(stderr, "cannot chdir to %s: %s\n", c.spec.cwd.c_str(), std::strerror(errno));
      _exit(127);
    }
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
  namespace cli = pronk::cli;
  CLI::App app{
      "Starts the processes of FILE.yaml, prefixes their output with [name], stops all "
      "on Ctrl-C. Exit 1 if a required process fails, 2 on a bad file (nothing "
      "started). Formats: the ROS 2 YAML launch format (launch: arg, let, set_env, node, "
      "executable, include, group; $(var), $(env), $(dirname), $(find-pkg-share pronk)) "
      "and pronk's older processes: schema (docs/tools.md, \"pronk launch\").",
      "pronk launch"};
  std::vector<std::string> positionals;
  bool show_args = false, print_only = false;
  double grace = -1.0;
  app.add_option("FILE", positionals,
                 "FILE.yaml, then name:=value to set declared launch arguments")
      ->required();
  app.add_flag("-s,--show-args", show_args, "lists the declared arguments and exits");
  app.add_flag("-p,--print", print_only, "prints each process's command line and exits");
  app.add_option("--grace-period-s", grace,
                 "SIGTERM -> SIGKILL delay (default 5; processes: files set their own)")
      ->check(cli::positiveUpTo(60));
  if (auto rc = cli::parse(app, argc, argv)) return *rc;
  std::string file;
  std::map<std::string, std::string> cli_args;
  for (const auto& a : positionals) {
    const auto k = a.find(":=");
    if (k != std::string::npos) {
      cli_args[a.substr(0, k)] = a.substr(k + 2);
    } else if (file.empty()) {
      file = a;
    } else {
      return cli::report(app, "unexpected argument '" + a + "' (one FILE, then name:=value)");
    }
  }
  if (file.empty()) return cli::report(app, "FILE is required");
  char tmpl[] = "/tmp/pronk_launch_XXXXXX";
  const char* tmp = mkdtemp(tmpl);
  if (tmp == nullptr) {
    std::fprintf(stderr, "pronk launch: error: cannot create a temporary folder: %s\n",
                 std::strerror(errno));
    return 1;
  }
  const std::string temp_dir = tmp;
  struct RemoveTemp {
    std::string dir;
    std::vector<std::string> files;
    ~RemoveTemp() {
      for (const auto& f : files) unlink(f.c_str());
      rmdir(dir.c_str());
    }
  } cleanup{temp_dir, {}};
  LaunchSpec spec;
  try {
    spec = pronk::cli::launch::parseLaunchFile(file, cli_args, temp_dir, selfDir(), show_args);
  } catch (const LaunchError& e) {
    std::fprintf(stderr, "pronk launch: error: %s\n", e.what());
    return 2;
  } catch (const YAML::Exception& e) {
    std::fprintf(stderr, "pronk launch: error: %s: %s\n", file.c_str(), e.what());
    return 2;
  }
  if (grace > 0) spec.grace_period_s = grace;
  if (show_args) {
    for (const auto& a : spec.args) {
      std::printf("'%s':\n    %s\n    (default: %s)\n", a.name.c_str(),
                  a.description.empty() ? "no description given" : a.description.c_str(),
                  a.has_default ? ("'" + a.default_value + "'").c_str() : "none, required");
    }
    return 0;
  }
  for (const auto& [path, text] : spec.param_files) {
    FILE* f = std::fopen(path.c_str(), "w");
    if (f == nullptr || std::fwrite(text.data(), 1, text.size(), f) != text.size()) {
      std::fprintf(stderr, "pronk launch: error: cannot write %s\n", path.c_str());
      if (f != nullptr) std::fclose(f);
      return 1;
    }
    std::fclose(f);
    cleanup.files.push_back(path);
  }
  if (print_only) {
    for (const auto& p : spec.processes) {
      std::printf("%s:", p.name.c_str());
      for (const auto& e : p.env) std::printf(" %s=%s", e.first.c_str(), e.second.c_str());
      std::printf(" %s", p.executable.c_str());
      for (const auto& a : p.args) std::printf(" %s", a.c_str());
      std::printf("%s\n", p.required ? "  (on_exit: shutdown)" : "");
    }
    return 0;
  }
  return run(spec);
}
