#!/usr/bin/python3
"""Writes out/demo/report.md from the files the demo produced.

usage: demo_report.py OUT_DIR [WALL_S] [--summary]

The centre is a Table III-style comparison: every quantity of the thesis' Table III (and the
timings and continuous-learning results quoted in its text) beside the number measured in this
run, with a stated check per row ("reproduced" only when the check holds). Missing results are
reported as "not run", never filled in. --summary also prints that table to stdout.
"""
import csv
import json
import math
import os
import sys

args = [a for a in sys.argv[1:] if not a.startswith("--")]
if not args:
    sys.exit("usage: demo_report.py OUT_DIR [WALL_S] [--summary]")
out = args[0]
wall = float(args[1]) if len(args) > 1 else float("nan")
summary = "--summary" in sys.argv


def load(path):
    try:
        with open(os.path.join(out, path)) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def num(v):
    """float or None (for missing / non-numeric values)."""
    try:
        v = float(v)
    except (TypeError, ValueError):
        return None
    return None if math.isnan(v) else v


def fmt(v, spec=".3g"):
    v = num(v)
    return "n/a" if v is None else format(v, spec)


def csv_rows(path):
    try:
        with open(os.path.join(out, path)) as f:
            return list(csv.DictReader(f))
    except OSError:
        return []


plans = {c: load(f"plans/{c}_plan.json") for c in ("elastic", "stiff")}
learn = {c: load(f"learn_{c}/summary.json") for c in ("elastic", "stiff")}
dds = {c: load(f"learn_dds_{c}/summary.json") for c in ("elastic", "stiff")}
cont = {t: load(f"continuous_{t}/summary.json") for t in ("flat", "rough")}
cont_dds = load("continuous_dds/summary.json")


# ------------------------------------------------------------------ Table III rows
# (quantity, thesis text, pronk text, check text, verdict True/False/None)
rows = []


def row(quantity, thesis, measured, check, ok):
    rows.append((quantity, thesis, measured, check, ok))


def plan_cot(c):
    p = plans[c]
    return num(p["cot"]) if p else None


def plan_wall(c):
    p = plans[c]
    return num(p["solver"]["wall_s"]) if p else None


def factor2(measured, thesis):
    """The numeric check of every Table III cell: within a factor 2 of the thesis."""
    return None if measured is None else 0.5 <= measured / thesis <= 2.0


F2 = "within a factor 2"
for c, thesis_cot, thesis_wall in (("stiff", 0.596, 9.0), ("elastic", 0.563, 7.0)):
    p = plans[c]
    status = p["solver"]["status"] if p else "not run"
    ok = factor2(plan_cot(c), thesis_cot)
    row(f"planner CoT, {c}", f"{thesis_cot}", f"{fmt(plan_cot(c))} ({status})", F2,
        None if ok is None else ok and status == "converged")
    row(f"planner solve time, {c}", f"~{thesis_wall:.0f} s", f"{fmt(plan_wall(c))} s",
        "not slower than the thesis", None if plan_wall(c) is None else plan_wall(c) <= thesis_wall)
if plan_cot("stiff") is not None and plan_cot("elastic") is not None:
    row("planner: elastic CoT < stiff CoT", "yes (0.563 < 0.596)",
        "yes" if plan_cot("elastic") < plan_cot("stiff") else "no", "same ordering",
        plan_cot("elastic") < plan_cot("stiff"))

open_loop = {}
for c, thesis_cot, thesis_mae in (("stiff", 2.83, 0.456), ("elastic", 3.83, 0.350)):
    s = learn[c] or {}
    cot, mae = num(s.get("open_loop_cot")), num(s.get("open_loop_mae"))
    open_loop[c] = (cot, mae)
    row(f"{c} without learning: CoT", f"{thesis_cot}", fmt(cot), F2, factor2(cot, thesis_cot))
    row(f"{c} without learning: MAE", f"{thesis_mae}", fmt(mae), F2, factor2(mae, thesis_mae))
    if cot is not None and plan_cot(c) is not None:
        row(f"{c} without learning: CoT above the planned CoT", f"yes ({thesis_cot} > "
            f"{0.596 if c == 'stiff' else 0.563})", f"{'yes' if cot > plan_cot(c) else 'no'} "
            f"({fmt(cot)} vs {fmt(plan_cot(c))})", "same", cot > plan_cot(c))

