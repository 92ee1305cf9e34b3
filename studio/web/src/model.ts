// What the views draw: a live run fed by the server's stream, or the replay of a recorded
// run. Both answer the same questions (the frame to draw now, trails, event marks), so the
// world view, the badges and the events log are the same code for both.
import { frameAt, indexAt, lerpAngle, type Recording } from "./replay";
import type { FinishedInfo, Frame, Header, PausedInfo, RunEvent, WireValues } from "./types";

export interface Trail {
  x: ArrayLike<number>;
  z: ArrayLike<number>;
  n: number;
}

export interface Mark {
  t: number;
  kind: string;
  x: number;
  z: number;
  label: string;
}

export interface WorldSource {
  readonly kind: "live" | "replay";
  header: Header | null;
  /** The frame to draw at wall-clock time `now` (ms, performance.now()). */
  frame(now: number): Frame | null;
  trail(robot: number): Trail;
  marks(): Mark[];
  events(): RunEvent[];
  /** The last frame as received or recorded (not interpolated). */
  latest(): Frame | null;
  /** The world box to fit, when the source knows it ahead (a recording). */
  extent?(): [number, number, number, number] | null;
}

const kMarkKinds = new Set([
  "bumper_pressed",
  "collision",
  "fault",
  "drive_fault",
  "robot_killed",
  "formation",
]);

/** The robot whose formation switches are marked: the operator's, else the first. A mark
 *  for every follower's switch too would stack four labels on each. */
function leaderOf(h: Header | null): string | undefined {
  return h?.operator?.robot || h?.robots[0]?.name;
}

function markOf(e: RunEvent, where: { x: number; z: number } | null, leader: string | undefined): Mark | null {
  if (!kMarkKinds.has(e.kind)) return null;
  if (e.kind === "formation" && e.robot !== leader) return null;
  const x = typeof e.x === "number" ? e.x : where?.x;
  const z = typeof e.z === "number" ? e.z : where?.z;
  if (x === undefined || z === undefined) return null;
  const label = e.kind === "formation" ? String(e.formation ?? "") : String(e.code ?? e.kind);
  return { t: e.t, kind: e.kind, x, z, label };
}

export interface WireSeries {
  t: number[];
  v: number[];
}

const kMaxTrail = 20000;
const kMaxSeries = 20000;

/** A run in the server, as its stream tells it. */
export class LiveRun implements WorldSource {
  readonly kind = "live";
  header: Header | null = null;
  paused: PausedInfo | null = null;
  finished: FinishedInfo | null = null;
  error: string | null = null;
  private prev: { f: Frame; at: number } | null = null;
  private cur: { f: Frame; at: number } | null = null;
  private trails: { x: number[]; z: number[] }[] = [];
  private log: RunEvent[] = [];
  private markList: Mark[] = [];
  readonly series = new Map<string, WireSeries>();
  lastWires: WireValues = {};
  /** The robot whose wires the stream carries (`?robot=`). */
  robot: string | null = null;

  constructor(public readonly id: number) {}

  onHeader(h: Header) {
    // A stream reopened for another robot sends the header again: keep the trails.
    if (this.trails.length !== h.robots.length) this.trails = h.robots.map(() => ({ x: [], z: [] }));
    this.header = h;
  }

  onFrame(f: Frame) {
    const now = performance.now();
    this.prev = this.cur;
    this.cur = { f, at: now };
    if (f.state === "running") this.paused = null;
    f.robots.forEach((r, i) => this.extendTrail(i, r.x, r.z));
    if (f.wires) {
      this.lastWires = { ...this.lastWires, ...f.wires };
      for (const [key, s] of this.series) {
        const v = Number(f.wires[key]);
        if (key in f.wires && isFinite(v) && s.t[s.t.length - 1] !== f.t) push(s, f.t, v);
      }
    }
  }

  private extendTrail(i: number, x: number, z: number) {
    const tr = this.trails[i];
    if (!tr) return;
    const n = tr.x.length;
    if (n && Math.hypot(tr.x[n - 1] - x, tr.z[n - 1] - z) < 0.02) return;
    if (n >= kMaxTrail) {
      tr.x = tr.x.filter((_, k) => k % 2 === 0);
      tr.z = tr.z.filter((_, k) => k % 2 === 0);
    }
    tr.x.push(x);
    tr.z.push(z);
  }

  onEvent(e: RunEvent) {
    this.log.push(e);
    const ri = this.header?.robots.findIndex((r) => r.name === e.robot) ?? -1;
    const pose = ri >= 0 ? this.cur?.f.robots[ri] : undefined;
    const m = markOf(e, pose ?? null, leaderOf(this.header));
    if (m) this.markList.push(m);
  }

  onPaused(p: PausedInfo) {
    this.paused = p;
    // The hit's wires are its robot's: the panel shows them when it is the selected one.
    const w = p.wires;
    if (w && typeof w === "object" && !Array.isArray(w) && p.robot === this.robot) this.lastWires = { ...this.lastWires, ...w };
  }

  onFinished(f: FinishedInfo) {
    this.finished = f;
  }

  watch(key: string) {
    if (!this.series.has(key)) this.series.set(key, { t: [], v: [] });
  }

  unwatch(key: string) {
    this.series.delete(key);
  }

  latest() {
    return this.cur?.f ?? null;
  }

