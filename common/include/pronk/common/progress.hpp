// Progress tags for long loops (sweeps, learning runs): "[12/150 0:41 eta 7:52]" = items done /
// total, elapsed, estimated time left from the mean time per item so far.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

namespace pronk {

/// "41s", "7:52" (m:ss), "1:02:05" (h:mm:ss).
inline std::string formatDuration(double seconds) {
  if (!(seconds >= 0.0)) seconds = 0.0;
  const long s = static_cast<long>(seconds + 0.5);
  char buf[32];
  if (s < 60)
    std::snprintf(buf, sizeof buf, "%lds", s);
  else if (s < 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  return buf;
}

class Progress {
 public:
  explicit Progress(long total) : total_(total), t0_(std::chrono::steady_clock::now()) {}
  /// Tag after `done` items (1-based count of finished items; clamped to [0, total]).
  std::string tag(long done) const {
    if (done > total_) done = total_;
    if (done < 0) done = 0;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    std::string eta = "?";
    if (done > 0)
      eta =
          formatDuration(elapsed / static_cast<double>(done) * static_cast<double>(total_ - done));
    char buf[96];
    const int w = static_cast<int>(std::to_string(total_).size());
    std::snprintf(buf, sizeof buf, "[%*ld/%ld %s eta %s]", w, done, total_,
                  formatDuration(elapsed).c_str(), eta.c_str());
    return buf;
  }
  long total() const { return total_; }

 private:
  long total_;
  std::chrono::steady_clock::time_point t0_;
};

}  // namespace pronk
