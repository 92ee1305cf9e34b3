// docs/studio.md's walk-through ("the counter, from an empty canvas") followed in a real
// browser, as a student would: clicks, typing, drags from handle to handle. The page's
// window.__formica hook is only read. The saved file must pass `formica check` and count as
// the shipped diagrams/examples/counter.diagram.json counts. Also: a block dragged from the
// palette lands where it is dropped. Screenshots go to build/studio-screens/.
import assert from "node:assert/strict";
import { spawnSync } from "node:child_process";
import fs from "node:fs";
import path from "node:path";
import { after, before, describe, test } from "node:test";
import { formica, openBrowser, openStudioPage, projectCopy, screenshot, startStudio, waitFor } from "./lib.mjs";

let dir;
let studio;
let browser;

before(async () => {
  dir = projectCopy();
  studio = await startStudio(dir);
  browser = await openBrowser();
});

after(async () => {
  await browser?.close();
  await studio?.stop();
  if (dir) fs.rmSync(dir, { recursive: true, force: true });
});

const tabOf = (page, p) => page.evaluate((x) => JSON.parse(JSON.stringify(window.__formica.editor.tabs.find((t) => t.path === x) ?? null)), p);
const docOf = async (page, p) => JSON.parse((await tabOf(page, p)).text);

/** Waits for the next check reply of tab `p` after `n` replies (the edit's own check). */
async function checkedAfter(page, p, n) {
  await waitFor(page, ([x, k]) => (window.__formica.editor.tabs.find((t) => t.path === x)?.checked ?? 0) > k, [p, n]);
  await page.waitForTimeout(300); // the 150 ms pause, then a second reply if one was queued
}
const checks = async (page, p) => (await tabOf(page, p)).checked;

const handle = (ed, id, port, kind) => ed.locator(`.react-flow__node[data-id="${id}"] .react-flow__handle-${kind === "out" ? "right" : "left"}[data-handleid="${port}"]`);

/** Drags from an output handle to an input handle with the mouse, as a student would. */
async function dragWire(page, ed, from, to) {
  const a = await handle(ed, from[0], from[1], "out").boundingBox();
  const b = await handle(ed, to[0], to[1], "in").boundingBox();
  assert.ok(a, `${from.join(".")} is drawn`);
  assert.ok(b, `${to.join(".")} is drawn`);
  await page.mouse.move(a.x + a.width / 2, a.y + a.height / 2);
  await page.mouse.down();
  await page.waitForTimeout(300); // the server's answer on assignable types
  const steps = 12;
  for (let i = 1; i <= steps; i++) {
    await page.mouse.move(a.x + ((b.x - a.x) * i) / steps + a.width / 2, a.y + ((b.y - a.y) * i) / steps + a.height / 2);
    await page.waitForTimeout(20);
  }
  await page.waitForTimeout(150);
  await page.mouse.up();
  await page.waitForTimeout(100);
}

/** Drags block `id` by its title so that its top-left corner is at (x, y) on the page. */
async function moveBlock(page, ed, id, x, y) {
  const box = await ed.locator(`.react-flow__node[data-id="${id}"]`).boundingBox();
  await page.mouse.move(box.x + 20, box.y + 8);
  await page.mouse.down();
  for (let i = 1; i <= 12; i++) await page.mouse.move(box.x + 20 + ((x - box.x) * i) / 12, box.y + 8 + ((y - box.y) * i) / 12);
  await page.mouse.up();
  await page.waitForTimeout(100);
}

/** Drags palette entry `type` onto the canvas, dropped at the fractions (fx, fy) of its
 *  width and height, with the mouse (an HTML5 drag, as a student's). */
