// One editor tab: a diagram file as a graph (React Flow), its palette, the inspector of the
// selected block, and the checker's diagnostics of the text as it is now. The document is
// the file as parsed (doc.ts); every edit is a new document on the undo stack.
import {
  Background,
  Controls,
  ReactFlow,
  ReactFlowProvider,
  useReactFlow,
  type Connection,
  type Edge,
  type EdgeChange,
  type NodeChange,
  type OnConnectStartParams,
} from "@xyflow/react";
import "@xyflow/react/dist/style.css";
import { memo, useCallback, useEffect, useMemo, useRef, useState } from "react";
import * as api from "../api";
import { isSubDiagramType, layout as elkLayout, subDiagramFile, type DiagramFile, type NodePorts as LoadPorts } from "../diagram/load";
import { hook, type HookEditorTab } from "../testhook";
import type { Diagnostic } from "../types";
import * as D from "./doc";
import { boxAt, FarCanvas, farScene } from "./FarCanvas";
import { DiagramInspector, Inspector } from "./Inspector";
import { besideNeighbours, entries as catalogEntries, placeOf, portsOf, typeColour, typeFamily, withTypedPorts, type CheckView, type Entry } from "./model";
import { geometry, kWidth, nodeHeight, nodeTypes, useFar, type EditNode } from "./Nodes";
import { kDragType, Palette } from "./Palette";

/** The canvas draws the file's `view` this much wider and taller: the files' positions are
 *  a compact grid (160-180 apart), the nodes show their parameters. A move writes back. */
const kSX = 1.15;
const kSY = 1.5;
const toFile = (p: { x: number; y: number }): [number, number] => [p.x / kSX, p.y / kSY];

/** Copy and paste work between tabs: one clipboard for the page. */
let clipboard: D.Clip | null = null;

export interface LiveUse {
  runId: number;
  /** Whether a robot of the run uses this file (its diagram or a sub-diagram of it). */
  uses: boolean;
}

interface Props {
  path: string;
  active: boolean;
  live: LiveUse | null;
  onOpen(path: string): void;
  onDirty(path: string, dirty: boolean): void;
}

interface Opened {
  text: string;
  stamp: string | null;
}

interface Checked {
  doc: D.Doc;
  reply: api.CheckReply;
}

function useCatalog(path: string) {
  const [cat, setCat] = useState<Map<string, Entry>>(new Map());
  const [error, setError] = useState<string | null>(null);
  useEffect(() => {
    api
      .getCatalog(path)
      .then((c) => setCat(catalogEntries(c)))
      .catch((e) => setError(`no catalog: ${e.message ?? e}`));
  }, [path]);
  return { cat, error };
}

/** The server's check of the document, 150 ms after the last edit. */
function useCheck(path: string, doc: D.Doc | null) {
  const [checked, setChecked] = useState<Checked | null>(null);
  const [error, setError] = useState<string | null>(null);
  const seq = useRef(0);
  useEffect(() => {
    if (!doc) return;
    const n = ++seq.current;
    const h = window.setTimeout(() => {
      api
        .check(path, D.serialize(doc))
        .then((reply) => n === seq.current && (setChecked({ doc, reply }), setError(null)))
        .catch((e) => n === seq.current && setError(`check failed: ${e.message ?? e}`));
    }, 150);
    return () => window.clearTimeout(h);
  }, [path, doc]);
  return { checked, error };
}

const typing = (e: KeyboardEvent) => {
  const t = e.target as HTMLElement | null;
  return !!t && (t.tagName === "INPUT" || t.tagName === "TEXTAREA" || t.tagName === "SELECT" || t.isContentEditable);
};

/** Re-rendered only when its own props change (the page redraws ten times a second). */
export const Editor = memo(
  function Editor(p: Props) {
    return (
      <ReactFlowProvider>
        <EditorInner {...p} />
      </ReactFlowProvider>
    );
  },
  (a, b) => a.path === b.path && a.active === b.active && a.onOpen === b.onOpen && a.onDirty === b.onDirty && a.live?.runId === b.live?.runId && a.live?.uses === b.live?.uses,
);

