// Drawing the world from above (docs/world.md): the ground is the X-Z plane, headings
// run from +Z towards +X, and seen from above with +Z up the page, +X points LEFT (as in
// trajectory.svg), so a growing heading turns counter-clockwise on screen.
import type { Mark, Trail } from "../model";
import type { Frame, Header, ObstacleInfo } from "../types";

/** Pioneer 3-DX footprint about the axle's middle (docs/world.md). */
export const kRobotWidth = 0.381;
export const kAxleToFront = 0.21;
export const kAxleToRear = 0.455 - 0.21;

export interface View {
  /** World point at the canvas centre. */
  cx: number;
  cz: number;
  /** Pixels per metre. */
  scale: number;
  width: number;
  height: number;
}

export function toScreen(v: View, x: number, z: number): [number, number] {
  return [v.width / 2 - (x - v.cx) * v.scale, v.height / 2 - (z - v.cz) * v.scale];
}

export function toWorld(v: View, px: number, py: number): [number, number] {
  return [v.cx - (px - v.width / 2) / v.scale, v.cz - (py - v.height / 2) / v.scale];
}

/** Sets the canvas transform so that drawing at (x, z) lands where toScreen says. */
function worldTransform(ctx: CanvasRenderingContext2D, v: View, dpr: number) {
  const s = v.scale * dpr;
  ctx.setTransform(-s, 0, 0, -s, (v.width / 2 + v.cx * v.scale) * dpr, (v.height / 2 + v.cz * v.scale) * dpr);
}

/** Into a body's frame: local +X left, +Z forward. */
function bodyTransform(ctx: CanvasRenderingContext2D, x: number, z: number, h: number) {
  ctx.transform(Math.cos(h), -Math.sin(h), Math.sin(h), Math.cos(h), x, z);
}

export function niceStep(minMetres: number): number {
  const p = Math.pow(10, Math.floor(Math.log10(minMetres)));
  for (const m of [1, 2, 5, 10]) if (m * p >= minMetres) return m * p;
  return 10 * p;
}

function drawGrid(ctx: CanvasRenderingContext2D, v: View, dpr: number) {
  const step = niceStep(70 / v.scale);
  const [x0, z0] = toWorld(v, v.width, v.height);
  const [x1, z1] = toWorld(v, 0, 0);
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.lineWidth = 1;
  ctx.font = "11px sans-serif";
  ctx.fillStyle = "#8a94a6";
  for (let x = Math.ceil(x0 / step) * step; x <= x1; x += step) {
    const [px] = toScreen(v, x, 0);
    ctx.strokeStyle = Math.abs(x) < step / 2 ? "#c3cad6" : "#e3e7ee";
    line(ctx, px, 0, px, v.height);
    ctx.fillText(`x ${fmtM(x)}`, px + 3, v.height - 4);
  }
  for (let z = Math.ceil(z0 / step) * step; z <= z1; z += step) {
    const [, py] = toScreen(v, 0, z);
    ctx.strokeStyle = Math.abs(z) < step / 2 ? "#c3cad6" : "#e3e7ee";
    line(ctx, 0, py, v.width, py);
    ctx.fillText(`z ${fmtM(z)}`, 3, py - 3);
  }
}

const fmtM = (m: number) => `${Math.round(m * 100) / 100} m`;

function line(ctx: CanvasRenderingContext2D, a: number, b: number, c: number, d: number) {
  ctx.beginPath();
  ctx.moveTo(a, b);
  ctx.lineTo(c, d);
  ctx.stroke();
}

function drawScaleBar(ctx: CanvasRenderingContext2D, v: View, dpr: number) {
  const metres = niceStep(100 / v.scale);
  const w = metres * v.scale;
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  const x = v.width - w - 16;
  const y = v.height - 22;
  ctx.fillStyle = "rgba(255,255,255,0.85)";
  ctx.fillRect(x - 6, y - 16, w + 12, 26);
  ctx.strokeStyle = "#222";
  ctx.lineWidth = 2;
  line(ctx, x, y, x + w, y);
  line(ctx, x, y - 4, x, y + 4);
  line(ctx, x + w, y - 4, x + w, y + 4);
  ctx.fillStyle = "#222";
  ctx.font = "11px sans-serif";
  ctx.textAlign = "center";
  ctx.fillText(fmtM(metres), x + w / 2, y - 5);
  ctx.textAlign = "start";
  // North arrow: which way +Z and +X are.
  ctx.fillText("+z ↑   +x ←", x + w / 2, y - 24 < 0 ? y + 14 : y - 22);
}

