// Writer/reader throughput of pronk::bag (not a test): pronk_bag_bench [N] [BYTES]
#include <unistd.h>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "pronk/bag/reader.hpp"
#include "pronk/bag/writer.hpp"

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 100000;
  const size_t bytes = argc > 2 ? std::strtoul(argv[2], nullptr, 10) : 400;
  if (n <= 0 || bytes < 4) {
    std::fprintf(stderr, "usage: pronk_bag_bench [N>0] [BYTES>=4]\n");
    return 2;
  }
  const auto dir =
      std::filesystem::temp_directory_path() / ("pronk_bag_bench_" + std::to_string(::getpid()));
  std::vector<uint8_t> payload(bytes, 0x5a);
  payload[0] = 0;
  payload[1] = 1;
  payload[2] = payload[3] = 0;
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  {
    pronk::bag::Writer w(dir.string());
    w.addTopic(
        {"/pronk/joint_states", "pronk_msgs/msg/JointState", "cdr", {pronk::bag::QosProfile{}}});
    for (int i = 0; i < n; ++i) w.write("/pronk/joint_states", 1000000LL * i, payload);
  }
  const auto t1 = Clock::now();
  pronk::bag::Reader r(dir.string());
  size_t got = 0;
  while (auto m = r.next()) got += m->data.size() == bytes;
  const auto t2 = Clock::now();
  const double w_s = std::chrono::duration<double>(t1 - t0).count();
  const double r_s = std::chrono::duration<double>(t2 - t1).count();
  std::printf(
      "%d messages x %zu B: write %.3f s (%.0f msg/s, incl. close), read %.3f s (%.0f msg/s), ok "
      "%zu, "
      "file %.1f MiB\n",
      n, bytes, w_s, n / w_s, r_s, n / r_s, got,
      std::filesystem::file_size(dir / (dir.filename().string() + "_0.db3")) / 1048576.0);
  std::filesystem::remove_all(dir);
  return got == static_cast<size_t>(n) ? 0 : 1;
}