le = learn["elastic"] or {}
ol_mae, ol_cot = num(le.get("open_loop_mae")), num(le.get("open_loop_cot"))
f_mae, f_cot = num(le.get("final_mae")), num(le.get("final_cot"))
its, status = le.get("iterations_run"), le.get("status", "not run")
if not le:
    run_note = "not run"
else:
    run_note = f"{its} it., {status}" + ("" if status in ("converged", "completed")
                                         else ", best weights")
row("elastic with fILC: MAE", "0.00983 (150 it., converged)", f"{fmt(f_mae)} ({run_note})", F2,
    factor2(f_mae, 0.00983))
row("elastic with fILC: CoT", "0.765", f"{fmt(f_cot)} ({run_note})", F2, factor2(f_cot, 0.765))
if ol_mae and f_mae:
    row("fILC MAE reduction (elastic)", f"{0.350 / 0.00983:.0f}x", f"{ol_mae / f_mae:.1f}x",
        ">= 10x", ol_mae / f_mae >= 10)
if ol_cot and f_cot:
    row("fILC lowers the CoT (elastic)", f"yes, {3.83 / 0.765:.1f}x", f"{ol_cot / f_cot:.2f}x",
        "> 1", ol_cot / f_cot > 1)
lw = num(le.get("total_wall_s"))
row("learning wall time (elastic, incl. H)", "~4 s (150 it.)",
    f"{fmt(lw)} s ({its} it.)" if le else "not run",
    "<= 2x the thesis for 150 iterations",
    None if lw is None or not its else lw / max(int(its), 1) * 150 <= 8.0)
de = dds["elastic"] or {}
d_mae = num(de.get("last_iteration_mae"))
row("elastic with fILC over DDS (Gaussians replace the plan torques): MAE",
    "0.00983 (150 it.)",
    f"{fmt(d_mae)} ({de.get('iterations_run')} it., {de.get('status')})" if de else "not run", F2,
    factor2(d_mae, 0.00983))
ls = learn["stiff"] or {}
row("stiff with fILC: MAE / CoT", "not reported",
    f"{fmt(ls.get('final_mae'))} / {fmt(ls.get('final_cot'))} ({ls.get('iterations_run')} it., "
    f"{ls.get('status')})" if ls else "not run", "-", None)

for t, thesis in (("flat", "110 it., 8 m, no fall, ~25 s"),
                  ("rough", "traverses, weights from flat, ~5 s")):
    s = cont[t]
    if not s:
        row(f"continuous fILC, {t}", thesis, "not run", "no fall, >= 4 m forward", None)
        continue
    dist, falls = num(s.get("distance_m")), s.get("falls")
    row(f"continuous fILC, {t}", thesis,
        f"{s.get('strides')} strides, {fmt(dist)} m, {falls} fall(s), {fmt(s.get('sim_time_s'))} s "
        f"simulated ({s.get('status')})",
        "no fall, >= 4 m forward" if t == "flat" else "no fall, moves forward",
        falls == 0 and dist is not None and dist >= (4.0 if t == "flat" else 0.5))


if cont_dds:
    dist, falls = num(cont_dds.get("distance_m")), cont_dds.get("falls")
    row("continuous fILC over DDS (sim real time), flat", "110 it., 8 m, no fall, ~25 s",
        f"{cont_dds.get('strides')} strides, {fmt(dist)} m, {falls} fall(s), "
        f"{fmt(cont_dds.get('wall_s'))} s wall ({cont_dds.get('status')})",
        "no fall, >= 4 m forward", falls == 0 and dist is not None and dist >= 4.0)


def verdict(ok):
    return {True: "reproduced", False: "**not reproduced**", None: "-"}[ok]


table = ["| quantity | thesis | pronk (this run) | check | result |", "|---|---|---|---|---|"]
table += [f"| {q} | {t} | {m} | {c} | {verdict(ok)} |" for q, t, m, c, ok in rows]
n_ok = sum(1 for r in rows if r[4] is True)
n_bad = sum(1 for r in rows if r[4] is False)

# ------------------------------------------------------------------ report
lines = ["# pronk demo report", ""]
lines.append(f"Generated by `make demo` (scripts/demo.sh); total wall time {fmt(wall, '.0f')} s on "
             f"this {os.cpu_count()}-core machine. Every number in the pronk column was measured in "
             "this run (read from the files next to this report); the thesis column is Table III "
             "of van Loben Sels (2023) and the timings / continuous results quoted in its text.")
lines += ["", "## Table III: measured beside the thesis", "",
          f"{n_ok} checks reproduced, {n_bad} not reproduced, "
          f"{len(rows) - n_ok - n_bad} without a check. The check column states what "
          "\"reproduced\" means for each row; pronk's models differ from the thesis' (see the "
          "notes below), so absolute numbers are not expected to match.", ""] + table

