// Test support: start helper executables as child processes (DDS peers, nodes
// under test) and collect PASS/FAIL checks in driver executables. Header-only;
// tests link `pronk::testing`.
#pragma once

#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

namespace pronk::testing {

struct SpawnOptions {
  std::string log_file;     ///< stdout + stderr of the child go here ("" = inherited)
  std::string working_dir;  ///< "" = the parent's
  bool own_group = false;   ///< setpgid(0, 0): a signal to the driver's group never reaches it
};

/// fork + execv of args[0] (an absolute path) with args; returns the child's pid.
/// The child exits with 127 if the executable cannot be started (126: bad working_dir).
inline pid_t spawnProcess(const std::vector<std::string>& args, const SpawnOptions& opt = {}) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (!opt.working_dir.empty() && chdir(opt.working_dir.c_str()) != 0) _exit(126);
    if (opt.own_group) setpgid(0, 0);
    if (!opt.log_file.empty()) {
      if (FILE* f = std::fopen(opt.log_file.c_str(), "w")) {
        dup2(fileno(f), 1);
        dup2(fileno(f), 2);
      }
    }
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    std::perror("execv");
    _exit(127);
  }
  return pid;
}

/// Waits up to `timeout` for pid: its exit code, 128 + signal, or -1 when it was still running
/// (it is then killed with SIGKILL, with its process group if it leads one).
inline int waitExit(pid_t pid, std::chrono::duration<double> timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    int st = 0;
    if (waitpid(pid, &st, WNOHANG) == pid)
      return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (getpgid(pid) == pid) kill(-pid, SIGKILL);
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  return -1;
}

/// PASS/FAIL lines of a driver executable; failures() is its exit status.
class CheckLog {
 public:
  bool operator()(bool ok, const std::string& what) {
    std::printf("[%s] %s\n", ok ? "PASS" : "FAIL", what.c_str());
    std::fflush(stdout);
    if (!ok) ++failures_;
    return ok;
  }
  int failures() const { return failures_; }

 private:
  int failures_ = 0;
};

}  // namespace pronk::testing