function drawObstacle(ctx: CanvasRenderingContext2D, o: ObstacleInfo, x: number, z: number, h: number) {
  ctx.save();
  bodyTransform(ctx, x, z, h);
  ctx.fillStyle = o.movable ? "#c9a66b" : "#7d8796";
  ctx.strokeStyle = o.movable ? "#8a6a30" : "#4a525e";
  ctx.lineWidth = 0.03;
  ctx.beginPath();
  if (o.shape === "cylinder") ctx.arc(0, 0, o.radius, 0, 2 * Math.PI);
  else ctx.rect(-o.width / 2, -o.length / 2, o.width, o.length);
  ctx.fill();
  ctx.stroke();
  ctx.restore();
}

function drawTrail(ctx: CanvasRenderingContext2D, tr: Trail, colour: string, scale: number) {
  if (tr.n < 2) return;
  ctx.strokeStyle = colour;
  ctx.globalAlpha = 0.45;
  ctx.lineWidth = 2 / scale;
  ctx.beginPath();
  ctx.moveTo(tr.x[0], tr.z[0]);
  for (let i = 1; i < tr.n; i++) if (!isNaN(tr.x[i])) ctx.lineTo(tr.x[i], tr.z[i]);
  ctx.stroke();
  ctx.globalAlpha = 1;
}

function drawRobot(ctx: CanvasRenderingContext2D, x: number, z: number, h: number, colour: string, selected: boolean, scale: number, killed = false) {
  ctx.save();
  bodyTransform(ctx, x, z, h);
  if (killed) ctx.globalAlpha = 0.35;
  ctx.fillStyle = colour;
  ctx.strokeStyle = selected ? "#ffbf00" : "#111";
  ctx.lineWidth = (selected ? 3 : 1) / scale;
  ctx.beginPath();
  ctx.rect(-kRobotWidth / 2, -kAxleToRear, kRobotWidth, kAxleToRear + kAxleToFront);
  ctx.fill();
  ctx.stroke();
  // Heading mark: a white arrow from the axle to the front.
  ctx.fillStyle = "#fff";
  ctx.beginPath();
  ctx.moveTo(0, kAxleToFront - 0.02);
  ctx.lineTo(0.11, -0.05);
  ctx.lineTo(-0.11, -0.05);
  ctx.closePath();
  ctx.fill();
  ctx.restore();
}

function drawTarget(ctx: CanvasRenderingContext2D, x: number, z: number, colour: string, scale: number) {
  const r = 7 / scale;
  ctx.strokeStyle = colour;
  ctx.lineWidth = 1.5 / scale;
  ctx.beginPath();
  ctx.arc(x, z, r, 0, 2 * Math.PI);
  ctx.stroke();
  line(ctx, x - r * 1.5, z, x + r * 1.5, z);
  line(ctx, x, z - r * 1.5, x, z + r * 1.5);
}

function drawLaser(ctx: CanvasRenderingContext2D, f: Frame, header: Header, scale: number) {
  const l = f.laser;
  if (!l || !l.ranges.length) return;
  const ri = header.robots.findIndex((r) => r.name === l.robot);
  const p = f.robots[ri];
  if (!p) return;
  const n = l.ranges.length;
  const step = n > 1 ? (l.angles[1] - l.angles[0]) / (n - 1) : 0;
  const max = l.max_range ?? Infinity;
  // Rays that hit something are drawn stronger than misses (which read the maximum range).
  for (const hits of [false, true]) {
    ctx.strokeStyle = hits ? "rgba(230, 40, 40, 0.45)" : "rgba(230, 40, 40, 0.12)";
    ctx.lineWidth = 1 / scale;
    ctx.beginPath();
    for (let i = 0; i < n; i += n > 180 ? 2 : 1) {
      if (l.ranges[i] < max !== hits) continue;
      const a = p.heading + l.angles[0] + i * step;
      ctx.moveTo(p.x, p.z);
      ctx.lineTo(p.x + l.ranges[i] * Math.sin(a), p.z + l.ranges[i] * Math.cos(a));
    }
    ctx.stroke();
  }
}

const kMarkColour: Record<string, string> = {
  formation: "#e0b000",
  collision: "#d00000",
  bumper_pressed: "#ff7a00",
  fault: "#ff7a00",
  drive_fault: "#ff7a00",
  robot_killed: "#000",
};

