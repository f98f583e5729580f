// Foxglove WebSocket client checks for `pronk foxglove` against a live `pronk-sim-node realtime`.
// Uses the protocol's reference client (@foxglove/ws-protocol) over the `ws` package (Node 20 has
// no global WebSocket), parses the advertised ros2msg schema with @foxglove/rosmsg and decodes
// the CDR payloads with @foxglove/rosmsg2-serialization.
//
//   node foxglove_client.js live URL   values, rates, unsubscribe
//   node foxglove_client.js slow URL   one stalled client: drops counted, others and the sim unaffected
//   node foxglove_client.js publish URL   --sim-time and --client-publish (sim at --rtf 0.5):
//                                      Time frames from /clock, commands published through the
//                                      bridge reach the sim, which still rejects non-finite ones
//
// Rates are judged against what the sim actually published (JointState.seq span), not against
// 500 Hz: the machine is shared, so the sim may run slower than real time, and the bridge must
// forward >= 90 % of whatever was published. The published rate itself only has to exceed 200 Hz
// (a 500 Hz stream, generous margin for load), so the check is still about a high-rate stream.
"use strict";
const WebSocket = require("ws");
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const { parse } = require("@foxglove/rosmsg");
const { MessageReader, MessageWriter } = require("@foxglove/rosmsg2-serialization");
const fs = require("fs");
const path = require("path");

const [mode, url] = process.argv.slice(2);
const STANDING_Z_M = 0.321; // sim's standing sagittal height (pronk_sim_node.cpp)

let failures = 0;
function check(ok, what) {
  console.log(`${ok ? "ok  " : "FAIL"} ${what}`);
  if (!ok) failures++;
}
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// One connection: channels by topic, decoders, per-subscription message lists and status text.
function connect(name) {
  const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  const client = new FoxgloveClient({ ws });
  const c = { name, ws, client, info: null, channels: new Map(), subs: new Map(), statuses: [] };
  client.on("serverInfo", (i) => (c.info = i));
  client.on("advertise", (chs) => chs.forEach((ch) => c.channels.set(ch.topic, ch)));
  client.on("unadvertise", (ids) => {
    for (const [t, ch] of c.channels) if (ids.includes(ch.id)) c.channels.delete(t);
  });
  client.on("status", (s) => c.statuses.push(s));
  client.on("error", (e) => console.log(`${name}: error ${e}`));
  client.on("message", ({ subscriptionId, timestamp, data }) => {
    const s = c.subs.get(subscriptionId);
    if (!s) return;
    const msg = s.reader.readMessage(data);
    s.msgs.push({ t_ns: timestamp, recv_ms: Date.now(), msg, trailing: s.reader.lastReadHadTrailingBytes() });
  });
  c.waitFor = async (topics, ms) => {
    const end = Date.now() + ms;
    while (Date.now() < end && !topics.every((t) => c.channels.has(t))) await sleep(50);
    return topics.every((t) => c.channels.has(t));
  };
  c.subscribe = (topic) => {
    const ch = c.channels.get(topic);
    const defs = parse(ch.schema, { ros2: true });
    const id = client.subscribe(ch.id);
    const s = { topic, ch, reader: new MessageReader(defs), msgs: [] };
    c.subs.set(id, s);
    return { id, s };
  };
  return c;
}

const finite = (a) => Array.from(a).every(Number.isFinite);
const seqOf = (m) => Number(m.msg.seq); // uint64 -> BigInt

function seqStats(msgs, from_ms, to_ms) {
  const w = msgs.filter((m) => m.recv_ms >= from_ms && m.recv_ms < to_ms);
  if (w.length < 2) return { received: w.length, published: 0, rate_hz: 0 };
  const first = seqOf(w[0]), last = seqOf(w[w.length - 1]);
  const published = last - first + 1;
  const dt_s = (w[w.length - 1].recv_ms - w[0].recv_ms) / 1000;
  return { received: w.length, published, rate_hz: (published - 1) / dt_s };
}

