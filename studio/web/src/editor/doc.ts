// The editor's document: a diagram file as lossless-json parses it (every number keeps its
// source text: "0.0" stays "0.0"), and every edit a pure function doc -> doc. The file on
// disk stays the truth: the server writes the canonical form of what `serialize` gives
// (PUT /api/file), so an edit changes only the lines of the values it changed.
import { isLosslessNumber, LosslessNumber, parse, stringify } from "lossless-json";

export type Json = null | boolean | string | LosslessNumber | Json[] | { [k: string]: Json };
export type Obj = { [k: string]: Json };
export type Doc = Obj;

export interface Block extends Obj {
  id: string;
  type: string;
}
export interface Wire extends Obj {
  from: string;
  to: string;
}

/** The text of a diagram file as a document; throws on text that is not JSON. */
export function parseDoc(text: string): Doc {
  const v = parse(text) as Json;
  if (!v || typeof v !== "object" || Array.isArray(v) || isLosslessNumber(v)) throw new Error("a diagram file is a JSON object");
  return v as Doc;
}

/** Documents are never changed in place (every edit makes a new one), so what is derived
 *  from one is kept with it: a 1,000-block diagram asks for its text and its view many
 *  times a render. */
const texts = new WeakMap<Doc, string>();
const views = new WeakMap<Doc, Record<string, [number, number]>>();

/** The document as JSON text (compact; the server lays it out canonically). */
export function serialize(d: Doc): string {
  let t = texts.get(d);
  if (t === undefined) texts.set(d, (t = stringify(d) ?? "{}"));
  return t;
}

export const num = (v: number) => new LosslessNumber(String(v));
export const isNum = (v: unknown): v is LosslessNumber => isLosslessNumber(v);

/** A plain JS value (numbers as numbers) of a document value, for display. */
export function plain(v: Json | undefined): unknown {
  if (isNum(v)) return Number(v.value);
  if (Array.isArray(v)) return v.map(plain);
  if (v && typeof v === "object") return Object.fromEntries(Object.entries(v).map(([k, x]) => [k, plain(x)]));
  return v;
}

/** A document value as JSON text, numbers as written. */
export const jsonText = (v: Json | undefined) => (v === undefined ? "" : (stringify(v) ?? ""));

export function blocks(d: Doc): Block[] {
  return Array.isArray(d.blocks) ? (d.blocks as Block[]) : [];
}
export function wires(d: Doc): Wire[] {
  return Array.isArray(d.wires) ? (d.wires as Wire[]) : [];
}
/** The blocks' positions (a copy: the caller may change it). */
export function view(d: Doc): Record<string, [number, number]> {
  let out = views.get(d);
  if (!out) {
    out = {};
    const v = d.view;
    if (v && typeof v === "object" && !Array.isArray(v) && !isNum(v))
      for (const [k, p] of Object.entries(v)) if (Array.isArray(p) && p.length === 2) out[k] = [Number(plain(p[0])), Number(plain(p[1]))];
    views.set(d, out);
  }
  return { ...out };
}
export function block(d: Doc, id: string): Block | undefined {
  return blocks(d).find((b) => b.id === id);
}
/** The names of a declaration object (params, inputs, outputs, variables). */
export function declared(d: Doc, key: "params" | "inputs" | "outputs" | "variables"): string[] {
  const v = d[key];
  return v && typeof v === "object" && !Array.isArray(v) && !isNum(v) ? Object.keys(v) : [];
}

/** The block (or "inputs" / "outputs") and port of a wire end: "me.pose.heading" -> me, pose. */
export function endOf(s: string): { block: string; port: string } {
  const [block, port] = s.split(".");
  return { block, port: port ?? "" };
}

/** The document with `key` set to `value`, the key kept where it was (new keys at the end;
 *  `view` is written last by the formatter whatever its place). */
function withKey(o: Obj, key: string, value: Json | undefined): Obj {
  const out: Obj = {};
  let done = false;
  for (const [k, v] of Object.entries(o)) {
    if (k === key) {
      done = true;
      if (value !== undefined) out[k] = value;
    } else out[k] = v;
  }
  if (!done && value !== undefined) out[key] = value;
  return out;
}

/** A member of the file set (name, doc, params, inputs, outputs, variables); undefined removes it. */
export const setTop = (d: Doc, key: string, value: Json | undefined): Doc => withKey(d, key, value);

const ids = (d: Doc) => new Set([...blocks(d).map((b) => b.id), "inputs", "outputs"]);

