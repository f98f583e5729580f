# Measured state of the 12 joints, published by the plant (sim or hardware bridge)
# on /pronk/joint_states at the control rate.
# Joint order (every array): Unitree FR, FL, RR, RL x (hip, thigh, calf), see
# common/include/pronk/common/robot_layout.hpp. Angles are rotations about the
# joint axis, positive thigh angle swings the foot backward.

uint32 STATUS_OK = 0
uint32 STATUS_OVER_TEMPERATURE = 1
uint32 STATUS_OVER_CURRENT = 2
uint32 STATUS_ENCODER_FAULT = 4
uint32 STATUS_COMM_TIMEOUT = 8
uint32 STATUS_POSITION_LIMIT = 16
uint32 STATUS_TORQUE_LIMIT = 32
uint32 STATUS_DISABLED = 64

builtin_interfaces/Time stamp
uint64 seq  # [1] sample counter, increments by one per message of a publisher
float64[12] position  # [rad]
float64[12] velocity  # [rad/s]
float64[12] effort  # [N m] motor torque applied by the actuator
float64[12] spring_torque  # [N m] torque of the parallel elastic element
uint32[12] status  # [1] bitmask of STATUS_* flags, 0 = ok
float32[12] temperature  # [degC] motor winding temperature (0 in simulation)
