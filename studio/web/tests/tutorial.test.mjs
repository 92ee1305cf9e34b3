// Tutorial 5 in the studio (issue 16, docs/tutorials.md), as a student does it: run the
// go-to-point scenario, open its diagram, raise the steering gain of the PID block in the
// inspector, save, run again, and see the robot swing further past the bearing. The
// overshoot is measured on each run's trajectory.csv, as tests/cli/tutorials_test.cpp
// measures it. Screenshots go to build/studio-screens/.
import assert from "node:assert/strict";
import fs from "node:fs";
import path from "node:path";
import { after, before, describe, test } from "node:test";
import { openBrowser, openStudioPage, projectCopy, repo, runScenario, screenshot, speedMaxAndPlay, startStudio, waitFor } from "./lib.mjs";

let dir;
let studio;
let browser;

before(async () => {
  dir = projectCopy();
  // The READMEs link their blocks to docs/blocks.md, as in the repository.
  fs.mkdirSync(path.join(dir, "docs"));
  fs.copyFileSync(path.join(repo, "docs", "blocks.md"), path.join(dir, "docs", "blocks.md"));
  studio = await startStudio(dir);
  browser = await openBrowser();
});

after(async () => {
  await browser?.close();
  await studio?.stop();
  if (dir) fs.rmSync(dir, { recursive: true, force: true });
});

const rel = "diagrams/tutorials/05-go-to-a-point/go-to-point.diagram.json";

/** Degrees r1 turned past 90 (due east), in the sense it turned from its start heading. */
function overshoot(csv) {
  const lines = fs.readFileSync(csv, "utf8").trim().split("\n");
  const head = lines[0].split(",");
  const col = (n) => head.indexOf(n);
  const wrap = (a) => Math.atan2(Math.sin(a), Math.cos(a));
  const rows = lines.slice(1).map((l) => l.split(",")).filter((c) => c[col("robot")] === "r1");
  const target = Math.PI / 2;
  const sense = wrap(target - Number(rows[0][col("heading")])) >= 0 ? 1 : -1;
  let worst = 0;
  for (const c of rows) worst = Math.max(worst, sense * wrap(Number(c[col("heading")]) - target));
  return (worst * 180) / Math.PI;
}

/** Runs the go-to-point scenario to its end; the trajectory.csv of the run's folder. */
async function runToTheEnd(page, seen) {
  await page.locator('.tab[data-tab=""]').click();
  await runScenario(page, "go-to-point");
  await speedMaxAndPlay(page);
  await waitFor(page, () => window.__formica.state === "finished", undefined, 120000);
  const runs = path.join(dir, "out", "studio");
  const fresh = fs.readdirSync(runs).filter((f) => f.startsWith("go-to-point") && !seen.has(f));
  assert.equal(fresh.length, 1, `one new run folder: ${fresh.join(" ")}`);
  seen.add(fresh[0]);
  return path.join(runs, fresh[0], "trajectory.csv");
}

describe("tutorial 5 in the studio", () => {
  test("its README opens beside the world, with its pictures, and its block links go to the catalog", async () => {
    const { page, errors } = await openStudioPage(browser, studio.url);
    const folder = page.locator('.folder[data-folder="diagrams/tutorials/05-go-to-a-point"]').first();
    await folder.locator(".readme-link").click();
    const readme = page.locator('[data-testid=readme][data-path="diagrams/tutorials/05-go-to-a-point/README.md"]');
    await readme.locator("h1", { hasText: "Tutorial 5: go to a point" }).waitFor();
    // Its two pictures, the diagram and the trajectory, come from the project folder.
    const images = readme.locator("img");
    assert.equal(await images.count(), 2);
    for (let i = 0; i < 2; ++i) {
      await waitFor(page, ([sel, n]) => document.querySelectorAll(sel)[n]?.naturalWidth > 0, ['[data-testid=readme] img', i]);
    }
    await screenshot(page, "49-tutorial5-readme");
    // The diagram's picture opens the diagram in the editor.
    await images.first().click();
    await waitFor(page, (x) => window.__formica.editor.tabs.some((t) => t.path === x && t.nodes > 0), rel);
    await page.locator('.tab[data-tab="diagrams/tutorials/05-go-to-a-point/README.md"]').click();
    // A block's link opens the catalog at the block's heading.
    await readme.locator("a", { hasText: "control.pid" }).click();
    const catalog = page.locator('[data-testid=readme][data-path="docs/blocks.md"]');
    await catalog.locator("#controlpid").waitFor();
    await waitFor(page, () => {
      const h = document.querySelector('[data-path="docs/blocks.md"] #controlpid');
      const r = h?.getBoundingClientRect();
      return !!r && r.top >= 0 && r.top < window.innerHeight;
    });
    assert.equal(await page.locator('.tab[data-tab="docs/blocks.md"]').count(), 1);
    await screenshot(page, "49-tutorial5-catalog");
    // The README's scenario link runs it in the world tab.
    await page.locator('.tab[data-tab="diagrams/tutorials/05-go-to-a-point/README.md"]').click();
    await readme.locator("a", { hasText: "go-to-point.scenario.json" }).click();
    await waitFor(page, () => window.__formica.mode === "live" && window.__formica.robots.length === 1);
    assert.ok(await page.locator(".world-tab").isVisible());
    assert.deepEqual(errors, []);
    await page.close();
  });

  test("the gain raised in the inspector: the robot overshoots more", async () => {
    const { page, errors } = await openStudioPage(browser, studio.url);
    await page.locator(".file.scenario").first().waitFor();
    // The run folders already there (the README test ran the scenario too).
    const runs = path.join(dir, "out", "studio");
    const seen = new Set(fs.existsSync(runs) ? fs.readdirSync(runs) : []);
    const before = overshoot(await runToTheEnd(page, seen));
    // The diagram opens with its view, the PID block selected, kp from "$kp" to 3.2.
    await page.locator(`.file.diagram .file-name[data-path="${rel}"]`).click();
    await waitFor(page, (x) => window.__formica.editor.tabs.some((t) => t.path === x && t.nodes > 0 && t.checked > 0), rel);
    const ed = page.locator(`[data-testid=editor][data-path="${rel}"]`);
    await ed.locator('.react-flow__node[data-id="steer"]').click();
    await ed.locator("[data-testid=inspector]").waitFor();
    const kp = ed.locator("[data-testid=param-kp]");
    assert.equal(await kp.inputValue(), "$kp");
    await kp.click();
    await kp.fill("3.2");
    await kp.press("Tab");
    await waitFor(page, (x) => window.__formica.editor.tabs.find((t) => t.path === x).dirty, rel);
    await screenshot(page, "50-tutorial5-kp");
    await ed.locator("[data-testid=save]").click();
    await waitFor(page, (x) => window.__formica.editor.tabs.find((t) => t.path === x).lastSave, rel);
    assert.match(fs.readFileSync(path.join(dir, rel), "utf8"), /"kp": 3\.2/);
    const after = overshoot(await runToTheEnd(page, seen));
    console.log(`tutorial 5: heading overshoot ${before.toFixed(1)} degrees with kp = 1.6, ${after.toFixed(1)} with 3.2`);
    // tests/cli/tutorials_test.cpp's double-kp change: measured 12.9 -> 30.3 degrees.
    assert.ok(before > 5 && after > 2 * before, `${before} -> ${after}`);
    assert.deepEqual(errors, []);
  });
});
