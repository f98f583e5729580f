<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>geometry_msgs</name>
  <version>5.3.5</version>
  <description>Vendored subset of ROS 2's geometry_msgs (the .msg files are byte-identical copies of github.com/ros2/common_interfaces, Jazzy branch) for pronk's own build; Debian ships no ROS 2 messages. COLCON_IGNORE: a ROS 2 workspace uses ROS's own geometry_msgs.</description>
  <maintainer email="pronk@example.com">pronk maintainers</maintainer>
  <license>Apache License 2.0</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
  <depend>std_msgs</depend>
  <exec_depend>rosidl_default_runtime</exec_depend>

  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
