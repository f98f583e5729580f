#!/bin/bash
# Sources ROS 2 and the pronk_msgs overlay, then runs the dashboard with rclpy.
set -e
source "/opt/ros/${ROS_DISTRO}/setup.bash"
source /ws/install/setup.bash
exec python3 /opt/pronk/dashboard/pronk_dashboard.py "$@"
