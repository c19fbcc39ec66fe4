// For scripts/foxglove-shot: node prepare.mjs LAYOUT_IN LAYOUT_OUT RUN.mcap
// 1. Writes the layout Foxglove Studio 1.48 shows from docs/foxglove-layout.json: each
//    "Image!x" panel (the 3D-renderer image panel of Foxglove >= 1.54 and Lichtblick, config
//    imageMode.imageTopic) becomes "ImageViewPanel!x" (1.48's image panel, config cameraTopic);
//    everything else is kept.
// 2. Prints the MCAP's last message time (ns), from its Statistics record.
// Exit 2 with a message on a layout or MCAP it cannot use.
import fs from "node:fs";

const [layoutIn, layoutOut, mcapPath] = process.argv.slice(2);
const fail = (msg) => {
  console.error(`foxglove-shot: ${msg}`);
  process.exit(2);
};

let layout;
try {
  layout = JSON.parse(fs.readFileSync(layoutIn, "utf8"));
} catch (e) {
  fail(`${layoutIn}: not a JSON layout (${e.message})`);
}
if (typeof layout.configById !== "object" || layout.layout == undefined) {
  fail(`${layoutIn}: no configById or layout`);
}
const renamed = new Map();
const configById = {};
for (const [id, config] of Object.entries(layout.configById)) {
  if (!id.startsWith("Image!")) {
    configById[id] = config;
    continue;
  }
  const topic = config?.imageMode?.imageTopic;
  if (typeof topic !== "string") fail(`${layoutIn}: panel ${id} has no imageMode.imageTopic`);
  const newId = "ImageViewPanel!" + id.slice("Image!".length);
  renamed.set(id, newId);
  configById[newId] = { cameraTopic: topic, enabledMarkerTopics: [], mode: "fit",
    pan: { x: 0, y: 0 }, rotation: 0, synchronize: false, transformMarkers: false, zoom: 1 };
}
const rename = (node) => {
  if (typeof node === "string") return renamed.get(node) ?? node;
  if (node && typeof node === "object") {
    return { ...node, first: rename(node.first), second: rename(node.second) };
  }
  return node;
};
fs.writeFileSync(layoutOut, JSON.stringify({ ...layout, configById, layout: rename(layout.layout) }));

// MCAP: magic, ..., Footer record (opcode 0x02: summary_start, summary_offset_start, crc), magic.
const fd = fs.openSync(mcapPath, "r");
const size = fs.fstatSync(fd).size;
const read = (pos, len) => {
  const b = Buffer.alloc(len);
  if (fs.readSync(fd, b, 0, len, pos) !== len) fail(`${mcapPath}: cut short`);
  return b;
};
const magic = Buffer.from([0x89, 0x4d, 0x43, 0x41, 0x50, 0x30, 0x0d, 0x0a]);
if (size < 2 * 8 + 29 || !read(0, 8).equals(magic) || !read(size - 8, 8).equals(magic)) {
  fail(`${mcapPath}: not a complete MCAP file (no magic at both ends)`);
}
const footer = read(size - 8 - 29, 29);
if (footer[0] !== 0x02) fail(`${mcapPath}: no footer`);
let pos = Number(footer.readBigUInt64LE(9));
const summaryEnd = Number(footer.readBigUInt64LE(17)) || size - 8 - 29;
if (pos === 0) fail(`${mcapPath}: no summary`);
while (pos + 9 <= summaryEnd) {
  const head = read(pos, 9);
  const len = Number(head.readBigUInt64LE(1));
  if (head[0] === 0x0b) {  // Statistics: message_count u64, schema_count u16, 4 u32 counts, start, end
    const body = read(pos + 9, len);
    console.log(body.readBigUInt64LE(8 + 2 + 4 * 4 + 8).toString());
    process.exit(0);
  }
  pos += 9 + len;
}
fail(`${mcapPath}: no Statistics record in the summary`);
