// The editor's document model (src/editor/doc.ts, model.ts): every edit a pure function
// doc -> doc over the file as lossless-json parses it. Compiled with esbuild, run in node --test.
import assert from "node:assert/strict";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { before, test } from "node:test";
import { fileURLToPath, pathToFileURL } from "node:url";
import { build } from "esbuild";

const here = path.dirname(fileURLToPath(import.meta.url));
const src = path.join(here, "..", "src");
const repo = path.resolve(here, "..", "..", "..");
let D;
let M;

before(async () => {
  const out = path.join(fs.mkdtempSync(path.join(os.tmpdir(), "formica-editor-")), "doc.mjs");
  await build({
    stdin: { contents: `export * as D from "./editor/doc"; export * as M from "./editor/model";`, resolveDir: src, loader: "ts" },
    bundle: true,
    format: "esm",
    platform: "node",
    outfile: out,
    logLevel: "error",
  });
  ({ D, M } = await import(pathToFileURL(out).href));
});

const follower = () => fs.readFileSync(path.join(repo, "diagrams", "follower.diagram.json"), "utf8");
const counter = () => fs.readFileSync(path.join(repo, "diagrams", "examples", "counter.diagram.json"), "utf8");

test("parse and serialise keep every number's text and every key's order", () => {
  const text = '{"format": "formica-diagram/1", "b": [0.0, 1e-3, -0, 12345678901234567890], "a": {"z": 1, "y": 2.50}}';
  const s = D.serialize(D.parseDoc(text));
  assert.equal(s, '{"format":"formica-diagram/1","b":[0.0,1e-3,-0,12345678901234567890],"a":{"z":1,"y":2.50}}');
  // The shipped follower: the same values (a no-op edit is no change).
  const d = D.parseDoc(follower());
  assert.equal(D.serialize(d), D.serialize(D.parseDoc(follower())));
  assert.deepEqual(JSON.parse(D.serialize(d)), JSON.parse(follower()));
  assert.match(D.serialize(d), /"default":1\.0,/);
});

test("addBlock: a fresh id from the type, its view line; an id that clashes is renamed add -> add_2", () => {
  let d = D.parseDoc(counter());
  const a = D.addBlock(d, "math.add", [100.4, 200.6]);
  assert.equal(a.id, "add");
  assert.deepEqual(D.view(a.doc).add, [100, 201]);
  const b = D.addBlock(a.doc, "math.add", [0, 0]);
  assert.equal(b.id, "add_2");
  const c = D.addBlock(b.doc, "math.add", [0, 0]);
  assert.equal(c.id, "add_3");
  assert.equal(D.blocks(c.doc).length, D.blocks(d).length + 3);
  // The input is never changed: edits are pure.
  assert.equal(D.serialize(d), D.serialize(D.parseDoc(counter())));
  assert.equal(D.addBlock(d, "parts/own_pose.diagram.json", [0, 0]).id, "own_pose");
  assert.equal(D.freshId("tick", new Set(["tick", "tick_2"])), "tick_3");
});

test("moveBlocks writes only the moved block's view entry; the same place is no change", () => {
  const d = D.parseDoc(counter());
  const m = D.moveBlocks(d, { next: [260, 90] });
  const before = JSON.parse(D.serialize(d));
  const after = JSON.parse(D.serialize(m));
  assert.deepEqual(after.view.next, [260, 90]);
  delete before.view.next;
  delete after.view.next;
  assert.deepEqual(after, before);
  assert.equal(D.moveBlocks(d, { next: [200, 80] }), d);
  // Key order of view kept.
  assert.deepEqual(Object.keys(JSON.parse(D.serialize(m)).view), Object.keys(JSON.parse(counter()).view));
});

test("removeBlocks takes the block's wires and view line with it", () => {
  const d = D.parseDoc(counter());
  const r = D.removeBlocks(d, ["next"]);
  assert.ok(!D.block(r, "next"));
  assert.ok(D.wires(r).every((w) => !w.from.startsWith("next.") && !w.to.startsWith("next.")));
  assert.equal(D.wires(r).length, D.wires(d).length - 3);
  assert.ok(!("next" in D.view(r)));
  assert.equal(D.removeWires(d, [0, 1]).wires.length, D.wires(d).length - 2);
});

test("addWire appends a wire once; setParam keeps number text and removes an emptied params", () => {
  const d = D.parseDoc(counter());
  const w = D.addWire(d, "tick.tick", "word.in");
  assert.equal(D.wires(w).length, D.wires(d).length + 1);
  assert.equal(D.addWire(w, "tick.tick", "word.in"), w);
  const p = D.setParam(d, "tick", "period", D.valueOf("0.50", "number"));
  assert.match(D.serialize(p), /"period":0\.50/);
  const r = D.setParam(p, "tick", "period", D.valueOf("$period", "number"));
  assert.equal(D.block(r, "tick").params.period, "$period");
  const gone = D.setParam(r, "tick", "period", undefined);
  assert.ok(!("params" in D.block(gone, "tick")));
  assert.equal(D.valueOf("abc", "number"), "abc");
  assert.equal(D.valueOf("true", "bool"), true);
  assert.deepEqual(D.plain(D.valueOf('["a", "b"]', "list<string>")), ["a", "b"]);
});

test("renameBlock renames its wires and view line; a taken id is refused", () => {
  const d = D.parseDoc(counter());
  const r = D.renameBlock(d, "next", "plus_one");
  assert.ok(D.block(r, "plus_one"));
  assert.ok(D.wires(r).some((w) => w.from === "plus_one.out"));
  assert.deepEqual(D.view(r).plus_one, [200, 80]);
  assert.equal(D.renameBlock(d, "next", "tick"), d);
});

