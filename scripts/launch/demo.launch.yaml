# The DDS part of `make demo` (scripts/demo.sh, step "pronk launch"): recorder, planner service,
# four sim episode workers (two per case, each running the plant its learner config names with the
# sagittal state at the whole-body CoM), the sim in real-time mode, and the learner (episodic fILC
# through the workers, elastic then stiff; scripts/demo_learner.sh). When the learner ends,
# everything stops. ROS 2 YAML launch format (docs/tools.md, "pronk launch"):
#   pronk launch scripts/launch/demo.launch.yaml out:=out/demo iterations:=150
launch:
- arg: {name: out, description: "demo output folder (plans/ and configs/ in it; recording, learn_dds_* written)"}
- arg: {name: iterations, default: "150", description: "episodic fILC iterations per case"}
- arg: {name: root, default: "$(dirname)/../..", description: "repository root (scripts/demo_learner.sh)"}
- arg: {name: configs, default: "$(var out)/configs", description: "folder with default_com.yaml and stiff_com.yaml"}
- arg: {name: rtf, default: "1.0", description: "real-time factor of the real-time sim"}
- executable: {name: recorder, cmd: "pronk-record -o $(var out)/recording"}
- executable: {name: planner, cmd: "pronk-planner --preload elastic,stiff"}
- executable: {name: sim_worker_0, cmd: "pronk-sim-node episode --config $(var configs)/default_com.yaml --service /pronk/sim/episode_0"}
- executable: {name: sim_worker_1, cmd: "pronk-sim-node episode --config $(var configs)/default_com.yaml --service /pronk/sim/episode_1"}
- executable: {name: sim_stiff_worker_0, cmd: "pronk-sim-node episode --config $(var configs)/stiff_com.yaml --service /pronk/sim/stiff/episode_0"}
- executable: {name: sim_stiff_worker_1, cmd: "pronk-sim-node episode --config $(var configs)/stiff_com.yaml --service /pronk/sim/stiff/episode_1"}
- executable: {name: sim_realtime, cmd: "pronk-sim-node realtime --rtf $(var rtf) --rate-hz 500"}
- executable:
    name: learner
    cmd: "bash $(var root)/scripts/demo_learner.sh $(var out) $(var iterations) $(var root)"
    on_exit: shutdown
