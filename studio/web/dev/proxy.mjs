#!/usr/bin/env node
// DEV ONLY: serves this worktree's dist/ and passes /api to a running `formica studio`
// (its token added, Host and Origin made its own), to try the page on a server built
// elsewhere.   node dev/proxy.mjs 'http://127.0.0.1:PORT/?token=T' [LISTEN_PORT]
import fs from "node:fs";
import http from "node:http";
import path from "node:path";
import { fileURLToPath } from "node:url";

const target = new URL(process.argv[2]);
const token = target.searchParams.get("token");
const dist = path.join(path.dirname(fileURLToPath(import.meta.url)), "..", "dist");
const types = { ".html": "text/html", ".js": "text/javascript", ".css": "text/css" };

http.createServer((req, res) => {
  if (req.url.startsWith("/api/")) {
    const headers = { ...req.headers, host: target.host, "x-formica-token": token };
    if (headers.origin) headers.origin = target.origin;
    delete headers.referer;
    const up = http.request({ host: target.hostname, port: target.port, path: req.url, method: req.method, headers }, (r) => {
      res.writeHead(r.statusCode, r.headers);
      r.pipe(res);
    });
    up.on("error", (e) => { res.writeHead(502); res.end(String(e)); });
    req.pipe(up);
    res.on("close", () => up.destroy());
    return;
  }
  const u = new URL(req.url, "http://x");
  const f = path.join(dist, u.pathname === "/" ? "index.html" : u.pathname);
  if (!f.startsWith(dist) || !fs.existsSync(f)) { res.writeHead(404); return res.end(); }
  res.writeHead(200, { "Content-Type": types[path.extname(f)] ?? "application/octet-stream" });
  res.end(fs.readFileSync(f));
}).listen(+(process.argv[3] ?? 8766), "127.0.0.1", function () {
  console.log(`http://127.0.0.1:${this.address().port}/?token=${token}`);
});
