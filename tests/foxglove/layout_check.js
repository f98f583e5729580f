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
console.log(failures ? `${failures} check(s) failed` : "all checks passed");
process.exit(failures ? 1 : 0);
