// Checks tools/foxglove/pronk_layout.json against the message definitions in idl/: every panel
// in the layout tree has a config (and vice versa), and every message path (/topic.field[i])
// names a pronk topic, an existing field of its type (parsed with @foxglove/rosmsg), an index
// inside fixed-size arrays and a plottable (numeric or bool) value.
//   node layout_check.js REPO_ROOT
"use strict";
const fs = require("fs");
const path = require("path");
const { parse } = require("@foxglove/rosmsg");

const root = process.argv[2];
const layout = JSON.parse(fs.readFileSync(path.join(root, "tools/foxglove/pronk_layout.json"), "utf8"));
// Topic -> type, as in README.md "Topics".
const TOPICS = {
  "/pronk/joint_states": "JointState",
  "/pronk/base_state": "BaseState",
  "/pronk/learning_status": "LearningStatus",
  "/pronk/stride_result": "StrideResult",
  "/pronk/estop": "EStop",
  "/pronk/diagnostics": "Diagnostics",
};
const NUMERIC = new Set(["bool", "int8", "uint8", "int16", "uint16", "int32", "uint32", "int64", "uint64", "float32", "float64"]);
let failures = 0;
const check = (ok, what) => {
  console.log(`${ok ? "ok  " : "FAIL"} ${what}`);
  if (!ok) failures++;
};

const ids = [];
(function walk(n) {
  if (typeof n === "string") ids.push(n);
  else if (n) { walk(n.first); walk(n.second); }
})(layout.layout);
check(ids.length > 0 && ids.every((id) => layout.configById[id]), `layout tree panels all configured (${ids.length})`);
check(Object.keys(layout.configById).every((id) => ids.includes(id)), "no configured panel missing from the tree");

const paths = [];
(function collect(v) {
  if (typeof v === "string") { if (/^\/pronk\//.test(v)) paths.push(v); }
  else if (Array.isArray(v)) v.forEach(collect);
  else if (v && typeof v === "object") Object.values(v).forEach(collect);
})(layout.configById);
check(paths.length > 0, `${paths.length} message paths found`);
for (const p of new Set(paths)) {
  const m = /^(\/[a-z_\/]+?)(?:\.([a-z_]+)(?:\[(\d+)\])?)?$/.exec(p);
  if (!m) { check(false, `${p}: unrecognised path`); continue; }
  const [, topic, field, index] = m;
  const type = TOPICS[topic];
  if (!type) { check(false, `${p}: ${topic} is not a pronk topic`); continue; }
  const text = fs.readFileSync(path.join(root, `idl/pronk_msgs/msg/${type}.msg`), "utf8");
  const def = parse(text, { ros2: true })[0];
  if (!field) { check(true, `${p}: topic of pronk_msgs/msg/${type}`); continue; }
  const f = def.definitions.find((d) => d.name === field && !d.isConstant);
  if (!f) { check(false, `${p}: no field ${field} in ${type}`); continue; }
  const okIndex = index === undefined ? !f.isArray : f.isArray && (f.arrayLength === undefined || Number(index) < f.arrayLength);
  check(okIndex && NUMERIC.has(f.type), `${p}: ${f.type}${f.isArray ? `[${f.arrayLength ?? ""}]` : ""} of ${type}`);
}
// 3D panels: the URDF comes from the plants' latched /robot_description (std_msgs/msg/String),
// the frames from /tf (odom -> trunk) and /tf_static; every frame the panel names is odom or a
// link of the model the plants publish (sim/models/ego.urdf).
const STANDARD = { "/robot_description": "std_msgs/msg/String", "/tf": "tf2_msgs/msg/TFMessage", "/tf_static": "tf2_msgs/msg/TFMessage" };
const urdf = fs.readFileSync(path.join(root, "sim/models/ego.urdf"), "utf8");
const frames = new Set(["odom", ...[...urdf.matchAll(/<link\s+name="([^"]+)"/g)].map((m) => m[1])]);
const panels3d = Object.keys(layout.configById).filter((id) => id.startsWith("3D!"));
check(panels3d.length > 0, `${panels3d.length} 3D panel(s)`);
for (const id of panels3d) {
  const c = layout.configById[id];
  check(frames.has(c.followTf), `${id}: followTf '${c.followTf}' is a frame of ego.urdf or odom`);
  const layers = Object.values(c.layers || {});
  const urdfLayers = layers.filter((l) => l.layerId === "foxglove.Urdf");
  check(urdfLayers.length === 1 && urdfLayers[0].sourceType === "topic" && urdfLayers[0].topic === "/robot_description" && urdfLayers[0].visible,
    `${id}: one visible URDF layer from topic /robot_description`);
  for (const l of layers.filter((x) => x.frameId !== undefined))
    check(frames.has(l.frameId), `${id}: layer ${l.instanceId} frame '${l.frameId}' exists`);
  for (const t of Object.keys(c.topics || {})) check(t in STANDARD, `${id}: topic ${t} (${STANDARD[t]}) is a standard topic the plants publish`);
  check("/tf" in (c.topics || {}), `${id}: shows /tf`);
  for (const f of Object.keys(c.transforms || {}))
    check(f.startsWith("frame:") && frames.has(f.slice(6)), `${id}: transform ${f} exists`);
  // With the vendored std_msgs (ROS 2 ecosystem issue), String has the one `string data` field.
  const stringMsg = path.join(root, "idl/std_msgs/msg/String.msg");
  if (fs.existsSync(stringMsg)) {
    const def = parse(fs.readFileSync(stringMsg, "utf8"), { ros2: true })[0];
    check(def.definitions.some((f) => f.name === "data" && f.type === "string" && !f.isConstant), `${id}: std_msgs/msg/String.data is a string`);
  }
}
console.log(failures ? `${failures} check(s) failed` : "all checks passed");
process.exit(failures ? 1 : 0);
