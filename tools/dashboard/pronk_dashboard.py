#!/usr/bin/python3
"""pronk dashboard: watch a pronk run (live or replayed from a bag) from Python.

Panels: CoM x-z path against the reference with the time-instance crosses of the
last stride, MAE and CoT per learning iteration, joint torques and spring torques
(sagittal joints of the front-right and rear-right legs), learning status.

Data sources (--source):
  rclpy     ROS 2 (Humble/Jazzy) with the pronk_msgs package built from idl/ by colcon
  pronk_py  pronk's own DDS subscription API through the pybind11 binding (no ROS 2)
  auto      rclpy when `rclpy` and `pronk_msgs` import, else pronk_py (default)
Both deliver every message as a dict with the .msg field names.

--png DIR renders frames headless (matplotlib Agg) into DIR/frame_NNNN.png.
Run with /usr/bin/python3 (Debian's numpy and matplotlib).
"""
import argparse
import collections
import json
import math
import os
import sys
import time

TOPICS = {
    "joint_states": "/pronk/joint_states",
    "base_state": "/pronk/base_state",
    "stride_result": "/pronk/stride_result",
    "learning_status": "/pronk/learning_status",
    "plan": "/pronk/reference",
}
STATE_NAMES = {0: "idle", 1: "running", 2: "converged", 3: "stopped", 4: "failed"}
# Unitree order FR, FL, RR, RL x (hip, thigh, calf); the sagittal joints shown.
SHOWN_JOINTS = [("FR thigh", 1), ("FR calf", 2), ("RR thigh", 7), ("RR calf", 8)]


class PronkPySource:
    """pronk's DDS subscription API through the pybind11 module pronk_py."""

    name = "pronk_py"

    # A fast publisher (the sim with --rtf 0 streams several kHz) must not stall the frames:
    # decode at most POLL_MAX messages per poll, keep at most QUEUE_MAX undecoded (the oldest
    # are dropped and counted in `dropped`).
    POLL_MAX = 4000
    QUEUE_MAX = 20000

    def __init__(self, topics):
        import pronk_py  # noqa: built in build/lib (PYTHONPATH set by build/bin/pronk-dashboard)
        self._sub = pronk_py.Subscriber(list(topics), max_queue=self.QUEUE_MAX)

    def poll(self):
        return [(topic, msg) for topic, _type, _t, msg in self._sub.poll(self.POLL_MAX)]

    def dropped(self):
        return self._sub.dropped

    def close(self):
        self._sub.close()


class RclpySource:
    """ROS 2 subscriptions with the pronk_msgs Python package."""

    name = "rclpy"

    def __init__(self, topics):
        import rclpy
        from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
        import pronk_msgs.msg as m
        types = {
            TOPICS["joint_states"]: m.JointState,
            TOPICS["base_state"]: m.BaseState,
            TOPICS["stride_result"]: m.StrideResult,
            TOPICS["learning_status"]: m.LearningStatus,
            TOPICS["plan"]: m.Plan,
        }
        rclpy.init()
        self._rclpy = rclpy
        self._node = rclpy.create_node("pronk_dashboard")
        self._inbox = []
        for topic in topics:
            # best effort readers match both kinds of writers; the plan is latched
            latched = topic == TOPICS["plan"]
            qos = QoSProfile(
                depth=1 if latched else 100,
                reliability=ReliabilityPolicy.RELIABLE if latched else ReliabilityPolicy.BEST_EFFORT,
                durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)
            self._node.create_subscription(
                types[topic], topic, lambda msg, t=topic: self._inbox.append((t, to_dict(msg))), qos)

    def poll(self):
        deadline = time.monotonic() + 0.05
        while time.monotonic() < deadline:
            self._rclpy.spin_once(self._node, timeout_sec=0.01)
        out, self._inbox = self._inbox, []
        return out

    def dropped(self):
        return 0

    def close(self):
        self._node.destroy_node()
        self._rclpy.shutdown()


def to_dict(msg):
    """ROS message -> dict with the .msg field names (recursively)."""
    if hasattr(msg, "get_fields_and_field_types"):
        return {f: to_dict(getattr(msg, f)) for f in msg.get_fields_and_field_types()}
    if isinstance(msg, (list, tuple)) or type(msg).__name__ in ("ndarray", "array"):
        return [to_dict(v) for v in msg]
    return msg


def open_source(kind, topics):
    if kind in ("auto", "rclpy"):
        try:
            return RclpySource(topics)
        except ImportError as e:
            if kind == "rclpy":
                raise SystemExit(f"pronk dashboard: rclpy source unavailable: {e}")
    return PronkPySource(topics)


