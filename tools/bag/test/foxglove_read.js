// Usage: npm install @foxglove/rosbag2-web@4.1.1 (in any scratch folder), then
//   NODE_PATH=<that folder>/node_modules node tools/bag/test/foxglove_read.js BAG/BAG_0.db3
// Prints topics with their parsed QoS, counts, time range and the number of messages read.
// Independent reader check: Foxglove's rosbag2 SQLite reader (sql.js) on a pronk bag.
const fs = require("fs");
const { SqliteSqljs } = require("@foxglove/rosbag2-web");
(async () => {
  const path = process.argv[2];
  await SqliteSqljs.Initialize({ wasmBinary: fs.readFileSync(require.resolve("@foxglove/sql.js/dist/sql-wasm.wasm")) });
  const db = new SqliteSqljs(new Uint8Array(fs.readFileSync(path)));
  await db.open();
  const topics = await db.readTopics();
  for (const t of topics) console.log("topic", t.name, t.type, t.serializationFormat, JSON.stringify(t.offeredQosProfiles));
  console.log("counts", JSON.stringify([...(await db.messageCounts()).entries()]));
  const [min, max] = await db.timeRange();
  console.log("timeRange", JSON.stringify(min), JSON.stringify(max));
  let n = 0, hdr = 0;
  for await (const m of db.readMessages()) { n++; if (m.data[0] === 0 && m.data[1] === 1) hdr++; }
  console.log("read", n, "messages,", hdr, "with CDR_LE header");
})().catch((e) => { console.error("FAILED", e); process.exit(1); });
