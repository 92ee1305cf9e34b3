// A large diagram zoomed out, drawn on ONE canvas instead of React Flow's nodes and edges:
// a box per block (its border red or orange for a diagnostic, blue when selected, its id
// once a box is wide enough to hold it) and a curve per wire, in the wire's colour. While
// the view pans or zooms, React Flow only changes its transform; this canvas redraws what
// is in view once per animation frame, and React renders nothing.
import { useStoreApi, type Edge, type ReactFlowState } from "@xyflow/react";
import { useEffect, useRef } from "react";
import { worst } from "./model";
import type { EditNode } from "./Nodes";

/** A block as the canvas draws it (flow coordinates, as React Flow places the node). */
export interface FarBox {
  id: string;
  x: number;
  y: number;
  w: number;
  h: number;
  kind: "block" | "note" | "own";
  sev: "" | "error" | "warning" | "note";
  selected: boolean;
}

/** What the canvas draws: the boxes, and the wires as [x1, y1, x2, y2] per stroke. */
export interface FarScene {
  boxes: FarBox[];
  wires: { stroke: string; width: number; ends: number[] }[];
}

const kNoteSize = { width: 200, height: 60 };

/** Where a node's handle `id` of `type` is, in flow coordinates (an edge's end, as React
 *  Flow draws it: the right side of a source, the left side of a target). */
function handleEnd(n: EditNode, id: string | null | undefined, type: "source" | "target"): [number, number] | null {
  const h = n.handles?.find((x) => x.type === type && x.id === id);
  if (!h) return null;
  return [n.position.x + h.x + (type === "source" ? (h.width ?? 0) : 0), n.position.y + h.y + (h.height ?? 0) / 2];
}

/** The scene of `nodes` and `edges` as the editor gives them to React Flow. */
export function farScene(nodes: EditNode[], edges: Edge[]): FarScene {
  const byId = new Map(nodes.map((n) => [n.id, n]));
  const boxes = nodes.map((n): FarBox => {
    const size = n.measured?.width ? n.measured : n.type === "note" ? kNoteSize : { width: n.width ?? 0, height: n.height ?? 0 };
    const kind = n.type === "note" ? "note" : n.type === "own" ? "own" : "block";
    return { id: n.id, x: n.position.x, y: n.position.y, w: size.width ?? 0, h: size.height ?? 0, kind, sev: worst(n.data.diagnostics), selected: !!n.selected };
  });
  const strokes = new Map<string, FarScene["wires"][number]>();
  for (const e of edges) {
    const s = byId.get(e.source);
    const t = byId.get(e.target);
    const a = s && handleEnd(s, e.sourceHandle, "source");
    const b = t && handleEnd(t, e.targetHandle, "target");
    if (!a || !b) continue;
    const stroke = String(e.style?.stroke ?? "#9aa3b0");
    const width = Number(e.style?.strokeWidth ?? 1.6);
    const key = `${stroke} ${width}`;
    if (!strokes.has(key)) strokes.set(key, { stroke, width, ends: [] });
    strokes.get(key)!.ends.push(a[0], a[1], b[0], b[1]);
  }
  return { boxes, wires: [...strokes.values()] };
}

/** The box under a point in flow coordinates (the last drawn, the topmost), or null. */
export function boxAt(scene: FarScene, x: number, y: number): FarBox | null {
  for (let i = scene.boxes.length - 1; i >= 0; i--) {
    const b = scene.boxes[i];
    if (x >= b.x && x <= b.x + b.w && y >= b.y && y <= b.y + b.h) return b;
  }
  return null;
}

/** React Flow's bezier control offset (getBezierPath, curvature 0.25). */
const offset = (d: number) => (d >= 0 ? 0.5 * d : 0.25 * 25 * Math.sqrt(-d));

const kFill = { block: "#eef2f8", note: "#fff6b3", own: "#f1f5ff" };
const kBorder = { "": "#8f9bb0", note: "#8f9bb0", warning: "#e08a00", error: "#c0172b" };
const kSelected = "#2463eb";

interface View {
  tx: number;
  ty: number;
  k: number;
  /** The flow rectangle in view. */
  x0: number;
  y0: number;
  x1: number;
  y1: number;
}

function drawWires(ctx: CanvasRenderingContext2D, scene: FarScene, v: View) {
  for (const w of scene.wires) {
    ctx.beginPath();
    const e = w.ends;
    for (let i = 0; i < e.length; i += 4) {
      const [ax, ay, bx, by] = [e[i], e[i + 1], e[i + 2], e[i + 3]];
      const c = offset(bx - ax);
      if (Math.max(ax, bx) + c < v.x0 || Math.min(ax, bx) - c > v.x1 || Math.max(ay, by) < v.y0 || Math.min(ay, by) > v.y1) continue;
      ctx.moveTo(ax, ay);
      ctx.bezierCurveTo(ax + c, ay, bx - c, by, bx, by);
    }
    ctx.strokeStyle = w.stroke;
    ctx.lineWidth = Math.max(w.width, 1 / v.k);
    ctx.stroke();
  }
}