class State:
    """Everything the panels show, accumulated from the messages."""

    def __init__(self, history):
        self.counts = collections.Counter()
        self.com = collections.deque(maxlen=history)          # (x, z)
        self.torque_t = collections.deque(maxlen=history)
        self.effort = collections.deque(maxlen=history)       # shown joints
        self.spring = collections.deque(maxlen=history)
        self.iterations = []                                   # (iteration, mae, cot)
        self.last_stride = None
        self.plan_xz = None
        self.status = None
        self._t0 = None
        self.z_stats = {"n": 0, "finite": 0, "min": None, "max": None, "last": None}

    def _z(self, z):
        zs = self.z_stats
        zs["n"] += 1
        if isinstance(z, (int, float)) and math.isfinite(z):
            zs["finite"] += 1
            zs["min"] = z if zs["min"] is None else min(zs["min"], z)
            zs["max"] = z if zs["max"] is None else max(zs["max"], z)
            zs["last"] = z

    def add(self, topic, msg):
        self.counts[topic] += 1
        if topic == TOPICS["base_state"]:
            s = msg["sagittal_state"]
            self.com.append((s[0], s[1]))
            self._z(s[1])
        elif topic == TOPICS["joint_states"]:
            t = msg["stamp"]["sec"] + 1e-9 * msg["stamp"]["nanosec"]
            if self._t0 is None:
                self._t0 = t
            self.torque_t.append(t - self._t0)
            self.effort.append([msg["effort"][i] for _, i in SHOWN_JOINTS])
            self.spring.append([msg["spring_torque"][i] for _, i in SHOWN_JOINTS])
        elif topic == TOPICS["stride_result"]:
            self.last_stride = msg
            self.iterations.append((msg["iteration"], msg["mae"], msg["cot"]))
        elif topic == TOPICS["learning_status"]:
            self.status = msg
        elif topic == TOPICS["plan"]:
            x = msg["x"]
            self.plan_xz = ([x[i] for i in range(0, len(x), 6)], [x[i + 1] for i in range(0, len(x), 6)])


class Figure:
    def __init__(self, plt):
        self.plt = plt
        self.fig, axes = plt.subplots(2, 3, figsize=(15, 8))
        (self.ax_path, self.ax_mae, self.ax_cot), (self.ax_tau, self.ax_spring, self.ax_status) = axes
        self.fig.suptitle("pronk dashboard")

    def draw(self, st, source_name):
        for ax in (self.ax_path, self.ax_mae, self.ax_cot, self.ax_tau, self.ax_spring, self.ax_status):
            ax.clear()
        ax = self.ax_path
        if st.plan_xz:
            ax.plot(st.plan_xz[0], st.plan_xz[1], "k--", lw=1, label="plan reference")
        if st.com:
            xs, zs = zip(*st.com)
            ax.plot(xs, zs, "C0-", lw=1, label="CoM (base state)")
        if st.last_stride and st.last_stride["reference"]:
            ref, out = st.last_stride["reference"], st.last_stride["outputs"]
            ax.plot(ref[0::6], ref[1::6], "kx", ms=8, label="reference at time instances")
            ax.plot(out[0::6], out[1::6], "C3+", ms=8, label="measured at time instances")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("z [m]")
        ax.set_title("CoM x-z path")
        if ax.lines:
            ax.legend(fontsize=7, loc="best")

        # One line per learning run: a new run starts when the iteration number goes down.
        runs, run = [], []
        for rec in st.iterations:
            if run and rec[0] < run[-1][0]:
                runs.append(run)
                run = []
            run.append(rec)
        if run:
            runs.append(run)
        for k, r in enumerate(runs):
            its = [i for i, _, _ in r]
            self.ax_mae.plot(its, [m for _, m, _ in r], f"C{(1 + 2 * k) % 10}o-", ms=3)
            self.ax_cot.plot(its, [c for _, _, c in r], f"C{(2 + 2 * k) % 10}o-", ms=3)
        self.ax_mae.set_title("MAE per iteration")
        self.ax_mae.set_xlabel("iteration")
        self.ax_cot.set_title("CoT per iteration")
        self.ax_cot.set_xlabel("iteration")

        for ax, data, title in ((self.ax_tau, st.effort, "joint torques [N m]"),
                                (self.ax_spring, st.spring, "spring torques [N m]")):
            if data:
                cols = list(zip(*data))
                for (label, _), col in zip(SHOWN_JOINTS, cols):
                    ax.plot(list(st.torque_t), col, lw=1, label=label)
                ax.legend(fontsize=7, loc="upper right")
            ax.set_title(title)
            ax.set_xlabel("t [s]")

        ax = self.ax_status
        ax.axis("off")
        lines = [f"source: {source_name}"]
        if st.status:
            s = st.status
            lines += [f"mode: {s['mode']}",
                      f"state: {STATE_NAMES.get(s['state'], s['state'])}",
                      f"iteration: {s['iteration']} / {s['max_iterations']}",
                      f"MAE: {s['mae']:.4g} (best {s['best_mae']:.4g})",
                      f"CoT: {s['cot']:.4g}",
                      f"{s['message']}"]
        else:
            lines.append("learning status: (none yet)")
        lines.append("messages:")
        lines += [f"  {k} {v}" for k, v in sorted(st.counts.items())]
        lines = [l if len(l) <= 48 else l[:45] + "..." for l in lines]  # keep the panel's width
        ax.text(0.0, 1.0, "\n".join(lines), va="top", family="monospace", fontsize=9)
        ax.set_title("learning status")
        self.fig.tight_layout()


