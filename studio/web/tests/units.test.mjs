// The app's pure parts (replay parser, interpolation, operator axes, wire names), compiled
// from src/ with esbuild (Vite's own) and run in node --test: no browser needed.
import assert from "node:assert/strict";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { before, test } from "node:test";
import { fileURLToPath, pathToFileURL } from "node:url";
import { build } from "esbuild";

const src = path.join(path.dirname(fileURLToPath(import.meta.url)), "..", "src");
let m;

before(async () => {
  const out = path.join(fs.mkdtempSync(path.join(os.tmpdir(), "formica-units-")), "units.mjs");
  await build({
    stdin: {
      contents: `export * from "./replay"; export * from "./operator"; export * from "./diagram/values"; export { joinPath, portsOf, fromView, isSubDiagramType, subDiagramFile } from "./diagram/load"; export { ReplayRun } from "./model"; export { align } from "./plot/align"; export * from "./panels/folders";`,
      resolveDir: src,
      loader: "ts",
    },
    bundle: true,
    format: "esm",
    platform: "node",
    outfile: out,
    logLevel: "error",
  });
  m = await import(pathToFileURL(out).href);
});

const csv = [
  "t,robot,x,z,heading,left,right,formation,target_x,target_z,error",
  "0.000000,leader,0.000000,0.000000,3.000000,0,0,square,,,",
  "0.000000,crate,2.000000,5.000000,0.000000,,,,,,",
  "0.100000,leader,0.000000,1.000000,-3.000000,0,0,line,0.5,1.5,0.25",
  "0.100000,crate,2.000000,6.000000,0.000000,,,,,,",
].join("\n");
const run = JSON.stringify({
  format: "formica-run/1",
  scenario: "diagrams/scenarios/x.scenario.json",
  control_period: 0.1,
  robots: [{ name: "leader", colour: "red", diagram: "diagrams/leader.diagram.json" }],
  obstacles: [{ name: "crate", shape: "box", width: 0.5, length: 0.4, pose: { x: 2, z: 5, heading_deg: 90 }, movable: true }],
});
const events = '{"t": 0.1, "kind": "formation", "robot": "leader", "formation": "line", "from": "square"}\n{"t": 0.05, "kind": "collision", "robot": "leader", "with": "crate", "x": 1, "z": 2}\n';

test("a run folder's texts parse into robots, movable obstacles and events in time order", () => {
  const rec = m.parseRun({ name: "r", run, trajectory: csv, events, summary: '{"collisions": 1}' });
  assert.deepEqual([...rec.times], [0, 0.1]);
  assert.equal(rec.header.robots[0].colour, "red");
  assert.equal(rec.header.obstacles[0].heading, Math.PI / 2);
  assert.ok(rec.header.obstacles[0].movable);
  assert.deepEqual([...rec.obstacles.get("crate").z], [5, 6]);
  assert.deepEqual(rec.events.map((e) => e.kind), ["collision", "formation"]);
  assert.equal(rec.summary.collisions, 1);
});

test("movable obstacles from obstacles.csv land on the robots' times", () => {
  const traj = csv.split("\n").filter((l) => !l.includes("crate")).join("\n");
  const obstacles = "t,obstacle,x,z,heading\n0.000000,crate,2.000000,5.000000,0.000000\n0.100000,crate,2.500000,5.000000,0.200000\n";
  const rec = m.parseRun({ name: "r", run, trajectory: traj, events: null, summary: null, obstacles });
  assert.deepEqual([...rec.obstacles.get("crate").x], [2, 2.5]);
  const f = m.frameAt(rec, 0.05);
  assert.ok(Math.abs(f.obstacles[0].x - 2.25) < 1e-9 && Math.abs(f.obstacles[0].heading - 0.1) < 1e-9);
});

test("a folder without run.json still replays: robots from the CSV", () => {
  const rec = m.parseRun({ name: "r", run: null, trajectory: csv.split("\n").filter((l) => !l.includes("crate")).join("\n"), events: null, summary: null });
  assert.deepEqual(rec.header.robots.map((r) => r.name), ["leader"]);
  assert.equal(rec.header.duration, 0.1);
});

test("frames between two rows interpolate the pose, the heading the short way round", () => {
  const rec = m.parseRun({ name: "r", run, trajectory: csv, events, summary: null });
  const f = m.frameAt(rec, 0.05);
  assert.ok(Math.abs(f.robots[0].z - 0.5) < 1e-9);
  // 3 rad to -3 rad is 0.28 rad through pi, not 6 rad back through 0.
  assert.ok(Math.abs(Math.abs(f.robots[0].heading) - (3 + (2 * Math.PI - 6) / 2)) < 1e-9, `heading ${f.robots[0].heading}`);
  assert.ok(Math.abs(f.obstacles[0].z - 5.5) < 1e-9);
  const end = m.frameAt(rec, 5);
  assert.equal(end.robots[0].formation, "line");
  assert.equal(end.robots[0].target_x, 0.5);
});

