// Browser tests of the diagram editor (issue 13) against the real `formica studio`: the
// graph of a file, edits saved through the server's formatter, the checker's diagnostics
// and wire rule, and tuning a running robot. Screenshots go to build/studio-screens/.
import assert from "node:assert/strict";
import { spawnSync } from "node:child_process";
import fs from "node:fs";
import path from "node:path";
import { after, before, describe, test } from "node:test";
import { formica, openBrowser, repo, openStudioPage, projectCopy, runScenario, screenshot, startStudio, state, waitFor } from "./lib.mjs";

let dir;
let studio;
let browser;

/** The counter without its `view`, as an importer might write it. */
const kNoView = "diagrams/examples/counter_no_view.diagram.json";
/** A large diagram: a clock and a chain of 400 low-pass filters on a grid of 20 columns; f7
 *  has a parameter its type does not have (an error on the block). */
const kLarge = "diagrams/examples/large.diagram.json";
function largeDiagram() {
  const blocks = [{ id: "tick", type: "flow.clock", params: { period: 0.1 } }];
  const wires = [];
  const view = { tick: [0, 0] };
  for (let i = 0; i < 400; i++) {
    blocks.push({ id: `f${i}`, type: "control.low_pass", params: i === 7 ? { tau: 0.5, nope: 1 } : { tau: 0.5 } });
    wires.push({ from: i ? `f${i - 1}.out` : "tick.tick", to: `f${i}.in` });
    view[`f${i}`] = [220 * ((i + 1) % 20), 140 * Math.floor((i + 1) / 20)];
  }
  return { format: "formica-diagram/1", name: "large", doc: "400 blocks: drawn on one canvas when zoomed out", blocks, wires, view };
}

before(async () => {
  dir = projectCopy();
  const counter = JSON.parse(fs.readFileSync(path.join(dir, "diagrams", "examples", "counter.diagram.json"), "utf8"));
  delete counter.view;
  counter.name = "counter_no_view";
  fs.writeFileSync(path.join(dir, kNoView), JSON.stringify(counter, null, 2) + "\n");
  spawnSync(formica, ["fmt", path.join(dir, kNoView)]);
  fs.writeFileSync(path.join(dir, kLarge), JSON.stringify(largeDiagram(), null, 2) + "\n");
  spawnSync(formica, ["fmt", path.join(dir, kLarge)]);
  studio = await startStudio(dir);
  browser = await openBrowser();
});

after(async () => {
  await browser?.close();
  await studio?.stop();
  if (dir) fs.rmSync(dir, { recursive: true, force: true });
});

const read = (rel) => fs.readFileSync(path.join(dir, rel), "utf8");
const editorTab = (page, p) => page.evaluate((x) => JSON.parse(JSON.stringify(window.__formica.editor.tabs.find((t) => t.path === x) ?? null)), p);

/** Opens a diagram of the project panel in an editor tab; waits for its first check. */
async function openDiagram(page, rel) {
  await page.locator(`.file.diagram .file-name[data-path="${rel}"]`).click();
  await waitFor(page, (x) => window.__formica.editor.tabs.some((t) => t.path === x && t.nodes > 0 && t.checked > 0), rel);
  return page.locator(`[data-testid=editor][data-path="${rel}"]`);
}

/** Zooms the canvas in with the wheel, at block `id`, until it is drawn at least `px` wide. */
async function zoomAt(page, ed, id, px = 150) {
  for (let i = 0; i < 30; i++) {
    const box = await ed.locator(`.react-flow__node[data-id="${id}"]`).boundingBox();
    if (box.width >= px) return;
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    await page.mouse.wheel(0, -200);
    await page.waitForTimeout(60);
  }
}

const handle = (ed, id, port, kind) => ed.locator(`.react-flow__node[data-id="${id}"] .react-flow__handle-${kind === "out" ? "right" : "left"}[data-handleid="${port}"]`);