/** An id not yet used in `taken`: the base itself, else base_2, base_3, ... */
export function freshId(base: string, taken: Set<string>): string {
  const stem = base.replace(/[^A-Za-z0-9_]/g, "_").replace(/^(\d)/, "_$1") || "block";
  if (!taken.has(stem)) return stem;
  const m = /^(.*)_(\d+)$/.exec(stem);
  const root = m ? m[1] : stem;
  for (let i = m ? Number(m[2]) + 1 : 2; ; i++) if (!taken.has(`${root}_${i}`)) return `${root}_${i}`;
}

/** The id a new block of `type` gets: its last name ("math.add" -> "add", "parts/own_pose.diagram.json" -> "own_pose"). */
export function baseId(type: string): string {
  const last = type.replace(/\.diagram\.json$/, "").split(/[./]/).pop() ?? "block";
  return last || "block";
}

const pos = (p: [number, number]): Json => [num(Math.round(p[0])), num(Math.round(p[1]))];

function setView(d: Doc, entries: Record<string, [number, number] | undefined>): Doc {
  let v: Obj = d.view && typeof d.view === "object" && !Array.isArray(d.view) && !isNum(d.view) ? (d.view as Obj) : {};
  for (const [id, p] of Object.entries(entries)) v = withKey(v, id, p ? pos(p) : undefined);
  return withKey(d, "view", v);
}

/** A new block of `type` at `at`; its id is fresh. */
export function addBlock(d: Doc, type: string, at: [number, number], params?: Obj): { doc: Doc; id: string } {
  const id = freshId(baseId(type), ids(d));
  const b: Obj = { id, type };
  if (params && Object.keys(params).length) b.params = params;
  const next = withKey(d, "blocks", [...blocks(d), b]);
  return { doc: setView(next, { [id]: at }), id };
}

/** Without the blocks `gone`, the wires to and from them, and their `view` lines. */
export function removeBlocks(d: Doc, gone: string[]): Doc {
  if (!gone.length) return d;
  const g = new Set(gone);
  const touches = (w: Wire) => g.has(endOf(w.from).block) || g.has(endOf(w.to).block);
  let next = withKey(d, "blocks", blocks(d).filter((b) => !g.has(b.id)));
  if (Array.isArray(d.wires)) next = withKey(next, "wires", wires(d).filter((w) => !touches(w)));
  const inView = Object.keys(view(d)).filter((id) => g.has(id));
  return inView.length ? setView(next, Object.fromEntries(inView.map((id) => [id, undefined]))) : next;
}

/** Without the wires at these indices. */
export function removeWires(d: Doc, indices: number[]): Doc {
  if (!indices.length) return d;
  const g = new Set(indices);
  return withKey(d, "wires", wires(d).filter((_, i) => !g.has(i)));
}

/** Blocks moved: their `view` entries written (whole numbers), the others untouched. */
export function moveBlocks(d: Doc, to: Record<string, [number, number]>): Doc {
  const old = view(d);
  const changed = Object.entries(to).filter(([id, p]) => !old[id] || Math.round(p[0]) !== old[id][0] || Math.round(p[1]) !== old[id][1]);
  return changed.length ? setView(d, Object.fromEntries(changed)) : d;
}

/** A wire from "block.port" to "block.port", unless the same wire is there already. */
export function addWire(d: Doc, from: string, to: string): Doc {
  if (wires(d).some((w) => w.from === from && w.to === to)) return d;
  return withKey(d, "wires", [...wires(d), { from, to }]);
}

function mapBlock(d: Doc, id: string, f: (b: Block) => Block): Doc {
  return withKey(d, "blocks", blocks(d).map((b) => (b.id === id ? f(b) : b)));
}

/** Block `id`'s parameter `name` set to `value` (undefined: removed; the last one removed
 *  takes `params` with it). */
export function setParam(d: Doc, id: string, name: string, value: Json | undefined): Doc {
  return mapBlock(d, id, (b) => {
    const params = b.params && typeof b.params === "object" && !Array.isArray(b.params) && !isNum(b.params) ? (b.params as Obj) : {};
    const next = withKey(params, name, value);
    return withKey(b, "params", Object.keys(next).length ? next : undefined) as Block;
  });
}

/** Block `id`'s doc (empty: none). */
export function setBlockDoc(d: Doc, id: string, text: string): Doc {
  return mapBlock(d, id, (b) => withKey(b, "doc", text ? text : undefined) as Block);
}

/** A wire end with its block renamed. */
function renameEnd(s: string, from: string, to: string): string {
  const i = s.indexOf(".");
  return i > 0 && s.slice(0, i) === from ? to + s.slice(i) : s;
}

