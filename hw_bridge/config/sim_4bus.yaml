# Calibration for the sim-backed emulator (pronk-hw-bridge --backend sim), used by the swap test
# and learner/launch/continuous_hw.yaml: the layout of vcan_4bus.yaml (3 Go1-like drives per bus,
# identity calibration), but WITHOUT the Eq. 30 spring compensation, because the simulated robot
# of sim/config/default.yaml already has its 50 Nm/rad parallel springs (the thesis simulation):
# the joint impedance is then exactly what the learner commands, as with pronk-sim-node.
# The soft joint limits are the simulated robot's joint stops (sim/config/*.yaml q_min/q_max, the
# Go1 2022 URDF), so the bridge's soft-limit law engages where the simulated stops do.
# The bus names are not opened by the sim backend (in-process virtual bus).
buses:
  bus0: vcan0
  bus1: vcan1
  bus2: vcan2
  bus3: vcan3
loop:
  rate_Hz: 1000
  watchdog_timeout_s: 0.1 
  reply_timeout_s: 0.02
  enable_timeout_s: 0.5
  ramp_s: 1.0
  disable_damping_s: 0.3
  disabled_poll_Hz: 50    # zero-torque frames while disabled so joint states stay published
safety:
  damping_kd_Nms_per_rad: 1.0
  max_temperature_C: 80
  enobufs_fault_ticks: 50
  soft_stop_kp_Nm_per_rad: 100
  soft_stop_kd_Nms_per_rad: 0.4
  hard_limit_margin_rad: 0.3
  max_command_kp_Nm_per_rad: 200
  max_command_kd_Nms_per_rad: 10
  max_command_qd_rad_s: 30
  estop_wait_s: 1.0            # activate waits up to this long (from configure) for the latched /pronk/estop state
feedforward:                   # hard profile limits (docs/hw_bridge.md "Safety guarantees")
  max_columns: 64              # Gaussian basis columns (a stride uses 12..36)
  max_samples: 4096            # nominal samples (a plan has 150)
  dt_min_s: 0.0001             # nominal grid step range
  dt_max_s: 0.05
  max_window_s: 2.0            # execution window, stride-sized (a pronking stride is < 1 s)
  max_start_delay_s: 1.0       # time origin at most this far ahead
  torque_limit_factor: 2.0     # analytic profile bound <= factor x tau_max_Nm per joint
spring_compensation:   # thesis Eq. 30; off: the simulated robot has its own springs
  enabled: false
  kp_Nm_per_rad: 60
  kd_Nms_per_rad: 1.0
  include_hips: false
actuator_models:       # adds to / overrides the built-in table (AK10-9, AK80-9, Go1-calf, ...)
  Go1-calf-geared:     # example of a firmware-specific range set
    p_max_rad: 12.5
    v_max_rad_s: 20.06
    t_max_Nm: 35.55
    kp_max_Nm_per_rad: 500
    kd_max_Nms_per_rad: 5
    reply_format: tmotor
joints:
  FR_hip: {bus: 0, motor_id: 1, model: Go1-hip-thigh, zero_offset_rad: 0.0, direction: 1, gear_ratio: 1.0, q_min_rad: -1.0471975512, q_max_rad: 1.0471975512, tau_max_Nm: 23.7}
  FR_thigh: {bus: 0, motor_id: 2, model: Go1-hip-thigh, zero_offset_rad: 0.0, direction: 1, gear_ratio: 1.0, q_min_rad: -0.663225, q_max_rad: 2.967060, tau_max_Nm: 23.7}
  FR_calf: {bus: 0, motor_id: 3, model: Go1-calf, zero_offset_rad: 0.0, direction: 1, gear_ratio: 1.0, q_min_rad: -2.722714, q_max_rad: -0.837758, tau_max_Nm: 35.55}
  FL_hip: {bus: 1, motor_id: 1, model: Go1-hip-thigh, zero_offset_rad: 0.0, direction: -1, gear_ratio: 1.0, q_min_rad: -1.0471975512, q_max_rad: 1.0471975512, tau_max_Nm: 23.7}
  FL_thigh: {bus: 1, motor_id: 2, model: Go1-hip-thigh, zero_offset_rad: 0.0, direction: 1, gear_ratio: 1.0, q_min_rad: -0.663225, q_max_rad: 2.967060, tau_max_Nm: 23.7}
  FL_calf: {bus: 1, motor_id: 3, model: Go1-calf, zero_offset_rad: 0.0, direction: 1, gear_ratio: 1.0, q_min_rad: -2.722714, q_max_rad: -0.837758, tau_max_Nm: 35.55}
  RR_hip: {bus: 2, motor_id: 1, model: Go1-hip-thigh, zero_offset_rad: 0.0, direction: 1, gear_ratio: 1.0, q_min_rad: -1.0471975512, q_max_rad: 1.0471975512, tau_max_Nm: 23.7}
  RR_thigh: {bus: 2, motor_id: 2, model: Go1-hip-thigh, zero_offset_rad: 0.0, direction: 1, gear_ratio: 1.0, q_min_rad: -0.663225, q_max_rad: 2.967060, tau_max_Nm: 23.7}
  RR_calf: {bus: 2, motor_id: 3, model: Go1-calf, zero_offset_rad: 0.0, direction: 1, gear_ratio: 1.0, q_min_rad: -2.722714, q_max_rad: -0.837758, tau_max_Nm: 35.55}
  RL_hip: {bus: 3, motor_id: 1, model: Go1-hip-thigh, zero_offset_rad: 0.0, direction: -1, gear_ratio: 1.0, q_min_rad: -1.0471975512, q_max_rad: 1.0471975512, tau_max_Nm: 23.7}
  RL_thigh: {bus: 3, motor_id: 2, model: Go1-hip-thigh, zero_offset_rad: 0.0, direction: 1, gear_ratio: 1.0, q_min_rad: -0.663225, q_max_rad: 2.967060, tau_max_Nm: 23.7}
  RL_calf: {bus: 3, motor_id: 3, model: Go1-calf, zero_offset_rad: 0.0, direction: 1, gear_ratio: 1.0, q_min_rad: -2.722714, q_max_rad: -0.837758, tau_max_Nm: 35.55}
