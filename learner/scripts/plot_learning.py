#!/usr/bin/python3
"""Plots of a pronk-learn output directory (thesis Fig. 7-10 style).

Run with Debian's interpreter: /usr/bin/python3 plot_learning.py --mode episodic|continuous DIR
episodic:   learning_curve.png (Fig. 7: CoM x-z at selected iterations + MAE curve),
            tracking.png (Fig. 8: all states, reference crosses, input, weights),
            openloop.png (App. B Fig. 13/14: plan torques without learning)
continuous: continuous.png (Fig. 9: CoM path, MAE per stride, learned input),
            com_path.png (Fig. 10: CoM over the terrain)
"""
import argparse
import glob
import json
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

STATES = ["x_m", "z_m", "pitch_rad", "xd_mps", "zd_mps", "pitch_rate_radps"]
LABELS = ["x [m]", "z [m]", "pitch [rad]", "xd [m/s]", "zd [m/s]", "pitch rate [rad/s]"]
TORQUES = ["tau_hind_thigh_Nm", "tau_hind_calf_Nm", "tau_front_thigh_Nm", "tau_front_calf_Nm"]


def load(path):
    if not os.path.exists(path):
        return None
    data = np.genfromtxt(path, delimiter=",", names=True, dtype=None, encoding="utf-8")
    return np.atleast_1d(data)


def reference_panel(ax, ref, key):
    ax.plot(ref["t_s"], ref[key], "k--", lw=0.8, label="reference")
    inst = ref["instance"] == 1
    ax.plot(ref["t_s"][inst], ref[key][inst], "kx", ms=9, mew=2)


