# Continuous fILC on a running robot through the streaming topics (docs/learner.md, "DDS process").
# ROS 2 YAML launch format (pronk launch or ros2 launch; docs/tools.md, "pronk launch").
# continuous_sim.yaml and continuous_hw.yaml differ in the plant line only (the swap test checks
# it): pronk-sim-node realtime (real-time pacing, 500 Hz), or pronk-hw-bridge with its drives
# emulated on the simulated robot (--backend sim, 1 kHz loop, CAN codec, safety layer).
#
# Run from the repository root, after identifying H in simulation (as the thesis did):
#   build/bin/pronk-learn --continuous --plan planner/examples/elastic_plan.json --iterations 1 \
#       --no-plots --quiet --out out/continuous_h          # writes out/continuous_h/H.json
#   build/bin/pronk launch learner/launch/continuous_sim.yaml     # or continuous_hw.yaml
#   (arguments: iterations:=N out:=DIR plan:=FILE h_in:=FILE; --show-args lists them)
# The learner runs learner/config/continuous.yaml (tuned on sim/config/ego_real.yaml with the
# outputs at the whole-body CoM); both plants run learner/launch/ego_real_com.yaml, that plant
# reporting the CoM on /pronk/base_state, and the learner holds its PD (Kp 60 / Kd 1, Eq. 30) by
# /pronk/joint_command. Outputs in out/continuous_dds (strides.csv, weights.json, summary.json, ...).
# Ctrl-C stops it with the weights written; either process ending stops the other.
launch:
- arg: {name: iterations, default: "110", description: "strides to learn"}
- arg: {name: plan, default: planner/examples/elastic_plan.json, description: "reference plan"}
- arg: {name: h_in, default: out/continuous_h/H.json, description: "H identified in simulation"}
- arg: {name: out, default: out/continuous_dds, description: "output folder of the learner"}
- executable: {name: plant, cmd: "pronk-sim-node realtime --config learner/launch/ego_real_com.yaml --rtf 1 --rate-hz 500", on_exit: shutdown, sigterm_timeout: "10"}
- executable:
    name: learner
    cmd: "pronk-learner --continuous --plan $(var plan) --h-in $(var h_in) --iterations $(var iterations) --out $(var out)"
    on_exit: shutdown
    sigterm_timeout: "10"
