// Browser tests of Formica Studio against the real `formica studio` (node --test).
// Screenshots of each main view go to build/studio-screens/ (not in git).
import assert from "node:assert/strict";
import { spawnSync } from "node:child_process";
import fs from "node:fs";
import path from "node:path";
import { after, before, describe, test } from "node:test";
import { pathToFileURL } from "node:url";
import {
  dist,
  formica,
  openBrowser,
  openStudioPage,
  projectCopy,
  repo,
  runScenario,
  screenshot,
  speedMaxAndPlay,
  startStudio,
  state,
  waitFor,
} from "./lib.mjs";

let dir;
let studio;
let browser;

before(async () => {
  // FORMICA_STUDIO_URL and FORMICA_STUDIO_DIR: test a server that is already running.
  dir = process.env.FORMICA_STUDIO_DIR ?? projectCopy();
  studio = process.env.FORMICA_STUDIO_URL ? { url: process.env.FORMICA_STUDIO_URL, stop: async () => 0 } : await startStudio(dir);
  browser = await openBrowser();
});

after(async () => {
  await browser?.close();
  await studio?.stop();
  if (dir && !process.env.FORMICA_STUDIO_DIR) fs.rmSync(dir, { recursive: true, force: true });
});

const moved = (a, b) => Math.max(...a.robots.map((r, i) => Math.hypot(r.px - b.robots[i].px, r.py - b.robots[i].py)));

/** The trajectory.csv row of `robot` nearest to time t. */
function csvRow(file, robot, t) {
  const lines = fs.readFileSync(file, "utf8").trim().split("\n");
  const head = lines[0].split(",");
  let best = null;
  for (const l of lines.slice(1)) {
    const c = l.split(",");
    if (c[1] !== robot) continue;
    if (!best || Math.abs(+c[0] - t) < Math.abs(+best[0] - t)) best = c;
  }
  return Object.fromEntries(head.map((h, i) => [h, best[i]]));
}

async function setTimeline(page, t) {
  await page.locator("[data-testid=timeline]").evaluate((el, v) => {
    const set = Object.getOwnPropertyDescriptor(HTMLInputElement.prototype, "value").set;
    set.call(el, String(v));
    el.dispatchEvent(new Event("input", { bubbles: true }));
  }, t);
  await waitFor(page, (v) => Math.abs(window.__formica.t - v) < 0.02, t);
}

