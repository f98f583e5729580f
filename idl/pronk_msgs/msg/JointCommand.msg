# Joint-level command consumed by the plant on /pronk/joint_command.
# Per joint: tau = kp * (q_ref - q) + kd * (qd_ref - qd) + tau_ff, then the plant
# adds the local feedforward profile (if any) and clamps to the torque limit.
# Joint order: Unitree FR, FL, RR, RL x (hip, thigh, calf).

uint8 MODE_PASSIVE = 0
uint8 MODE_PD = 1
uint8 MODE_DAMPING = 2

builtin_interfaces/Time stamp
uint64 seq  # [1] command counter
uint8 mode  # [1] MODE_PASSIVE (zero torque), MODE_PD (law above), MODE_DAMPING (kd only, safe stop)
float64[12] q_ref  # [rad]
float64[12] qd_ref  # [rad/s]
float64[12] kp  # [N m/rad]
float64[12] kd  # [N m s/rad]
float64[12] tau_ff  # [N m]