test("copy and paste: the blocks and the wires among them; clashing ids renamed, wires follow", () => {
  const d = D.parseDoc(counter());
  const clip = D.copy(d, ["tick", "next"]);
  assert.equal(clip.blocks.length, 2);
  assert.deepEqual(clip.wires.map((w) => `${w.from}>${w.to}`), ["tick.tick>next.in"]);
  const p = D.paste(d, clip, [40, 40]);
  assert.deepEqual(p.ids, ["tick_2", "next_2"]);
  assert.ok(D.wires(p.doc).some((w) => w.from === "tick_2.tick" && w.to === "next_2.in"));
  assert.deepEqual(D.view(p.doc).tick_2, [80, 120]);
  // Into another diagram where the ids are free: kept.
  const other = D.parseDoc('{"format": "formica-diagram/1", "name": "x", "blocks": [], "wires": []}');
  const q = D.paste(other, clip, [0, 0]);
  assert.deepEqual(q.ids, ["tick", "next"]);
  assert.equal(D.wires(q.doc).length, 1);
});

test("undo and redo over 150 steps restore each document exactly", () => {
  const d0 = D.parseDoc(follower());
  let h = D.start(d0);
  const texts = [D.serialize(d0)];
  for (let i = 0; i < 150; i++) {
    h = D.push(h, D.moveBlocks(D.current(h), { tick: [i * 3, i] }));
    texts.push(D.serialize(D.current(h)));
  }
  for (let i = 150; i > 0; i--) {
    assert.equal(D.serialize(D.current(h)), texts[i]);
    h = D.undo(h);
  }
  assert.equal(D.serialize(D.current(h)), texts[0]);
  assert.ok(!D.canUndo(h));
  for (let i = 1; i <= 150; i++) {
    h = D.redo(h);
    assert.equal(D.serialize(D.current(h)), texts[i]);
  }
  assert.ok(!D.canRedo(h));
  // A new edit after an undo drops the redo steps.
  h = D.push(D.undo(h), D.removeBlocks(D.current(h), ["tick"]));
  assert.ok(!D.canRedo(h));
  assert.equal(D.push(h, D.current(h)), h);
});

test("ports: the check's view types them, the catalog gives a new block's, wires add theirs", () => {
  const d = D.addBlock(D.parseDoc(counter()), "math.add", [0, 0]).doc;
  const cat = M.entries({
    blocks: [{ type: "math.add", family: "math", doc: "a + b", inputs: [{ name: "a", type: "number" }, { name: "b", type: "number" }], outputs: [{ name: "out", type: "number" }], params: [] }],
    diagrams: [{ type: "parts/x.diagram.json", file: "diagrams/parts/x.diagram.json", name: "x", doc: "", params: [], inputs: [], outputs: [{ name: "y", type: "vec2" }] }],
  });
  assert.equal(cat.get("parts/x.diagram.json").family, "project diagrams");
  const view = { blocks: [{ id: "next", inputs: [{ name: "in", type: "number" }], outputs: [{ name: "out", type: "int" }] }], outputs: [{ name: "count", type: "int" }] };
  const p = M.portsOf(d, cat, view);
  assert.deepEqual(p.get("add").inputs.map((x) => `${x.name}:${x.type}`), ["a:number", "b:number"]);
  assert.deepEqual(p.get("next").outputs.map((x) => `${x.name}:${x.type}`), ["out:int"]);
  assert.deepEqual(p.get("store").inputs.map((x) => x.name), ["set"]);
  assert.deepEqual(p.get("outputs").inputs.map((x) => `${x.name}:${x.type}`), ["count:int", "odd:string"]);
});

test("a diagnostic is placed by its pointer: a block by index, a wire by index, else its block", () => {
  const d = D.parseDoc(counter());
  assert.deepEqual(M.placeOf({ pointer: "/blocks/1/params/expression", code: "E", severity: "error", message: "" }, d), { block: "next" });
  assert.deepEqual(M.placeOf({ pointer: "/wires/3/to", code: "E", severity: "error", message: "" }, d), { wire: 3 });
  assert.deepEqual(M.placeOf({ block: "me/gps", code: "E", severity: "error", message: "" }, d), { block: "me" });
  assert.notEqual(M.typeColour("number"), M.typeColour("bool"));
});

test("blocks the view does not place go beside their wired neighbours; a diagram with no view is left to elkjs", () => {
  const doc = (view) =>
    D.parseDoc(
      JSON.stringify({
        format: "formica-diagram/1",
        name: "partial",
        blocks: ["a", "b", "reply", "req", "lone"].map((id) => ({ id, type: "flow.noop" })),
        wires: [
          { from: "a.out", to: "reply.in" },
          { from: "b.out", to: "reply.in" },
          { from: "req.out", to: "b.in" },
        ],
        view,
      }),
    );
  const at = M.besideNeighbours(doc({ a: [100, 40], b: [300, 120] }));
  const [ax, ay] = [100, 40];
  const [bx, by] = [300, 120];
  assert.ok(at.get("reply")[0] > Math.max(ax, bx), `reply (${at.get("reply")}) right of its sources`);
  assert.equal(at.get("reply")[1], (ay + by) / 2);
  assert.ok(at.get("req")[0] < bx, `req (${at.get("req")}) left of its target`);
  assert.equal(at.get("req")[1], by);
  assert.equal(at.has("lone"), false, "wired to nothing placed: not placed");
  assert.equal(at.has("a"), false, "the view's own blocks are not moved");
  assert.equal(M.besideNeighbours(doc({})).size, 0);
});
