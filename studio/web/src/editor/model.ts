// What the editor draws, from the document, the catalog and the last check: each node's
// ports with their types, the colour of a type, where a diagnostic belongs.
import type { Catalog, CatalogBlock, CatalogDiagram, CatalogParam, CatalogPort } from "../api";
import type { Diagnostic } from "../types";
import { blocks, declared, endOf, view, wires, type Doc } from "./doc";

export interface Port {
  name: string;
  type: string;
  doc?: string;
  fault?: boolean;
  /** A wire uses it. */
  wired?: boolean;
}
export interface NodePorts {
  inputs: Port[];
  outputs: Port[];
}

interface ViewPort {
  name: string;
  type?: string;
  doc?: string;
}
interface ViewBlock {
  id: string;
  type?: string;
  inputs?: ViewPort[];
  outputs?: ViewPort[];
}
/** The check's `view` (engine/compile/diagram_view.h): the ports' resolved types. */
export interface CheckView {
  inputs?: ViewPort[];
  outputs?: ViewPort[];
  blocks?: ViewBlock[];
}

/** `v` with each block's ports completed from `typed`, the last view that compiled, where
 *  the block is there with the same type: while the text has an error (an output declared
 *  and not yet wired), the ports only a compile resolves (flow.if's then and else) stay. */
export function withTypedPorts(v: CheckView | null, typed: CheckView | null): CheckView | null {
  if (!v || !typed || v === typed) return v;
  const had = new Map((typed.blocks ?? []).map((b) => [b.id, b]));
  const more = (a: ViewPort[] = [], b: ViewPort[] = []) => [...a, ...b.filter((p) => !a.some((q) => q.name === p.name))];
  const blocks = (v.blocks ?? []).map((b) => {
    const t = had.get(b.id);
    return t && t.type === b.type ? { ...b, inputs: more(b.inputs, t.inputs), outputs: more(b.outputs, t.outputs) } : b;
  });
  return { ...v, blocks };
}

/** A catalog entry for a block type: a library block or a project diagram. */
export interface Entry {
  type: string;
  family: string;
  doc: string;
  inputs: CatalogPort[];
  outputs: CatalogPort[];
  params: CatalogParam[];
  diagram?: CatalogDiagram;
  layoutOnly?: boolean;
}

/** A project diagram's declared parameters as catalog parameters (the default as text). */
function diagramParams(d: CatalogDiagram): CatalogParam[] {
  const list = Array.isArray(d.params) ? d.params : Object.entries(d.params ?? {}).map(([name, p]) => ({ name, ...(p as Record<string, unknown>) }));
  return list.map((p) => {
    const q = { type: "any", ...(p as Record<string, unknown>) } as CatalogParam;
    if (q.default_text === undefined && q.default !== undefined && q.default !== null) q.default_text = JSON.stringify(q.default);
    return q;
  });
}

export function entries(c: Catalog | null): Map<string, Entry> {
  const m = new Map<string, Entry>();
  for (const b of c?.blocks ?? []) m.set(b.type, fromBlock(b));
  for (const d of c?.diagrams ?? [])
    m.set(d.type, { type: d.type, family: "project diagrams", doc: d.doc, inputs: d.inputs ?? [], outputs: d.outputs ?? [], params: diagramParams(d), diagram: d });
  return m;
}

function fromBlock(b: CatalogBlock): Entry {
  const dyn = b.dynamic_ports?.with_defaults;
  return {
    type: b.type,
    family: b.family,
    doc: b.doc,
    inputs: b.inputs.length || !dyn ? b.inputs : dyn.inputs,
    outputs: dyn && dyn.outputs.length > b.outputs.length ? dyn.outputs : b.outputs,
    params: b.params,
    layoutOnly: b.layout_only,
  };
}

const add = (list: Port[], p: Port) => {
  const had = list.find((x) => x.name === p.name);
  if (!had) list.push(p);
  else if (had.type === "?" && p.type !== "?") had.type = p.type;
};

/** Every node's ports: the check's view where it has the block, else the catalog's, and
 *  every port a wire names. "inputs" and "outputs" are the diagram's own ports. */
