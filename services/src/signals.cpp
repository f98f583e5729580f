#include "pronk/services/signals.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>

namespace pronk::services {
namespace {
std::atomic<bool> g_shutdown{false};
std::atomic<int> g_signals{0};
int g_pipe[2] = {-1, -1};
std::mutex g_mutex;
std::condition_variable g_cv;

void notifyAll() {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_cv.notify_all();
}

extern "C" void onSignal(int) {
  if (g_signals.fetch_add(1) >= 1) _exit(130);
  g_shutdown.store(true);
  if (g_pipe[1] >= 0) {
    const char c = 1;
    [[maybe_unused]] ssize_t n = write(g_pipe[1], &c, 1);
  }
}
}  // namespace

void installSignalHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (pipe(g_pipe) != 0) g_pipe[0] = g_pipe[1] = -1;
    // Watcher thread turns the async-signal-safe pipe write into a condition notification.
    std::thread([] {
      char c;
      while (g_pipe[0] >= 0 && read(g_pipe[0], &c, 1) == 1) notifyAll();
    }).detach();
    struct sigaction sa {};
    sa.sa_handler = onSignal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
  });
}

bool shutdownRequested() { return g_shutdown.load(); }

void requestShutdown() {
  g_shutdown.store(true);
  notifyAll();
}

void waitForShutdown() {
  std::unique_lock<std::mutex> lock(g_mutex);
  g_cv.wait(lock, [] { return g_shutdown.load(); });
}

bool waitForShutdown(std::chrono::nanoseconds timeout) {
  std::unique_lock<std::mutex> lock(g_mutex);
  g_cv.wait_for(lock, timeout, [] { return g_shutdown.load(); });
  return g_shutdown.load();
}

}  // namespace pronk::services
