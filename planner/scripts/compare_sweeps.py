#!/usr/bin/python3
"""Compare theta sweeps (sweep.csv of `pronk-plan --sweep`) of several strategies or configs
point by point: the CoT of each, the lowest any of them found, and the checked strategy's
excess over that lowest CoT. Exit 1 if the checked strategy misses a point, is more than
--max-excess above the lowest CoT at any angle, or its speed-vs-theta fit has R^2 below
--min-r2.

usage: /usr/bin/python3 compare_sweeps.py --check LABEL [--max-excess 0.01] [--min-r2 0.95]
           LABEL=sweep.csv [LABEL=sweep.csv ...]
"""
import argparse
import csv
import sys


def read(path):
    rows = {}
    with open(path) as f:
        for r in csv.DictReader(f):
            rows[float(r["theta_deg"])] = r
    return rows


def r2(xs, ys):
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    sxy = sum((x - mx) * (y - my) for x, y in zip(xs, ys))
    sxx = sum((x - mx) ** 2 for x in xs)
    syy = sum((y - my) ** 2 for y in ys)
    return sxy * sxy / (sxx * syy), sxy / sxx, my - sxy / sxx * mx


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--check", required=True)
    ap.add_argument("--max-excess", type=float, default=0.01)
    ap.add_argument("--min-r2", type=float, default=0.95)
    ap.add_argument("sweeps", nargs="+")
    a = ap.parse_args()
    data = {}
    for s in a.sweeps:
        label, _, path = s.partition("=")
        data[label] = read(path)
    if a.check not in data:
        print(f"--check {a.check}: no such label", file=sys.stderr)
        return 2
    labels = list(data)
    thetas = sorted(set().union(*[set(d) for d in data.values()]))
    print("| theta (deg) | " + " | ".join(f"CoT {l}" for l in labels) + " | lowest | "
          f"{a.check} excess |")
    print("|---" * (len(labels) + 3) + "|")
    ok = True
    worst = 0.0
    xs, ys = [], []
    for th in thetas:
        cots = {}
        for l in labels:
            r = data[l].get(th)
            if r and r["status"] == "converged":
                cots[l] = float(r["cot"])
        low = min(cots.values()) if cots else float("nan")
        c = cots.get(a.check)
        if c is None:
            ok = False
            ex = "missing"
        else:
            e = c / low - 1.0
            worst = max(worst, e)
            ok = ok and e <= a.max_excess
            ex = f"{100 * e:.2f} %" + (" **FAIL**" if e > a.max_excess else "")
            xs.append(th)
            ys.append(float(data[a.check][th]["avg_speed_mps"]))
        cells = [f"{cots[l]:.5f}" if l in cots else "-" for l in labels]
        print(f"| {th:g} | " + " | ".join(cells) + f" | {low:.5f} | {ex} |")
    rr, slope, icpt = r2(xs, ys) if len(xs) > 2 else (float("nan"),) * 3
    ok = ok and rr >= a.min_r2
    print(f"\n{a.check}: {len(xs)}/{len(thetas)} converged, worst excess over the lowest CoT "
          f"{100 * worst:.2f} % (limit {100 * a.max_excess:g} %), fit avg_speed_mps = "
          f"{slope:.4f} theta_deg {icpt:+.4f}, R^2 {rr:.4f} (limit {a.min_r2}): "
          + ("PASS" if ok else "FAIL"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