/** Block `id` renamed to `to` (its wires and view line follow); unchanged when `to` is taken. */
export function renameBlock(d: Doc, id: string, to: string): Doc {
  if (id === to || ids(d).has(to) || !/^[A-Za-z_][A-Za-z0-9_]*$/.test(to)) return d;
  let next = mapBlock(d, id, (b) => withKey(b, "id", to) as Block);
  if (Array.isArray(d.wires)) next = withKey(next, "wires", wires(d).map((w) => withKey(withKey(w, "from", renameEnd(w.from, id, to)), "to", renameEnd(w.to, id, to)) as Wire));
  const v = next.view;
  if (v && typeof v === "object" && !Array.isArray(v) && !isNum(v) && id in v) {
    next = withKey(next, "view", Object.fromEntries(Object.entries(v).map(([k, p]) => [k === id ? to : k, p])));
  }
  return next;
}

/** What copy takes: blocks, the wires among them, their positions. */
export interface Clip {
  blocks: Block[];
  wires: Wire[];
  view: Record<string, [number, number]>;
}

export function copy(d: Doc, selected: string[]): Clip {
  const s = new Set(selected);
  const v = view(d);
  return {
    blocks: blocks(d).filter((b) => s.has(b.id)),
    wires: wires(d).filter((w) => s.has(endOf(w.from).block) && s.has(endOf(w.to).block)),
    view: Object.fromEntries(selected.filter((id) => v[id]).map((id) => [id, v[id]])),
  };
}

/** The clip pasted, moved by `offset`; a clashing id is renamed (add -> add_2) and its
 *  wires follow. Returns the new blocks' ids. */
export function paste(d: Doc, clip: Clip, offset: [number, number]): { doc: Doc; ids: string[] } {
  const taken = ids(d);
  const rename = new Map<string, string>();
  for (const b of clip.blocks) {
    const id = freshId(b.id, taken);
    taken.add(id);
    rename.set(b.id, id);
  }
  const end = (s: string) => {
    const e = endOf(s);
    const to = rename.get(e.block);
    return to ? renameEnd(s, e.block, to) : s;
  };
  const newBlocks = clip.blocks.map((b) => withKey(b, "id", rename.get(b.id)!) as Block);
  const newWires = clip.wires.map((w) => withKey(withKey(w, "from", end(w.from)), "to", end(w.to)) as Wire);
  let next = withKey(d, "blocks", [...blocks(d), ...newBlocks]);
  if (newWires.length) next = withKey(next, "wires", [...wires(d), ...newWires]);
  const at: Record<string, [number, number]> = {};
  clip.blocks.forEach((b, i) => {
    const p = clip.view[b.id] ?? [40 + 30 * i, 40 + 30 * i];
    at[rename.get(b.id)!] = [p[0] + offset[0], p[1] + offset[1]];
  });
  return { doc: setView(next, at), ids: [...rename.values()] };
}

/** A value typed in a parameter field as JSON: "$name" a reference, a number as its text,
 *  true/false, else a string. `kind` is the catalog's type of the parameter. */
export function valueOf(text: string, kind: string): Json {
  const t = text.trim();
  if (t.startsWith("$")) return t;
  if (kind === "number" || kind === "int") return /^-?(0|[1-9]\d*)(\.\d+)?([eE][+-]?\d+)?$/.test(t) ? new LosslessNumber(t) : text;
  if (kind === "bool") return t === "true" ? true : t === "false" ? false : text;
  if (kind === "string") return text;
  try {
    return parse(t) as Json;
  } catch {
    return text;
  }
}

/** Undo and redo: a stack of documents. */
export interface History {
  docs: Doc[];
  at: number;
}
export const kHistory = 200;

export const start = (d: Doc): History => ({ docs: [d], at: 0 });
export const current = (h: History): Doc => h.docs[h.at];

/** `d` after the current one (the redo steps are dropped); the same doc is no step. */
export function push(h: History, d: Doc): History {
  if (d === current(h)) return h;
  const docs = [...h.docs.slice(Math.max(0, h.at + 1 - kHistory + 1), h.at + 1), d];
  return { docs, at: docs.length - 1 };
}
export const undo = (h: History): History => (h.at > 0 ? { ...h, at: h.at - 1 } : h);
export const redo = (h: History): History => (h.at < h.docs.length - 1 ? { ...h, at: h.at + 1 } : h);
export const canUndo = (h: History) => h.at > 0;
export const canRedo = (h: History) => h.at < h.docs.length - 1;
