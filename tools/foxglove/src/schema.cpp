#include "pronk/foxglove/schema.hpp"

#include "pronk/msgs/type_registry.hpp"

namespace pronk::foxglove {

Schema schemaFor(const std::string& type) {
  Schema s;
  if (const msgs::TypeInfo* t = msgs::findType(type)) {
    s.name = t->ros_name;
    s.encoding = "ros2msg";
    s.text = t->definition;
  } else {
    s.name = msgs::ddsToRosTypeName(type);
  }
  return s;
}

}  // namespace pronk::foxglove