function drawMarks(ctx: CanvasRenderingContext2D, v: View, marks: Mark[], dpr: number) {
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.font = "10px sans-serif";
  for (const m of marks.slice(-400)) {
    const [px, py] = toScreen(v, m.x, m.z);
    ctx.fillStyle = ctx.strokeStyle = kMarkColour[m.kind] ?? "#555";
    ctx.lineWidth = 2;
    if (m.kind === "collision") {
      line(ctx, px - 5, py - 5, px + 5, py + 5);
      line(ctx, px - 5, py + 5, px + 5, py - 5);
    } else if (m.kind === "formation") {
      ctx.beginPath();
      ctx.moveTo(px, py - 6);
      ctx.lineTo(px + 5, py);
      ctx.lineTo(px, py + 6);
      ctx.lineTo(px - 5, py);
      ctx.closePath();
      ctx.fill();
      ctx.fillText(m.label, px + 7, py + 3);
    } else if (m.kind === "robot_killed") {
      ctx.fillRect(px - 5, py - 5, 10, 10);
    } else {
      ctx.beginPath();
      ctx.moveTo(px, py - 6);
      ctx.lineTo(px + 6, py + 5);
      ctx.lineTo(px - 6, py + 5);
      ctx.closePath();
      ctx.fill();
      ctx.fillText(m.label, px + 7, py + 3);
    }
  }
}

function drawNames(ctx: CanvasRenderingContext2D, v: View, f: Frame, header: Header, dpr: number) {
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  if (header.robots.length > 16) return;
  ctx.font = "12px sans-serif";
  ctx.fillStyle = "#1b2330";
  f.robots.forEach((r, i) => {
    const [px, py] = toScreen(v, r.x, r.z);
    const off = Math.max(10, 0.3 * v.scale);
    ctx.fillText(header.robots[i].name, px + off, py - off);
  });
}

export interface Scene {
  header: Header;
  frame: Frame;
  trails: Trail[];
  marks: Mark[];
  selected: string | null;
}

export function drawScene(ctx: CanvasRenderingContext2D, v: View, dpr: number, s: Scene) {
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.fillStyle = "#f7f8fa";
  ctx.fillRect(0, 0, v.width, v.height);
  drawGrid(ctx, v, dpr);
  worldTransform(ctx, v, dpr);
  const moved = new Map(s.frame.obstacles.map((o) => [o.name, o]));
  for (const o of s.header.obstacles) {
    const m = moved.get(o.name);
    drawObstacle(ctx, o, m?.x ?? o.x, m?.z ?? o.z, m?.heading ?? o.heading);
  }
  s.header.robots.forEach((r, i) => drawTrail(ctx, s.trails[i], r.colour, v.scale));
  drawLaser(ctx, s.frame, s.header, v.scale);
  s.frame.robots.forEach((p, i) => {
    const info = s.header.robots[i];
    if (!info) return;
    if (p.target_x !== null && p.target_z !== null) drawTarget(ctx, p.target_x, p.target_z, info.colour, v.scale);
    drawRobot(ctx, p.x, p.z, p.heading, info.colour, info.name === s.selected, v.scale, p.killed);
  });
  drawMarks(ctx, v, s.marks, dpr);
  drawNames(ctx, v, s.frame, s.header, dpr);
  drawScaleBar(ctx, v, dpr);
}

/** The world box that holds the obstacles, the robots and their trails. */
export function sceneBounds(s: Scene, known?: [number, number, number, number] | null): [number, number, number, number] {
  let x0 = Infinity;
  let x1 = -Infinity;
  let z0 = Infinity;
  let z1 = -Infinity;
  const add = (x: number, z: number) => {
    if (isNaN(x) || isNaN(z)) return;
    x0 = Math.min(x0, x);
    x1 = Math.max(x1, x);
    z0 = Math.min(z0, z);
    z1 = Math.max(z1, z);
  };
  for (const o of s.header.obstacles) {
    const r = o.shape === "cylinder" ? o.radius : Math.hypot(o.width, o.length) / 2;
    add(o.x - r, o.z - r);
    add(o.x + r, o.z + r);
  }
  for (const r of s.frame.robots) add(r.x, r.z);
  if (known) {
    add(known[0], known[2]);
    add(known[1], known[3]);
  }
  for (const tr of s.trails) for (let i = 0; i < tr.n; i += 8) add(tr.x[i], tr.z[i]);
  if (x0 === Infinity) return [-5, 5, -5, 5];
  const m = 1 + 0.08 * Math.max(x1 - x0, z1 - z0);
  return [x0 - m, x1 + m, z0 - m, z1 + m];
}
