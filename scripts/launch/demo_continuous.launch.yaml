# Continuous fILC as separate DDS processes in `make demo` (scripts/demo.sh): pronk-sim-node
# realtime streams the robot, pronk-learner --continuous learns stride by stride from
# /pronk/base_state and latches /pronk/feedforward. Either process ending stops the other.
#   pronk launch scripts/launch/demo_continuous.launch.yaml plan:=P h_in:=H.json out:=DIR
launch:
- arg: {name: plan, description: "reference plan (plans/elastic_plan.json of the demo)"}
- arg: {name: h_in, description: "H identified in simulation (pronk learn --continuous --iterations 1)"}
- arg: {name: out, description: "output folder of the learner"}
- arg: {name: iterations, default: "110", description: "strides to learn"}
# The plant learner/config/continuous.yaml is tuned on (ego_real, CoM outputs), as
# learner/launch/continuous_sim.yaml: the sim default (50 N m/rad passive legs, trunk origin)
# does not match the H identified on ego_real.
- executable:
    name: plant
    cmd: "pronk-sim-node realtime --config $(dirname)/../../learner/launch/ego_real_com.yaml --rtf 1 --rate-hz 500"
    on_exit: shutdown
    sigterm_timeout: "10"
- executable:
    name: learner
    cmd: "pronk-learner --continuous --plan $(var plan) --h-in $(var h_in) --iterations $(var iterations) --out $(var out)"
    on_exit: shutdown
    sigterm_timeout: "10"