async function live() {
  const c = connect("live");
  const topics = ["/pronk/joint_states", "/pronk/base_state"];
  check(await c.waitFor(topics, 20000), `channels advertised: ${[...c.channels.keys()].join(" ")}`);
  if (failures) return;
  check(c.info && c.info.name === "pronk", `serverInfo name '${c.info && c.info.name}'`);
  check(c.info && Array.isArray(c.info.capabilities) && !c.info.capabilities.includes("clientPublish"),
    `capabilities [${c.info && c.info.capabilities}] (no clientPublish without the flag)`);
  for (const t of topics) {
    const ch = c.channels.get(t);
    const type = t.endsWith("joint_states") ? "JointState" : "BaseState";
    check(ch.encoding === "cdr" && ch.schemaEncoding === "ros2msg", `${t}: encoding ${ch.encoding}, schemaEncoding ${ch.schemaEncoding}`);
    check(ch.schemaName === `pronk_msgs/msg/${type}`, `${t}: schemaName ${ch.schemaName}`);
    check(ch.schema.includes("\n" + "=".repeat(80) + "\nMSG: builtin_interfaces/Time\n"),
      `${t}: schema carries its dependency builtin_interfaces/Time`);
  }
  const js = c.subscribe("/pronk/joint_states").s;
  const bsSub = c.subscribe("/pronk/base_state");
  const bs = bsSub.s;
  await sleep(1000); // subscription set up (DDS reader created on demand)
  const t0 = Date.now();
  await sleep(5000);
  const t1 = Date.now();
  const j = seqStats(js.msgs, t0, t1);
  const nb = bs.msgs.filter((m) => m.recv_ms >= t0 && m.recv_ms < t1).length;
  console.log(`joint_states: received ${j.received} of ${j.published} published in ${(t1 - t0) / 1000} s, sim rate ${j.rate_hz.toFixed(1)} Hz; base_state: received ${nb}`);
  check(j.rate_hz > 200, `sim published at ${j.rate_hz.toFixed(1)} Hz (> 200 Hz: a 500 Hz stream on a shared machine)`);
  check(j.received >= 0.9 * j.published, `joint_states forwarded ${(100 * j.received / j.published).toFixed(1)} % of published (>= 90 %)`);
  // base_state is published right after each joint_states sample: same count.
  check(nb >= 0.9 * j.published, `base_state forwarded ${(100 * nb / j.published).toFixed(1)} % of the published count (>= 90 %)`);

  const jm = js.msgs[js.msgs.length - 1];
  const m = jm.msg;
  check(m.position.length === 12 && m.velocity.length === 12 && m.effort.length === 12 && m.spring_torque.length === 12,
    "JointState: 12 positions, velocities, efforts, spring torques");
  check(js.msgs.every((x) => finite(x.msg.position) && finite(x.msg.velocity) && finite(x.msg.effort)),
    "JointState: every value finite");
  check(js.msgs.every((x) => !x.trailing) && bs.msgs.every((x) => !x.trailing),
    "payloads decode with the advertised schema without trailing bytes");
  let increasing = true;
  for (let i = 1; i < js.msgs.length; i++) if (seqOf(js.msgs[i]) <= seqOf(js.msgs[i - 1])) increasing = false;
  check(increasing, "JointState.seq strictly increasing (in order, no duplicates)");
  const b = bs.msgs[bs.msgs.length - 1].msg;
  const zs = bs.msgs.map((x) => x.msg.position[2]);
  const zmin = Math.min(...zs), zmax = Math.max(...zs);
  console.log(`base z in [${zmin.toFixed(4)}, ${zmax.toFixed(4)}] m, quaternion ${Array.from(b.orientation).map((v) => v.toFixed(3))}`);
  check(b.position.length === 3 && finite(b.position) && finite(b.orientation), "BaseState: finite position and orientation");
  check(Math.abs(zmin - STANDING_Z_M) < 0.05 && Math.abs(zmax - STANDING_Z_M) < 0.05,
    `BaseState z within 5 cm of the standing height ${STANDING_Z_M} m`);
  const q = b.orientation;
  check(Math.abs(Math.hypot(q[0], q[1], q[2], q[3]) - 1) < 1e-6, "BaseState orientation is a unit quaternion");
  // Receive timestamps: wall clock in ns (same host), non-decreasing.
  const tns = Number(jm.t_ns) / 1e6;
  check(Math.abs(tns - jm.recv_ms) < 2000, `message timestamp ${jm.t_ns} ns is the receive wall time (|dt| = ${Math.abs(tns - jm.recv_ms).toFixed(1)} ms)`);
  let mono = true;
  for (let i = 1; i < js.msgs.length; i++) if (js.msgs[i].t_ns < js.msgs[i - 1].t_ns) mono = false;
  check(mono, "message timestamps non-decreasing");

  // Unsubscribe is honoured: base_state stops, joint_states continues.
  c.client.unsubscribe(bsSub.id);
  await sleep(500);
  const nb_before = bs.msgs.length, nj_before = js.msgs.length;
  await sleep(1000);
  check(bs.msgs.length === nb_before, `after unsubscribe: ${bs.msgs.length - nb_before} base_state messages (0)`);
  check(js.msgs.length - nj_before > 200, `joint_states still flowing: ${js.msgs.length - nj_before} in 1 s`);
  // Subscribing to an unknown channel gives an error status, not a crash.
  c.client.subscribe(999999);
  await sleep(300);
  check(c.statuses.some((s) => s.level === 2 && /unknown channel/.test(s.message)), "subscribe to an unknown channel -> error status");
  c.client.close();
}