def episodic(d):
    lc = load(os.path.join(d, "learning.csv"))
    ref = load(os.path.join(d, "reference.csv"))
    trk = load(os.path.join(d, "tracking.csv"))
    inp = load(os.path.join(d, "input.csv"))
    summary = json.load(open(os.path.join(d, "summary.json")))
    # Fig. 7
    fig, (a0, a1) = plt.subplots(2, 1, figsize=(7, 7))
    its = []
    for f in glob.glob(os.path.join(d, "tracking_iter*.csv")):
        its.append((int(re.search(r"iter(\d+)", f).group(1)), f))
    for j, f in sorted(its):
        t = load(f)
        a0.plot(t["x_m"], t["z_m"], lw=1, label=f"iteration {j}")
    if trk is not None and len(trk) > 1:
        a0.plot(trk["x_m"], trk["z_m"], "r", lw=2, label=f"iteration {len(lc) - 1}")
    a0.plot(ref["x_m"], ref["z_m"], "k--", lw=0.8, label="reference")
    inst = ref["instance"] == 1
    a0.plot(ref["x_m"][inst], ref["z_m"][inst], "kx", ms=10, mew=2)
    a0.set_xlabel("x [m]")
    a0.set_ylabel("z [m]")
    a0.legend(fontsize=7)
    a1.semilogy(lc["iteration"], lc["mae"], "b")
    a1.set_xlabel("iteration")
    a1.set_ylabel("MAE")
    a1.set_title(f"final MAE = {summary['final_mae']:.3g}, open loop {summary['open_loop_mae']:.3g}")
    a1.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "learning_curve.png"), dpi=110)
    plt.close(fig)
    # Fig. 8 / open loop
    for name, path, title in [("tracking.png", "tracking.csv", f"fILC, CoT = {summary['final_cot']:.3f}"),
                              ("openloop.png", "openloop.csv",
                               f"open loop (plan torques), CoT = {summary['open_loop_cot']:.3f}")]:
        t = load(os.path.join(d, path))
        if t is None or len(t) < 2:
            continue
        fig, axes = plt.subplots(4, 2, figsize=(10, 10))
        for i, key in enumerate(STATES):
            ax = axes.flat[i]
            ax.plot(t["t_s"], t[key], "b", lw=1.2, label="sim")
            reference_panel(ax, ref, key)
            ax.set_ylabel(LABELS[i])
        ax = axes.flat[6]
        for k in TORQUES:
            ax.plot(t["t_s"], t[k], lw=1, label=k.replace("tau_", "").replace("_Nm", ""))
        ax.set_ylabel("motor torque [N m]")
        ax.legend(fontsize=6)
        ax = axes.flat[7]
        if name == "tracking.png":
            w = json.load(open(os.path.join(d, "weights.json")))["weights_Nms"]
            ax.bar(range(len(w)), w, color=["C0", "C1", "C2", "C3"] * (len(w) // 4 + 1))
            ax.set_xlabel("basis column i (colour = input i mod 4)")
            ax.set_ylabel("weight [N m s]")
        elif inp is not None:
            for k in TORQUES:
                ax.plot(inp["t_s"], inp[k], lw=1)
            ax.set_ylabel("feedforward [N m]")
        for ax in axes.flat[:7]:
            ax.set_xlabel("t [s]")
        fig.suptitle(title)
        fig.tight_layout()
        fig.savefig(os.path.join(d, name), dpi=100)
        plt.close(fig)


def continuous(d):
    st = load(os.path.join(d, "strides.csv"))
    com = load(os.path.join(d, "com_path.csv"))
    ref = load(os.path.join(d, "reference.csv"))
    inp = load(os.path.join(d, "input.csv"))
    summary = json.load(open(os.path.join(d, "summary.json")))
    peaks = [k for k in (st.dtype.names or ()) if k.startswith("ff_peak_")]
    limits = summary.get("actuator_limit_Nm")
    fig, axes = plt.subplots(4 if peaks else 3, 1, figsize=(9, 12 if peaks else 9))
    a0, a1, a2 = axes[0], axes[1], axes[2]
    if com is not None and len(com) > 1:
        a0.plot(com["x_m"], com["z_m"], "r", lw=0.8, label="CoM (trunk origin)")
        a0.plot(com["x_m"], com["terrain_z_m"], "g", lw=0.8, label="terrain")
        # Reference strides repeated along the path.
        L = ref["x_m"][-1] - ref["x_m"][0]
        n = int(max(1, np.ceil((com["x_m"].max() - com["x_m"].min()) / max(L, 1e-3))))
        for k in range(min(n, 200)):
            a0.plot(com["x_m"][0] + k * L + ref["x_m"] - ref["x_m"][0], ref["z_m"], "k--", lw=0.4,
                    label="reference" if k == 0 else None)
    a0.set_xlabel("x [m]")
    a0.set_ylabel("z [m]")
    a0.legend(fontsize=7)
    a0.set_title(f"{summary['terrain']}: {summary['strides']} strides, {summary['distance_m']:.2f} m, "
                 f"falls {summary['falls']}")
    a1.semilogy(st["iteration"], st["mae"], "b", label="MAE (Eq. 29, x rel. to stride start)")
    a1.semilogy(st["iteration"], st["weighted_mae"], "m", label="mean |W E|")
    mae = np.asarray(st["mae"], dtype=float)
    ok = np.isfinite(mae) & (mae > 0)
    if ok.sum() >= 20:
        it = np.asarray(st["iteration"])[ok]
        m = mae[ok]
        f10, l10 = m[:10].mean(), m[-10:].mean()
        a1.hlines(f10, it[0], it[9], colors="k", lw=2, label=f"first 10: {f10:.3f}")
        a1.hlines(l10, it[-10], it[-1], colors="g", lw=2,
                  label=f"last 10: {l10:.3f} ({l10 / f10:.2f} x first 10)")
        # Issue 21 goal: last 10 <= half the first 10.
        a1.axhline(0.5 * f10, color="r", ls=":", lw=1, label=f"goal: 0.5 x first 10 = {0.5 * f10:.3f}")
    a1.set_xlabel("stride")
    a1.legend(fontsize=7)
    a1.grid(True, which="both", alpha=0.3)
    if inp is not None:
        for k in TORQUES:
            a2.plot(inp["t_s"], inp[k], lw=1, label=k.replace("tau_", "").replace("_Nm", ""))
        a2.set_xlabel("t since stride start [s]")
        a2.set_ylabel("feedforward [N m]")
        if limits:
            for v in sorted(set(limits)):
                a2.axhline(v, color="r", ls=":", lw=0.8)
                a2.axhline(-v, color="r", ls=":", lw=0.8)
        a2.set_title("final learned feedforward (dotted: sagittal actuator limits)", fontsize=9)
        a2.legend(fontsize=7)
    if peaks:
        a3 = axes[3]
        for i, k in enumerate(peaks):
            line, = a3.plot(st["iteration"], st[k], lw=1,
                            label=k.replace("ff_peak_", "").replace("_Nm", ""))
            if limits:
                a3.axhline(limits[i], color=line.get_color(), ls=":", lw=1)
        a3.set_xlabel("stride")
        a3.set_ylabel("max |feedforward| [N m]")
        a3.set_title("feedforward peak per stride vs actuator limit (dotted)", fontsize=9)
        a3.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "continuous.png"), dpi=100)
    plt.close(fig)
    if com is not None and len(com) > 1:
        fig, ax = plt.subplots(figsize=(12, 3))
        sc = ax.scatter(com["x_m"], com["z_m"], c=com["t_s"], s=1, cmap="viridis")
        ax.plot(com["x_m"], com["terrain_z_m"], "k", lw=0.8)
        fig.colorbar(sc, label="t [s]")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("z [m]")
        ax.set_title(f"CoM path ({summary['terrain']})")
        fig.tight_layout()
        fig.savefig(os.path.join(d, "com_path.png"), dpi=100)
        plt.close(fig)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--mode", choices=["episodic", "continuous"], required=True)
    p.add_argument("dir")
    a = p.parse_args()
    if not os.path.isdir(a.dir):
        print(f"no such directory: {a.dir}", file=sys.stderr)
        return 2
    (episodic if a.mode == "episodic" else continuous)(a.dir)
    return 0


if __name__ == "__main__":
    sys.exit(main())