/** Drags from an output handle to an input handle with the mouse; `during` runs over the target. */
async function dragWire(page, ed, from, to, during) {
  const a = await handle(ed, from[0], from[1], "out").boundingBox();
  const b = await handle(ed, to[0], to[1], "in").boundingBox();
  await page.mouse.move(a.x + a.width / 2, a.y + a.height / 2);
  await page.mouse.down();
  await page.waitForTimeout(300); // the server's answer on assignable types
  const steps = 12;
  for (let i = 1; i <= steps; i++) {
    await page.mouse.move(a.x + ((b.x - a.x) * i) / steps + a.width / 2, a.y + ((b.y - a.y) * i) / steps + a.height / 2);
    await page.waitForTimeout(20);
  }
  await page.waitForTimeout(150);
  if (during) await during();
  await page.mouse.up();
  await page.waitForTimeout(100);
}

/** The lines of b that are not in a, and of a not in b (a multiset line diff), with the
 *  trailing comma of a list's former last entry not counted as a change. */
function lineDiff(a, b) {
  const norm = (t) => t.split("\n").map((l) => l.replace(/,$/, ""));
  const count = (lines) => lines.reduce((m, l) => m.set(l, (m.get(l) ?? 0) + 1), new Map());
  const ma = count(norm(a));
  const mb = count(norm(b));
  const only = (x, y) => [...x].flatMap(([l, n]) => Array(Math.max(0, n - (y.get(l) ?? 0))).fill(l));
  return { added: only(mb, ma), removed: only(ma, mb) };
}