async function dragFromPalette(page, ed, type, fx, fy) {
  const item = await ed.locator(`.palette-item[data-type="${type}"]`).boundingBox();
  const canvas = await ed.locator(".editor-canvas").boundingBox();
  const to = { x: canvas.x + canvas.width * fx, y: canvas.y + canvas.height * fy };
  await page.mouse.move(item.x + item.width / 2, item.y + item.height / 2);
  await page.mouse.down();
  for (let i = 1; i <= 12; i++) await page.mouse.move(item.x + item.width / 2 + ((to.x - item.x - item.width / 2) * i) / 12, item.y + item.height / 2 + ((to.y - item.y - item.height / 2) * i) / 12);
  await page.mouse.up();
  return to;
}

/** Types `text` into a field of the inspector and clicks outside it (on the canvas). */
async function typeInto(ed, testid, text) {
  const f = ed.locator(`[data-testid=${testid}]`);
  await f.click();
  await f.fill(text);
  await f.press("Tab");
}

/** The `count` lines `formica run` prints for a diagram, over `seconds`. */
function counts(file, seconds) {
  const r = spawnSync(formica, ["run", file, "--duration", String(seconds)], { encoding: "utf8" });
  assert.equal(r.status, 0, `formica run ${file}: ${r.stdout}${r.stderr}`);
  return r.stdout.split("\n").filter((l) => /^t=\S+\s+count = /.test(l));
}

