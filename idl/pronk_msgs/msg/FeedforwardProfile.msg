# Feedforward torque profile executed locally by a plant, mirror of
# pronk::FeedforwardProfile (common/include/pronk/common/feedforward.hpp),
# published on /pronk/feedforward (latched) and carried inside Episode requests.
#
# Sagittal torque at time t (seconds since the time origin):
#   u(t) = nominal(t) + sum_i weights[i] * N(t; means_s[i], variance_s2) for input (i mod 4),
# Gaussian columns active only in [t_touchdown_s, t_takeoff_s].
# Sagittal input order: hind_thigh, hind_calf, front_thigh, front_calf; each 3D
# joint of a pair receives 0.5 x the sagittal torque.

uint8 TIME_ORIGIN_STAMP = 0
uint8 TIME_ORIGIN_NEXT_TOUCHDOWN = 1
uint8 TIME_ORIGIN_NEXT_APEX = 2
uint8 TIME_ORIGIN_EPISODE_START = 3

builtin_interfaces/Time stamp
uint64 profile_id  # [1] stride / episode / iteration id this profile belongs to
uint8 time_origin  # [1] TIME_ORIGIN_*: t = 0 at `stamp`, at the next detected touchdown, apex, or at episode start
float64 t_touchdown_s  # [s] start of the stance window of the basis
float64 t_takeoff_s  # [s] end of the stance window of the basis
float64 variance_s2  # [s^2] variance of every Gaussian column
float64[] means_s  # [s] mean of each basis column
float64[] weights  # [N m] alpha, one per basis column (same length as means_s)
float64 nominal_dt_s  # [s] ZOH sample period of the nominal torques, 0 = no nominal part
float64[] nominal_torque  # [N m] nominal sagittal torques, 4 per sample, flattened sample-major
