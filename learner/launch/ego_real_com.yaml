# Plant of learner/launch/continuous_{sim,hw}.yaml: sim/config/ego_real.yaml (the plant of
# learner/config/continuous.yaml, `sim_config`) with the sagittal state reported at the whole-body
# CoM (`outputs.point: com`, the config's `output_point`), so /pronk/base_state carries the
# outputs the learner was tuned for (pronk-learn sets the same point in process).
# Keep in step with learner/config/continuous.yaml (sim_config, output_point).
#
# Real Delft E-Go: soft springs (thigh 16, calf 6 Nm/rad) + PD Kp 60, Kd 1 around the rest posture (thesis Sec. VII-D).
# Every key is checked strictly: unknown keys, missing sections and out-of-range
# values are rejected with a message naming the key.
model_file: ""                 # "" = sim/models/ego.urdf (Go1 geometry, 2022 inertias, 12.013 kg)
gravity_mps2: 9.81
joints:                        # Unitree order FR, FL, RR, RL x (hip, thigh, calf)
  spring_k_Nm_per_rad: [0, 16, 6, 0, 16, 6, 0, 16, 6, 0, 16, 6]   # real E-Go springs
  spring_rest_rad: [0, 0.7853981633974483, -1.5707963267948966, 0, 0.7853981633974483, -1.5707963267948966,
                    0, 0.7853981633974483, -1.5707963267948966, 0, 0.7853981633974483, -1.5707963267948966]
  damping_Nms_per_rad: 0.1 
  friction_Nm: 0.0
  friction_vel_rad_per_s: 0.05
  stop_stiffness_Nm_per_rad: 500
  stop_damping_s: 0.05
  q_min_rad: [-1.0471975512, -0.663225, -2.722714]     # hip, thigh, calf (Go1 2022 URDF)
  q_max_rad: [1.0471975512, 2.967060, -0.837758]
  torque_limit_Nm: [23.7, 23.7, 35.55]
contact:
  foot_radius_m: 0.02
  stiffness_N_per_m1p5: 2.0e5  # Hunt-Crossley fn = k d^1.5 (1 + c d_dot)
  dissipation_s_per_m: 2.0
  friction_mu: 0.8
  friction_vel_mps: 0.01
terrain:
  type: flat                   # flat | rough
  seed: 1
  amplitude_m: 0.02
  scale_m: 0.2
  extent_m: 20.0
integrator:                    # docs/sim.md "Integration" (convergence study there)
  method: fixed_step           # fixed_step (Rosenbrock-W on a fixed grid, smooth, fast) | cvode_bdf (adaptive, Simbody rhs)
  fixed_step_scheme: ros34pw2  # issue 21: ROS2 here amplified rounding ~2x per step after touchdown (1 ulp of g
                               # changed a 110-stride continuous run); ROS34PW2 gives the same run (docs/learner.md)
  fixed_step_s: 1.0e-3         # fixed_step: step of the grid
  stance_step_s: 5.0e-4        # fixed_step: step in the planned stance window +- stance_margin_s
  stance_margin_s: 0.05
  # cvode_bdf only:
  rtol: 1.0e-5
  atol_position_m: 1.0e-6
  atol_quaternion: 1.0e-6
  atol_velocity: 1.0e-4
  atol_energy_J: 1.0e-4
  max_step_s: 2.0e-3
  max_steps: 200000
control:
  rate_hz: 0                   # 0 = continuous PD + feedforward inside the ODE; > 0 = ZOH
fall:
  min_trunk_height_m: 0.08
  max_abs_pitch_rad: 1.2
  max_abs_roll_rad: 1.2
gains:                         # thesis hardware PD-impedance, all joints
  kp_Nm_per_rad: [60, 60, 60, 60, 60, 60, 60, 60, 60, 60, 60, 60]
  kd_Nms_per_rad: [1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]
outputs:
  point: com