const inView = (b: FarBox, v: View) => b.x + b.w >= v.x0 && b.x <= v.x1 && b.y + b.h >= v.y0 && b.y <= v.y1;

/** The boxes: one path per fill and per border colour (a few fills and strokes a frame). */
function drawBoxes(ctx: CanvasRenderingContext2D, shown: FarBox[], v: View) {
  for (const kind of ["block", "note", "own"] as const) {
    ctx.beginPath();
    for (const b of shown) if (b.kind === kind) ctx.rect(b.x, b.y, b.w, b.h);
    ctx.fillStyle = kFill[kind];
    ctx.fill();
  }
  const px = 1 / v.k;
  const border = (b: FarBox) => (b.selected ? kSelected : kBorder[b.sev]);
  for (const colour of new Set(shown.map(border))) {
    ctx.beginPath();
    for (const b of shown) if (border(b) === colour) ctx.rect(b.x, b.y, b.w, b.h);
    ctx.strokeStyle = colour;
    ctx.lineWidth = colour === kBorder[""] ? px : Math.max(2.5 * px, 4);
    ctx.stroke();
  }
}

/** Ids (and a diagnostic's dot) in screen pixels, once a box is wide enough for them. */
function drawLabels(ctx: CanvasRenderingContext2D, shown: FarBox[], v: View, dpr: number) {
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.font = "11px system-ui, sans-serif";
  ctx.fillStyle = "#1f2937";
  ctx.textBaseline = "top";
  for (const b of shown) {
    const sx = b.x * v.k + v.tx;
    const sy = b.y * v.k + v.ty;
    const sw = b.w * v.k;
    if (sw >= 44) ctx.fillText(b.id, sx + 4, sy + 4, sw - 8);
  }
  for (const b of shown) {
    if (b.sev !== "error" && b.sev !== "warning") continue;
    ctx.beginPath();
    ctx.arc((b.x + b.w) * v.k + v.tx, b.y * v.k + v.ty, Math.max(3, Math.min(7, 0.06 * b.w * v.k)), 0, 2 * Math.PI);
    ctx.fillStyle = kBorder[b.sev];
    ctx.fill();
  }
}

/** The scene drawn for React Flow's transform on a canvas of w x h CSS pixels. */
export function drawScene(ctx: CanvasRenderingContext2D, scene: FarScene, transform: [number, number, number], w: number, h: number, dpr: number) {
  const [tx, ty, k] = transform;
  const v: View = { tx, ty, k, x0: -tx / k, y0: -ty / k, x1: (w - tx) / k, y1: (h - ty) / k };
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.clearRect(0, 0, w, h);
  ctx.setTransform(dpr * k, 0, 0, dpr * k, dpr * tx, dpr * ty);
  drawWires(ctx, scene, v);
  const shown = scene.boxes.filter((b) => inView(b, v));
  drawBoxes(ctx, shown, v);
  drawLabels(ctx, shown, v, dpr);
  return shown.length;
}

const moved = (a: ReactFlowState, b: ReactFlowState) => a.transform !== b.transform || a.width !== b.width || a.height !== b.height;

/** The canvas, over React Flow's pane (the pane still pans, zooms and takes the clicks). */
export function FarCanvas({ scene }: { scene: FarScene }) {
  const ref = useRef<HTMLCanvasElement | null>(null);
  const store = useStoreApi();
  useEffect(() => {
    let frame = 0;
    const draw = () => {
      frame = 0;
      const c = ref.current;
      const ctx = c?.getContext("2d");
      if (!c || !ctx) return;
      const { transform, width, height } = store.getState();
      const dpr = window.devicePixelRatio || 1;
      const [bw, bh] = [Math.round(width * dpr), Math.round(height * dpr)];
      if (c.width !== bw || c.height !== bh) [c.width, c.height] = [bw, bh];
      const n = drawScene(ctx, scene, transform, width, height, dpr);
      c.dataset.drawn = String(Number(c.dataset.drawn ?? 0) + 1);
      c.dataset.boxes = String(n);
    };
    const ask = () => void (frame ||= requestAnimationFrame(draw));
    ask();
    const stop = store.subscribe((s, prev) => moved(s, prev) && ask());
    return () => {
      stop();
      cancelAnimationFrame(frame);
    };
  }, [scene, store]);
  return <canvas ref={ref} className="far-canvas" data-testid="far-canvas" />;
}