# planner details
lines += ["", "## Planner (Ipopt, N = 150, theta_virt = 13 deg)", "",
          "| case | CoT | status | iterations | wall [s] | h [ms] | avg speed [m/s] |",
          "|---|---|---|---|---|---|---|"]
for c, p in plans.items():
    if p is None:
        lines.append(f"| {c} | failed / not run | | | | | |")
        continue
    s = p["solver"]
    lines.append(f"| {c} | {fmt(p['cot'])} | {s['status']} | {s['iterations']} | "
                 f"{fmt(s['wall_s'])} | {fmt(p['h'] * 1e3)} | {fmt(p['avg_speed_mps'])} |")
sweep = csv_rows("sweep/sweep.csv")
if sweep:
    ok = [r for r in sweep if r.get("status") == "converged"]
    xs = [float(r["theta_deg"]) for r in ok]
    ys = [float(r["avg_speed_mps"]) for r in ok]
    r2 = float("nan")
    if len(xs) > 2:
        mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
        sxx = sum((x - mx) ** 2 for x in xs)
        sxy = sum((x - mx) * (y - my) for x, y in zip(xs, ys))
        b = sxy / sxx
        ss_res = sum((y - (my + b * (x - mx))) ** 2 for x, y in zip(xs, ys))
        ss_tot = sum((y - my) ** 2 for y in ys)
        r2 = 1 - ss_res / ss_tot if ss_tot > 0 else float("nan")
    lines += ["", f"Sweep theta_virt 5..30 deg (Fig. 4): {len(ok)}/{len(sweep)} points converged, "
              f"linear fit of average speed over theta_virt R^2 = {fmt(r2, '.3f')} (thesis: "
              "linear). Plot: `sweep/sweep.png`."]
else:
    lines += ["", "Sweep theta_virt (Fig. 4): not run."]

# learner over DDS
lines += ["", "## Learner over DDS (pronk-learner + 2 pronk-sim-node episode workers per case, inside "
          "`pronk launch`; elastic: Gaussians replace the plan torques, stiff: on top of them; "
          "CoM outputs, H re-identified every 10 / 3 iterations)", "",
          "| case | iteration-0 MAE | last MAE | best MAE | last CoT | iterations | status | wall [s] |",
          "|---|---|---|---|---|---|---|---|"]
for c, s in dds.items():
    if not s:
        started = os.path.isdir(os.path.join(out, f"learn_dds_{c}"))
        state = "failed (no summary.json; see logs/launch.log)" if started else "not run"
        lines.append(f"| {c} | n/a | | | | | {state} | |")
        continue
    last = (csv_rows(f"learn_dds_{c}/learning.csv") or [{}])[-1]
    lines.append(f"| {c} | {fmt(s.get('iteration0_mae'))} | {fmt(s.get('last_iteration_mae'))} | "
                 f"{fmt(s.get('best_mae'))} | {fmt(last.get('cot'))} | {s.get('iterations_run')} | "
                 f"{s.get('status')} | {fmt(s.get('total_wall_s'))} |")

# in-process learner details
lines += ["", "## Learner in-process (`pronk learn` with the default config for each plan: "
          "learner/config/episodic.yaml for elastic, episodic_stiff.yaml for stiff; "
          "docs/learner.md)", ""]
for c, s in learn.items():
    if not s:
        lines.append(f"- {c}: not run.")
        continue
    stop = s.get("status")
    note = ""
    if stop not in ("converged", "completed"):
        note = (f" The run stopped early (`{stop}`): the reported final MAE/CoT are those of the "
                "best weights found before it stopped, not of a converged controller.")
    lines.append(f"- {c}: status `{stop}` after {s.get('iterations_run')} of the requested "
                 f"iterations; open loop MAE {fmt(s.get('open_loop_mae'))}, CoT "
                 f"{fmt(s.get('open_loop_cot'))}; final MAE {fmt(s.get('final_mae'))} (best "
                 f"{fmt(s.get('best_mae'))}), CoT {fmt(s.get('final_cot'))} (planned "
                 f"{fmt(s.get('planned_cot'))}); rho(I - LH) = {fmt(s.get('spectral_radius'), '.9f')}, "
                 f"cond(H) = {fmt(s.get('h_condition'))}, H identification "
                 f"{fmt(s.get('h_identification_wall_s'))} s, whole run "
                 f"{fmt(s.get('total_wall_s'))} s.{note}")

