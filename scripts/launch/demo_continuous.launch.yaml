# Continuous fILC as separate DDS processes in `make demo` (scripts/demo.sh): pronk-sim-node
# realtime streams the robot, pronk-learner --continuous learns stride by stride from
# /pronk/base_state and latches /pronk/feedforward. Either process ending stops the other.
#   pronk launch scripts/launch/demo_continuous.launch.yaml plan:=P h_in:=H.json out:=DIR
launch:
- arg: {name: plan, description: "reference plan (plans/elastic_plan.json of the demo)"}
- arg: {name: h_in, description: "H identified in simulation (pronk learn --continuous --iterations 1)"}
- arg: {name: out, description: "output folder of the learner"}
- arg: {name: iterations, default: "110", description: "strides to learn"}
- executable: {name: plant, cmd: "pronk-sim-node realtime --rtf 1 --rate-hz 500", on_exit: shutdown, sigterm_timeout: "10"}
- executable:
    name: learner
    cmd: "pronk-learner --continuous --plan $(var plan) --h-in $(var h_in) --iterations $(var iterations) --out $(var out)"
    on_exit: shutdown
    sigterm_timeout: "10"
