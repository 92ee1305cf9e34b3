// Frame time of Formica Studio's world view in the browser, 64 robots against 4 (not part
// of ctest: a benchmark; docs/performance.md has its figures).
//   node bench/studio-fps.mjs [SECONDS]      (default 20 s of wall time per scenario)
// Writes two wander scenarios into a temporary project (the arena of
// bench/scenario_bench.cpp: an N-robot grid 3 m apart, walls, a pillar between every four
// robots), starts `formica studio` on it (build/cli/formica, or FORMICA_BIN), opens each in
// Debian's Chromium headless (playwright-core from studio/web/node_modules), plays it at
// x1 with the world view showing, and measures in the page: the intervals between
// requestAnimationFrame callbacks (median, p95, fps) and the stream's frames per second.
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { openBrowser, openStudioPage, repo, runScenario, startStudio, waitFor } from "../studio/web/tests/lib.mjs";

const seconds = Number(process.argv[2] ?? 20);

function arena(n) {
  const spacing = 3;
  const side = Math.ceil(Math.sqrt(n));
  const half = (spacing * side) / 2 + 1.5;
  const box = (name, x, z, length, width) => ({ name, shape: "box", length, width, height: 0.5, pose: { x, z } });
  const obstacles = [box("north", 0, half, 0.3, 2 * half), box("south", 0, -half, 0.3, 2 * half), box("east", -half, 0, 2 * half, 0.3), box("west", half, 0, 2 * half, 0.3)];
  for (let i = 0; i + 1 < side; i += 2)
    for (let j = 0; j + 1 < side; j += 2)
      obstacles.push({ name: `pillar${i}_${j}`, shape: "cylinder", radius: 0.3, height: 1, pose: { x: -half + 1.5 + spacing * (i + 0.5), z: -half + 1.5 + spacing * (j + 0.5) } });
  const robots = [];
  for (let k = 0; k < n; k++) {
    const start = { x: -half + 1.5 + spacing * (k % side), z: -half + 1.5 + spacing * Math.floor(k / side), heading_deg: Number(((0.7 * k * 180) / Math.PI).toFixed(2)) };
    robots.push({ name: `r${k}`, start, diagram: "../examples/wander.diagram.json" });
  }
  return { format: "formica-scenario/1", name: `fps${n}`, doc: `${n} robots wander (bench/studio-fps.mjs).`, duration: 600, seed: 7, world: { step: 0.01, obstacles }, robots };
}

const quantile = (xs, q) => {
  const s = [...xs].sort((a, b) => a - b);
  return s[Math.min(s.length - 1, Math.floor(q * s.length))];
};

async function measure(browser, url, n) {
  const { page, errors } = await openStudioPage(browser, url);
  await page.locator(".file.scenario").first().waitFor();
  await runScenario(page, `fps${n}`);
  await page.getByRole("button", { name: "×1", exact: true }).click();
  await page.getByRole("button", { name: "▶ Play" }).click();
  await waitFor(page, () => window.__formica.state === "running");
  await page.waitForTimeout(1000);
  const start = await page.evaluate(() => {
    const b = (window.__bench = { times: [], last: null, on: true });
    const tick = (now) => {
      if (b.last !== null) b.times.push(now - b.last);
      b.last = now;
      if (b.on) requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
    return { received: window.__formica.received, drawn: window.__formica.drawn, t: window.__formica.t, at: performance.now() };
  });
  await page.waitForTimeout(seconds * 1000);
  const end = await page.evaluate(() => {
    window.__bench.on = false;
    return { times: window.__bench.times, received: window.__formica.received, drawn: window.__formica.drawn, t: window.__formica.t, at: performance.now(), robots: window.__formica.robots.length };
  });
  await page.close();
  if (errors.length) throw new Error(`page errors: ${errors.join("\n")}`);
  const wall = (end.at - start.at) / 1000;
  const median = quantile(end.times, 0.5);
  return {
    robots: end.robots,
    wall,
    sim: end.t - start.t,
    median,
    p95: quantile(end.times, 0.95),
    fps: 1000 / median,
    rafPerS: end.times.length / wall,
    drawnPerS: (end.drawn - start.drawn) / wall,
    streamPerS: (end.received - start.received) / wall,
  };
}

const dir = fs.mkdtempSync(path.join(os.tmpdir(), "formica-studio-fps-"));
fs.cpSync(path.join(repo, "diagrams"), path.join(dir, "diagrams"), { recursive: true });
for (const n of [4, 64]) fs.writeFileSync(path.join(dir, "diagrams", "scenarios", `fps${n}.scenario.json`), JSON.stringify(arena(n), null, 1));
const studio = await startStudio(dir);
const browser = await openBrowser();
try {
  const r = {};
  for (const n of [4, 64]) {
    r[n] = await measure(browser, studio.url, n);
    const x = r[n];
    console.log(
      `${String(x.robots).padStart(2)} robots: frame time median ${x.median.toFixed(2)} ms, p95 ${x.p95.toFixed(2)} ms, ` +
        `${x.fps.toFixed(1)} fps (callbacks ${x.rafPerS.toFixed(1)}/s, world drawn ${x.drawnPerS.toFixed(1)}/s); stream ${x.streamPerS.toFixed(1)} frames/s; ` +
        `${x.sim.toFixed(1)} s simulated in ${x.wall.toFixed(1)} s`,
    );
  }
  console.log(`64 / 4 robots: median frame time x${(r[64].median / r[4].median).toFixed(2)}, stream frames/s x${(r[64].streamPerS / r[4].streamPerS).toFixed(2)}`);
} finally {
  await browser.close();
  await studio.stop();
  fs.rmSync(dir, { recursive: true, force: true });
}
