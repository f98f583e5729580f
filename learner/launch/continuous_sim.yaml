# Continuous fILC on a running robot through the streaming topics (docs/learner.md, "DDS process").
# continuous_sim.yaml and continuous_hw.yaml differ in the plant line only (the swap test checks
# it): pronk-sim-node realtime (real-time pacing, 500 Hz), or pronk-hw-bridge with its drives
# emulated on the simulated robot (--backend sim, 1 kHz loop, CAN codec, safety layer).
#
# Run from the repository root, after identifying H in simulation (as the thesis did):
#   build/bin/pronk-learn --continuous --plan planner/examples/elastic_plan.json --iterations 1 \
#       --no-plots --quiet --out out/continuous_h          # writes out/continuous_h/H.json
#   build/bin/pronk launch learner/launch/continuous_sim.yaml     # or continuous_hw.yaml
# The learner runs learner/config/continuous.yaml (tuned on sim/config/ego_real.yaml with the
# outputs at the whole-body CoM); both plants run learner/launch/ego_real_com.yaml, that plant
# reporting the CoM on /pronk/base_state, and the learner holds its PD (Kp 60 / Kd 1, Eq. 30) by
# /pronk/joint_command. Outputs in out/continuous_dds (strides.csv, weights.json, summary.json, ...). Ctrl-C stops it
# with the weights written.
grace_period_s: 10.0
processes:
  - {name: plant, executable: pronk-sim-node, args: [realtime, --config, learner/launch/ego_real_com.yaml, --rtf, "1", --rate-hz, "500"]}
  - name: learner
    executable: pronk-learner
    args: [--continuous, --plan, planner/examples/elastic_plan.json, --h-in, out/continuous_h/H.json,
           --iterations, "110", --out, out/continuous_dds]