async function slow() {
  const fast = connect("fast");
  const slowc = connect("slow");
  const topic = "/pronk/joint_states";
  check(await fast.waitFor([topic], 20000) && await slowc.waitFor([topic], 20000), "both clients see the channel");
  if (failures) return;
  const fs = fast.subscribe(topic).s;
  // The slow client stops reading before its data starts: TCP backpressure, then the server's
  // queue for this client fills. (Paused later, Linux receive-buffer autotuning, grown while it
  // was reading, would absorb megabytes first.)
  slowc.ws.pause();
  const ss = slowc.subscribe(topic).s;
  await sleep(1500);
  const tA = Date.now();
  await sleep(3000);
  const tB = Date.now();
  await sleep(5000);
  const tC = Date.now();
  slowc.ws.resume();
  await sleep(3000); // drain; drop status arrives (reported once per second)
  const before = seqStats(fs.msgs, tA, tB);
  const during = seqStats(fs.msgs, tB, tC);
  console.log(`sim rate before the stall ${before.rate_hz.toFixed(1)} Hz, during ${during.rate_hz.toFixed(1)} Hz; fast client got ${during.received} of ${during.published} during the stall`);
  // A stall reaching the DDS side would stop the sim's stream (rate near 0). The sim's own rate
  // varies with the machine's load (seen: 530 Hz before, 338 Hz during, at load average 19 on 2
  // cores), so the bound is the live test's floor and half the rate before, not a tight ratio.
  check(during.rate_hz > 200 && during.rate_hz >= 0.5 * before.rate_hz,
    "sim kept publishing during the stall (> 200 Hz and >= 50 % of before: the stalled client does not slow DDS)");
  check(during.received >= 0.9 * during.published, `fast client forwarded ${(100 * during.received / during.published).toFixed(1)} % during the stall (>= 90 %)`);
  const drops = slowc.statuses
    .map((s) => /^(\S+): (\d+) messages dropped/.exec(s.message))
    .filter((m) => m && m[1] === topic)
    .map((m) => Number(m[2]));
  const dropped = drops.length ? Math.max(...drops) : 0;
  const first = seqOf(ss.msgs[0]), last = seqOf(ss.msgs[ss.msgs.length - 1]);
  const span = last - first + 1;
  const gaps = span - ss.msgs.length;
  console.log(`slow client: received ${ss.msgs.length} of ${span} in its seq span, ${gaps} missing, server reported ${dropped} dropped (${drops.length} status messages)`);
  check(dropped > 0, "drops reported to the slow client");
  check(Math.abs(gaps - dropped) <= 0.05 * span + 10, "reported drops account for the missing messages (within 5 %)");
  const tail = ss.msgs.filter((m) => m.recv_ms > tC + 1500).length;
  check(tail > 200, `slow client receives live data again after resuming: ${tail} in the last 1.5 s`);
  fast.client.close();
  slowc.client.close();
}

// ros2msg text for a pronk message from idl/ (the client writes JointCommand, which nobody
// advertises in this test), in the same form the server sends.
function definitionFromIdl(type) {
  const idl = path.join(__dirname, "..", "..", "idl");
  return fs.readFileSync(path.join(idl, "pronk_msgs/msg", `${type}.msg`), "utf8") + "\n" + "=".repeat(80) +
    "\nMSG: builtin_interfaces/Time\n" + fs.readFileSync(path.join(idl, "builtin_interfaces/msg/Time.msg"), "utf8");
}

