// Test support: start helper executables as child processes (DDS peers, nodes
// under test). Header-only; tests link `pronk::test_support`.
#pragma once

#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <string>
#include <vector>

namespace pronk::testing {

/// fork + execv of args[0] (an absolute path) with args; returns the child's pid.
/// The child exits with 127 if the executable cannot be started.
inline pid_t spawnProcess(const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

}  // namespace pronk::testing