# continuous
lines += ["", "## Continuous learning (no reset between strides)", "",
          "| terrain | strides | distance [m] | falls | final MAE | simulated [s] | wall [s] | status |",
          "|---|---|---|---|---|---|---|---|"]
for t, s in cont.items():
    if s:
        name = t + (f" (seed {s.get('seed')}, {s.get('amplitude_m')} m)" if t == "rough" else "")
        lines.append(f"| {name} | {s.get('strides')} | {fmt(s.get('distance_m'))} | {s.get('falls')} | "
                     f"{fmt(s.get('final_mae'))} | {fmt(s.get('sim_time_s'))} | {fmt(s.get('wall_s'))} | "
                     f"{s.get('status')} |")
    else:
        lines.append(f"| {t} | | | | | | | not run |")
if cont_dds:
    lines.append(f"| flat, over DDS (pronk-sim-node realtime + pronk-learner --continuous) | "
                 f"{cont_dds.get('strides')} | {fmt(cont_dds.get('distance_m'))} | "
                 f"{cont_dds.get('falls')} | {fmt(cont_dds.get('final_mae'))} | "
                 f"{fmt(cont_dds.get('plant_time_s'))} | {fmt(cont_dds.get('wall_s'))} | "
                 f"{cont_dds.get('status')} |")
lines.append("")
lines.append("Thesis (Fig. 9, 10): after 110 iterations a stable forward pronking gait, 8 m in "
             "about 25 s on flat ground without a fall; the flat weights carry the robot over "
             "rough terrain.")

# figures
lines += ["", "## Figures", ""]
figs = [("Fig. 4 sweep", "sweep/sweep.png"),
        ("Fig. 7 learning curve (elastic)", "learn_elastic/learning_curve.png"),
        ("Fig. 8 tracking (elastic)", "learn_elastic/tracking.png"),
        ("Learning curve (stiff)", "learn_stiff/learning_curve.png"),
        ("Fig. 9 continuous, flat", "continuous_flat/continuous.png"),
        ("Fig. 10 CoM path, flat", "continuous_flat/com_path.png"),
        ("Fig. 10 CoM path, rough", "continuous_rough/com_path.png"),
        ("Dashboard, last frame (the recording replayed)", "dashboard/frame_0003.png")]
present = [(t, p) for t, p in figs if os.path.exists(os.path.join(out, p))]
lines += [f"- {t}: ![{t}]({p})" for t, p in present]
missing = [t for t, p in figs if (t, p) not in present]
if missing:
    lines.append(f"- not produced in this run: {', '.join(missing)}")

# recording
lines += ["", "## Recording", ""]
info_path = os.path.join(out, "logs", "bag_info.txt")
info = open(info_path).read().splitlines() if os.path.exists(info_path) else []
msgs = next((l.split(":", 1)[1].strip() for l in info if l.startswith("Messages:")), None)
dur = next((l.split(":", 1)[1].strip() for l in info if l.startswith("Duration:")), None)
if msgs:
    lines.append(f"The DDS traffic of the launch step is in `recording/` (rosbag2, sqlite3 schema 3, "
                 f"metadata v5: the layout `ros2 bag` Humble and Jazzy read; not opened with a real ROS 2 "
                 f"install here): {msgs} messages over "
                 f"{dur}; `logs/bag_info.txt` lists the topics. Replay it with "
                 "`pronk replay out/demo/recording` and watch it with `pronk dashboard`.")
else:
    lines.append("No recording (the recorder did not run or `pronk bag info` failed).")

lines += ["", "## Notes", "",
          "- Rows marked **not reproduced** are real differences of this implementation from the "
          "thesis on this run, not rounding: the reasons (planner model and cost scaling, the "
          "Simbody plant versus the thesis' PyBullet model, learning-rule settings) are discussed "
          "in docs/planner.md, docs/sim.md and docs/learner.md.",
          "- The logs of every step (one line per iteration) are in `logs/`."]

with open(os.path.join(out, "report.md"), "w") as f:
    f.write("\n".join(lines) + "\n")
if summary:
    print(f"Table III, measured beside the thesis ({n_ok} reproduced, {n_bad} not reproduced):")
    width = max(len(r[0]) for r in rows) if rows else 10
    for q, t, m, c, ok in rows:
        mark = {True: "ok ", False: "NO ", None: " - "}[ok]
        print(f"  {mark} {q:<{width}}  thesis {t:<30}  pronk {m}")
