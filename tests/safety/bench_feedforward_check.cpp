// Cost of pronk::checkFeedforward (the plants' profile acceptance test) at the configured maximum
// sizes and for a typical stride profile, in thread CPU time (robust on a loaded machine).
//   bench_feedforward_check [--repeats N]
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "pronk/common/cli.hpp"
#include "pronk/common/feedforward.hpp"

namespace {

double cpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

pronk::FeedforwardProfile profile(int columns, int samples, double window_s, double variance) {
  pronk::FeedforwardProfile p;
  p.t_touchdown_s = 0.25 * window_s;
  p.t_takeoff_s = 0.75 * window_s;
  p.variance_s2 = variance;
  p.means_s = pronk::FeedforwardProfile::evenlySpacedMeans(p.t_touchdown_s, p.t_takeoff_s, columns);
  p.weights.assign(std::size_t(columns), 0.1 * std::sqrt(variance / 1e-3));  // same peak
  p.nominal_dt_s = window_s / samples;
  p.nominal_Nm.assign(std::size_t(samples), {10.0, -5.0, 8.0, -3.0});
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Cost of pronk::checkFeedforward on profiles of several sizes.",
               "bench_feedforward_check"};
  int repeats = 200;
  app.add_option("--repeats", repeats, "calls per case")
      ->check(pronk::cli::intRange(1, 100000000))
      ->capture_default_str();
  if (auto rc = pronk::cli::parse(app, argc, argv)) return *rc;
  pronk::FeedforwardLimits lim;  // defaults: 64 columns, 4096 samples, 2 s
  struct Case {
    const char* name;
    pronk::FeedforwardProfile p;
  };
  const std::vector<Case> cases{
      {"stride (24 columns, 150 samples, 0.4 s, sigma^2 1e-3)", profile(24, 150, 0.4, 1e-3)},
      {"limits (64 columns, 4096 samples, 2 s, sigma^2 1e-3)", profile(64, 4096, 2.0, 1e-3)},
      {"limits, narrow Gaussians (sigma^2 1e-8: grid cap 2048)", profile(64, 4096, 2.0, 1e-8)},
  };
  std::printf("checkFeedforward, thread CPU time, median of %d\n", repeats);
  for (const Case& c : cases) {
    std::vector<double> t;
    bool ok = true;
    for (int r = 0; r < repeats; ++r) {
      const double t0 = cpuSeconds();
      ok = pronk::checkFeedforward(c.p, lim).ok() && ok;
      t.push_back(cpuSeconds() - t0);
    }
    std::sort(t.begin(), t.end());
    std::printf("  %-58s %8.1f us  (%s)\n", c.name, 1e6 * t[t.size() / 2],
                ok ? "accepted" : "rejected");
  }
  return 0;
}
