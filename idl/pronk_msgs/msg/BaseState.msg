# Floating-base (trunk) state, published by the plant on /pronk/base_state.
# World frame: x forward, y left, z up. Pitch about +y, positive = nose down.

builtin_interfaces/Time stamp
float64[3] position  # [m] trunk origin in the world frame
float64[4] orientation  # [1] unit quaternion world<-trunk, order x, y, z, w
float64[3] linear_velocity  # [m/s] trunk origin velocity in the world frame
float64[3] angular_velocity  # [rad/s] trunk angular velocity in the trunk frame
bool[4] foot_contact  # [1] contact flag per foot, order FR, FL, RR, RL
float64[4] foot_force_z  # [N] vertical ground reaction force per foot, order FR, FL, RR, RL
float64[6] sagittal_state  # [m, m, rad, m/s, m/s, rad/s] x, z, pitch, xd, zd, pitch_rate of the sagittal model