describe("the walk-through: the counter, from an empty canvas", () => {
  let page;
  let errors;
  const rel = "diagrams/my_counter.diagram.json";
  let ed;
  before(async () => {
    ({ page, errors } = await openStudioPage(browser, studio.url));
    await page.locator(".file.diagram").first().waitFor();
  });

  test("1. + New diagram, my_counter, the empty template: an empty canvas that checks", async () => {
    await page.getByRole("button", { name: "+ New diagram" }).click();
    const dialog = page.locator("[data-testid=new-dialog]");
    await dialog.getByRole("textbox", { name: "name" }).fill("my_counter");
    await dialog.locator("label.template", { hasText: /empty/i }).click();
    assert.equal(await dialog.locator("[data-template=empty]").isChecked(), true, "the empty template is picked");
    await screenshot(page, "40-walk-new-diagram");
    await dialog.getByRole("button", { name: "Create and open" }).click();
    await waitFor(page, (x) => window.__formica.editor.tabs.some((t) => t.path === x && t.checked > 0), rel);
    ed = page.locator(`[data-testid=editor][data-path="${rel}"]`);
    await ed.waitFor();
    assert.equal((await tabOf(page, rel)).nodes, 0, "an empty canvas");
    assert.match(await ed.locator("[data-testid=check-state]").textContent(), /✓ checks/);
    assert.ok(fs.existsSync(path.join(dir, rel)), "the file was created");
  });

  test("2. the diagram's variables: count, an int from 0", async () => {
    await ed.locator(".react-flow__pane").click({ position: { x: 200, y: 200 } });
    await ed.locator("[data-testid=diagram-inspector]").waitFor();
    const n = await checks(page, rel);
    const area = ed.locator("[data-testid=decl-variables]");
    await area.click();
    await area.fill('{"count": {"type": "int", "initial": 0}}');
    await ed.locator(".react-flow__pane").click({ position: { x: 200, y: 200 } });
    await checkedAfter(page, rel, n);
    const d = await docOf(page, rel);
    assert.deepEqual(d.variables, { count: { type: "int", initial: 0 } });
  });

  test("3. flow.clock dragged from the palette to the left of the canvas, its period 0.5 s", async () => {
    await ed.locator("[data-testid=palette-search]").fill("clock");
    await dragFromPalette(page, ed, "flow.clock", 0.08, 0.35);
    await ed.locator('.react-flow__node[data-id="clock"]').waitFor();
    // The first block of an empty canvas is brought to its middle: dragged to the left.
    await page.waitForTimeout(500);
    const canvas = await ed.locator(".editor-canvas").boundingBox();
    await moveBlock(page, ed, "clock", canvas.x + canvas.width * 0.03, canvas.y + canvas.height * 0.3);
    await typeInto(ed, "param-period", "0.5");
    await waitFor(page, (x) => JSON.parse(window.__formica.editor.tabs.find((t) => t.path === x).text).blocks[0]?.params?.period === 0.5, rel);
    await screenshot(page, "41-walk-clock");
  });

  test("4. flow.calculate, state.count + 1; unwired it is flagged; a typo shows its code and column", async () => {
    await ed.locator("[data-testid=palette-search]").fill("calculate");
    await dragFromPalette(page, ed, "flow.calculate", 0.4, 0.35);
    await ed.locator('.react-flow__node[data-id="calculate"]').waitFor();
    const typo = "state.count + * 1";
    let n = await checks(page, rel);
    await typeInto(ed, "param-expression", typo);
    await checkedAfter(page, rel, n);
    const shown = ed.locator("[data-testid=expr-diag]", { hasText: "column" }).first();
    await shown.waitFor();
    assert.equal(Number(await shown.getAttribute("data-column")), typo.indexOf("*") + 1);
    assert.match(await shown.textContent(), /error\[E05\d\] at column \d+/);
    await screenshot(page, "42-walk-typo");
    n = await checks(page, rel);
    await typeInto(ed, "param-expression", "state.count + 1");
    await checkedAfter(page, rel, n);
    const list = await ed.locator("[data-testid=diagnostics] li").allTextContents();
    console.log(`unwired: ${list.join(" | ")}`);
    assert.ok(list.length > 0, "the diagnostics list says what is missing");
    assert.ok(list.every((l) => !/^error/.test(l)), `the typo put right: ${list.join(" | ")}`);
  });

  test("5. flow.variable count; clock.tick -> calculate.in -> variable.set", async () => {
    await ed.locator("[data-testid=palette-search]").fill("variable");
    await dragFromPalette(page, ed, "flow.variable", 0.63, 0.2);
    await ed.locator('.react-flow__node[data-id="variable"]').waitFor();
    await typeInto(ed, "param-name", "count");
    await page.waitForTimeout(500);
    await dragWire(page, ed, ["clock", "tick"], ["calculate", "in"]);
    await dragWire(page, ed, ["calculate", "out"], ["variable", "set"]);
    await waitFor(page, (x) => window.__formica.editor.tabs.find((t) => t.path === x).edges === 2, rel);
    await screenshot(page, "43-walk-wired");
  });

  test("6. flow.if value % 3 == 0; the outputs count; if.then -> outputs.count; Ctrl+S; formica check passes", async () => {
    await ed.locator("[data-testid=palette-search]").fill("if");
    await screenshot(page, "44-walk-search-if");
    await dragFromPalette(page, ed, "flow.if", 0.63, 0.55);
    await ed.locator('.react-flow__node[data-id="if"]').waitFor();
    let n = await checks(page, rel);
    await typeInto(ed, "param-condition", "value % 3 == 0");
    await checkedAfter(page, rel, n);
    n = await checks(page, rel);
    await dragWire(page, ed, ["calculate", "out"], ["if", "in"]);
    await checkedAfter(page, rel, n);
    await handle(ed, "if", "then", "out").waitFor();
    await ed.locator(".react-flow__pane").click({ position: { x: 200, y: 500 } });
    const area = ed.locator("[data-testid=decl-outputs]");
    await area.click();
    await area.fill('{"count": {"type": "int"}}');
    n = await checks(page, rel);
    await ed.locator(".react-flow__pane").click({ position: { x: 200, y: 500 } });
    await ed.locator('.react-flow__node[data-id="outputs"]', { hasText: "diagram outputs" }).waitFor();
    await checkedAfter(page, rel, n);
    await screenshot(page, "45-walk-outputs");
    // Declared and not yet driven, outputs.count is an error (E062): the if keeps its then.
    assert.ok((await tabOf(page, rel)).diagnostics.some((d) => d.code === "E062"), "outputs.count is not driven yet");
    const out = await handle(ed, "outputs", "count", "in").boundingBox();
    const canvas = await ed.locator(".editor-canvas").boundingBox();
    if (out.x + 160 > canvas.x + canvas.width) {
      // Off to the right: the background dragged to the left brings it into view.
      await page.mouse.move(canvas.x + canvas.width * 0.9, canvas.y + canvas.height * 0.9);
      await page.mouse.down();
      await page.mouse.move(canvas.x + canvas.width * 0.7, canvas.y + canvas.height * 0.9, { steps: 8 });
      await page.mouse.up();
    }
    await dragWire(page, ed, ["if", "then"], ["outputs", "count"]);
    await waitFor(page, (x) => window.__formica.editor.tabs.find((t) => t.path === x).edges === 4, rel);
    await ed.locator("[data-testid=check-state]", { hasText: "✓ checks" }).waitFor();
    await page.keyboard.press("Control+s");
    await waitFor(page, (x) => window.__formica.editor.tabs.find((t) => t.path === x).dirty === false, rel);
    await page.waitForTimeout(500);
    await screenshot(page, "46-walk-saved");
    const file = path.join(dir, rel);
    const r = spawnSync(formica, ["check", file], { encoding: "utf8" });
    assert.equal(r.status, 0, `formica check ${rel}: ${r.stdout}${r.stderr}`);
    const mine = counts(file, 10);
    const shipped = counts(path.join(dir, "diagrams", "examples", "counter.diagram.json"), 10);
    console.log(`my_counter: ${mine.join("; ")}`);
    assert.ok(shipped.length >= 3, `the shipped counter counts: ${shipped.join("; ")}`);
    assert.deepEqual(mine, shipped, "the same counts at the same times as the shipped counter");
    assert.deepEqual(errors, []);
  });
});

