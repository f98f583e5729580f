// Writer/reader throughput of pronk::bag (not a test): pronk_bag_bench [N] [BYTES]
#include <unistd.h>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "pronk/bag/reader.hpp"
#include "pronk/bag/writer.hpp"
#include "pronk/common/cli.hpp"

int main(int argc, char** argv) {
  namespace cli = pronk::cli;
  CLI::App app{"Bag writer and reader throughput: N messages of BYTES each.", "pronk_bag_bench"};
  int n = 100000;
  size_t bytes = 400;
  app.add_option("N", n, "messages")->check(cli::intRange(1, 1000000000))->capture_default_str();
  app.add_option("BYTES", bytes, "payload per message")
      ->check(cli::intRange(4, 1 << 30))
      ->capture_default_str();
  if (auto rc = cli::parse(app, argc, argv)) return *rc;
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
