#!/usr/bin/env node
// DEV ONLY: a stand-in for `formica studio` while the web app is written, NOT the server
// (that is studio/server/ in C++). It serves dist/ and docs/studio-api.md's API by
// playing back a run that `formica run` recorded, so the page has something to draw.
//   node dev/mock-server.mjs PROJECT_DIR FORMICA_BINARY [PORT]
import { spawnSync } from "node:child_process";
import fs from "node:fs";
import http from "node:http";
import path from "node:path";
import { fileURLToPath } from "node:url";

const [dir, formica, portArg] = process.argv.slice(2);
const dist = path.join(path.dirname(fileURLToPath(import.meta.url)), "..", "dist");
const runs = new Map();
let nextId = 1;

function walk(d, out = []) {
  for (const e of fs.readdirSync(d, { withFileTypes: true })) {
    if (e.name.startsWith(".") || e.name === "build" || e.name === "node_modules" || e.name === "out") continue;
    const p = path.join(d, e.name);
    if (e.isDirectory()) walk(p, out);
    else if (/\.(scenario|diagram)\.json$/.test(e.name)) out.push(path.relative(dir, p));
  }
  return out;
}

function project() {
  return {
    dir: path.resolve(dir),
    files: walk(dir).sort().map((p) => {
      let j = {};
      try { j = JSON.parse(fs.readFileSync(path.join(dir, p), "utf8")); } catch { /* shown as is */ }
      return { path: p, kind: p.endsWith(".scenario.json") ? "scenario" : "diagram", name: j.name ?? p, doc: j.doc ?? "", errors: 0, warnings: 0, diagnostics: [] };
    }),
  };
}

function record(scenario) {
  const spec = JSON.parse(fs.readFileSync(path.join(dir, scenario), "utf8"));
  const out = path.join(dir, "out", "studio", spec.name);
  const r = spawnSync(formica, ["run", path.join(dir, scenario), "--out", out, "--quiet"], { encoding: "utf8" });
  if (r.status !== 0) throw new Error(r.stderr || "formica run failed");
  const rows = fs.readFileSync(path.join(out, "trajectory.csv"), "utf8").trim().split("\n").slice(1).map((l) => l.split(","));
  const events = fs.readFileSync(path.join(out, "events.jsonl"), "utf8").trim().split("\n").filter(Boolean).map((l) => JSON.parse(l));
  const times = [...new Set(rows.map((r) => +r[0]))];
  const byTime = new Map(times.map((t) => [t, []]));
  for (const r of rows) byTime.get(+r[0]).push(r);
  const base = path.dirname(scenario);
  const header = {
    scenario: scenario, duration: spec.duration, control_period: 0.1,
    robots: spec.robots.map((r) => ({ name: r.name, colour: r.colour, diagram: path.join(base, r.diagram) })),
    obstacles: (spec.world?.obstacles ?? []).map((o) => ({ name: o.name, shape: o.shape, length: o.length ?? 0, width: o.width ?? 0, radius: o.radius ?? 0, x: o.pose?.x ?? 0, z: o.pose?.z ?? 0, heading: ((o.pose?.heading_deg ?? 0) * Math.PI) / 180, movable: !!o.mass })),
    operator: spec.operator ? { robot: spec.operator.robot, live: !!spec.operator.live, buttons: ["square", "line"] } : null,
  };
  return { header, times, byTime, events };
}

function frameOf(run) {
  const i = Math.min(run.i, run.rec.times.length - 1);
  const t = run.rec.times[i];
  const n = (s) => (s === "" ? null : +s);
  const robots = run.rec.byTime.get(t).map((r) => ({ x: +r[2], z: +r[3], heading: +r[4], formation: r[7] || null, target_x: n(r[8]), target_z: n(r[9]), error: n(r[10]) }));
  const wires = { "tick.tick": t, "stick.forward": 0.5, "look.ahead": robots[0].z > 6 && robots[0].z < 14, "speed.out": 0.5 + 0.1 * Math.sin(t) };
  return { t, rtf: run.state === "running" ? run.speed || 50 : 0, state: run.state, speed: run.speed, robots, obstacles: [], laser: null, wires };
}

