# Emergency stop, published latched on /pronk/estop. A plant receiving
# engaged = true switches to damping mode and ignores commands until released.

builtin_interfaces/Time stamp
bool engaged  # [1] true = stop
string source  # who triggered it
string reason  # why
