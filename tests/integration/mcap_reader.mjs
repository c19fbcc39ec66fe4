// Reads a run.mcap with @mcap/core, the MCAP reader of the MCAP project (not ours), and checks it
// against what the test counted in the run's own record:
//
//   node mcap_reader.mjs NPM_DIR FILE.mcap EXPECTED.json
//
// NPM_DIR holds node_modules/@mcap/core; EXPECTED.json: {"robots": N, "poses": P, "cycles": C,
// "scene": S, "thresholds": [per robot], "events": E, "schemas": {topic: schema name}}. Checks the
// magic at both ends, the summary (statistics, channels, schemas, chunk indexes), every message
// read through the index and again from start to end (chunk CRCs, the data section's CRC), each
// message's JSON, and that a copy cut short is reported as truncated. Prints one line per check
// and "N passed, N failed"; exits 1 if any failed.
import { readFileSync } from "node:fs";
import { createRequire } from "node:module";
import { join } from "node:path";

const [npmDir, file, expectedFile] = process.argv.slice(2);
const require = createRequire(join(npmDir, "package.json"));
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");
const { crc32 } = require("@foxglove/crc");

let passed = 0;
let failed = 0;
function check(ok, what) {
  console.log(`${ok ? "ok" : "FAILED"}: ${what}`);
  if (ok) passed++;
  else failed++;
}

const bytes = new Uint8Array(readFileSync(file));
const expected = JSON.parse(readFileSync(expectedFile, "utf8"));
const magic = [0x89, 0x4d, 0x43, 0x41, 0x50, 0x30, 0x0d, 0x0a];
const same = (a, b) => a.length === b.length && a.every((v, i) => v === b[i]);
check(same([...bytes.subarray(0, 8)], magic), "the file starts with the MCAP magic");
check(same([...bytes.subarray(bytes.length - 8)], magic), "the file ends with the MCAP magic");

function readable(data) {
  return {
    size: async () => BigInt(data.length),
    read: async (offset, size) => data.subarray(Number(offset), Number(offset + size)),
  };
}

// What a topic should hold, from the record's own counts.
function expectedCount(topic) {
  if (topic === "/scene") return expected.scene;
  if (topic === "/tf") return expected.poses;
  if (topic === "/rw") return expected.cycles;
  if (topic === "/events") return expected.events;
  const m = /^\/robot(\d+)\/(camera|thresholds)$/.exec(topic);
  if (m === null) return undefined;
  return m[2] === "camera" ? expected.poses : expected.thresholds[Number(m[1])];
}

const reader = await McapIndexedReader.Initialize({ readable: readable(bytes) });
const stats = reader.statistics;
check(stats !== undefined, "the summary holds a Statistics record");
check(reader.chunkIndexes.length > 0 && reader.chunkIndexes.length === stats.chunkCount,
  `the summary indexes every chunk (${reader.chunkIndexes.length} chunk indexes, ` +
  `statistics: ${stats.chunkCount})`);
check(reader.channelsById.size === 2 * expected.robots + 4,
  `${reader.channelsById.size} channels: /scene, /tf, /rw, /events and a camera and thresholds ` +
  `per robot (${expected.robots} robots)`);

const counts = new Map();  // topic: messages read through the index
const byId = new Map();
for (const [id, channel] of reader.channelsById) {
  byId.set(id, channel.topic);
  counts.set(channel.topic, 0);
  const schema = reader.schemasById.get(channel.schemaId);
  const want = expected.schemas[channel.topic] ??
    (channel.topic.endsWith("/camera") ? "foxglove.RawImage" : "bioforage.Thresholds");
  check(schema !== undefined && schema.name === want && schema.encoding === "jsonschema" &&
    channel.messageEncoding === "json" && JSON.parse(new TextDecoder().decode(schema.data)).title === want,
    `${channel.topic}: schema ${schema?.name} (${schema?.encoding}), messages in ${channel.messageEncoding}`);
}
for (const topic of ["/scene", "/tf", "/rw", "/events"]) {
  check(counts.has(topic), `a channel ${topic}`);
}

let last = -1n;
let ordered = true;
let badJson = 0;
let badImages = 0;
const decoder = new TextDecoder();
for await (const m of reader.readMessages()) {
  const topic = byId.get(m.channelId);
  counts.set(topic, counts.get(topic) + 1);
  if (m.logTime < last) ordered = false;
  last = m.logTime;
  let msg;
  try {
    msg = JSON.parse(decoder.decode(m.data));
  } catch {
    badJson++;
    continue;
  }
  const t = BigInt(msg.timestamp?.sec ?? msg.transforms?.[0]?.timestamp.sec ?? -1) * 1000000000n +
    BigInt(msg.timestamp?.nsec ?? msg.transforms?.[0]?.timestamp.nsec ?? 0);
  if (msg.entities === undefined && t !== m.logTime) badJson++;
  if (topic.endsWith("/camera") &&
    Buffer.from(msg.data, "base64").length !== msg.width * msg.height * 3) badImages++;
}
check(ordered, "the index yields the messages in log time order");
check(badJson === 0, `every message is JSON stamped with its log time (${badJson} not)`);
check(badImages === 0, `every camera frame holds width x height rgb8 pixels (${badImages} not)`);
for (const [id, topic] of byId) {
  const want = expectedCount(topic);
  const inStats = Number(stats.channelMessageCounts.get(id) ?? -1);
  check(counts.get(topic) === want && inStats === want,
    `${topic}: ${counts.get(topic)} messages read, ${inStats} in the statistics, the run's ${want}`);
}

// From start to end, as a stream: every record, the chunks' CRCs checked by the reader, and the
// Data End's CRC of the data section checked here.
function readStream(data) {
  const stream = new McapStreamReader({ validateCrcs: true });
  stream.append(data);
  const found = { messages: 0, dataEnd: undefined, footer: false, dataEndAt: -1 };
  for (let record; (record = stream.nextRecord()); ) {
    if (record.type === "Message") found.messages++;
    if (record.type === "DataEnd") found.dataEnd = record.dataSectionCrc;
    if (record.type === "Footer") found.footer = true;
  }
  found.done = stream.done();
  return found;
}
const whole = readStream(bytes);
check(whole.done && whole.footer && whole.messages === Number(stats.messageCount),
  `read from start to end: ${whole.messages} messages, the footer, nothing left over`);
const dataEndAt = Number(reader.footer.summaryStart) - 13;  // opcode, length, CRC
check(whole.dataEnd === crc32(bytes.subarray(0, dataEndAt)),
  "the Data End's CRC is the CRC-32 of the data section");

// A copy cut short (the run's writer killed mid-file): both readers say so.
const cut = bytes.subarray(0, Math.floor(bytes.length * 0.6));
let indexedError = "";
try {
  await McapIndexedReader.Initialize({ readable: readable(cut) });
} catch (e) {
  indexedError = String(e.message ?? e);
}
check(indexedError !== "", `a truncated copy: the indexed reader refuses it (${indexedError})`);
let streamError = "";
let part;
try {
  part = readStream(cut);
} catch (e) {
  streamError = String(e.message ?? e);
}
check(streamError !== "" || (part !== undefined && !part.done && !part.footer),
  `a truncated copy: the stream reader ends before the footer, data left over ` +
  `(${streamError || `${part.messages} messages, then a cut record`})`);
console.log(JSON.stringify({ counts: Object.fromEntries(counts), chunks: reader.chunkIndexes.length }));
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed === 0 ? 0 : 1);
