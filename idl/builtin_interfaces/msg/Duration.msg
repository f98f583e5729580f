# A signed duration (same layout as ROS 2 builtin_interfaces/msg/Duration).
# The duration is sec + nanosec * 1e-9; nanosec is always in [0, 1e9).

int32 sec  # [s]
uint32 nanosec  # [ns]