export function portsOf(d: Doc, cat: Map<string, Entry>, v: CheckView | null): Map<string, NodePorts> {
  const m = new Map<string, NodePorts>();
  const viewed = new Map((v?.blocks ?? []).map((b) => [b.id, b]));
  for (const b of blocks(d)) {
    const p: NodePorts = { inputs: [], outputs: [] };
    const vb = viewed.get(b.id);
    const e = cat.get(b.type);
    for (const x of vb?.inputs ?? []) add(p.inputs, { name: x.name, type: x.type ?? "?", doc: x.doc });
    for (const x of vb?.outputs ?? []) add(p.outputs, { name: x.name, type: x.type ?? "?", doc: x.doc, fault: x.type === "fault" });
    if (!vb) {
      for (const x of e?.inputs ?? []) add(p.inputs, { name: x.name, type: x.type, doc: x.doc });
      for (const x of e?.outputs ?? []) add(p.outputs, { name: x.name, type: x.type, doc: x.doc, fault: x.fault });
    } else {
      for (const x of p.inputs.concat(p.outputs)) {
        const c = [...(e?.inputs ?? []), ...(e?.outputs ?? [])].find((y) => y.name === x.name);
        if (c && !x.doc) x.doc = c.doc;
      }
    }
    m.set(b.id, p);
  }
  const own = (key: "inputs" | "outputs", vp: ViewPort[] | undefined) => {
    const names = declared(d, key);
    if (!names.length) return;
    const decl = d[key] as Record<string, { type?: string; doc?: string }>;
    const ports = names.map((n) => {
      const t = vp?.find((x) => x.name === n)?.type ?? (typeof decl[n]?.type === "string" ? decl[n].type : "any");
      return { name: n, type: t ?? "any", doc: typeof decl[n]?.doc === "string" ? decl[n].doc : undefined };
    });
    m.set(key, key === "inputs" ? { inputs: [], outputs: ports } : { inputs: ports, outputs: [] });
  };
  own("inputs", v?.inputs);
  own("outputs", v?.outputs);
  for (const w of wires(d)) {
    const f = endOf(w.from);
    const t = endOf(w.to);
    const fp = m.get(f.block);
    if (fp && f.port) add(fp.outputs, { name: f.port, type: "?" });
    const used = fp?.outputs.find((x) => x.name === f.port);
    if (used) used.wired = true;
    const tp = m.get(t.block);
    if (tp && t.port) add(tp.inputs, { name: t.port, type: "?" });
  }
  return m;
}

/** A type's colour: fixed for the common ones, a hue from its text for the rest. */
const fixed: Record<string, string> = {
  number: "#2463eb",
  int: "#0f9488",
  bool: "#e07b00",
  string: "#2f9e44",
  vec2: "#8b3fd9",
  pose: "#a0522d",
  scan: "#5f6b7a",
  any: "#9aa3b0",
  fault: "#d62728",
  "?": "#c3c9d2",
};
export function typeColour(t: string): string {
  if (fixed[t]) return fixed[t];
  if (t.startsWith("{")) return "#c2185b";
  if (t.startsWith("list")) return "#6d4c41";
  let h = 0;
  for (const ch of t) h = (h * 31 + ch.charCodeAt(0)) % 360;
  return `hsl(${h} 55% 42%)`;
}
/** The name of a type in the legend: records and lists by their kind. */
export const typeFamily = (t: string) => (t.startsWith("{") ? "record {…}" : t.startsWith("list") ? "list<…>" : t);

/** Where a diagnostic belongs: a block (by the JSON pointer's index into the checked doc,
 *  else its `block`), or a wire. */
export function placeOf(diag: Diagnostic, checked: Doc): { block?: string; wire?: number } {
  const m = /^\/(blocks|wires|view)\/([^/]+)/.exec(diag.pointer ?? "");
  if (m?.[1] === "blocks") {
    const b = blocks(checked)[Number(m[2])];
    if (b) return { block: b.id };
  }
  if (m?.[1] === "wires") return { wire: Number(m[2]) };
  if (m?.[1] === "view") return { block: m[2] };
  if (diag.block) return { block: diag.block.split("/")[0] };
  return {};
}

export const worst = (list: Diagnostic[]) => (list.some((d) => d.severity === "error") ? "error" : list.some((d) => d.severity === "warning") ? "warning" : list.length ? "note" : "");

/** How far (in the file's units) a block the view does not place goes from its neighbour. */
const kBeside = 160;

/** Where a file's `view` places some blocks but not all (import-vpl's reply and notify
 *  blocks), each of the others beside the blocks it is wired with, in the view's own units:
 *  right of its sources, else left of its targets, at their mean height. Empty when the
 *  view places no block (elkjs lays such a diagram out). A block wired to nothing placed
 *  is left out. */
export function besideNeighbours(d: Doc): Map<string, [number, number]> {
  const v = view(d);
  const at = new Map<string, [number, number]>();
  for (const b of blocks(d)) if (v[b.id]) at.set(b.id, v[b.id]);
  const out = new Map<string, [number, number]>();
  if (!at.size) return out;
  const links = wires(d).map((w) => [endOf(w.from).block, endOf(w.to).block]);
  const missing = blocks(d)
    .map((b) => b.id)
    .filter((id) => !at.has(id));
  for (let more = true; more; ) {
    more = false;
    for (const id of missing) {
      if (at.has(id)) continue;
      const from = links.flatMap(([f, t]) => (t === id && at.has(f) ? [at.get(f)!] : []));
      const to = links.flatMap(([f, t]) => (f === id && at.has(t) ? [at.get(t)!] : []));
      const near = from.length ? from : to;
      if (!near.length) continue;
      const x = from.length ? Math.max(...from.map((p) => p[0])) + kBeside : Math.min(...to.map((p) => p[0])) - kBeside;
      const p: [number, number] = [x, near.reduce((s, q) => s + q[1], 0) / near.length];
      at.set(id, p);
      out.set(id, p);
      more = true;
    }
  }
  return out;
}