async function publish() {
  const c = connect("publish");
  const times = [];
  c.client.on("time", ({ timestamp }) => times.push(Number(timestamp)));
  check(await c.waitFor(["/pronk/joint_states", "/clock"], 20000), `channels: ${[...c.channels.keys()].join(" ")}`);
  if (failures) return;
  const caps = c.info.capabilities;
  check(caps.includes("time") && caps.includes("clientPublish"), `capabilities [${caps}] with --sim-time --client-publish`);
  check(JSON.stringify(c.info.supportedEncodings) === JSON.stringify(["cdr"]), `supportedEncodings ${JSON.stringify(c.info.supportedEncodings)}`);
  const js = c.subscribe("/pronk/joint_states").s;
  await sleep(2000);
  // Sim time: /clock starts at 0 with the sim, so Time frames and message stamps are small and
  // follow each other; the sim runs at half real time.
  check(times.length > 50, `${times.length} Time frames in 2 s`);
  let inc = true;
  for (let i = 1; i < times.length; i++) if (times[i] < times[i - 1]) inc = false;
  check(inc && times[times.length - 1] < 600e9, `Time frames non-decreasing, in sim time (last ${(times[times.length - 1] / 1e9).toFixed(3)} s)`);
  const last = js.msgs[js.msgs.length - 1];
  const stamp = Number(last.msg.stamp.sec) * 1e9 + last.msg.stamp.nanosec;
  check(Math.abs(Number(last.t_ns) - stamp) < 0.1e9, `message timestamp ${(Number(last.t_ns) / 1e9).toFixed(3)} s = sim clock (JointState stamp ${(stamp / 1e9).toFixed(3)} s)`);

  const defs = parse(definitionFromIdl("JointCommand"), { ros2: true });
  const writer = new MessageWriter(defs);
  const chan = c.client.advertise({ topic: "/pronk/joint_command", encoding: "cdr", schemaName: "pronk_msgs/msg/JointCommand" });
  await sleep(1500); // DDS writer created and matched with the sim's reader
  const zeros = () => new Float64Array(12);
  const cmd = (mode, q_ref) => writer.writeMessage({ stamp: { sec: 0, nanosec: 0 }, seq: 1n, mode, q_ref, qd_ref: zeros(), kp: zeros(), kd: zeros(), tau_ff: zeros() });
  // A non-finite command goes through the bridge (it is a valid JointCommand) and the sim rejects
  // it: the standing PD keeps holding the robot (finite, non-zero torques).
  const nan = zeros().fill(NaN);
  for (let i = 0; i < 5; i++) { c.client.sendMessage(chan, cmd(1, nan)); await sleep(50); }
  await sleep(700);
  const after_nan = js.msgs.slice(-100).map((m) => Array.from(m.msg.effort));
  const max_nan = Math.max(...after_nan.flat().map(Math.abs));
  check(after_nan.flat().every(Number.isFinite) && max_nan > 0.5, `after NaN commands: torques finite, max |effort| ${max_nan.toFixed(2)} N m (the sim rejected them)`);
  // A valid passive command (mode 0: zero torque) through the bridge reaches the sim. Streamed
  // (every 20 ms wall = 10 ms sim time) and sampled while streaming: the sim's command watchdog
  // (0.1 s sim time) switches to damping when commands stop.
  for (let i = 0; i < 35; i++) { c.client.sendMessage(chan, cmd(0, zeros())); await sleep(20); }
  const passive = js.msgs.slice(-50).map((m) => Array.from(m.msg.effort)).flat();
  const max_passive = Math.max(...passive.map(Math.abs));
  check(max_passive < 1e-6, `after a passive command published by the client: max |effort| ${max_passive.toExponential(2)} N m (0)`);
  // Garbage is refused by the bridge itself, and so is a type that is not a pronk message.
  c.client.sendMessage(chan, new Uint8Array([0, 1, 0]));
  c.client.advertise({ topic: "/pronk/joint_command", encoding: "cdr", schemaName: "nav_msgs/msg/Odometry" });  // not vendored in idl/
  await sleep(500);
  check(c.statuses.some((s) => s.level === 2 && /not a valid pronk_msgs\/msg\/JointCommand/.test(s.message)), "truncated payload -> error status");
  check(c.statuses.some((s) => s.level === 2 && /not a pronk message type/.test(s.message)), "unknown schemaName -> error status");
  c.client.close();
}

(async () => {
  if (mode === "live") await live();
  else if (mode === "slow") await slow();
  else if (mode === "publish") await publish();
  else throw new Error("usage: foxglove_client.js live|slow|publish URL");
  console.log(failures ? `${failures} check(s) failed` : "all checks passed");
  process.exit(failures ? 1 : 0);
})().catch((e) => {
  console.error("FAILED", e);
  process.exit(1);
});
