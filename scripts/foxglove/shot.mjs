// For scripts/foxglove-shot: node --experimental-websocket shot.mjs DEVTOOLS_PORT URL OUT.png
//   W H DEADLINE_S SETTLE_S
// Drives the headless Chromium listening on 127.0.0.1:DEVTOOLS_PORT over the DevTools protocol:
// opens URL at W x H, waits until the page's text shows the event log's first line (the data
// is loaded and the panels have it), lets the panels draw for SETTLE_S seconds, then captures
// until two captures 3 s apart are identical (the picture is still) and writes OUT.png.
// Everything by DEADLINE_S seconds from the start, or exit 1 with what was last seen.
import fs from "node:fs";

const [port, url, out, W, H, deadlineS, settleS] = process.argv.slice(2);
const t0 = Date.now();
const deadline = t0 + Number(deadlineS) * 1000;
const elapsed = () => `${Math.round((Date.now() - t0) / 1000)} s`;
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const fail = (msg) => {
  console.error(`foxglove-shot: ${msg} (after ${elapsed()})`);
  process.exit(1);
};
const say = (msg) => console.error(`foxglove-shot: ${msg} (${elapsed()})`);

let page;
while (!page) {
  if (Date.now() > deadline) fail("Chromium has no page to drive");
  try {
    const targets = await (await fetch(`http://127.0.0.1:${port}/json`)).json();
    page = targets.find((t) => t.type === "page");
  } catch {}
  if (!page) await sleep(500);
}
const ws = new WebSocket(page.webSocketDebuggerUrl);
await new Promise((resolve, reject) => {
  ws.addEventListener("open", resolve);
  ws.addEventListener("error", () => reject(new Error("no DevTools connection")));
}).catch((e) => fail(e.message));
let id = 0;
const pending = new Map();
const errors = [];
ws.addEventListener("message", (ev) => {
  const m = JSON.parse(ev.data);
  if (m.id && pending.has(m.id)) {
    pending.get(m.id)(m);
    pending.delete(m.id);
  } else if (m.method === "Runtime.exceptionThrown") {
    errors.push(m.params.exceptionDetails?.exception?.description ?? m.params.exceptionDetails?.text);
  } else if (m.method === "Runtime.consoleAPICalled" && m.params.type === "error") {
    errors.push(m.params.args.map((a) => a.value ?? a.description ?? "").join(" ").slice(0, 300));
  }
});
let done = false;
ws.addEventListener("close", () => done || fail("Chromium closed the DevTools connection"));
const send = (method, params = {}) => new Promise((resolve) => {
  const i = ++id;
  pending.set(i, resolve);
  ws.send(JSON.stringify({ id: i, method, params }));
});
const evaluate = async (expression) =>
  (await send("Runtime.evaluate", { expression, returnByValue: true })).result?.result?.value;

await send("Runtime.enable");
await send("Emulation.setDeviceMetricsOverride",
           { width: Number(W), height: Number(H), deviceScaleFactor: 1, mobile: false });
await send("Page.navigate", { url });

// The event log's lines read "[LEVEL][time][name]: message"; the supervisor logs every run's
// retrievals, so its name in the page text means the log panel, hence the source, is loaded.
const READY = 'document.body.innerText.includes("supervisor]")';
for (;;) {
  if (await evaluate(READY)) break;
  if (await evaluate('document.title === "HOST ERROR"')) fail(`the page failed: ${errors.join("; ")}`);
  if (Date.now() > deadline) {
    const text = (await evaluate("document.body.innerText")) ?? "";
    fail(`the data did not load; the page says: ${text.replace(/\s+/g, " ").slice(0, 300)}` +
         (errors.length ? `; errors: ${errors.slice(0, 3).join("; ")}` : ""));
  }
  await sleep(1000);
}
say("the data is loaded");
await sleep(Math.min(Number(settleS) * 1000, Math.max(0, deadline - Date.now())));
let last;
for (;;) {
  const shot = (await send("Page.captureScreenshot", { format: "png" })).result?.data;
  if (!shot) fail("Chromium returned no screenshot");
  if (shot === last) {
    fs.writeFileSync(out, Buffer.from(shot, "base64"));
    say(`wrote ${out}`);
    break;
  }
  if (Date.now() > deadline) fail("the picture was still changing at the deadline");
  last = shot;
  await sleep(3000);
}
done = true;
ws.close();
process.exit(0);