describe("the palette", () => {
  test("a block dragged from the palette onto the canvas lands where it is dropped", async () => {
    const { page, errors } = await openStudioPage(browser, studio.url);
    const rel = "diagrams/examples/wander.diagram.json";
    await page.locator(`.file.diagram .file-name[data-path="${rel}"]`).click();
    await waitFor(page, (x) => window.__formica.editor.tabs.some((t) => t.path === x && t.nodes > 0 && t.checked > 0), rel);
    const ed = page.locator(`[data-testid=editor][data-path="${rel}"]`);
    const before = await tabOf(page, rel);
    assert.equal(JSON.parse(before.text).blocks.some((b) => b.id === "add"), false);
    await ed.locator("[data-testid=palette-search]").fill("math.add");
    // Near the bottom left corner: far from the middle, where a click would put it.
    const to = await dragFromPalette(page, ed, "math.add", 0.2, 0.85);
    const node = ed.locator('.react-flow__node[data-id="add"]');
    await node.waitFor();
    const box = await node.boundingBox();
    const canvas = await ed.locator(".editor-canvas").boundingBox();
    const zoom = box.width / 160; // the editor draws a block 160 wide (Nodes.tsx kWidth)
    console.log(`dropped at (${to.x.toFixed(0)}, ${to.y.toFixed(0)}); the block's top middle at (${(box.x + box.width / 2).toFixed(0)}, ${box.y.toFixed(0)}), zoom ${zoom.toFixed(2)}`);
    assert.ok(Math.abs(box.x + box.width / 2 - to.x) < 8, `centred on the drop: ${JSON.stringify(box)} for ${JSON.stringify(to)}`);
    assert.ok(Math.abs(box.y + 15 * zoom - to.y) < 8, `its title at the drop: ${JSON.stringify(box)} for ${JSON.stringify(to)}`);
    assert.ok(Math.hypot(to.x - (canvas.x + canvas.width / 2), to.y - (canvas.y + canvas.height / 2)) > 200, "not where a click puts it");
    const after = await tabOf(page, rel);
    const d = JSON.parse(after.text);
    assert.ok(d.blocks.some((b) => b.id === "add" && b.type === "math.add"), "the block is in the document");
    assert.ok(Array.isArray(d.view.add), "with its view line");
    assert.equal(after.nodes, before.nodes + 1);
    assert.equal(after.selected.join(), "add", "and selected, for the inspector");
    await screenshot(page, "47-palette-dropped");
    assert.deepEqual(errors, []);
    await page.close();
  });
});
