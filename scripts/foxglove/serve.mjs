// A static file server for scripts/foxglove-shot, on 127.0.0.1 only, with HTTP Range requests
// (Foxglove's remote-file source reads the MCAP by ranges). Usage: node serve.mjs ROOT PORTFILE
// It listens on a free port and writes that port to PORTFILE once it is listening.
import fs from "node:fs";
import http from "node:http";
import path from "node:path";

const root = path.resolve(process.argv[2]);
const portFile = process.argv[3];
const types = { ".html": "text/html", ".js": "text/javascript", ".json": "application/json",
  ".wasm": "application/wasm", ".png": "image/png", ".ttf": "font/ttf" };
const server = http.createServer((req, res) => {
  let p;
  try {
    p = path.join(root, decodeURIComponent(new URL(req.url, "http://x").pathname));
  } catch {
    res.writeHead(400).end();
    return;
  }
  if (p !== root && !p.startsWith(root + path.sep)) return void res.writeHead(403).end();
  fs.stat(p, (err, st) => {
    if (err || !st.isFile()) return void res.writeHead(404).end();
    const h = { "Content-Type": types[path.extname(p)] ?? "application/octet-stream",
      "Accept-Ranges": "bytes", "Access-Control-Allow-Origin": "*",
      "Access-Control-Expose-Headers": "Accept-Ranges, Content-Range, Content-Length" };
    const m = /^bytes=(\d*)-(\d*)$/.exec(req.headers.range ?? "");
    let start = 0, end = st.size - 1, status = 200;
    if (m && (m[1] || m[2])) {
      start = m[1] ? Number(m[1]) : Math.max(0, st.size - Number(m[2]));
      end = m[1] && m[2] ? Math.min(Number(m[2]), st.size - 1) : st.size - 1;
      if (start > end) return void res.writeHead(416, { "Content-Range": `bytes */${st.size}` }).end();
      status = 206;
      h["Content-Range"] = `bytes ${start}-${end}/${st.size}`;
    }
    res.writeHead(status, { ...h, "Content-Length": end - start + 1 });
    if (req.method === "HEAD" || st.size === 0) return void res.end();
    fs.createReadStream(p, { start, end }).pipe(res);
  });
});
server.listen(0, "127.0.0.1", () => {
  fs.writeFileSync(portFile, String(server.address().port));
});
