// Polls a condition until it holds or a timeout passes (DDS tests: discovery, delivery).
#pragma once

#include <chrono>
#include <thread>

namespace pronk::testing {

/// True as soon as pred() is; pred() once more at the deadline, so a late success counts.
template <typename F>
bool waitFor(F pred, std::chrono::milliseconds timeout,
             std::chrono::milliseconds poll = std::chrono::milliseconds(5)) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(poll);
  }
  return pred();
}

}  // namespace pronk::testing