describe("the paper scenario, live", () => {
  let page;
  let errors;
  let requests;
  before(async () => {
    ({ page, errors, requests } = await openStudioPage(browser, studio.url));
  });

  test("the project lists the scenarios with their doc", async () => {
    await page.locator(".file.scenario").first().waitFor();
    const names = await page.locator(".file.scenario .file-name").allTextContents();
    assert.ok(names.includes("▶ paper"), `scenarios listed: ${names.join(", ")}`);
    const doc = await page.locator(".file.scenario", { hasText: "▶ paper" }).locator(".doc").textContent();
    assert.match(doc, /four Pioneer 3-DX/);
    await screenshot(page, "1-project");
  });

  test("the files are grouped by folder, fold, and the filter finds a tutorial", async () => {
    const scenarios = page.locator("section", { has: page.locator("h3", { hasText: "Scenarios" }) });
    const folder = (name) => scenarios.locator(`.folder[data-folder="${name}"]`);
    await folder("diagrams/scenarios").waitFor();
    assert.ok(await folder("diagrams/tutorials/05-go-to-a-point").locator(".file-name", { hasText: "go-to-point" }).count());
    // Folding hides the folder's files, unfolding shows them again.
    await folder("diagrams/scenarios").locator(".folder-name").click();
    assert.equal(await folder("diagrams/scenarios").locator(".file").count(), 0);
    await folder("diagrams/scenarios").locator(".folder-name").click();
    assert.ok((await folder("diagrams/scenarios").locator(".file").count()) > 10);
    // Every word of the filter, in a name, a folder or a doc.
    await page.getByLabel("filter the files").fill("tutorials/05");
    const kept = await page.locator(".file.scenario .file-name").allTextContents();
    assert.deepEqual(kept, ["▶ go-to-point"]);
    await screenshot(page, "1-project-filter");
    await page.getByLabel("filter the files").fill("no such file at all");
    await page.locator(".project .hint", { hasText: "no file matches" }).waitFor();
    await page.getByLabel("filter the files").fill("");
    assert.ok((await page.locator(".file.scenario").count()) > 30);
  });

  test("run at full speed: the robots' drawn positions change", async () => {
    await runScenario(page, "paper");
    const s0 = await state(page);
    assert.equal(s0.robots.length, 4);
    await speedMaxAndPlay(page);
    await waitFor(page, () => window.__formica.t > 8);
    const s1 = await state(page);
    assert.ok(s1.robots[0].z - s0.robots[0].z > 2, `the leader drove from z ${s0.robots[0].z} to ${s1.robots[0].z}`);
    assert.ok(moved(s0, s1) > 5, `drawn positions moved by ${moved(s0, s1)} px`);
    await screenshot(page, "2-live-world");
    await waitFor(page, () => window.__formica.state === "finished", undefined, 120000);
  });

  test("the formation goes to line in the UI (a second run, at x10)", async () => {
    await runScenario(page, "paper");
    await page.getByRole("button", { name: "×10" }).click();
    await page.getByRole("button", { name: "▶ Play" }).click();
    await page.locator("[data-testid=formation-leader]", { hasText: /^line$/ }).waitFor({ timeout: 60000 });
    const s = await state(page);
    assert.equal(s.formation.leader, "line");
    assert.ok(s.events.some((e) => e.kind === "formation" && e.formation === "line"), "a formation event to line is in the log");
    await page.locator("[data-testid=events] .ev-formation", { hasText: "line" }).first().waitFor();
    await screenshot(page, "3-formation-line");
  });

  test("a robot's diagram opens read-only, sub-diagrams open on a click", async () => {
    await page.locator("[data-robot=leader]").click();
    await page.locator(".react-flow__node").nth(10).waitFor();
    const nodes = await page.locator(".react-flow__node").count();
    assert.ok(nodes >= 21, `the leader's diagram shows ${nodes} nodes`);
    // dispatchEvent: the node may lie outside the part of the graph in view.
    await page.locator(".react-flow__node", { hasText: "own_pose" }).first().dispatchEvent("click");
    await page.locator(".breadcrumb", { hasText: "me" }).waitFor();
    await screenshot(page, "4-sub-diagram");
    await page.locator(".breadcrumb a").first().dispatchEvent("click");
    await page.locator(".react-flow__node", { hasText: "stick" }).waitFor();
    await screenshot(page, "5-robot-diagram");
  });

  test("the run finishes, nothing was loaded from the network, no page error", async () => {
    await page.getByRole("button", { name: "max" }).click();
    await waitFor(page, () => window.__formica.state === "finished", undefined, 120000);
    const outside = requests.filter((u) => !u.startsWith("http://127.0.0.1:") && !u.startsWith("data:"));
    assert.deepEqual(outside, []);
    assert.deepEqual(errors, []);
  });
});

