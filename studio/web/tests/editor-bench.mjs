// A benchmark of the diagram editor, not a test (run it by hand: `node tests/editor-bench.mjs`
// after the build; figures recorded in docs/performance.md): how long the follower takes to
// open and become interactive, and the frame rate while a 1,000-block diagram is panned and
// zoomed, in headless Chromium against the real `formica studio`.
import fs from "node:fs";
import path from "node:path";
import { formica, openBrowser, openStudioPage, projectCopy, startStudio, waitFor } from "./lib.mjs";
import { spawnSync } from "node:child_process";

const kBig = "diagrams/bench_1000.diagram.json";

/** A chain of 1,000 low-pass filters after a clock, on a grid of 25 columns. */
function bigDiagram() {
  const blocks = [{ id: "tick", type: "flow.clock", params: { period: 0.1 } }];
  const wires = [];
  const view = { tick: [0, 0] };
  for (let i = 0; i < 999; i++) {
    const id = `f${i}`;
    blocks.push({ id, type: "control.low_pass", params: { tau: 0.5 } });
    wires.push({ from: i ? `f${i - 1}.out` : "tick.tick", to: `${id}.in` });
    view[id] = [220 * ((i + 1) % 25), 140 * Math.floor((i + 1) / 25)];
  }
  return { format: "formica-diagram/1", name: "bench_1000", doc: "1,000 blocks for the editor's benchmark", blocks, wires, view };
}

async function frameRate(page, action) {
  await page.evaluate(() => {
    window.__bench = [];
    let last = performance.now();
    const f = (t) => {
      window.__bench.push(t - last);
      last = t;
      if (window.__bench.length < 100000) window.__benchId = requestAnimationFrame(f);
    };
    window.__benchId = requestAnimationFrame(f);
  });
  await action();
  const dt = await page.evaluate(() => {
    cancelAnimationFrame(window.__benchId);
    return window.__bench.slice(2);
  });
  const total = dt.reduce((a, b) => a + b, 0);
  const sorted = [...dt].sort((a, b) => a - b);
  return { fps: (1000 * dt.length) / total, p95: sorted[Math.floor(sorted.length * 0.95)], frames: dt.length };
}

const dir = projectCopy();
fs.writeFileSync(path.join(dir, kBig), JSON.stringify(bigDiagram(), null, 2) + "\n");
spawnSync(formica, ["fmt", path.join(dir, kBig)]);
const studio = await startStudio(dir);
const browser = await openBrowser();
try {
  const { page } = await openStudioPage(browser, studio.url);
  await page.locator(".file.diagram").first().waitFor();
  for (const rel of ["diagrams/follower.diagram.json", kBig]) {
    // Drawn: React Flow's nodes, or (a large diagram zoomed out) the canvas that stands for them.
    const drawn = (x) => {
      const ed = `[data-testid=editor][data-path="${x}"]`;
      const shown = document.querySelectorAll(`${ed} .react-flow__node`).length > 0 || !!document.querySelector(`${ed} [data-testid=far-canvas][data-drawn]`);
      return shown && window.__formica.editor.tabs.some((t) => t.path === x && t.nodes > 0);
    };
    // Timed in the page too, from the click event to the first frame that shows it (without
    // playwright's own round trips: its checks before the click, its polling after).
    await page.evaluate(
      ([x, f]) => {
        const shown = new Function(`return (${f})`)();
        const t = (window.__open = {});
        document.addEventListener("click", () => (t.click ??= performance.now()), { capture: true, once: true });
        const poll = () => {
          if (t.click !== undefined && t.drawn === undefined && shown(x)) t.drawn = performance.now() - t.click;
          if (t.click !== undefined && window.__formica.editor.tabs.some((q) => q.path === x && q.checked > 0)) t.checked = performance.now() - t.click;
          else requestAnimationFrame(poll);
        };
        requestAnimationFrame(poll);
      },
      [rel, drawn.toString()],
    );
    const t0 = Date.now();
    await page.locator(`.file.diagram .file-name[data-path="${rel}"]`).click();
    await waitFor(page, drawn, rel, 60000);
    const shown = Date.now() - t0;
    const checked = await waitFor(page, (x) => window.__formica.editor.tabs.some((t) => t.path === x && t.checked > 0), rel, 10000).then(
      () => Date.now() - t0,
      () => "never (no POST /api/check?)",
    );
    await waitFor(page, () => window.__open.checked !== undefined, undefined, 10000);
    const inPage = await page.evaluate(() => window.__open);
    const tab = await page.evaluate((x) => window.__formica.editor.tabs.find((t) => t.path === x), rel);
    console.log(`${rel}: ${tab.nodes} nodes, ${tab.edges} edges drawn (${tab.drawing}) in ${shown} ms; first check back at ${checked} ms (server ${tab.checkMs?.toFixed(1)} ms)`);
    console.log(`  in the page, from the click: drawn in ${inPage.drawn.toFixed(0)} ms, first check back at ${inPage.checked.toFixed(0)} ms`);
    const box = await page.locator(`[data-testid=editor][data-path="${rel}"] .react-flow__pane`).boundingBox();
    const cx = box.x + box.width / 2;
    const cy = box.y + box.height / 2;
    const pan = await frameRate(page, async () => {
      await page.mouse.move(cx, cy);
      await page.mouse.down();
      for (let i = 0; i < 120; i++) await page.mouse.move(cx + 200 * Math.sin(i / 10), cy + 120 * Math.cos(i / 10));
      await page.mouse.up();
    });
    const zoom = await frameRate(page, async () => {
      await page.mouse.move(cx, cy);
      for (let i = 0; i < 40; i++) {
        await page.mouse.wheel(0, i < 20 ? -120 : 120);
        await page.waitForTimeout(16);
      }
    });
    console.log(`  pan: ${pan.fps.toFixed(1)} fps (p95 frame ${pan.p95.toFixed(1)} ms, ${pan.frames} frames); zoom: ${zoom.fps.toFixed(1)} fps (p95 ${zoom.p95.toFixed(1)} ms)`);
  }
} finally {
  await browser.close();
  await studio.stop();
  fs.rmSync(dir, { recursive: true, force: true });
}
