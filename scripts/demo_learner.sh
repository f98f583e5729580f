#!/usr/bin/env bash
# Learner process of the demo launch: episodic fILC through the sim episode
# workers over DDS, the elastic then the stiff case. Exits 0 when both ran, so
# `pronk launch` then stops the planner, sim workers and recorder.
set -uo pipefail
OUT=$1; ITER=$2; ROOT=$3
rc=0
for c in elastic stiff; do
  # Elastic: the Gaussians replace the plan torques (converges monotonically here). Stiff: no
  # springs carry the robot, so the learned torques go on top of the plan torques.
  cfg=$ROOT/learner/config/episodic_replace.yaml
  [ "$c" = stiff ] && cfg=$ROOT/learner/config/episodic.yaml
  echo "episodic fILC over DDS, $c case, $ITER iterations ($(basename "$cfg"))"
  pronk-learner --plan "$OUT/plans/${c}_plan.json" --iterations "$ITER" \
    --workers /pronk/sim/episode_0,/pronk/sim/episode_1 \
    --config "$cfg" --out "$OUT/learn_dds_$c" || rc=1
done
exit $rc