describe("the editor", () => {
  let page;
  let errors;
  before(async () => {
    ({ page, errors } = await openStudioPage(browser, studio.url));
    await page.locator(".file.diagram").first().waitFor();
  });

  test("follower opens with exactly the blocks and wires of the file", async () => {
    const rel = "diagrams/follower.diagram.json";
    const file = JSON.parse(read(rel));
    const ed = await openDiagram(page, rel);
    const t = await editorTab(page, rel);
    const own = ["inputs", "outputs"].filter((k) => Object.keys(file[k] ?? {}).length).length;
    assert.equal(t.nodes, file.blocks.length + own, `${t.nodes} nodes for ${file.blocks.length} blocks and ${own} port nodes`);
    assert.equal(t.edges, file.wires.length);
    const drawn = await ed.locator(".react-flow__node").evaluateAll((ns) => ns.map((n) => n.getAttribute("data-id")));
    assert.deepEqual(drawn.filter((x) => x !== "inputs" && x !== "outputs").sort(), file.blocks.map((b) => b.id).sort());
    assert.equal(await ed.locator(".react-flow__edge").count(), file.wires.length);
    assert.equal(t.dirty, false);
    console.log(`follower: ${file.blocks.length} blocks, ${file.wires.length} wires; checked in ${t.checkMs} ms on the server`);
    await screenshot(page, "20-editor-follower");
  });

  test("add a math.add, wire it, save: formica check passes, the diff is the block, its wires and its view line", async () => {
    const rel = "diagrams/follower.diagram.json";
    const before = read(rel);
    const ed = page.locator(`[data-testid=editor][data-path="${rel}"]`);
    await zoomAt(page, ed, "table");
    const edgesBefore = await page.evaluate((x) => window.__formica.editor.tabs.find((t) => t.path === x).edges, rel);
    // Dragged in from the palette, below the formation table.
    await ed.locator("[data-testid=palette-search]").fill("math.add");
    // Clicked in the palette: it lands in the middle of the canvas; then dragged below the table.
    await ed.locator('.palette-item[data-type="math.add"]').click();
    await ed.locator('.react-flow__node[data-id="add"]').waitFor();
    const tbox = await ed.locator('.react-flow__node[data-id="table"]').boundingBox();
    const abox = await ed.locator('.react-flow__node[data-id="add"]').boundingBox();
    const to = { x: tbox.x + tbox.width * 1.5, y: tbox.y + tbox.height * 2.2 };
    await page.mouse.move(abox.x + 20, abox.y + 8);
    await page.mouse.down();
    for (let i = 1; i <= 12; i++) await page.mouse.move(abox.x + 20 + ((to.x - abox.x - 20) * i) / 12, abox.y + 8 + ((to.y - abox.y - 8) * i) / 12);
    await page.mouse.up();
    await waitFor(page, (x) => window.__formica.editor.tabs.find((t) => t.path === x).dirty, rel);
    await page.waitForTimeout(400); // the new block checked: its ports typed
    await dragWire(page, ed, ["table", "L"], ["add", "a"]);
    await dragWire(page, ed, ["table", "theta"], ["add", "b"]);
    await waitFor(page, (x) => window.__formica.editor.tabs.find((t) => t.path === x[0]).edges === x[1] + 2, [rel, edgesBefore], 5000);
    await page.waitForTimeout(500); // checked again, wired
    await screenshot(page, "21-editor-added-block");
    await page.keyboard.press("Control+s");
    await waitFor(page, (x) => window.__formica.editor.tabs.find((t) => t.path === x).dirty === false, rel);
    const after = read(rel);
    const r = spawnSync(formica, ["check", path.join(dir, rel)], { encoding: "utf8" });
    assert.equal(r.status, 0, `formica check on the saved file: ${r.stdout}${r.stderr}`);
    const d = lineDiff(before, after);
    assert.deepEqual(d.removed, [], `lines removed: ${d.removed.join("\n")}`);
    assert.equal(d.added.length, 4, `lines added:\n${d.added.join("\n")}`);
    assert.ok(d.added.some((l) => /^\s*\{"id": "add", "type": "math\.add"\}$/.test(l)), d.added.join("\n"));
    assert.ok(d.added.includes('    {"from": "table.L", "to": "add.a"}'), d.added.join("\n"));
    assert.ok(d.added.includes('    {"from": "table.theta", "to": "add.b"}'), d.added.join("\n"));
    assert.ok(d.added.some((l) => /^ {4}"add": \[-?\d+, -?\d+\]$/.test(l)), d.added.join("\n"));
    const fmt = spawnSync(formica, ["fmt", "--check", path.join(dir, rel)], { encoding: "utf8" });
    assert.equal(fmt.status, 0, `the saved file is in canonical form: ${fmt.stdout}${fmt.stderr}`);
  });

  test("a record output into a number input is refused while dragging, with the checker's reason", async () => {
    const rel = "diagrams/follower.diagram.json";
    const ed = page.locator(`[data-testid=editor][data-path="${rel}"]`);
    const edges = (await editorTab(page, rel)).edges;
    let shown = "";
    await dragWire(page, ed, ["relation", "out"], ["add", "a"], async () => {
      await ed.locator("[data-testid=refusal]").waitFor({ timeout: 3000 });
      shown = await ed.locator("[data-testid=refusal]").textContent();
      await screenshot(page, "22-editor-wire-refused");
    });
    const t = await editorTab(page, rel);
    assert.equal(t.edges, edges, "no wire was made");
    // The reason is the server's, for this pair of types.
    const from = t.assignable?.from;
    assert.ok(from?.startsWith("{"), `relation.out is a record: ${from}`);
    const res = await page.evaluate(async (f) => {
      const r = await fetch("api/assignable", { method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify({ from: f, to: ["number"] }) });
      return r.json();
    }, from);
    assert.equal(res.results[0].ok, false);
    assert.ok(shown.includes(res.results[0].reason), `tooltip "${shown}" shows the reason "${res.results[0].reason}"`);
    console.log(`refused: ${shown}`);
  });

  test("a broken expression shows the checker's code at its column", async () => {
    const rel = "diagrams/follower.diagram.json";
    const ed = page.locator(`[data-testid=editor][data-path="${rel}"]`);
    await ed.locator('.react-flow__node[data-id="name"]').dispatchEvent("click");
    await ed.locator("[data-testid=inspector]").waitFor();
    const expr = 'value == 1 ? "line" : * 2';
    await ed.locator("[data-testid=param-expression]").fill(expr);
    await ed.locator("[data-testid=param-expression]").press("Enter");
    await ed.locator("[data-testid=expr-diag]").first().waitFor({ timeout: 5000 });
    const t = await editorTab(page, rel);
    const dg = t.diagnostics.find((d) => d.block === "name" || /\/params\/expression/.test(d.pointer ?? ""));
    assert.ok(dg, JSON.stringify(t.diagnostics));
    assert.equal(dg.severity, "error");
    assert.equal(dg.expr_column, expr.indexOf("*") + 1, `the error is at the '*': ${JSON.stringify(dg)}`);
    const shown = ed.locator("[data-testid=expr-diag]").first();
    assert.equal(Number(await shown.getAttribute("data-column")), dg.expr_column);
    assert.match(await shown.textContent(), new RegExp(`${dg.code}.*column ${dg.expr_column}`));
    const caret = (await shown.locator(".expr-caret").textContent()).split("\n");
    assert.equal(caret[0], expr);
    assert.equal(caret[1].indexOf("^"), expr.indexOf("*"));
    // On the block too: a red badge with the code.
    assert.match(await ed.locator('.react-flow__node[data-id="name"] [data-testid=diag-badge]').textContent(), new RegExp(dg.code));
    await screenshot(page, "23-editor-expression-error");
    await page.keyboard.press("Escape");
  });

  test("undo and redo restore the file exactly", async () => {
    const rel = "diagrams/follower.diagram.json";
    const ed = page.locator(`[data-testid=editor][data-path="${rel}"]`);
    const saved = read(rel);
    const t0 = await editorTab(page, rel);
    const texts = [];
    // Undo every edit since the save: the text as saved.
    await ed.locator(".react-flow__pane").click({ position: { x: 5, y: 5 } });
    for (let i = 0; i < 200 && (await editorTab(page, rel)).undo > 0; i++) {
      texts.push((await editorTab(page, rel)).text);
      await ed.locator("[data-testid=undo]").click();
    }
    const first = await editorTab(page, rel);
    assert.ok(t0.undo >= 4, `${t0.undo} steps to undo`);
    assert.equal(first.undo, 0);
    // Saved now, the file is the one the test started from (before the math.add).
    await ed.locator("[data-testid=save]").click();
    await waitFor(page, (x) => window.__formica.editor.tabs.find((t) => t.path === x).dirty === false, rel);
    const original = fs.readFileSync(path.join(repo, rel), "utf8");
    assert.equal(read(rel), original, "all undone: the file as shipped");
    for (let i = texts.length - 1; i >= 0; i--) {
      await ed.locator("[data-testid=redo]").click();
      assert.equal((await editorTab(page, rel)).text, texts[i], `redo step ${texts.length - i}`);
    }
    // Back to the broken expression: undo it, save: the file as it was saved after the add.
    await page.keyboard.press("Control+z");
    await ed.locator("[data-testid=save]").click();
    await waitFor(page, (x) => window.__formica.editor.tabs.find((t) => t.path === x).status.startsWith("saved"), rel);
    await waitFor(page, (x) => window.__formica.editor.tabs.find((t) => t.path === x).dirty === false, rel);
    assert.equal(read(rel), saved);
  });

  test("moving a block changes its view line only", async () => {
    const rel = "diagrams/examples/wander.diagram.json";
    const before = read(rel);
    const ed = await openDiagram(page, rel);
    const id = JSON.parse(before).blocks[0].id;
    const box = await ed.locator(`.react-flow__node[data-id="${id}"]`).boundingBox();
    await page.mouse.move(box.x + box.width / 2, box.y + 8);
    await page.mouse.down();
    for (let i = 1; i <= 10; i++) await page.mouse.move(box.x + box.width / 2 + 6 * i, box.y + 8 + 4 * i);
    await page.mouse.up();
    await waitFor(page, (x) => window.__formica.editor.tabs.find((t) => t.path === x).dirty, rel);
    await ed.locator("[data-testid=save]").click();
    await waitFor(page, (x) => window.__formica.editor.tabs.find((t) => t.path === x).dirty === false, rel);
    const d = lineDiff(before, read(rel));
    assert.equal(d.added.length, 1, d.added.join("\n"));
    assert.equal(d.removed.length, 1, d.removed.join("\n"));
    assert.match(d.added[0], new RegExp(`^ {4}"${id}": \\[-?\\d+, -?\\d+\\]$`));
    assert.match(d.removed[0], new RegExp(`^ {4}"${id}": `));
    await page.locator(`.tab[data-tab="${rel}"] .tab-close`).click();
  });

  test("a handle answers the mouse over all of it, the half outside its block's border too", async () => {
    const rel = "diagrams/examples/counter.diagram.json";
    const ed = await openDiagram(page, rel);
    // Each handle straddles its block's border: a point near each of its four sides is the
    // handle (a clip on the block, overflow: hidden, took the outer half away).
    const missed = await ed.locator(".react-flow__node .react-flow__handle").evaluateAll((hs) =>
      hs.flatMap((h) => {
        const pane = h.closest(".react-flow").getBoundingClientRect();
        const r = h.getBoundingClientRect();
        const at = [[0.2, 0.5], [0.8, 0.5], [0.5, 0.2], [0.5, 0.8]].map(([fx, fy]) => [r.x + r.width * fx, r.y + r.height * fy]);
        const node = h.closest(".react-flow__node").dataset.id;
        if (r.x < pane.x || r.y < pane.y || r.right > pane.right || r.bottom > pane.bottom) return [`${node}.${h.dataset.handleid} out of view`];
        return at.filter(([x, y]) => document.elementFromPoint(x, y) !== h).map(([x, y]) => `${node}.${h.dataset.handleid} at (${x.toFixed(1)}, ${y.toFixed(1)}): ${document.elementFromPoint(x, y)?.className}`);
      }),
    );
    const count = await ed.locator(".react-flow__node .react-flow__handle").count();
    assert.ok(count >= 6, `${count} handles drawn`);
    assert.deepEqual(missed, []);
    // A press on the outer part of an output starts a wire (React Flow's connection line).
    const out = await handle(ed, "tick", "tick", "out").boundingBox();
    await page.mouse.move(out.x + out.width * 0.85, out.y + out.height / 2);
    await page.mouse.down();
    await page.mouse.move(out.x + 60, out.y + 40, { steps: 5 });
    await ed.locator(".react-flow__connectionline").waitFor({ timeout: 3000 });
    await page.mouse.up();
    assert.equal((await editorTab(page, rel)).dirty, false, "no wire made, nothing moved");
    await page.locator(`.tab[data-tab="${rel}"] .tab-close`).click();
  });

  test("a large diagram zoomed out is drawn on one canvas: blocks where they are, an error's border, a click selects, zoomed in the nodes are back", async () => {
    const ed = await openDiagram(page, kLarge);
    await waitFor(page, (x) => window.__formica.editor.tabs.find((t) => t.path === x).drawing === "canvas", kLarge);
    const canvas = ed.locator("[data-testid=far-canvas]");
    await page.waitForFunction((c) => Number(c.dataset.drawn) > 0, await canvas.elementHandle());
    assert.equal(await ed.locator(".react-flow__node").count(), 0, "React Flow draws no node");
    assert.equal(await ed.locator(".react-flow__edge").count(), 0, "nor any edge");
    // Where React Flow would put a block: its transform, and the file's view (Editor.tsx kSX, kSY).
    const onScreen = async (id, fx, fy) => {
      const v = JSON.parse(read(kLarge)).view[id];
      const t = await ed.locator(".react-flow__viewport").evaluate((e) => e.style.transform.match(/-?[\d.]+/g).map(Number));
      const c = await canvas.boundingBox();
      return { x: c.x + t[0] + (v[0] * 1.15 + 160 * fx) * t[2], y: c.y + t[1] + (v[1] * 1.5 + 60 * fy) * t[2], zoom: t[2] };
    };
    const pixel = (p) =>
      canvas.evaluate((c, q) => {
        const r = c.getBoundingClientRect();
        const k = c.width / r.width;
        return [...c.getContext("2d").getImageData(Math.round((q.x - r.x) * k), Math.round((q.y - r.y) * k), 1, 1).data];
      }, p);
    const inside = await onScreen("f30", 0.5, 0.5);
    assert.ok(inside.zoom < 0.4, `zoomed out: ${inside.zoom}`);
    assert.deepEqual((await pixel(inside)).slice(0, 3), [0xee, 0xf2, 0xf8], "f30's box is drawn in the block colour");
    assert.equal((await pixel(await onScreen("f30", 1.2, 0.3)))[3], 0, "nothing between two blocks");
    const red = await pixel(await onScreen("f7", 0, 0.5));
    assert.ok(red[0] > 150 && red[1] < 90 && red[2] < 90, `f7 (an error) has a red border: ${red}`);
    // A click on a block selects it: the inspector shows it, its border is the accent colour.
    await page.mouse.click(inside.x, inside.y);
    await waitFor(page, (x) => window.__formica.editor.tabs.find((t) => t.path === x).selected.join() === "f30", kLarge);
    await ed.locator(".editor-side h4", { hasText: "Block f30" }).waitFor();
    await page.waitForTimeout(100);
    const blue = await pixel(await onScreen("f30", 0, 0.5));
    assert.ok(blue[2] > 200 && blue[0] < 90, `the selected block's border is blue: ${blue}`);
    await screenshot(page, "31-editor-large-canvas");
    // Zoomed in at it: React Flow's nodes again, the block still selected.
    for (let i = 0; i < 30 && (await editorTab(page, kLarge)).drawing === "canvas"; i++) {
      const p = await onScreen("f30", 0.5, 0.5);
      await page.mouse.move(p.x, p.y);
      await page.mouse.wheel(0, -200);
      await page.waitForTimeout(60);
    }
    await ed.locator('.react-flow__node[data-id="f30"] .eblock.selected').waitFor();
    assert.equal(await canvas.count(), 0, "no canvas");
    await page.locator(`.tab[data-tab="${kLarge}"] .tab-close`).click();
  });

  test("every shipped diagram opened and saved is byte-identical", async () => {
    const files = fs.readdirSync(path.join(dir, "diagrams"), { recursive: true }).filter((f) => f.endsWith(".diagram.json")).map((f) => `diagrams/${f}`);
    assert.ok(files.length >= 10, files.join(" "));
    for (const rel of files) {
      if (rel === "diagrams/follower.diagram.json") continue; // saved by the tests above
      const before = read(rel);
      const ed = await openDiagram(page, rel);
      await ed.locator("[data-testid=save]").click();
      await waitFor(page, (x) => window.__formica.editor.tabs.find((t) => t.path === x).lastSave, rel);
      const t = await editorTab(page, rel);
      assert.equal(t.lastSave.changed, false, `${rel}: the server wrote it`);
      assert.equal(read(rel), before, `${rel} changed`);
      assert.equal(t.dirty, false);
      if (rel.endsWith("counter.diagram.json")) await screenshot(page, "24-editor-counter");
      await page.locator(`.tab[data-tab="${rel}"] .tab-close`).click();
    }
    console.log(`${files.length} diagrams opened and saved: no byte changed`);
  });

  test("a diagram without view is laid out by elkjs, left to right along its wires", async () => {
    const ed = await openDiagram(page, kNoView);
    await page.waitForTimeout(500);
    const x = Object.fromEntries(
      await ed.locator(".react-flow__node").evaluateAll((ns) => ns.map((n) => [n.getAttribute("data-id"), n.getBoundingClientRect().x])),
    );
    const file = JSON.parse(read(kNoView));
    for (const w of file.wires) {
      const [a, b] = [w.from.split(".")[0], w.to.split(".")[0]];
      if (b !== "outputs") assert.ok(x[a] < x[b], `${a} (x ${x[a]}) left of ${b} (x ${x[b]})`);
    }
    assert.equal(new Set(Object.values(x)).size > 2, true, "spread out");
    await screenshot(page, "29-editor-auto-layout");
    await page.locator(`.tab[data-tab="${kNoView}"] .tab-close`).click();
  });

  test("a file changed on disk since it was opened: the save asks before overwriting", async () => {
    const rel = "diagrams/examples/counter.diagram.json";
    const ed = await openDiagram(page, rel);
    await ed.locator('.react-flow__node[data-id="tick"]').dispatchEvent("click");
    await ed.locator("[data-testid=block-doc]").fill("the heartbeat of the counter");
    await ed.locator("[data-testid=block-doc]").press("Enter");
    await waitFor(page, (x) => window.__formica.editor.tabs.find((t) => t.path === x).dirty, rel);
    const theirs = read(rel).replace('"doc": "the heartbeat"', '"doc": "changed by someone else"');
    fs.writeFileSync(path.join(dir, rel), theirs);
    await ed.locator("[data-testid=save]").click();
    await ed.locator("[data-testid=conflict]").waitFor();
    await screenshot(page, "25-editor-conflict");
    assert.equal(read(rel), theirs, "not written before the user says so");
    await ed.locator("[data-testid=conflict-overwrite]").click();
    await waitFor(page, (x) => window.__formica.editor.tabs.find((t) => t.path === x).dirty === false, rel);
    assert.match(read(rel), /"doc": "the heartbeat of the counter"/);
    assert.equal(spawnSync(formica, ["check", path.join(dir, rel)]).status, 0);
  });

  test("copy and paste: within a diagram (ids renamed) and into another tab (wires among them kept)", async () => {
    const from = "diagrams/examples/counter.diagram.json";
    const to = "diagrams/examples/waypoint.diagram.json";
    await page.locator(`.tab[data-tab="${from}"]`).click();
    const ed = page.locator(`[data-testid=editor][data-path="${from}"]`);
    await ed.locator('.react-flow__node[data-id="tick"]').click();
    await ed.locator('.react-flow__node[data-id="next"]').click({ modifiers: ["Shift"] });
    await waitFor(page, (x) => window.__formica.editor.tabs.find((t) => t.path === x).selected.length === 2, from);
    await page.keyboard.press("Control+c");
    const a = await editorTab(page, from);
    await page.keyboard.press("Control+v");
    await waitFor(page, (x) => window.__formica.editor.tabs.find((t) => t.path === x).nodes > 0 && window.__formica.editor.tabs.find((t) => t.path === x).selected.includes("tick_2"), from);
    const b = await editorTab(page, from);
    assert.equal(b.nodes, a.nodes + 2);
    assert.equal(b.edges, a.edges + 1, "the wire tick -> next comes along");
    assert.deepEqual([...b.selected].sort(), ["next_2", "tick_2"]);
    assert.ok(JSON.parse(b.text).wires.some((w) => w.from === "tick_2.tick" && w.to === "next_2.in"));
    const other = await openDiagram(page, to);
    const c = await editorTab(page, to);
    await other.locator(".react-flow__pane").click({ position: { x: 5, y: 5 } });
    await page.keyboard.press("Control+v");
    await waitFor(page, (x) => window.__formica.editor.tabs.find((t) => t.path === x).nodes > 0 && window.__formica.editor.tabs.find((t) => t.path === x).dirty, to);
    const d = await editorTab(page, to);
    assert.equal(d.nodes, c.nodes + 2);
    assert.equal(d.edges, c.edges + 1);
    assert.ok(JSON.parse(d.text).blocks.some((x) => x.id === "tick" && x.type === "flow.clock"), "free ids are kept");
    await page.keyboard.press("Control+z");
    await waitFor(page, (x) => !window.__formica.editor.tabs.find((t) => t.path === x).dirty, to);
    await page.locator(`.tab[data-tab="${from}"]`).click();
    await page.keyboard.press("Control+z");
    await waitFor(page, (x) => window.__formica.editor.tabs.find((t) => t.path === x).nodes === 0 || !window.__formica.editor.tabs.find((t) => t.path === x).dirty, from);
    await page.locator(`.tab[data-tab="${to}"] .tab-close`).click();
  });

  test("a sub-diagram block opens its file in a new tab; a new diagram from a template", async () => {
    const ed = await openDiagram(page, "diagrams/leader.diagram.json");
    await ed.locator('.react-flow__node[data-id="me"]').dblclick();
    await waitFor(page, () => window.__formica.editor.tabs.some((t) => t.path === "diagrams/parts/own_pose.diagram.json" && t.nodes > 0));
    await page.locator("[data-testid=new-diagram]").click();
    await page.locator("[data-testid=new-dialog] [data-template=robot]").check();
    await page.locator("[data-testid=new-name]").fill("my_robot");
    await screenshot(page, "26-editor-new-diagram");
    await page.locator("[data-testid=new-create]").click();
    const rel = "diagrams/my_robot.diagram.json";
    await waitFor(page, (x) => window.__formica.editor.tabs.some((t) => t.path === x && t.checked > 0), rel);
    assert.equal(spawnSync(formica, ["check", path.join(dir, rel)]).status, 0, "the robot template checks");
    const t = await editorTab(page, rel);
    assert.ok(t.nodes >= 3, `${t.nodes} blocks: GPS, laser and drive at least`);
    assert.deepEqual(t.diagnostics.filter((d) => d.severity === "error"), []);
    await screenshot(page, "27-editor-robot-template");
    // The 409 of the conflict test is an answer the page handles (it asks the user).
    assert.deepEqual(errors.filter((e) => !/status of 409/.test(e)), []);
  });
});

