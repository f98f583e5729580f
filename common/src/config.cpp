#include "pronk/common/config.hpp"

#include <sstream>

namespace pronk {

std::string formatNumber(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

}  // namespace pronk