describe("breakpoints and wire values", () => {
  test("a 'becomes true' breakpoint on the leader's look-out wire stops the run; step_wave says whose wave", async () => {
    const { page, errors } = await openStudioPage(browser, studio.url);
    await page.locator(".file.scenario").first().waitFor();
    await runScenario(page, "paper");
    await page.locator("[data-robot=leader]").click();
    await page.locator(".react-flow__node").nth(10).waitFor();
    // The form lists the server's probe names: pick the look-out's "ahead" in it.
    const wires = await page.locator("[data-testid=bp-wire] option").allTextContents();
    const ahead = wires.find((w) => /^look[^/]*\.ahead$/.test(w));
    assert.ok(ahead, `a probe look*.ahead among ${wires.length}: ${wires.slice(0, 12).join(", ")}`);
    await page.locator("[data-testid=bp-wire]").selectOption(ahead);
    await page.locator("[data-testid=bp-condition]").selectOption("becomes_true");
    await page.locator("[data-testid=bp-add]").click();
    await page.locator("[data-testid=bp-list] li", { hasText: ahead }).waitFor();
    await speedMaxAndPlay(page);
    await page.locator("[data-testid=bp-hit-value]").waitFor({ timeout: 60000 });
    await waitFor(page, () => window.__formica.state === "paused");
    const s = await state(page);
    console.log(`stopped at ${s.paused.wire} = ${JSON.stringify(s.paused.value)} at t = ${s.t.toFixed(3)} s (wave ${s.paused.wave})`);
    assert.equal(s.paused.reason, "breakpoint");
    assert.equal(s.paused.wire, ahead);
    assert.ok(s.t > 0 && s.t < 70, `stopped at t = ${s.t}`);
    assert.equal(await page.locator("[data-testid=bp-hit-value]").textContent(), "true");
    assert.equal((await page.locator("[data-testid=bp-hit-wire]").textContent()).trim(), `leader ${ahead}`);
    // The wire is drawn highlighted, labelled with its value; other wires carry values too.
    await page.locator(".react-flow__edge.wire.hit").first().waitFor();
    const labels = await page.locator(".react-flow__edge-textwrapper").allTextContents();
    assert.ok(labels.filter((l) => l.trim()).length >= 10, `edge labels: ${labels.join(" | ")}`);
    await screenshot(page, "10-breakpoint-hit");
    await page.getByRole("button", { name: "Step wave" }).click();
    await page.locator("[data-testid=paused-wave]", { hasText: "wave of" }).waitFor();
    const w = await state(page);
    assert.equal(w.paused.reason, "wave");
    const text = await page.locator("[data-testid=paused-wave]").textContent();
    console.log(text);
    assert.match(text, new RegExp(`^paused: wave of ${w.paused.robot} at t = `));
    assert.ok(w.paused.t >= s.t - 1e-9, `the wave at t = ${w.paused.t}, after the hit at ${s.t}`);
    // Removed, the breakpoint stops nothing: the run plays to its end (and its folder,
    // the newest of the paper's, is whole for the replay test).
    await page.locator("[data-testid=bp-list] li button").first().click();
    await page.locator("[data-testid=bp-list] li").first().waitFor({ state: "detached" });
    await page.getByRole("button", { name: "▶ Play" }).click();
    await waitFor(page, () => window.__formica.state === "finished", undefined, 120000);
    assert.ok((await state(page)).t > 69, "the run reached its end");
    assert.deepEqual(errors, []);
  });
});

describe("replay of a run folder", () => {
  test("open the paper's folder and scrub: the page shows the recorded poses", async () => {
    const { page, errors } = await openStudioPage(browser, studio.url);
    // Newest first: the paper's latest run.
    const folder = page.locator("[data-run]", { hasText: "paper" }).first();
    await folder.waitFor();
    const run = await folder.getAttribute("data-run");
    await folder.click();
    await waitFor(page, () => window.__formica.mode === "replay" && window.__formica.robots.length === 4);
    const csv = path.join(dir, run, "trajectory.csv");
    for (const t of [10, 40]) {
      await setTimeline(page, t);
      await page.waitForTimeout(100);
      const s = await state(page);
      const row = csvRow(csv, "leader", t);
      assert.ok(Math.abs(s.robots[0].z - +row.z) < 0.06, `at t=${t} the leader is drawn at z ${s.robots[0].z}, recorded ${row.z}`);
      assert.ok(Math.abs(s.robots[0].x - +row.x) < 0.06, `at t=${t} the leader is drawn at x ${s.robots[0].x}, recorded ${row.x}`);
      await screenshot(page, `6-replay-t${t}`);
    }
    await page.getByRole("button", { name: "×100" }).click();
    await setTimeline(page, 0);
    await page.getByRole("button", { name: "▶ Play" }).click();
    await waitFor(page, () => window.__formica.t > 20, undefined, 5000);
    assert.deepEqual(errors, []);
  });
});

describe("report.html", () => {
  test("the viewer replays a run inlined in a file:// page, with no network", async () => {
    const out = path.join(dir, "out", "report-test");
    const r = spawnSync(formica, ["run", path.join(dir, "diagrams", "scenarios", "paper.scenario.json"), "--out", out, "--quiet"], { encoding: "utf8" });
    assert.equal(r.status, 0, r.stderr);
    // `formica run --out` writes the page itself (cli/report.h), with the bundle the build made.
    const file = path.join(out, "report.html");
    assert.ok(fs.existsSync(file), `formica run --out wrote no report.html: ${r.stderr}`);
    const { page, errors, requests } = await openStudioPage(browser, pathToFileURL(file).href);
    await waitFor(page, () => window.__formica.mode === "replay" && window.__formica.robots.length === 4);
    const at = {};
    for (const t of [5, 30]) {
      await setTimeline(page, t);
      await page.waitForTimeout(100);
      at[t] = (await state(page)).robots[0];
      const row = csvRow(path.join(out, "trajectory.csv"), "leader", t);
      assert.ok(Math.abs(at[t].z - +row.z) < 0.06, `at t=${t}: drawn z ${at[t].z}, recorded ${row.z}`);
    }
    assert.ok(Math.abs(at[30].py - at[5].py) > 20, `the leader is drawn at y ${at[5].py}, then ${at[30].py}`);
    await page.locator("[data-testid=summary]").waitFor();
    // A picture of every diagram the run used, inline: the leader's and the follower's at least.
    const pictures = await page.locator("#report-diagrams figure svg").count();
    assert.ok(pictures >= 2, `${pictures} diagram pictures`);
    await screenshot(page, "7-report-html");
    assert.deepEqual(requests.filter((u) => !u.startsWith("file://") && !u.startsWith("data:")), []);
    assert.deepEqual(errors, []);
  });
});

