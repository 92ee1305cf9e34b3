// A diagram file as the read-only view needs it: blocks, the ports that wires use, wires,
// positions (the file's `view`, or a layout by elkjs where it has none), and which blocks
// are sub-diagrams (a block whose type names another diagram file).
import ELK from "elkjs/lib/elk.bundled.js";
import { getFile } from "../api";

export interface BlockSpec {
  id: string;
  type: string;
  doc?: string;
  params?: Record<string, unknown>;
}

export interface WireSpec {
  from: string;
  to: string;
  doc?: string;
  /** The wire's name in frames and breakpoints (the server's view); null: none. */
  probe?: string | null;
}

export interface DiagramFile {
  path: string;
  name: string;
  doc: string;
  blocks: BlockSpec[];
  wires: WireSpec[];
  inputs: Record<string, unknown>;
  outputs: Record<string, unknown>;
  view: Record<string, [number, number]>;
  /** The server's view: each sub-diagram block's own view, by block id. */
  subs?: Record<string, DiagramFile>;
}

export interface PortRef {
  block: string;
  port: string;
  /** Field access after the port: "me.pose.heading" reads field heading of me.pose. */
  member: string[];
}

export function parsePort(s: string): PortRef {
  const [block, port, ...member] = s.split(".");
  return { block, port: port ?? "", member };
}

export function dirname(p: string): string {
  const i = p.lastIndexOf("/");
  return i < 0 ? "" : p.slice(0, i);
}

/** `rel` relative to folder `base`, both with `/`, without `.` and `..` in the result. */
export function joinPath(base: string, rel: string): string {
  const out: string[] = [];
  for (const part of `${base}/${rel}`.split("/")) {
    if (!part || part === ".") continue;
    if (part === "..") out.pop();
    else out.push(part);
  }
  return out.join("/");
}

/** A block type that names another diagram (docs/diagram-format.md): a path ending
 *  `.diagram.json`, or a bare name (an id, as an importer writes `Worker`) for
 *  NAME.diagram.json beside the file. A library type always has a family (`flow.`). */
export const isSubDiagramType = (t: string) => (t.length > 13 && t.endsWith(".diagram.json")) || /^[A-Za-z_][A-Za-z0-9_]*$/.test(t);
export const isSubDiagram = (b: BlockSpec) => isSubDiagramType(b.type);
/** The project file that sub-diagram type `type` names, used in the diagram file `from`. */
export const subDiagramFile = (type: string, from: string) => joinPath(dirname(from), type.endsWith(".diagram.json") ? type : `${type}.diagram.json`);

const cache = new Map<string, Promise<DiagramFile>>();

interface ViewPort {
  name: string;
  type?: string;
  doc?: string;
}
interface ViewJson {
  name?: string;
  file?: string;
  doc?: string;
  inputs?: ViewPort[];
  outputs?: ViewPort[];
  blocks?: (BlockSpec & { position?: [number, number]; diagram?: ViewJson })[];
  wires?: WireSpec[];
}

/** A diagram view of the server (GET api/runs/ID/diagram) as the diagram view draws it;
 *  `key` names it (and, with "#block", each of its sub-diagrams). */
export function fromView(v: ViewJson, key: string): DiagramFile {
  const ports = (l: ViewPort[] | undefined) => Object.fromEntries((l ?? []).map((p) => [p.name, p]));
  const view: Record<string, [number, number]> = {};
  const subs: Record<string, DiagramFile> = {};
  for (const b of v.blocks ?? []) {
    if (b.position) view[b.id] = b.position;
    if (b.diagram) subs[b.id] = fromView(b.diagram, `${key}#${b.id}`);
  }
  const blocks = (v.blocks ?? []).map((b) => ({ id: b.id, type: b.type, doc: b.doc, params: b.params }));
  return { path: key, name: v.name ?? v.file ?? key, doc: v.doc ?? "", blocks, wires: v.wires ?? [], inputs: ports(v.inputs), outputs: ports(v.outputs), view, subs };
}

/** Makes `d` (and its sub-diagrams) what loadDiagram(d.path) gives. */
export function registerDiagram(d: DiagramFile) {
  cache.set(d.path, Promise.resolve(d));
  for (const s of Object.values(d.subs ?? {})) registerDiagram(s);
}

