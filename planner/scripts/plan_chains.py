#!/usr/bin/python3
"""The cheapest continuation chains for a theta sweep (sweep.search "chains", docs/planner.md,
"Issue 12, fifth pass").

Input: the trace of `bench_planner sweep --all-chains --trace FILE` (one line per solve:
path,theta_deg,ok,cot,speed,iterations; path "c3>4>5" = cold at angle index 3, then steps up
to 4 and 5). Every path searchSweep can take is in it, so a choice of cold seeds with a chain
up and a chain down from each can be evaluated exactly offline. This script solves the
covering problem as a mixed-integer program (scipy's HiGHS): every angle must be reached
within --tol of the lowest CoT (of the trace and of the reference sweep.csv files given), each
seed's chains run in one of --processes processes, and the largest process's Ipopt iterations
are minimised (then the total). Prints the plan and elastic.yaml's `sweep` lines.

usage: /usr/bin/python3 plan_chains.py TRACE [--tol 0.009] [--processes 2] [--first-deg 5]
           [--step-deg 1] [REFERENCE.csv ...]
"""
import argparse
import csv

import numpy as np
from scipy.optimize import Bounds, LinearConstraint, milp
from scipy.sparse import lil_matrix


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("trace")
    ap.add_argument("references", nargs="*")
    ap.add_argument("--tol", type=float, default=0.009)
    ap.add_argument("--processes", type=int, default=2)
    ap.add_argument("--first-deg", type=float, default=5.0)
    ap.add_argument("--step-deg", type=float, default=1.0)
    a = ap.parse_args()

    solves = {}
    for line in open(a.trace):
        key, _, ok, cot, _, it = line.strip().split(",")
        solves[key] = (ok == "1", float(cot), int(it))
    n = 1 + max(int(k.split(">")[-1].lstrip("c")) for k in solves)
    deg = [a.first_deg + i * a.step_deg for i in range(n)]
    low = [float("inf")] * n
    for key, (ok, cot, _) in solves.items():
        if ok:
            j = int(key.split(">")[-1].lstrip("c"))
            low[j] = min(low[j], cot)
    for ref in a.references:
        for r in csv.DictReader(open(ref)):
            if r["status"] != "converged":
                continue
            j = int(round((float(r["theta_deg"]) - a.first_deg) / a.step_deg))
            if 0 <= j < n:
                low[j] = min(low[j], float(r["cot"]))

    def good(key):
        ok, cot, _ = solves[key]
        return ok and cot <= low[int(key.split(">")[-1].lstrip("c"))] * (1 + a.tol)

    # One option per seed, direction and length: its iterations and the angles it reaches well.
    opts = []
    for s in range(n):
        for d in (+1, -1):
            key, cost, cov = "c%d" % s, 0, set()
            for u in range(1, n):
                j = s + d * u
                key += ">%d" % j
                if j < 0 or j >= n or key not in solves:
                    break
                cost += solves[key][2]
                if good(key):
                    cov.add(j)
                opts.append((s, d, u, cost, frozenset(cov)))
                if not solves[key][0]:
                    break
    cold = [solves["c%d" % s][2] for s in range(n)]
    P = a.processes
    nv = n * P + len(opts) * P + 1
    yi = lambda s, p: s * P + p
    xi = lambda o, p: n * P + o * P + p
    mi = nv - 1
    c = np.zeros(nv)
    c[mi] = 1.0
    for s in range(n):
        for p in range(P):
            c[yi(s, p)] = 1e-3 * cold[s]
    for o, (_, _, _, cost, _) in enumerate(opts):
        for p in range(P):
            c[xi(o, p)] = 1e-3 * cost
    A = lil_matrix((n + 2 * n * P + P + n, nv))
    lo, hi, r = [], [], 0
    for j in range(n):  # every angle reached within tol
        if good("c%d" % j):
            for p in range(P):
                A[r, yi(j, p)] = 1
        for o, (_, _, _, _, cov) in enumerate(opts):
            if j in cov:
                for p in range(P):
                    A[r, xi(o, p)] = 1
        lo.append(1), hi.append(np.inf)
        r += 1
    for s in range(n):  # one chain per seed and direction, only from a used seed
        for d in (+1, -1):
            for p in range(P):
                for o, (ss, dd, _, _, _) in enumerate(opts):
                    if ss == s and dd == d:
                        A[r, xi(o, p)] = 1
                A[r, yi(s, p)] = -1
                lo.append(-np.inf), hi.append(0)
                r += 1
    for p in range(P):  # process load <= M
        for s in range(n):
            A[r, yi(s, p)] = cold[s]
        for o, (_, _, _, cost, _) in enumerate(opts):
            A[r, xi(o, p)] = cost
        A[r, mi] = -1
        lo.append(-np.inf), hi.append(0)
        r += 1
    for s in range(n):  # a seed in one process
        for p in range(P):
            A[r, yi(s, p)] = 1
        lo.append(-np.inf), hi.append(1)
        r += 1
    integ = np.ones(nv)
    integ[mi] = 0
    res = milp(c, constraints=LinearConstraint(A[:r].tocsr(), lo, hi), integrality=integ,
               bounds=Bounds(0, np.r_[np.ones(nv - 1), np.inf]))
    if res.x is None:
        print("no cover:", res.message)
        return 1
    x = res.x
    seeds, up, down, group = [], [], [], []
    total = 0
    for p in range(P):
        load = 0
        for s in range(n):
            if x[yi(s, p)] < 0.5:
                continue
            load += cold[s]
            u_end, d_end = s, s
            for o, (ss, d, u, cost, _) in enumerate(opts):
                if ss == s and x[xi(o, p)] > 0.5:
                    load += cost
                    if d > 0:
                        u_end = s + u
                    else:
                        d_end = s - u
            seeds.append(deg[s]), up.append(deg[u_end]), down.append(deg[d_end]), group.append(p)
            print(f"process {p}: seed {deg[s]:g} deg, up to {deg[u_end]:g}, down to {deg[d_end]:g}")
        print(f"process {p}: {load} iterations")
        total += load
    print(f"total {total} iterations (tolerance {100 * a.tol:g} % of the lowest CoT)")
    f = lambda v: "[" + ", ".join(f"{e:g}" for e in v) + "]"
    print("sweep:\n  search: chains")
    print(f"  seeds_deg:   {f(seeds)}\n  up_to_deg:   {f(up)}\n  down_to_deg: {f(down)}")
    print(f"  seed_group:  {f(group)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