describe("tuning a running robot", () => {
  test("the leader's speed parameter lowered during the run: it slows; formica replay reproduces the run", async (t) => {
    const { page, errors } = await openStudioPage(browser, studio.url);
    await page.locator(".file.scenario").first().waitFor();
    await runScenario(page, "paper");
    const probe = await page.evaluate(async (id) => (await fetch(`api/runs/${id}/edit`, { method: "POST", headers: { "Content-Type": "application/json" }, body: "{}" })).status, (await state(page)).runId);
    if (probe === 404) return t.skip("POST /api/runs/ID/edit is not in this server yet (branch wt-tune)");
    await page.getByRole("button", { name: "×10" }).click();
    await page.getByRole("button", { name: "▶ Play" }).click();
    await waitFor(page, () => window.__formica.t > 8, undefined, 60000);
    await page.getByRole("button", { name: "×1", exact: true }).click();
    const speed = async () => {
      const a = await state(page);
      await page.waitForTimeout(1500);
      const b = await state(page);
      return Math.hypot(b.robots[0].x - a.robots[0].x, b.robots[0].z - a.robots[0].z) / (b.t - a.t);
    };
    const v0 = await speed();
    await page.locator("[data-robot=leader]").click();
    // The leader's root parameter `speed` (its drive.speed_limit's vmax is "$speed").
    await page.locator("[data-testid=tune-speed]").waitFor();
    await page.locator("[data-testid=tune-speed]").fill("0.3");
    await page.locator("[data-testid=tune-set-speed]").click();
    await page.locator("[data-testid=tune-result]", { hasText: "takes effect" }).waitFor();
    await screenshot(page, "28-tune-running");
    await page.waitForTimeout(1000);
    const v1 = await speed();
    console.log(`the leader's speed: ${v0.toFixed(2)} m/s, then ${v1.toFixed(2)} m/s with speed 0.3`);
    assert.ok(v1 < 0.7 * v0, `it slowed from ${v0} to ${v1}`);
    // An editor tab of the leader's file sends its text to the run ("Apply to run").
    await page.locator('.file.diagram .file-name[data-path="diagrams/leader.diagram.json"]').click();
    const ed = page.locator('[data-testid=editor][data-path="diagrams/leader.diagram.json"]');
    await ed.locator("[data-testid=apply-run]").click();
    await ed.locator("[data-testid=apply-result]", { hasText: "applied to run" }).waitFor();
    await screenshot(page, "30-editor-apply-to-run");
    await page.locator('.tab[data-tab=""]').click();
    await page.getByRole("button", { name: "max" }).click();
    await waitFor(page, () => window.__formica.state === "finished", undefined, 120000);
    // This run's folder: the newest of the paper's under out/studio/.
    const runs = path.join(dir, "out", "studio");
    const folder = fs
      .readdirSync(runs)
      .filter((f) => f.startsWith("paper"))
      .map((f) => path.join(runs, f))
      .sort((a, b) => fs.statSync(b).mtimeMs - fs.statSync(a).mtimeMs)[0];
    const inputs = fs.readFileSync(path.join(folder, "inputs.jsonl"), "utf8");
    assert.match(inputs, /"kind":\s*"param"/);
    const r = spawnSync(formica, ["replay", folder], { encoding: "utf8" });
    assert.equal(r.status, 0, `formica replay: ${r.stdout}${r.stderr}`);
    console.log(`formica replay ${path.relative(dir, folder)}: ${r.stdout.trim().split("\n").pop()}`);
    // The 400 is the probe above (an empty edit).
    assert.deepEqual(errors.filter((e) => !/status of 400/.test(e)), []);
  });
});
