// The UDP counters of this network namespace (/proc/net/snmp, line "Udp:"): inside the private
// namespace of tests/netns_run.sh they count exactly the traffic of the test or benchmark.
#pragma once

#include <fstream>
#include <sstream>
#include <string>

namespace pronk::testing {

/// The /proc/net/snmp Udp counter `name` ("InDatagrams", "OutDatagrams", ...), -1 if absent.
inline long udpCounter(const std::string& name) {
  std::ifstream f("/proc/net/snmp");
  std::string header, values;
  while (std::getline(f, header)) {
    if (header.rfind("Udp:", 0) != 0 || !std::getline(f, values)) continue;
    std::istringstream h(header), v(values);
    std::string column, value;
    while (h >> column && v >> value) {
      if (column == name) return std::stol(value);
    }
  }
  return -1;
}

}  // namespace pronk::testing
