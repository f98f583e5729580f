#!/usr/bin/python3
"""Plot sweep.csv (theta_deg, avg_speed_mps, cot, status, ...) from
`pronk-plan --sweep` with a least-squares line and its R^2 (thesis Fig. 4).

usage: /usr/bin/python3 plot_sweep.py sweep.csv sweep.png
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main(argv):
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    rows = list(csv.DictReader(open(argv[1])))
    ok = [r for r in rows if r["status"] == "converged"]
    bad = [r for r in rows if r["status"] != "converged"]
    th = np.array([float(r["theta_deg"]) for r in ok])
    v = np.array([float(r["avg_speed_mps"]) for r in ok])
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(th, v, "o", label="converged plans")
    if bad:
        ax.plot([float(r["theta_deg"]) for r in bad], [0.0] * len(bad), "rx",
                label="not converged")
    if len(th) >= 2:
        slope, icpt = np.polyfit(th, v, 1)
        pred = slope * th + icpt
        ss_res = float(np.sum((v - pred) ** 2))
        ss_tot = float(np.sum((v - v.mean()) ** 2))
        r2 = 1.0 - ss_res / ss_tot if ss_tot > 0 else float("nan")
        xs = np.linspace(th.min(), th.max(), 50)
        ax.plot(xs, slope * xs + icpt, "-",
                label=f"fit {slope:.4f} theta + {icpt:.3f}, R$^2$ = {r2:.4f}")
    ax.set_xlabel("virtual touchdown leg angle theta_virt (deg)")
    ax.set_ylabel("average forward speed (m/s)")
    ax.set_title("pronk-plan sweep (cf. thesis Fig. 4)")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    fig.savefig(argv[2], dpi=120)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