test("the replay clock: seek clamps, play advances at its speed and stops at the end", () => {
  const rec = m.parseRun({ name: "r", run, trajectory: csv, events, summary: null });
  const r = new m.ReplayRun(rec);
  r.seek(-1);
  assert.equal(r.t, 0);
  r.play(1);
  r.tick(1000);
  r.tick(1050);
  assert.ok(Math.abs(r.t - 0.05) < 1e-9);
  assert.deepEqual(r.events().map((e) => e.kind), ["collision"]);
  r.tick(2000);
  assert.equal(r.t, 0.1);
  assert.equal(r.playing, false);
  assert.equal(r.marks().length, 2);
});

test("keyboard axes: up is forward, left is +turn, Shift is the full stick", () => {
  assert.deepEqual(m.keyAxes(new Set(["ArrowUp", "ArrowLeft"]), false), { forward: 0.5, turn: 0.5 });
  assert.deepEqual(m.keyAxes(new Set(["s", "d"]), true), { forward: -1, turn: -1 });
  assert.deepEqual(m.keyAxes(new Set(["ArrowLeft", "ArrowRight"]), false), { forward: 0, turn: 0 });
  assert.equal(m.stickAxis(-0.8), 0.8);
  assert.equal(m.stickAxis(0.05), 0);
});

test("wire names: block path, a dot, the port; field access is left to the value", () => {
  assert.equal(m.wireKey([], "me.pose.heading"), "me.pose");
  assert.equal(m.wireKey(["me", "filter"], "gain.out"), "me/filter/gain.out");
  assert.equal(m.member({ pose: { x: 1 } }, ["pose", "x"]), 1);
  assert.equal(m.formatValue(true), "true");
  assert.equal(m.joinPath("diagrams/scenarios", "../leader.diagram.json"), "diagrams/leader.diagram.json");
});

test("sub-diagram types: a path ending .diagram.json or a bare name beside the file (as import-vpl writes them)", () => {
  for (const t of ["parts/own_pose.diagram.json", "Worker", "TurningRadiusToWheelPowers", "_x2"]) assert.equal(m.isSubDiagramType(t), true, t);
  for (const t of ["flow.calculate", "math.add", ".diagram.json", "2x", "a-b"]) assert.equal(m.isSubDiagramType(t), false, t);
  assert.equal(m.subDiagramFile("Worker", "VplExplorer/VplExplorer.diagram.json"), "VplExplorer/Worker.diagram.json");
  assert.equal(m.subDiagramFile("vpl/laser_replace.diagram.json", "VplExplorer/VplExplorer.diagram.json"), "VplExplorer/vpl/laser_replace.diagram.json");
  assert.equal(m.subDiagramFile("../parts/own_pose.diagram.json", "diagrams/scenarios/x.diagram.json"), "diagrams/parts/own_pose.diagram.json");
  assert.equal(m.subDiagramFile("Top", "Top.diagram.json"), "Top.diagram.json");
});

test("edge labels: numbers to 3 significant digits, records and lists abbreviated", () => {
  assert.equal(m.formatValue(0.123456), "0.123");
  assert.equal(m.formatValue(-4.8849), "-4.88");
  assert.equal(m.formatValue(1234.5), "1.23e+3");
  assert.equal(m.formatValue(2.5), "2.5");
  assert.equal(m.formatValue(7), "7");
  assert.equal(m.formatValue({ x: 1.23456, z: -2 }), "{x 1.23, z -2}");
  const long = m.formatValue({ position: { x: 1, z: 2 }, heading: 0.5, speed: 0.25, name: "leader" });
  assert.ok(long.length <= 32 && long.startsWith("{position") && long.endsWith("…}"), long);
  const list = m.formatValue([8, 8, 7.5, 6, 5, 4]);
  assert.ok(list.startsWith("[6: 8, 8, 7.5, 6") && list.includes("…"), list);
});

test("the server's diagram view: probes on wires, sub-diagrams nested by block id", () => {
  const d = m.fromView(
    {
      name: "leader",
      inputs: [{ name: "tick", type: "event" }],
      outputs: [],
      blocks: [
        { id: "look", type: "parts/look.diagram.json", position: [10, 20], diagram: { name: "look", blocks: [{ id: "c", type: "x" }], wires: [{ from: "c.ahead", to: "outputs.ahead", probe: "look/c.ahead" }] } },
        { id: "stop", type: "logic.not" },
      ],
      wires: [{ from: "look.ahead", to: "stop.in", type: "bool", probe: "look.ahead" }],
    },
    "run:1:leader",
  );
  assert.deepEqual(Object.keys(d.inputs), ["tick"]);
  assert.deepEqual(d.view, { look: [10, 20] });
  assert.equal(d.wires[0].probe, "look.ahead");
  assert.equal(d.subs.look.path, "run:1:leader#look");
  assert.equal(d.subs.look.wires[0].probe, "look/c.ahead");
  assert.equal(d.subs.stop, undefined);
});

