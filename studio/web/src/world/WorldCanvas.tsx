// The world from above, redrawn on every animation frame (requestAnimationFrame), with
// positions interpolated between the frames the server sends.
import { useEffect, useRef } from "react";
import type { WorldSource } from "../model";
import { hook } from "../testhook";
import { drawScene, sceneBounds, toScreen, toWorld, type Scene, type View } from "./draw";

export type ViewMode = "fit" | "free" | "follow";

interface Props {
  source: WorldSource | null;
  selected: string | null;
  onSelect(name: string | null): void;
  mode: ViewMode;
  onMode(m: ViewMode): void;
}

function fit(v: View, b: [number, number, number, number], smooth: boolean) {
  const [x0, x1, z0, z1] = b;
  const scale = Math.min(v.width / (x1 - x0), v.height / (z1 - z0), 400);
  const k = smooth ? 0.5 : 1;
  v.cx += ((x0 + x1) / 2 - v.cx) * k;
  v.cz += ((z0 + z1) / 2 - v.cz) * k;
  v.scale += (scale - v.scale) * k;
}

function recordForTests(v: View, s: Scene, now: number, last: number) {
  hook.robots = s.frame.robots.map((r, i) => {
    const [px, py] = toScreen(v, r.x, r.z);
    const name = s.header.robots[i]?.name ?? String(i);
    return { name, x: r.x, z: r.z, heading: r.heading, formation: r.formation, px, py };
  });
  hook.formation = Object.fromEntries(hook.robots.map((r) => [r.name, r.formation]));
  hook.t = s.frame.t;
  hook.state = s.frame.state;
  hook.rtf = s.frame.rtf;
  if (last) {
    hook.frameTimes.push(now - last);
    if (hook.frameTimes.length > 120) hook.frameTimes.shift();
  }
  hook.drawn++;
}

export function WorldCanvas({ source, selected, onSelect, mode, onMode }: Props) {
  const canvasRef = useRef<HTMLCanvasElement>(null);
  const view = useRef<View>({ cx: 0, cz: 0, scale: 40, width: 1, height: 1 });
  const props = useRef({ source, selected, mode });
  props.current = { source, selected, mode };
  const fitted = useRef<WorldSource | null>(null);

  useEffect(() => {
    let raf = 0;
    let last = 0;
    const draw = (now: number) => {
      raf = requestAnimationFrame(draw);
      const canvas = canvasRef.current;
      const { source: src, selected: sel, mode: m } = props.current;
      if (!canvas || !src?.header) return;
      const frame = src.frame(now);
      if (!frame) return;
      const dpr = window.devicePixelRatio || 1;
      const v = view.current;
      const { clientWidth: w, clientHeight: h } = canvas;
      if (canvas.width !== Math.round(w * dpr) || canvas.height !== Math.round(h * dpr)) {
        canvas.width = Math.round(w * dpr);
        canvas.height = Math.round(h * dpr);
      }
      v.width = w;
      v.height = h;
      const scene: Scene = {
        header: src.header,
        frame,
        trails: src.header.robots.map((_, i) => src.trail(i)),
        marks: src.marks(),
        selected: sel,
      };
      if (m === "fit") {
        fit(v, sceneBounds(scene, src.extent?.()), fitted.current === src);
        fitted.current = src;
      } else if (m === "follow") {
        const i = src.header.robots.findIndex((r) => r.name === sel);
        const p = frame.robots[i];
        if (p) [v.cx, v.cz] = [p.x, p.z];
      }
      drawScene(canvas.getContext("2d")!, v, dpr, scene);
      recordForTests(v, scene, now, last);
      last = now;
    };
    raf = requestAnimationFrame(draw);
    return () => cancelAnimationFrame(raf);
  }, []);

  const drag = useRef<{ x: number; y: number; moved: boolean } | null>(null);

  const pick = (px: number, py: number) => {
    const src = props.current.source;
    const f = src?.latest();
    if (!src?.header || !f) return;
    const [x, z] = toWorld(view.current, px, py);
    let best: string | null = null;
    let bestD = Math.max(0.5, 12 / view.current.scale);
    f.robots.forEach((r, i) => {
      const d = Math.hypot(r.x - x, r.z - z);
      if (d < bestD) [best, bestD] = [src.header!.robots[i].name, d];
    });
    if (best) onSelect(best);
  };

  return (
    <canvas
      ref={canvasRef}
      className="world"
      data-testid="world"
      onPointerDown={(e) => {
        drag.current = { x: e.clientX, y: e.clientY, moved: false };
        (e.target as HTMLElement).setPointerCapture(e.pointerId);
      }}
      onPointerMove={(e) => {
        const d = drag.current;
        if (!d) return;
        const dx = e.clientX - d.x;
        const dy = e.clientY - d.y;
        if (!d.moved && Math.hypot(dx, dy) < 4) return;
        d.moved = true;
        const v = view.current;
        v.cx += dx / v.scale;
        v.cz += dy / v.scale;
        d.x = e.clientX;
        d.y = e.clientY;
        if (props.current.mode !== "free") onMode("free");
      }}
      onPointerUp={(e) => {
        const d = drag.current;
        drag.current = null;
        if (d && !d.moved) {
          const r = (e.target as HTMLElement).getBoundingClientRect();
          pick(e.clientX - r.left, e.clientY - r.top);
        }
      }}
      onWheel={(e) => {
        const v = view.current;
        const r = (e.target as HTMLElement).getBoundingClientRect();
        const [wx, wz] = toWorld(v, e.clientX - r.left, e.clientY - r.top);
        const k = Math.exp(-e.deltaY * 0.0015);
        v.scale = Math.min(2000, Math.max(2, v.scale * k));
        const [nx, nz] = toWorld(v, e.clientX - r.left, e.clientY - r.top);
        if (props.current.mode !== "follow") {
          v.cx += wx - nx;
          v.cz += wz - nz;
          if (props.current.mode === "fit") onMode("free");
        }
      }}
    />
  );
}