const driveScenario = path.join(repo, "diagrams", "scenarios", "drive.scenario.json");

describe("the live operator", { skip: !fs.existsSync(driveScenario) && "no diagrams/scenarios/drive.scenario.json" }, () => {
  test("the keyboard drives the leader: up and left turn it left; the line button switches the formation", async (t) => {
    const { page, errors } = await openStudioPage(browser, studio.url);
    await page.locator(".file.scenario").first().waitFor();
    await runScenario(page, "drive");
    const op = (await state(page)).operator;
    if (!op?.live) return t.skip(`the server's header gives no live operator for drive (${JSON.stringify(op)})`);
    await page.locator("[data-testid=operator]").waitFor();
    await page.getByRole("button", { name: "▶ Play" }).click();
    await waitFor(page, () => window.__formica.state === "running");
    const s0 = await state(page);
    await page.locator("[data-testid=world]").click({ position: { x: 5, y: 5 } });
    await page.keyboard.down("ArrowUp");
    await page.keyboard.down("ArrowLeft");
    await page.waitForTimeout(2500);
    await screenshot(page, "8-operator-driving");
    await page.keyboard.up("ArrowLeft");
    await page.keyboard.up("ArrowUp");
    const s1 = await state(page);
    const turned = s1.robots[0].heading - s0.robots[0].heading;
    assert.ok(turned > 0.2, `the leader turned left by ${turned} rad`);
    assert.ok(Math.hypot(s1.robots[0].x - s0.robots[0].x, s1.robots[0].z - s0.robots[0].z) > 0.3, "and drove");
    const line = page.locator("[data-button=line]");
    await line.dispatchEvent("pointerdown");
    await page.waitForTimeout(300);
    await line.dispatchEvent("pointerup");
    await waitFor(page, () => window.__formica.events.some((e) => e.kind === "formation" && e.robot === "leader" && e.from === "square"), undefined, 20000);
    await page.locator("[data-testid=events] .ev-formation", { hasText: "leader" }).first().waitFor();
    await screenshot(page, "9-operator-line");
    assert.deepEqual(errors, []);
  });

  test("a gamepad drives the leader: its left stick up and to the left", async (t) => {
    // No gamepad can be plugged in here: the Gamepad API is given one whose stick is held
    // up and to the left, as the browser would report it.
    const initScript = () => {
      const pad = { id: "test pad", connected: true, axes: [-0.6, -1, 0, 0], buttons: [{ pressed: false }, { pressed: false }] };
      navigator.getGamepads = () => [pad];
    };
    const { page, errors } = await openStudioPage(browser, studio.url, { initScript });
    await page.locator(".file.scenario").first().waitFor();
    await runScenario(page, "drive");
    const op = (await state(page)).operator;
    if (!op?.live) return t.skip("no live operator for drive");
    await page.locator("[data-testid=operator]", { hasText: "test pad" }).waitFor();
    await page.getByRole("button", { name: "▶ Play" }).click();
    await waitFor(page, () => window.__formica.state === "running");
    const s0 = await state(page);
    await page.waitForTimeout(2500);
    const s1 = await state(page);
    const turned = s1.robots[0].heading - s0.robots[0].heading;
    assert.ok(turned > 0.2, `the leader turned left by ${turned} rad`);
    assert.ok(Math.hypot(s1.robots[0].x - s0.robots[0].x, s1.robots[0].z - s0.robots[0].z) > 0.3, "and drove");
    assert.deepEqual(errors, []);
  });
});