test("the ports of a diagram come from its wires, its own inputs and outputs", () => {
  const ports = m.portsOf({ blocks: [{ id: "a", type: "t" }], wires: [{ from: "inputs.tick", to: "a.in" }, { from: "a.out.x", to: "outputs.y" }], inputs: { tick: {} }, outputs: { y: {} }, view: {} });
  assert.deepEqual(ports.get("a"), { inputs: ["in"], outputs: ["out"] });
  assert.deepEqual(ports.get("inputs").outputs, ["tick"]);
  assert.deepEqual(ports.get("outputs").inputs, ["y"]);
});

test("plotted series are aligned on the union of their times", () => {
  const d = m.align([{ t: [0, 1], v: [5, 6] }, { t: [1, 2], v: [7, 8] }]);
  assert.deepEqual(d, [[0, 1, 2], [5, 6, null], [null, 7, 8]]);
});

test("the project panel groups files by folder, test data folded, the filter matching every word", () => {
  const f = (path, doc = "") => ({ path, name: path.split("/").pop().split(".")[0], doc });
  const files = [
    f("diagrams/scenarios/paper.scenario.json", "the paper's formation"),
    f("diagrams/tutorials/02-drive-a-square/square.scenario.json", "Tutorial 2: a square"),
    f("diagrams/scenarios/drive.scenario.json"),
    f("tests/data/bad-scenarios/E003.scenario.json", "a newer format"),
    f("top.scenario.json"),
  ];
  const groups = m.groupByFolder(files);
  assert.deepEqual(
    groups.map((g) => [g.folder, g.files.map((x) => x.name), g.open]),
    [
      ["diagrams/scenarios", ["paper", "drive"], true],
      ["diagrams/tutorials/02-drive-a-square", ["square"], true],
      ["tests/data/bad-scenarios", ["E003"], false],
      [".", ["top"], true],
    ],
  );
  // The user's choice wins, but a filter or the active file opens a folder.
  const toggled = { "diagrams/scenarios": false, "tests/data/bad-scenarios": true };
  const byUser = m.groupByFolder(files, { toggled });
  assert.equal(byUser[0].open, false);
  assert.equal(byUser[2].open, true);
  assert.equal(m.groupByFolder(files, { toggled, filtering: true })[0].open, true);
  assert.equal(m.groupByFolder(files, { active: "tests/data/bad-scenarios/E003.scenario.json" })[2].open, true);
  // Every word, in the name, the path or the doc, any case.
  const kept = (q) => files.filter((x) => m.matchesFilter(x, q)).map((x) => x.name);
  assert.deepEqual(kept(""), ["paper", "square", "drive", "E003", "top"]);
  assert.deepEqual(kept("tutorial square"), ["square"]);
  assert.deepEqual(kept("PAPER"), ["paper"]);
  assert.deepEqual(kept("scenarios"), ["paper", "drive", "E003"]);
  assert.deepEqual(kept("tutorial paper"), []);
});

test("a README's links: project files from its folder, headings as GitHub anchors them", () => {
  const at = "diagrams/tutorials/05-go-to-a-point/README.md";
  assert.deepEqual(m.readmeTarget(at, "../../../docs/blocks.md#controlpid"), { project: "docs/blocks.md", anchor: "controlpid" });
  assert.deepEqual(m.readmeTarget(at, "go-to-point.diagram.svg"), { project: "diagrams/tutorials/05-go-to-a-point/go-to-point.diagram.svg", anchor: "" });
  assert.deepEqual(m.readmeTarget(at, "../06-follow-a-leader/README.md"), { project: "diagrams/tutorials/06-follow-a-leader/README.md", anchor: "" });
  assert.deepEqual(m.readmeTarget(at, "https://example.org/x"), { outside: "https://example.org/x" });
  assert.equal(m.readmeTarget(at, "#the-idea"), null); // in the page
  assert.equal(m.readmeTarget(at, "javascript:alert(1)"), null);
  assert.equal(m.anchorOf("control.pid"), "controlpid");
  assert.equal(m.anchorOf("Changes to try"), "changes-to-try");
  assert.equal(m.anchorOf("Eq. 8 and 9: distance & bearing"), "eq-8-and-9-distance--bearing");
});

test("a README's picture of a diagram names it by its path from the README's folder", () => {
  const diagrams = [
    "diagrams/leader.diagram.json",
    "diagrams/paper-literal/follower.diagram.json",
    "diagrams/tutorials/05-go-to-a-point/go-to-point.diagram.json",
  ];
  const at = (step) => `diagrams/tutorials/${step}/README.md`;
  assert.equal(m.pictureDiagram(at("05-go-to-a-point"), "diagrams/tutorials/05-go-to-a-point/go-to-point.diagram.svg", diagrams), diagrams[2]);
  assert.equal(m.pictureDiagram(at("09-x"), "diagrams/tutorials/09-x/leader.diagram.svg", diagrams), diagrams[0]);
  assert.equal(m.pictureDiagram(at("11-y"), "diagrams/tutorials/11-y/paper-literal-follower.diagram.svg", diagrams), diagrams[1]);
  assert.equal(m.pictureDiagram(at("11-y"), "diagrams/tutorials/11-y/literal.trajectory.svg", diagrams), null);
  assert.equal(m.pictureDiagram(at("11-y"), "diagrams/tutorials/11-y/nobody.diagram.svg", diagrams), null);
});
