# Measured outcome of one stride (or episode), published by the learner's
# evaluation on /pronk/stride_result.

uint8 STATUS_OK = 0
uint8 STATUS_NO_TOUCHDOWN = 1
uint8 STATUS_FELL = 2
uint8 STATUS_TIMEOUT = 3
uint8 STATUS_ERROR = 4

builtin_interfaces/Time stamp
uint32 iteration  # [1] learning iteration index
uint64 profile_id  # [1] id of the FeedforwardProfile that produced this stride
uint8 status  # [1] STATUS_*
string message  # human-readable reason when status != STATUS_OK
float64[] output_times_s  # [s] time instances of the outputs, since touchdown
float64[] outputs  # [m, m, rad, m/s, m/s, rad/s] measured sagittal outputs, 6 per time instance, flattened
float64[] reference  # [m, m, rad, m/s, m/s, rad/s] reference outputs at the same instances, 6 per instance
float64 t_touchdown_s  # [s] detected touchdown time
float64 t_takeoff_s  # [s] detected take-off time
float64 cot  # [1] cost of transport of the stride
float64 mae  # [1] mean absolute error between outputs and reference (normalised, see docs/learner.md)
