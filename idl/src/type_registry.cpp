#include "pronk/msgs/type_registry.hpp"

#include <stdexcept>

namespace pronk::msgs {

const TypeInfo* findType(const std::string& name) {
  for (const TypeInfo& t : allTypes()) {
    if (t.dds_name == name || t.ros_name == name) return &t;
  }
  return nullptr;
}

std::string rosToDdsTypeName(const std::string& ros_name) {
  const auto a = ros_name.find('/');
  const auto b = a == std::string::npos ? a : ros_name.find('/', a + 1);
  if (a == std::string::npos || b == std::string::npos || a == 0 || b == a + 1 ||
      b + 1 >= ros_name.size() || ros_name.find('/', b + 1) != std::string::npos) {
    throw std::invalid_argument("type name '" + ros_name + "' is not of the form pkg/msg/Name");
  }
  return ros_name.substr(0, a) + "::" + ros_name.substr(a + 1, b - a - 1) +
         "::dds_::" + ros_name.substr(b + 1) + "_";
}

std::string ddsToRosTypeName(const std::string& dds_name) {
  const std::string marker = "::dds_::";
  const auto m = dds_name.find(marker);
  if (m == std::string::npos || dds_name.size() < m + marker.size() + 2 || dds_name.back() != '_') {
    return dds_name;
  }
  const auto a = dds_name.find("::");
  if (a == std::string::npos || a >= m) return dds_name;
  const std::string pkg = dds_name.substr(0, a);
  const std::string sub = dds_name.substr(a + 2, m - a - 2);
  const std::string name =
      dds_name.substr(m + marker.size(), dds_name.size() - m - marker.size() - 1);
  if (pkg.empty() || sub.empty() || sub.find("::") != std::string::npos) return dds_name;
  return pkg + "/" + sub + "/" + name;
}

}  // namespace pronk::msgs