function advance(run, steps) {
  const end = run.rec.times.length - 1;
  for (let k = 0; k < steps && run.i < end; k++) {
    run.i++;
    const t = run.rec.times[run.i];
    while (run.e < run.rec.events.length && run.rec.events[run.e].t <= t) send(run, "event", run.rec.events[run.e++]);
  }
  if (run.i >= end) run.state = "finished";
}

function send(run, ev, data) {
  for (const c of run.clients) c.write(`event: ${ev}\ndata: ${JSON.stringify(data)}\n\n`);
}

setInterval(() => {
  for (const run of runs.values()) {
    if (run.state === "running") advance(run, run.speed === 0 ? 30 : Math.max(1, Math.round((run.speed * 33) / 100)));
    send(run, "frame", frameOf(run));
  }
}, 33);

function body(req) {
  return new Promise((res) => {
    let s = "";
    req.on("data", (c) => (s += c));
    req.on("end", () => res(s ? JSON.parse(s) : {}));
  });
}

const json = (res, code, v) => { res.writeHead(code, { "Content-Type": "application/json" }); res.end(JSON.stringify(v)); };

async function api(req, res, url) {
  const p = url.pathname;
  if (p === "/api/project") return json(res, 200, project());
  if (p === "/api/file") {
    const f = path.join(dir, url.searchParams.get("path") ?? "");
    if (!fs.existsSync(f)) return json(res, 404, { error: "no such file" });
    res.writeHead(200, { "Content-Type": "text/plain" });
    return res.end(fs.readFileSync(f));
  }
  if (p === "/api/runs" && req.method === "POST") {
    const b = await body(req);
    try {
      const id = nextId++;
      runs.set(id, { id, rec: record(b.scenario), i: 0, e: 0, state: b.play ? "running" : "paused", speed: b.speed ?? 1, clients: new Set() });
      return json(res, 201, { id });
    } catch (e) { return json(res, 422, { error: String(e.message), diagnostics: [] }); }
  }
  const m = p.match(/^\/api\/runs\/(\d+)\/(\w+)/);
  const run = m && runs.get(+m[1]);
  if (!run) return json(res, 404, { error: "no such run" });
  if (m[2] === "stream") {
    res.writeHead(200, { "Content-Type": "text/event-stream", "Cache-Control": "no-cache" });
    res.write(`event: header\ndata: ${JSON.stringify(run.rec.header)}\n\n`);
    for (let k = 0; k < run.e; k++) res.write(`event: event\ndata: ${JSON.stringify(run.rec.events[k])}\n\n`);
    run.clients.add(res);
    req.on("close", () => run.clients.delete(res));
    return;
  }
  const b = await body(req);
  if (m[2] === "control") {
    if (b.action === "play") run.state = "running";
    if (b.action === "pause") { run.state = "paused"; send(run, "paused", { t: run.rec.times[run.i], reason: "user" }); }
    if (b.action === "step" || b.action === "step_wave") advance(run, 1);
    if (b.action === "speed") run.speed = b.value;
    if (b.action === "stop") run.state = "finished";
    return json(res, 200, {});
  }
  if (m[2] === "breakpoints") {
    run.state = "paused";
    const t = run.rec.times[run.i];
    setTimeout(() => send(run, "paused", { t, reason: "breakpoint", breakpoint: { ...b, values: frameOf(run).wires } }), 500);
    return json(res, 201, { id: 1 });
  }
  if (m[2] === "operator") { console.log("operator", JSON.stringify(b)); return json(res, 200, {}); }
  return json(res, 404, { error: "unknown" });
}

const types = { ".html": "text/html", ".js": "text/javascript", ".css": "text/css" };
http.createServer((req, res) => {
  const url = new URL(req.url, "http://x");
  if (url.pathname.startsWith("/api/")) return void api(req, res, url).catch((e) => json(res, 500, { error: String(e) }));
  const f = path.join(dist, url.pathname === "/" ? "index.html" : url.pathname);
  if (!f.startsWith(dist) || !fs.existsSync(f)) { res.writeHead(404); return res.end(); }
  res.writeHead(200, { "Content-Type": types[path.extname(f)] ?? "application/octet-stream" });
  res.end(fs.readFileSync(f));
}).listen(+(portArg ?? 8765), "127.0.0.1", function () {
  console.log(`http://127.0.0.1:${this.address().port}/?token=dev`);
});
