#!/usr/bin/python3
"""Plot a pronk-sim run: x-z path and the six sagittal states (plus the plan
reference if given).  Usage: plot_sim.py OUT_DIR [plan.json] -> OUT_DIR/sim.png"""
import csv
import json
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    out = sys.argv[1]
    plan = None
    if len(sys.argv) > 2:
        with open(sys.argv[2]) as f:
            plan = json.load(f)
    with open(os.path.join(out, "trajectory.csv")) as f:
        rows = list(csv.DictReader(f))
    t = [float(r["t_s"]) for r in rows]
    keys = ["x_m", "z_m", "pitch_rad", "xd_mps", "zd_mps", "pitch_rate_radps"]
    data = {k: [float(r[k]) for r in rows] for k in keys}
    fig = plt.figure(figsize=(11, 11))
    grid = fig.add_gridspec(4, 2)
    ax = fig.add_subplot(grid[0, :])
    axes = [[None, None]] + [[fig.add_subplot(grid[r, c]) for c in range(2)] for r in range(1, 4)]
    ax.plot(data["x_m"], data["z_m"], label="sim (trunk origin)")
    outputs = os.path.join(out, "outputs.csv")
    if plan is not None:
        px = [s[0] for s in plan["x"]]
        pz = [s[1] for s in plan["x"]]
        ax.plot(px, pz, "--", label="plan")
        if os.path.exists(outputs):
            with open(outputs) as f:
                orows = list(csv.DictReader(f))
            ax.plot([float(r["plan_x_m"]) for r in orows], [float(r["plan_z_m"]) for r in orows], "kx",
                    label="plan instances")
            ax.plot([float(r["x_m"]) for r in orows], [float(r["z_m"]) for r in orows], "ro",
                    mfc="none", label="sim at instances")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("z [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(loc="best")
    ax.grid(True)
    for i, k in enumerate(keys):
        a = axes[1 + i // 2][i % 2]
        a.plot(t, data[k], label="sim")
        if plan is not None:
            a.plot([tt - plan["t"][0] for tt in plan["t"]], [s[i] for s in plan["x"]], "--", label="plan")
        a.set_xlabel("t [s]")
        a.set_ylabel(k)
        a.grid(True)
    axes[1][0].legend(loc="best")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "sim.png"), dpi=90)


if __name__ == "__main__":
    main()
