# Simulated time published on /clock (same layout as ROS 2 rosgraph_msgs/msg/Clock).

builtin_interfaces/Time clock
