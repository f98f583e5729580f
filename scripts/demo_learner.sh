#!/usr/bin/env bash
# Learner process of the demo launch: episodic fILC through the sim episode
# workers over DDS, the elastic then the stiff case. Exits 0 when both ran, so
# `pronk launch` then stops the planner, sim workers and recorder.
set -uo pipefail
OUT=$1; ITER=$2; ROOT=$3
rc=0
for c in elastic stiff; do
  # The default configs of pronk-learn for each plan (docs/learner.md "Results"): elastic
  # learner/config/episodic.yaml (CoM outputs, Gaussians replace the plan torques, H re-identified
  # every 10 iterations), stiff episodic_stiff.yaml (spring-less plant, on top of the plan torques).
  # Each case has its own pair of workers running the matching plant (scripts/demo.sh).
  cfg=$ROOT/learner/config/episodic.yaml
  workers=/pronk/sim/episode_0,/pronk/sim/episode_1
  if [ "$c" = stiff ]; then
    cfg=$ROOT/learner/config/episodic_stiff.yaml
    workers=/pronk/sim/stiff/episode_0,/pronk/sim/stiff/episode_1
  fi
  echo "episodic fILC over DDS, $c case, $ITER iterations ($(basename "$cfg"))"
  pronk-learner --plan "$OUT/plans/${c}_plan.json" --iterations "$ITER" \
    --workers "$workers" --config "$cfg" --out "$OUT/learn_dds_$c" || rc=1
done
exit $rc
