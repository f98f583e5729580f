#!/usr/bin/python3
"""Dashboard test: a live publisher of joint states, base state, stride results,
learning status and a latched plan; the dashboard subscribes through pronk_py and
renders PNG frames headless. Checks the frames are real images with content and
that every topic arrived."""
import argparse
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
    p.add_argument("--publisher-args", default="12", help="arguments of the publisher (shell words)")
    p.add_argument("--expect", nargs="+", default=["/pronk/joint_states", "/pronk/base_state",
                                                   "/pronk/stride_result", "/pronk/learning_status",
                                                   "/pronk/reference"], help="topics that must arrive")
    a = p.parse_args()
    shutil.rmtree(a.out, ignore_errors=True)

    pub = subprocess.Popen([a.publisher] + shlex.split(a.publisher_args))
    try:
        dash = subprocess.run([a.dashboard, "--source", "pronk_py", "--png", a.out, "--frames", "3",
                               "--period", "0.7", "--wait", "5"],
                              capture_output=True, text=True, timeout=60)
    finally:
        pub.kill()
        pub.wait()
    print(dash.stdout)
    print(dash.stderr, file=sys.stderr)
    assert dash.returncode == 0, f"dashboard exited with {dash.returncode}"

    counts = dict(re.findall(r"(/[\w/]+)=(\d+)", dash.stdout.strip().splitlines()[-1]))
    for topic in a.expect:
        assert int(counts.get(topic, 0)) > 0, f"no messages on {topic}: {counts}"
    assert int(counts["/pronk/joint_states"]) > 100, counts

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