export function loadDiagram(path: string): Promise<DiagramFile> {
  let p = cache.get(path);
  if (!p) {
    p = getFile(path).then((text) => {
      const d = JSON.parse(text) as Partial<DiagramFile>;
      return {
        path,
        name: d.name ?? path,
        doc: d.doc ?? "",
        blocks: d.blocks ?? [],
        wires: d.wires ?? [],
        inputs: d.inputs ?? {},
        outputs: d.outputs ?? {},
        view: d.view ?? {},
      };
    });
    p.catch(() => cache.delete(path));
    cache.set(path, p);
  }
  return p;
}

/** A robot's diagram: the header names it as the scenario file does (relative to the
 *  scenario's folder), or relative to the project. */
export async function loadRobotDiagram(scenarioPath: string, diagram: string): Promise<DiagramFile> {
  const candidates = [joinPath(dirname(scenarioPath), diagram), joinPath("", diagram)];
  let last: unknown = null;
  for (const c of candidates) {
    try {
      return await loadDiagram(c);
    } catch (e) {
      last = e;
    }
  }
  throw last;
}

export interface NodePorts {
  inputs: string[];
  outputs: string[];
}

/** The ports of each node as the wires use them; `inputs` and `outputs` are the
 *  diagram's own ports, drawn as two nodes at the edges. */
export function portsOf(d: DiagramFile): Map<string, NodePorts> {
  const m = new Map<string, NodePorts>();
  const get = (id: string) => {
    let p = m.get(id);
    if (!p) m.set(id, (p = { inputs: [], outputs: [] }));
    return p;
  };
  for (const b of d.blocks) get(b.id);
  if (Object.keys(d.inputs).length) get("inputs").outputs.push(...Object.keys(d.inputs));
  if (Object.keys(d.outputs).length) get("outputs").inputs.push(...Object.keys(d.outputs));
  for (const w of d.wires) {
    const f = parsePort(w.from);
    const t = parsePort(w.to);
    const fp = get(f.block).outputs;
    if (!fp.includes(f.port)) fp.push(f.port);
    const tp = get(t.block).inputs;
    if (!tp.includes(t.port)) tp.push(t.port);
  }
  return m;
}

export const kNodeWidth = 170;
export const nodeHeight = (p: NodePorts) => 44 + 18 * Math.max(p.inputs.length, p.outputs.length, 1);

const elk = new ELK();

/** Positions of every node: the file's where it has them, elkjs's layered layout when
 *  any node has none. */
export async function layout(d: DiagramFile, ports: Map<string, NodePorts>): Promise<Map<string, [number, number]>> {
  const ids = [...ports.keys()];
  const given = new Map<string, [number, number]>();
  for (const id of ids) if (d.view[id]) given.set(id, d.view[id]);
  const blocksPlaced = d.blocks.every((b) => given.has(b.id));
  if (blocksPlaced) return placeRootPorts(given, ports);
  const graph = await elk.layout({
    id: "root",
    layoutOptions: { "elk.algorithm": "layered", "elk.direction": "RIGHT", "elk.spacing.nodeNode": "30", "elk.layered.spacing.nodeNodeBetweenLayers": "60" },
    children: ids.map((id) => ({ id, width: kNodeWidth, height: nodeHeight(ports.get(id)!) })),
    edges: d.wires.map((w, i) => ({ id: `e${i}`, sources: [parsePort(w.from).block], targets: [parsePort(w.to).block] })),
  });
  return new Map((graph.children ?? []).map((c) => [c.id, [c.x ?? 0, c.y ?? 0]]));
}

function placeRootPorts(given: Map<string, [number, number]>, ports: Map<string, NodePorts>) {
  const xs = [...given.values()].map((p) => p[0]);
  const ys = [...given.values()].map((p) => p[1]);
  const minX = Math.min(...xs, 0);
  const maxX = Math.max(...xs, 0);
  const midY = ys.length ? (Math.min(...ys) + Math.max(...ys)) / 2 : 0;
  if (ports.has("inputs") && !given.has("inputs")) given.set("inputs", [minX - kNodeWidth - 60, midY]);
  if (ports.has("outputs") && !given.has("outputs")) given.set("outputs", [maxX + kNodeWidth + 60, midY]);
  return given;
}