const kNoDiagnostics: Diagnostic[] = [];
const kNoNodes: EditNode[] = [];
const kNoEdges: Edge[] = [];
/** A diagram of more nodes than this is large: React Flow draws only the nodes in view, and
 *  zoomed out (Nodes.tsx kFarZoom) the diagram is drawn on one canvas (FarCanvas.tsx). */
const kLarge = 300;

/** A node of fixed size: React Flow takes it as measured, and its handles as given. */
const fixedSize = (g: { width: number; height: number; handles: EditNode["handles"] }) => ({ width: g.width, height: g.height, measured: { width: g.width, height: g.height }, handles: g.handles });

/** The same object for a node whose drawing did not change, so that React Flow redraws only
 *  the nodes that did (a 1,000-block diagram pans and zooms smoothly). */
function useStable<T extends { id: string }>(list: T[], key: (x: T) => string): T[] {
  const cache = useRef(new Map<string, { sig: string; v: T }>());
  return useMemo(() => {
    const next = new Map<string, { sig: string; v: T }>();
    const out = list.map((x) => {
      const sig = key(x);
      const had = cache.current.get(x.id);
      const v = had && had.sig === sig ? had.v : x;
      next.set(x.id, { sig, v });
      return v;
    });
    cache.current = next;
    return out;
    // eslint-disable-next-line react-hooks/exhaustive-deps
  }, [list]);
}

/** The rectangle around the nodes (React Flow's own fit sees no nodes while on the canvas). */
function boundsOf(nodes: EditNode[]) {
  const xs = nodes.flatMap((n) => [n.position.x, n.position.x + (n.width ?? n.measured?.width ?? 0)]);
  const ys = nodes.flatMap((n) => [n.position.y, n.position.y + (n.height ?? n.measured?.height ?? 0)]);
  const [x, y] = [Math.min(...xs), Math.min(...ys)];
  return { x, y, width: Math.max(...xs) - x, height: Math.max(...ys) - y };
}

