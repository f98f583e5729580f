# Health report of one component, published on /pronk/diagnostics
# (levels as in ROS diagnostic_msgs/DiagnosticStatus).

uint8 LEVEL_OK = 0
uint8 LEVEL_WARN = 1
uint8 LEVEL_ERROR = 2
uint8 LEVEL_STALE = 3

builtin_interfaces/Time stamp
string component_name  # e.g. sim, hw_bridge, learner
uint8 level  # [1] LEVEL_*
string message  # summary
KeyValue[] values  # details
