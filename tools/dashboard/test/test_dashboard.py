#!/usr/bin/python3
"""Dashboard test: a live publisher (the synthetic test publisher of joint states, base
state, stride results, learning status and a latched plan, or the real sim,
`pronk-sim-node realtime --rtf 0`); the dashboard subscribes through pronk_py and
renders PNG frames headless. Checks the frames are real images with content, that every
expected topic arrived (the dashboard's --stats JSON) and, with --expect-z, that the
base states carry a finite CoM height in the given range."""
import argparse
import json
import os
import re
import shlex
import shutil
import subprocess
import sys

import matplotlib.image
import numpy as np


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--publisher", required=True)
    p.add_argument("--dashboard", required=True)
    p.add_argument("--out", required=True)
    # The synthetic publisher runs far longer than the dashboard can take on a loaded machine;
    # the test ends it (SIGTERM) once the dashboard is done.
    p.add_argument("--publisher-args", default="600", help="arguments of the publisher (shell words)")
    p.add_argument("--expect", nargs="+", default=["/pronk/joint_states", "/pronk/base_state",
                                                   "/pronk/stride_result", "/pronk/learning_status",
                                                   "/pronk/reference"], help="topics that must arrive")
    p.add_argument("--min-joint-states", type=int, default=100)
    p.add_argument("--expect-z", nargs=2, type=float, metavar=("LO", "HI"),
                   help="every received base state has a finite CoM z in [LO, HI] m")
    p.add_argument("--wait", default="5", help="dashboard --wait (s) for the first data")
    a = p.parse_args()
    shutil.rmtree(a.out, ignore_errors=True)
    os.makedirs(a.out)
    stats_path = os.path.join(a.out, "stats.json")

    pub = subprocess.Popen([a.publisher] + shlex.split(a.publisher_args))
    try:
        dash = subprocess.run([a.dashboard, "--source", "pronk_py", "--png", a.out, "--frames", "3",
                               "--period", "0.7", "--wait", a.wait, "--stats", stats_path],
                              capture_output=True, text=True, timeout=150)
    finally:
        early_exit = pub.poll()  # the publisher must still be running when the dashboard ends
        pub.terminate()  # SIGTERM: the runtime nodes shut down cleanly
        try:
            pub.wait(timeout=10)
        except subprocess.TimeoutExpired:
            pub.kill()
            pub.wait()
    print(dash.stdout)
    print(dash.stderr, file=sys.stderr)
    assert dash.returncode == 0, f"dashboard exited with {dash.returncode}"
    assert early_exit is None, f"publisher {a.publisher} exited early with code {early_exit}"

    counts = dict(re.findall(r"(/[\w/]+)=(\d+)", dash.stdout.strip().splitlines()[-1]))
    with open(stats_path) as f:
        stats = json.load(f)
    assert stats["source"] == "pronk_py", stats
    assert stats["counts"] == {k: int(v) for k, v in counts.items()}, (stats["counts"], counts)
    for topic in a.expect:
        assert int(counts.get(topic, 0)) > 0, f"no messages on {topic}: {counts}"
    assert int(counts["/pronk/joint_states"]) > a.min_joint_states, counts
    zs = stats["base_state_z_m"]
    print(f"base state z [m]: {zs}, dropped by pronk_py: {stats['dropped']}")
    if a.expect_z:
        lo, hi = a.expect_z
        assert zs["n"] > 0 and zs["finite"] == zs["n"], f"non-finite CoM heights: {zs}"
        assert lo <= zs["min"] and zs["max"] <= hi, f"CoM height outside [{lo}, {hi}] m: {zs}"

    frames = sorted(f for f in os.listdir(a.out) if f.endswith(".png"))
    assert len(frames) == 3, frames
    last = os.path.join(a.out, frames[-1])
    size = os.path.getsize(last)
    assert size > 20000, f"{last} is only {size} bytes"
    img = matplotlib.image.imread(last)
    assert img.shape[0] >= 400 and img.shape[1] >= 800, img.shape
    rgb = img[..., :3].reshape(-1, 3)
    colours = np.unique((rgb * 255).astype(np.uint8), axis=0)
    assert rgb.std() > 0.05 and len(colours) > 50, (rgb.std(), len(colours))
    # The plotted data must differ between the first and the last frame (live updates).
    first = matplotlib.image.imread(os.path.join(a.out, frames[0]))
    assert np.abs(first[..., :3] - img[..., :3]).mean() > 1e-3, "frames do not change"
    print(f"ok: {len(frames)} frames, last {size} bytes, {len(colours)} colours, messages {counts}")


if __name__ == "__main__":
    main()