function EditorInner({ path, active, live, onOpen, onDirty }: Props) {
  const [opened, setOpened] = useState<Opened | null>(null);
  const [openError, setOpenError] = useState<string | null>(null);
  const [hist, setHist] = useState<D.History | null>(null);
  const [savedSerial, setSavedSerial] = useState("");
  const [selected, setSelected] = useState<string[]>([]);
  const [selectedWires, setSelectedWires] = useState<number[]>([]);
  const [dragPos, setDragPos] = useState<Record<string, [number, number]>>({});
  /** The size React Flow measured of each node that has no fixed size (a note): controlled
   *  nodes carry it back. Blocks have fixed sizes (Nodes.tsx `geometry`): never measured. */
  const [measured, setMeasured] = useState<Record<string, { width: number; height: number }>>({});
  const [autoPos, setAutoPos] = useState<Map<string, [number, number]>>(new Map());
  const [status, setStatus] = useState<string>("");
  const [conflict, setConflict] = useState<string | null>(null);
  const [refusal, setRefusal] = useState<{ x: number; y: number; text: string } | null>(null);
  const [applyResult, setApplyResult] = useState<{ ok: boolean; text: string; diagnostics: Diagnostic[] } | null>(null);
  const assignable = useRef<{ from: string; type: string; results: Map<string, api.Assignable> } | null>(null);
  const pointer = useRef({ x: 0, y: 0 });
  const wrapper = useRef<HTMLDivElement | null>(null);
  const flow = useReactFlow();
  /** Zoomed out: blocks drawn as boxes, wires without labels (changes only at the threshold). */
  const far = useFar();
  const { cat, error: catError } = useCatalog(path);

  const doc = hist ? D.current(hist) : null;
  const { checked, error: checkError } = useCheck(path, doc);
  const lastView = (checked?.reply.view ?? null) as CheckView | null;
  const typed = useRef<CheckView | null>(null);
  if (checked?.reply.ok && lastView) typed.current = lastView;
  const checkView = useMemo(() => withTypedPorts(lastView, typed.current), [lastView]);

  const load = useCallback(async () => {
    try {
      const o = await api.getFileStamped(path);
      const d = D.parseDoc(o.text);
      setOpened(o);
      setSavedSerial(D.serialize(d));
      setHist((h) => (h ? D.push(h, d) : D.start(d)));
      setOpenError(null);
    } catch (e) {
      setOpenError(`Cannot open ${path}: ${(e as Error).message ?? e}`);
    }
  }, [path]);
  useEffect(() => void load(), [load]);

  const edit = useCallback((f: (d: D.Doc) => D.Doc) => setHist((h) => (h ? D.push(h, f(D.current(h))) : h)), []);
  const dirty = !!doc && D.serialize(doc) !== savedSerial;
  useEffect(() => onDirty(path, dirty), [path, dirty, onDirty]);

  const ports = useMemo(() => (doc ? portsOf(doc, cat, checkView) : new Map()), [doc, cat, checkView]);

  // Where the file has no `view` for a block, it goes beside the blocks it is wired with
  // that the view places; a diagram with no view at all is laid out by elkjs, left to
  // right. A move writes the block's view.
  const needLayout = useMemo(() => {
    if (!doc) return false;
    const v = D.view(doc);
    return D.blocks(doc).some((b) => !v[b.id]);
  }, [doc]);
  const beside = useMemo(() => (doc && needLayout ? besideNeighbours(doc) : new Map<string, [number, number]>()), [doc, needLayout]);
  const viewed = !!doc && D.blocks(doc).some((b) => D.view(doc)[b.id]);
  useEffect(() => {
    if (!doc || !needLayout || viewed || autoPos.size) return;
    const lp = new Map<string, LoadPorts>([...ports].map(([id, x]) => [id, { inputs: x.inputs.map((q: { name: string }) => q.name), outputs: x.outputs.map((q: { name: string }) => q.name) }]));
    const file: DiagramFile = { path, name: "", doc: "", blocks: D.blocks(doc), wires: D.wires(doc), inputs: {}, outputs: {}, view: {} };
    void elkLayout(file, lp).then((m) => setAutoPos(m));
    // eslint-disable-next-line react-hooks/exhaustive-deps
  }, [needLayout, doc === null]);

  // Diagnostics, on the block or wire they name.
  const diagnostics = checked?.reply.diagnostics ?? kNoDiagnostics;
  const placed = useMemo(() => {
    const byBlock = new Map<string, Diagnostic[]>();
    const byWire = new Map<number, Diagnostic[]>();
    for (const dg of diagnostics) {
      const at = checked ? placeOf(dg, checked.doc) : {};
      if (at.block) byBlock.set(at.block, [...(byBlock.get(at.block) ?? []), dg]);
      if (at.wire !== undefined) byWire.set(at.wire, [...(byWire.get(at.wire) ?? []), dg]);
    }
    return { byBlock, byWire };
  }, [diagnostics, checked]);

  const derivedNodes = useMemo<EditNode[]>(() => {
    if (!doc) return [];
    const v = D.view(doc);
    const out: EditNode[] = [];
    const scaled = (p: [number, number] | undefined): [number, number] | undefined => (p ? [p[0] * kSX, p[1] * kSY] : undefined);
    const sel = new Set(selected);
    const at = (id: string, i: number): [number, number] => dragPos[id] ?? scaled(v[id] ?? beside.get(id)) ?? autoPos.get(id) ?? [40 + (i % 6) * 220, 40 + Math.floor(i / 6) * 160];
    D.blocks(doc).forEach((b, i) => {
      const params = b.params && typeof b.params === "object" && !Array.isArray(b.params) ? (b.params as D.Obj) : {};
      const comment = b.type === "flow.comment";
      const [x, y] = at(b.id, i);
      const data = {
        id: b.id,
        type: b.type,
        doc: typeof b.doc === "string" ? b.doc : undefined,
        params: Object.entries(params).map(([k, x]) => `${k} ${typeof x === "string" ? x : D.jsonText(x)}`),
        ports: ports.get(b.id) ?? { inputs: [], outputs: [] },
        sub: isSubDiagramType(b.type),
        diagnostics: placed.byBlock.get(b.id) ?? [],
        text: comment && typeof params.text === "string" ? params.text : undefined,
      };
      const size = comment ? { measured: measured[b.id] } : fixedSize(geometry(data, sel.has(b.id), false));
      out.push({ id: b.id, type: comment ? "note" : "block", position: { x, y }, selected: sel.has(b.id), ...size, data });
    });
    for (const own of ["inputs", "outputs"]) {
      if (!ports.has(own)) continue;
      const xs = out.map((n) => n.position.x);
      const ys = out.map((n) => n.position.y);
      const mid = ys.length ? (Math.min(...ys) + Math.max(...ys)) / 2 : 80;
      const def: [number, number] = own === "inputs" ? [Math.min(0, ...xs) - 220, mid] : [Math.max(0, ...xs) + 260, mid];
      const [x, y] = dragPos[own] ?? scaled(v[own]) ?? def;
      const data = { id: own, type: own, params: [], ports: ports.get(own)!, sub: false, diagnostics: placed.byBlock.get(own) ?? [] };
      out.push({ id: own, type: "own", position: { x, y }, ...fixedSize(geometry(data, sel.has(own), true)), selected: sel.has(own), deletable: false, draggable: false, data });
    }
    return out;
  }, [doc, dragPos, autoPos, beside, ports, selected, placed, measured]);
  const notes = useMemo(() => new Set(doc ? D.blocks(doc).filter((b) => b.type === "flow.comment").map((b) => b.id) : []), [doc]);
  const nodes = useStable(derivedNodes, (n) => JSON.stringify([n.position, n.selected, n.measured, n.handles, n.type, n.data]));

  const derivedEdges = useMemo<Edge[]>(() => {
    if (!doc) return [];
    const sel = new Set(selectedWires);
    const out: Edge[] = [];
    D.wires(doc).forEach((w, i) => {
      const f = D.endOf(w.from);
      const t = D.endOf(w.to);
      if (!ports.has(f.block) || !ports.has(t.block)) return;
      const type = ports.get(f.block)?.outputs.find((x: { name: string }) => x.name === f.port)?.type ?? "?";
      const member = w.from.split(".").slice(2).join(".");
      const diags = placed.byWire.get(i) ?? [];
      const sev = diags.some((d) => d.severity === "error") ? "error" : diags.length ? "warning" : "";
      out.push({
        id: `w${i}`,
        source: f.block,
        sourceHandle: f.port,
        target: t.block,
        targetHandle: t.port,
        selected: sel.has(i),
        label: member ? `.${member}` : undefined,
        className: `ewire${sev ? " " + sev : ""}`,
        style: { stroke: sev === "error" ? "#c0172b" : sev === "warning" ? "#e08a00" : typeColour(type), strokeWidth: sev ? 2.5 : 1.6 },
        data: { index: i, diagnostics: diags },
      });
    });
    return out;
  }, [doc, ports, placed, selectedWires]);
  const edges = useStable(derivedEdges, (e) => JSON.stringify([e.source, e.sourceHandle, e.target, e.targetHandle, e.selected, e.label, e.className, e.style]));
  /** A large diagram zoomed out: on the canvas, React Flow given no nodes and no edges. */
  const onCanvas = far && nodes.length > kLarge;
  const scene = useMemo(() => (onCanvas ? farScene(nodes, edges) : null), [onCanvas, nodes, edges]);

  // ---- edits ----
  const centre = (): [number, number] => {
    const r = wrapper.current?.getBoundingClientRect();
    if (!r) return [40, 40];
    const p = flow.screenToFlowPosition({ x: r.left + r.width / 2, y: r.top + r.height / 2 });
    return toFile({ x: p.x - kWidth / 2, y: p.y - 30 });
  };
  const addBlock = (type: string, at?: [number, number]) => {
    if (!doc) return;
    const r = D.addBlock(doc, type, at ?? centre());
    edit(() => r.doc);
    setSelected([r.id]);
    setSelectedWires([]);
  };
  const remove = () => {
    if (!selected.length && !selectedWires.length) return;
    edit((d) => D.removeBlocks(D.removeWires(d, selectedWires), selected.filter((s) => s !== "inputs" && s !== "outputs")));
    setSelected([]);
    setSelectedWires([]);
  };
  const doCopy = () => {
    if (doc && selected.length) clipboard = D.copy(doc, selected);
  };
  const doPaste = () => {
    if (!doc || !clipboard?.blocks.length) return;
    const clip = clipboard;
    const first = Object.values(clip.view)[0] ?? [0, 0];
    const c = centre();
    const inSame = clip.blocks.every((b) => D.block(doc, b.id));
    const offset: [number, number] = inSame ? [40, 40] : [c[0] - first[0], c[1] - first[1]];
    const r = D.paste(doc, clip, offset);
    edit(() => r.doc);
    setSelected(r.ids);
  };

  const save = useCallback(
    async (force = false) => {
      if (!doc || !opened) return;
      const text = D.serialize(doc);
      setStatus("saving…");
      try {
        const r = await api.putFile({ path, text, base: opened.text, expect_stamp: opened.stamp, force });
        const again = await api.getFileStamped(path);
        setOpened({ text: again.text, stamp: again.stamp ?? r.stamp });
        setSavedSerial(text);
        setConflict(null);
        setStatus(r.changed ? `saved ${new Date().toLocaleTimeString()}` : "saved: no byte changed");
        hookTab().lastSave = r;
      } catch (e) {
        if (e instanceof api.ApiError && e.status === 409) {
          setConflict(String(e.body?.error ?? "the file changed on disk since it was opened"));
          setStatus("");
        } else setStatus(`not saved: ${(e as Error).message ?? e}`);
      }
    },
    // eslint-disable-next-line react-hooks/exhaustive-deps
    [doc, opened, path],
  );

  const applyToRun = async () => {
    if (!doc || !live) return;
    try {
      const r = await api.editRun(live.runId, { robot: "*", kind: "diagram", file: path, text: D.serialize(doc) });
      setApplyResult({ ok: true, text: `applied to run ${live.runId}${r.t_ns !== undefined ? ` at t = ${(r.t_ns / 1e9).toFixed(3)} s` : ""}`, diagnostics: [] });
    } catch (e) {
      const body = e instanceof api.ApiError ? e.body : null;
      setApplyResult({ ok: false, text: `not applied: ${(e as Error).message ?? e}`, diagnostics: (body?.diagnostics as Diagnostic[]) ?? [] });
    }
  };

  // Keys: Ctrl+S save, Ctrl+Z / Ctrl+Shift+Z / Ctrl+Y, Ctrl+C / Ctrl+V, Delete.
  const keys = useRef<(e: KeyboardEvent) => void>(() => undefined);
  keys.current = (e: KeyboardEvent) => {
    const mod = e.ctrlKey || e.metaKey;
    const k = e.key.toLowerCase();
    if (mod && k === "s") {
      e.preventDefault();
      void save();
      return;
    }
    if (typing(e)) return;
    if (mod && k === "z" && !e.shiftKey) setHist((h) => h && D.undo(h));
    else if (mod && (k === "y" || (k === "z" && e.shiftKey))) setHist((h) => h && D.redo(h));
    else if (mod && k === "c") doCopy();
    else if (mod && k === "v") doPaste();
    else if (e.key === "Delete" || e.key === "Backspace") remove();
    else return;
    e.preventDefault();
  };
  useEffect(() => {
    if (!active) return;
    const h = (e: KeyboardEvent) => keys.current(e);
    window.addEventListener("keydown", h);
    return () => window.removeEventListener("keydown", h);
  }, [active]);

  // ---- React Flow ----
  const onNodesChange = (changes: NodeChange<EditNode>[]) => {
    let sel: string[] | null = null;
    const moving: Record<string, [number, number]> = {};
    let stopped = false;
    const sizes: Record<string, { width: number; height: number }> = {};
    for (const c of changes) {
      // Blocks have fixed sizes: only a note's measured size is kept.
      if (c.type === "dimensions" && c.dimensions && notes.has(c.id)) sizes[c.id] = c.dimensions;
      if (c.type === "select") {
        sel = sel ?? [...selected];
        sel = c.selected ? [...new Set([...sel, c.id])] : sel.filter((s) => s !== c.id);
      } else if (c.type === "position" && c.position) {
        moving[c.id] = [c.position.x, c.position.y];
        if (!c.dragging) stopped = true;
      } else if (c.type === "position" && c.dragging === false) stopped = true;
    }
    if (sel) setSelected(sel);
    if (Object.keys(sizes).length) setMeasured((m) => ({ ...m, ...sizes }));
    if (Object.keys(moving).length || stopped) {
      const next = { ...dragPos, ...moving };
      if (stopped) {
        edit((d) => D.moveBlocks(d, Object.fromEntries(Object.entries(next).map(([id, p]) => [id, toFile({ x: p[0], y: p[1] })]))));
        setDragPos({});
      } else setDragPos(next);
    }
  };
  const onEdgesChange = (changes: EdgeChange[]) => {
    let sel: number[] | null = null;
    for (const c of changes) {
      if (c.type !== "select") continue;
      const i = Number(c.id.slice(1));
      sel = sel ?? [...selectedWires];
      sel = c.selected ? [...new Set([...sel, i])] : sel.filter((s) => s !== i);
    }
    if (sel) setSelectedWires(sel);
  };

  const inputType = (node: string | null, handle: string | null | undefined) => ports.get(node ?? "")?.inputs.find((x: { name: string }) => x.name === handle)?.type;
  const outputType = (node: string | null, handle: string | null | undefined) => ports.get(node ?? "")?.outputs.find((x: { name: string }) => x.name === handle)?.type;

  // A drag from an output: the server says which of the canvas's input types it may flow
  // into (the checker's own rule and wording).
  const onConnectStart = (_: unknown, s: OnConnectStartParams) => {
    assignable.current = null;
    if (s.handleType !== "source") return;
    const from = outputType(s.nodeId, s.handleId);
    if (!from || from === "?") return;
    const to = new Set<string>();
    for (const np of ports.values()) for (const x of np.inputs) if (x.type !== "?") to.add(x.type);
    const list = [...to];
    const key = `${s.nodeId}.${s.handleId}`;
    assignable.current = { from: key, type: from, results: new Map() };
    api
      .assignable(from, list)
      .then((res) => {
        if (assignable.current?.from !== key) return;
        list.forEach((t, i) => assignable.current!.results.set(t, res[i]));
        hookTab().assignable = { from, results: Object.fromEntries(assignable.current.results) };
      })
      .catch(() => undefined);
  };
  const refused = (c: Connection | Edge): api.Assignable | null => {
    const a = assignable.current;
    if (!a || `${c.source}.${c.sourceHandle}` !== a.from) return null;
    const t = inputType(c.target, c.targetHandle);
    const r = t ? a.results.get(t) : undefined;
    return r && !r.ok ? r : null;
  };
  const isValidConnection = (c: Connection | Edge) => {
    if (c.source === c.target) return false;
    const r = refused(c);
    if (r) {
      const text = r.reason ?? "these types do not connect";
      window.requestAnimationFrame(() => setRefusal({ ...pointer.current, text }));
      hookTab().refusal = text;
      return false;
    }
    window.requestAnimationFrame(() => setRefusal(null));
    return true;
  };
  const onConnect = (c: Connection) => {
    if (!c.source || !c.target || refused(c)) return;
    edit((d) => D.addWire(d, `${c.source}.${c.sourceHandle}`, `${c.target}.${c.targetHandle}`));
  };
  const onConnectEnd = () => {
    assignable.current = null;
    window.setTimeout(() => setRefusal(null), 1500);
  };

  const focus = (id: string) => {
    setSelected([id]);
    const n = nodes.find((x) => x.id === id);
    if (n) void flow.setCenter(n.position.x + kWidth / 2, n.position.y + 40, { zoom: Math.max(flow.getZoom(), 0.9), duration: 200 });
  };

  // ---- the test hook ----
  const hookTab = (): HookEditorTab => {
    let t = hook.editor.tabs.find((x) => x.path === path);
    if (!t) hook.editor.tabs.push((t = { path, dirty: false, nodes: 0, edges: 0, selected: [], diagnostics: [], checked: 0, undo: 0, redo: 0 }));
    return t;
  };
  useEffect(() => {
    const t = hookTab();
    t.dirty = dirty;
    t.nodes = nodes.length;
    t.drawing = onCanvas ? "canvas" : "nodes";
    t.viewScale = [kSX, kSY];
    t.edges = edges.length;
    t.selected = selected;
    t.diagnostics = diagnostics;
    t.checked = checked ? t.checked + 1 : t.checked;
    t.checkMs = checked?.reply.ms;
    t.undo = hist?.at ?? 0;
    t.redo = hist ? hist.docs.length - 1 - hist.at : 0;
    t.text = doc ? D.serialize(doc) : undefined;
    t.opened = opened?.text;
    t.status = status;
    if (active) hook.editor.active = path;
  });
  useEffect(
    () => () => {
      hook.editor.tabs = hook.editor.tabs.filter((x) => x.path !== path);
    },
    [path],
  );

  const types = useMemo(() => {
    const s = new Set<string>();
    for (const np of ports.values()) for (const x of [...np.inputs, ...np.outputs]) if (x.type !== "?") s.add(typeFamily(x.type));
    return [...s].sort();
  }, [ports]);

  if (openError) return <div className="error editor-error">{openError}</div>;
  if (!doc) return <div className="hint editor-error">opening {path}…</div>;
  const one = selected.length === 1 && D.block(doc, selected[0]) ? selected[0] : null;
  const oneBlock = one ? D.block(doc, one)! : null;

  return (
    <div className="editor" data-testid="editor" data-path={path}>
      <div className="editor-bar">
        <button onClick={() => void save()} data-testid="save" title="Ctrl+S">
          Save{dirty ? " •" : ""}
        </button>
        <button onClick={() => setHist((h) => h && D.undo(h))} disabled={!D.canUndo(hist!)} title="Ctrl+Z" data-testid="undo">
          ↶ Undo
        </button>
        <button onClick={() => setHist((h) => h && D.redo(h))} disabled={!D.canRedo(hist!)} title="Ctrl+Shift+Z" data-testid="redo">
          ↷ Redo
        </button>
        <button onClick={doCopy} disabled={!selected.length} title="Ctrl+C">
          Copy
        </button>
        <button onClick={doPaste} title="Ctrl+V">
          Paste
        </button>
        <button onClick={remove} disabled={!selected.length && !selectedWires.length} title="Delete">
          Delete
        </button>
        {live?.uses && (
          <button onClick={() => void applyToRun()} data-testid="apply-run" title="send this text to the running robots that use this file (saving never does)">
            Apply to run {live.runId}
          </button>
        )}
        <span className="hint">{status}</span>
        <span className={`check-state ${checked?.reply.ok ? "ok" : "bad"}`} data-testid="check-state">
          {checkError ?? (checked ? (checked.reply.ok ? `✓ checks (${checked.reply.ms.toFixed(0)} ms)` : `✗ ${diagnostics.filter((d) => d.severity === "error").length} error(s)`) : "checking…")}
        </span>
      </div>
      {applyResult && (
        <div className={applyResult.ok ? "apply ok" : "problem"} data-testid="apply-result">
          {applyResult.text}
          <button className="small" onClick={() => setApplyResult(null)}>
            ✕
          </button>
        </div>
      )}
      <div className="editor-body">
        <Palette entries={cat} error={catError} onAdd={(t) => addBlock(t)} />
        <div
          className={`editor-canvas${far ? " far" : ""}`}
          ref={wrapper}
          onMouseMove={(e) => (pointer.current = { x: e.clientX, y: e.clientY })}
          onDragOver={(e) => {
            if (e.dataTransfer.types.includes(kDragType)) {
              e.preventDefault();
              e.dataTransfer.dropEffect = "copy";
            }
          }}
          onDrop={(e) => {
            const t = e.dataTransfer.getData(kDragType);
            if (!t) return;
            e.preventDefault();
            const q = flow.screenToFlowPosition({ x: e.clientX, y: e.clientY });
            addBlock(t, toFile({ x: q.x - kWidth / 2, y: q.y - 15 }));
          }}
        >
          <ReactFlow
            nodes={onCanvas ? kNoNodes : nodes}
            edges={onCanvas ? kNoEdges : edges}
            nodeTypes={nodeTypes}
            onNodesChange={onNodesChange}
            onEdgesChange={onEdgesChange}
            onConnectStart={onConnectStart}
            onConnect={onConnect}
            onConnectEnd={onConnectEnd}
            isValidConnection={isValidConnection}
            onNodeDoubleClick={(_, n) => {
              const b = D.block(doc, n.id);
              if (b && isSubDiagramType(b.type)) onOpen(cat.get(b.type)?.diagram?.file ?? subDiagramFile(b.type, path));
            }}
            onPaneClick={(e) => {
              // On the canvas, a click on a block selects it.
              const p = scene && flow.screenToFlowPosition({ x: e.clientX, y: e.clientY });
              const hit = scene && p ? boxAt(scene, p.x, p.y) : null;
              setSelected(hit ? [hit.id] : []);
              setSelectedWires([]);
            }}
            deleteKeyCode={null}
            selectionKeyCode="Shift"
            multiSelectionKeyCode={["Shift", "Control", "Meta"]}
            fitView
            fitViewOptions={{ padding: 0.05, maxZoom: 1 }}
            minZoom={0.05}
            onlyRenderVisibleElements={nodes.length > kLarge}
            proOptions={{ hideAttribution: true }}
          >
            {!far && <Background />}
            {scene && <FarCanvas scene={scene} />}
            <Controls showInteractive={false} onFitView={() => scene && void flow.fitBounds(boundsOf(nodes), { padding: 0.05 })} />
          </ReactFlow>
          <div className="legend" data-testid="legend">
            {types.map((t) => (
              <span key={t}>
                <i style={{ background: typeColour(t === "record {…}" ? "{" : t === "list<…>" ? "list" : t) }} />
                {t}
              </span>
            ))}
          </div>
          {refusal && (
            <div className="refusal" data-testid="refusal" style={{ left: refusal.x + 14, top: refusal.y + 14 }}>
              ✕ {refusal.text}
            </div>
          )}
          {needLayout && <div className="layout-note hint">laid out automatically (the file has no view for some blocks): move one to write its position</div>}
        </div>
        <div className="editor-side">
          <h4>{one ? `Block ${one}` : "The diagram"}</h4>
          {oneBlock ? (
            <Inspector doc={doc} id={one!} entry={cat.get(oneBlock.type)} diagnostics={placed.byBlock.get(one!) ?? []} edit={edit} />
          ) : (
            <>
              <div className="hint">Select a block to edit its parameters. Drag from an output (right) to an input (left) to wire them; Delete removes the selection.</div>
              <DiagramInspector doc={doc} edit={edit} />
            </>
          )}
          <h4>
            Diagnostics <span className="hint">{diagnostics.length ? `${diagnostics.length}` : "none"}</span>
          </h4>
          <ul className="diagnostics edit-diagnostics" data-testid="diagnostics">
            {diagnostics.map((d, i) => {
              const at = checked ? placeOf(d, checked.doc) : {};
              const target = at.block ?? (at.wire !== undefined ? D.endOf(D.wires(checked!.doc)[at.wire]?.to ?? "").block : undefined);
              return (
                <li key={i} className={d.severity} onClick={() => target && focus(target)} data-block={target}>
                  <b>
                    {d.severity}[{d.code}]
                  </b>{" "}
                  {target && <code>{at.wire !== undefined ? `wire ${at.wire}` : target}</code>}: {d.message}
                  {d.hint && <div className="hint">hint: {d.hint}</div>}
                </li>
              );
            })}
          </ul>
        </div>
      </div>
      {conflict && (
        <div className="dialog-back">
          <div className="dialog" data-testid="conflict">
            <h4>{path} changed on disk</h4>
            <p>{conflict}. It was changed since you opened it (by another program or tab).</p>
            <div className="dialog-buttons">
              <button onClick={() => void save(true)} data-testid="conflict-overwrite">
                Overwrite it with mine
              </button>
              <button
                onClick={() => {
                  setConflict(null);
                  void load();
                }}
                data-testid="conflict-reload"
              >
                Reload theirs (mine can be undone)
              </button>
              <button onClick={() => setConflict(null)} data-testid="conflict-cancel">
                Cancel
              </button>
            </div>
          </div>
        </div>
      )}
    </div>
  );
}

export { nodeHeight };
