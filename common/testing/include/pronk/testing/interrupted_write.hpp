// Test support: interrupt a file write for real. The writer runs in a forked child whose file
// size limit (RLIMIT_FSIZE) is `limit_bytes`; the write(2) that reaches the limit kills the child
// with SIGXFSZ in the middle of the file, as a crash or a full disk would. Header-only.
#pragma once

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

namespace pronk::testing {

/// Runs prepare() (no limit) then write() (limited to limit_bytes per file) in a forked child.
/// Returns the child's wait status: WIFSIGNALED && WTERMSIG == SIGXFSZ when the write was cut.
/// The child exits 0 if write() returned, 3 if it threw, 4 if prepare() threw.
template <class Prepare, class Write>
int runWithFileSizeLimit(long limit_bytes, Prepare prepare, Write write) {
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    try {
      prepare();
    } catch (...) {
      _exit(4);
    }
    signal(SIGXFSZ, SIG_DFL);
    struct rlimit rl;
    rl.rlim_cur = rl.rlim_max = static_cast<rlim_t>(limit_bytes);
    if (setrlimit(RLIMIT_FSIZE, &rl) != 0) _exit(5);
    try {
      write();
    } catch (...) {
      _exit(3);
    }
    _exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

inline bool killedByFileSizeLimit(int status) {
  return WIFSIGNALED(status) && WTERMSIG(status) == SIGXFSZ;
}

/// Whole file as bytes ("" if it cannot be opened).
inline std::string fileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace pronk::testing
