// pronk-bag: inspect rosbag2 bags written by pronk-record (or by ros2 bag record
// with the sqlite3 storage). `pronk bag info DIR` mirrors `ros2 bag info DIR`.
#include <cstring>
#include <iostream>
#include <string>

#include "pronk/bag/reader.hpp"

namespace {

int usage(std::ostream& os, int code) {
  os << "usage: pronk bag info BAG\n"
        "  BAG: a bag directory (metadata.yaml + .db3), a directory of .db3 files or a .db3 file\n"
        "  prints files, size, duration, start/end, message counts per topic\n";
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && (!std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")))
    return usage(std::cout, 0);
  if (argc != 3 || std::string(argv[1]) != "info") {
    std::cerr << "pronk bag: expected 'info BAG'\n";
    return usage(std::cerr, 2);
  }
  try {
    pronk::bag::Reader reader(argv[2]);
    std::cout << pronk::bag::formatSummary(reader.summary());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "pronk bag info: " << e.what() << "\n";
    return 2;
  }
}
