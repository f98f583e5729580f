// pronk-bag: inspect rosbag2 bags written by pronk-record (or by ros2 bag record
// with the sqlite3 storage). `pronk bag info DIR` mirrors `ros2 bag info DIR`.
#include <iostream>
#include <string>

#include "pronk/bag/reader.hpp"
#include "pronk/common/cli.hpp"

int main(int argc, char** argv) {
  namespace cli = pronk::cli;
  CLI::App app{
      "Inspects rosbag2 bags written by pronk-record (or by ros2 bag record with the "
      "sqlite3 storage).",
      "pronk bag"};
  app.require_subcommand(1);
  std::string bag;
  auto* info = app.add_subcommand(
      "info",
      "prints files, size, duration, start/end, message counts per topic (as ros2 bag info)");
  info->add_option("BAG", bag,
                   "a bag directory (metadata.yaml + .db3), a directory of .db3 files or a .db3 "
                   "file")
      ->required();
  if (auto rc = cli::parse(app, argc, argv)) return *rc;
  try {
    pronk::bag::Reader reader(bag);
    std::cout << pronk::bag::formatSummary(reader.summary());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "pronk bag info: " << e.what() << "\n";
    return 2;
  }
}