  frame(now: number): Frame | null {
    if (!this.cur) return null;
    const { prev, cur } = this;
    if (!prev || cur.f.state !== "running") return cur.f;
    const span = Math.max(1, cur.at - prev.at);
    const f = Math.min(1, Math.max(0, (now - cur.at) / span));
    return interpolate(prev.f, cur.f, f);
  }

  trail(i: number): Trail {
    const tr = this.trails[i] ?? { x: [], z: [] };
    return { x: tr.x, z: tr.z, n: tr.x.length };
  }

  marks() {
    return this.markList;
  }

  events() {
    return this.log;
  }
}

function push(s: WireSeries, t: number, v: number) {
  if (s.t.length >= kMaxSeries) {
    s.t.splice(0, s.t.length / 2);
    s.v.splice(0, s.v.length / 2);
  }
  s.t.push(t);
  s.v.push(v);
}

/** Positions between two frames: a live view is drawn one frame behind, so that motion
 *  is smooth at any display rate while frames come at 30 a second or fewer. */
function interpolate(a: Frame, b: Frame, f: number): Frame {
  const robots = b.robots.map((rb, i) => {
    const ra = a.robots[i];
    if (!ra) return rb;
    return {
      ...rb,
      x: ra.x + (rb.x - ra.x) * f,
      z: ra.z + (rb.z - ra.z) * f,
      heading: lerpAngle(ra.heading, rb.heading, f),
    };
  });
  const obstacles = b.obstacles.map((ob) => {
    const oa = a.obstacles.find((o) => o.name === ob.name);
    if (!oa) return ob;
    return {
      ...ob,
      x: oa.x + (ob.x - oa.x) * f,
      z: oa.z + (ob.z - oa.z) * f,
      heading: lerpAngle(oa.heading, ob.heading, f),
    };
  });
  return { ...b, t: a.t + (b.t - a.t) * f, robots, obstacles };
}

/** A recorded run played back: a clock that the timeline slider sets and play advances. */
export class ReplayRun implements WorldSource {
  readonly kind = "replay";
  header: Header;
  t = 0;
  speed = 1;
  playing = false;
  private lastTick: number | null = null;
  private allMarks: Mark[];

  constructor(public readonly rec: Recording) {
    this.header = rec.header;
    this.t = rec.times.length ? rec.times[0] : 0;
    this.allMarks = rec.events
      .map((e) => markOf(e, this.robotAt(e.robot, e.t), leaderOf(this.header)))
      .filter((m): m is Mark => m !== null);
  }

  get duration(): number {
    const n = this.rec.times.length;
    return n ? this.rec.times[n - 1] : 0;
  }

  get start(): number {
    return this.rec.times.length ? this.rec.times[0] : 0;
  }

  private robotAt(name: unknown, t: number) {
    const ri = this.header.robots.findIndex((r) => r.name === name);
    if (ri < 0) return null;
    const i = indexAt(this.rec.times, t);
    return { x: this.rec.robots[ri].x[i], z: this.rec.robots[ri].z[i] };
  }

  private box: [number, number, number, number] | null | undefined;

  extent(): [number, number, number, number] | null {
    if (this.box === undefined) this.box = this.computeExtent();
    return this.box;
  }

  private computeExtent(): [number, number, number, number] | null {
    let [x0, x1, z0, z1] = [Infinity, -Infinity, Infinity, -Infinity];
    for (const tr of this.rec.robots)
      for (let i = 0; i < tr.x.length; i++) {
        if (isNaN(tr.x[i])) continue;
        x0 = Math.min(x0, tr.x[i]);
        x1 = Math.max(x1, tr.x[i]);
        z0 = Math.min(z0, tr.z[i]);
        z1 = Math.max(z1, tr.z[i]);
      }
    return x0 === Infinity ? null : [x0, x1, z0, z1];
  }

  seek(t: number) {
    this.t = Math.min(this.duration, Math.max(this.start, t));
  }

  play(speed?: number) {
    if (speed !== undefined) this.speed = speed;
    if (this.t >= this.duration) this.t = this.start;
    this.playing = true;
    this.lastTick = null;
  }

  pause() {
    this.playing = false;
  }

  /** Advances the clock; the world view calls it once per drawn frame. */
  tick(now: number) {
    if (this.playing && this.lastTick !== null) {
      this.seek(this.t + ((now - this.lastTick) / 1000) * this.speed);
      if (this.t >= this.duration) this.playing = false;
    }
    this.lastTick = now;
  }

  frame(now: number): Frame {
    this.tick(now);
    const f = frameAt(this.rec, this.t);
    f.state = this.t >= this.duration ? "finished" : this.playing ? "running" : "paused";
    f.speed = this.speed;
    return f;
  }

  latest(): Frame {
    return frameAt(this.rec, this.t);
  }

  trail(i: number): Trail {
    const tr = this.rec.robots[i];
    const n = tr ? indexAt(this.rec.times, this.t) + 1 : 0;
    return { x: tr?.x ?? [], z: tr?.z ?? [], n };
  }

  marks() {
    return this.allMarks.filter((m) => m.t <= this.t);
  }

  events() {
    let n = 0;
    while (n < this.rec.events.length && this.rec.events[n].t <= this.t) n++;
    return this.rec.events.slice(0, n);
  }
}