def parse_args(argv):
    p = argparse.ArgumentParser(prog="pronk dashboard", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--source", choices=("auto", "rclpy", "pronk_py"), default="auto")
    p.add_argument("--png", metavar="DIR", help="render frames headless into DIR")
    p.add_argument("--frames", type=int, default=0, help="stop after N frames (0 = run until Ctrl-C)")
    p.add_argument("--period", type=float, default=1.0, help="seconds between frames (default 1)")
    p.add_argument("--wait", type=float, default=0.0,
                   help="with --png: wait up to S seconds for joint and base state data before the first frame")
    p.add_argument("--history", type=int, default=2000, help="samples kept per time series")
    p.add_argument("--stats", metavar="FILE",
                   help="at exit, write received message counts and base-state CoM height "
                        "statistics as JSON to FILE")
    for key, default in TOPICS.items():
        p.add_argument(f"--{key.replace('_', '-')}-topic", default=default, metavar="TOPIC")
    a = p.parse_args(argv)
    if a.period <= 0 or a.frames < 0 or a.history < 10 or a.wait < 0:
        p.error("--period must be > 0, --frames >= 0, --history >= 10, --wait >= 0")
    for key in TOPICS:
        TOPICS[key] = getattr(a, f"{key}_topic")
    return a


def main(argv=None):
    a = parse_args(sys.argv[1:] if argv is None else argv)
    import matplotlib
    if a.png:
        matplotlib.use("Agg")
        os.makedirs(a.png, exist_ok=True)
    import matplotlib.pyplot as plt

    source = open_source(a.source, TOPICS.values())
    st = State(a.history)
    fig = Figure(plt)
    frame = 0
    try:
        if a.png and a.wait > 0:
            end = time.monotonic() + a.wait
            while time.monotonic() < end and not (st.counts[TOPICS["joint_states"]] and
                                                  st.counts[TOPICS["base_state"]]):
                for topic, msg in source.poll():
                    st.add(topic, msg)
                time.sleep(0.05)
        next_frame = time.monotonic()
        while a.frames == 0 or frame < a.frames:
            for topic, msg in source.poll():
                st.add(topic, msg)
            now = time.monotonic()
            if now < next_frame:
                if a.png:
                    time.sleep(min(0.05, next_frame - now))
                else:
                    plt.pause(min(0.05, next_frame - now))
                continue
            next_frame = now + a.period
            fig.draw(st, source.name)
            if a.png:
                path = os.path.join(a.png, f"frame_{frame:04d}.png")
                fig.fig.savefig(path, dpi=80)
                print(f"pronk dashboard: wrote {path}", flush=True)
            else:
                plt.pause(0.001)
            frame += 1
    except KeyboardInterrupt:
        pass
    finally:
        source.close()
    print("pronk dashboard: messages " +
          " ".join(f"{k}={v}" for k, v in sorted(st.counts.items())), flush=True)
    if a.stats:
        stats = {"source": source.name, "frames": frame, "counts": dict(st.counts),
                 "dropped": source.dropped(), "base_state_z_m": st.z_stats,
                 "iterations": len(st.iterations)}
        tmp = a.stats + ".tmp"
        with open(tmp, "w") as f:
            json.dump(stats, f, indent=1, sort_keys=True)
        os.replace(tmp, a.stats)
    return 0


if __name__ == "__main__":
    sys.exit(main())
