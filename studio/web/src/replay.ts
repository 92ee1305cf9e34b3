// A finished run, read from the texts of its folder (run.json, trajectory.csv,
// events.jsonl, summary.json). The same parser serves the studio (texts fetched through
// the server) and report.html (texts inlined in the page, no server).
import type { Frame, Header, ObstacleInfo, RobotInfo, RunEvent } from "./types";

export interface RunTexts {
  name: string;
  run: string | null;
  trajectory: string;
  events: string | null;
  summary: string | null;
  inputs?: string | null;
  /** obstacles.csv: `t,obstacle,x,z,heading`, the movable obstacles at each tick. */
  obstacles?: string | null;
}

/** Columns of one robot (or movable obstacle) over the recording's times; NaN / null
 *  where the run has no value. */
interface Track {
  x: Float64Array;
  z: Float64Array;
  heading: Float64Array;
  targetX: Float64Array;
  targetZ: Float64Array;
  error: Float64Array;
  formation: (string | null)[];
}

export interface Recording {
  name: string;
  header: Header;
  times: Float64Array;
  robots: Track[];
  obstacles: Map<string, Track>;
  events: RunEvent[];
  summary: Record<string, unknown> | null;
  inputs: RunEvent[];
}

const num = (v: unknown, d = 0): number => (typeof v === "number" && isFinite(v) ? v : d);

function normaliseObstacle(o: Record<string, unknown>, i: number): ObstacleInfo {
  const pose = (o.pose ?? {}) as Record<string, unknown>;
  const pick = (k: string) => (k in o ? o[k] : pose[k]);
  let heading = num(pick("heading"), NaN);
  if (isNaN(heading)) heading = (num(pick("heading_deg")) * Math.PI) / 180;
  return {
    name: String(o.name ?? `obstacle ${i + 1}`),
    shape: String(o.shape ?? "box"),
    length: num(o.length, num(o.size_z, 1)),
    width: num(o.width, num(o.size_x, 1)),
    radius: num(o.radius, 0.5),
    x: num(pick("x")),
    z: num(pick("z")),
    heading,
    movable: Boolean(o.movable) || num(o.mass) > 0,
  };
}

const kPalette = ["red", "blue", "purple", "green", "orange", "teal", "brown", "magenta"];

/** run.json (or the stream's header) in the shape the views draw. */
export function normaliseHeader(raw: Record<string, unknown>, robotNames: string[]): Header {
  const robotsRaw = (Array.isArray(raw.robots) ? raw.robots : []) as Record<string, unknown>[];
  const robots: RobotInfo[] = robotsRaw.length
    ? robotsRaw.map((r, i) => ({
        name: String(r.name),
        colour: String(r.colour ?? r.color ?? kPalette[i % kPalette.length]),
        diagram: String(r.diagram ?? ""),
      }))
    : robotNames.map((name, i) => ({ name, colour: kPalette[i % kPalette.length], diagram: "" }));
  const world = (raw.world ?? {}) as Record<string, unknown>;
  const obsRaw = (raw.obstacles ?? world.obstacles ?? []) as Record<string, unknown>[];
  const op = raw.operator as Record<string, unknown> | undefined;
  return {
    scenario: String(raw.scenario ?? raw.name ?? ""),
    file: String(raw.file_absolute ?? raw.file ?? raw.scenario ?? ""),
    duration: num(raw.duration),
    control_period: num(raw.control_period, 0.1),
    robots,
    obstacles: obsRaw.map(normaliseObstacle),
    operator: op
      ? {
          robot: String(op.robot ?? ""),
          live: Boolean(op.live),
          buttons: (op.buttons as string[]) ?? [],
        }
      : null,
  };
}

function parseJsonLines(text: string | null | undefined): RunEvent[] {
  if (!text) return [];
  const out: RunEvent[] = [];
  for (const line of text.split("\n")) {
    if (!line.trim()) continue;
    try {
      out.push(JSON.parse(line) as RunEvent);
    } catch {
      /* a line cut by a killed run */
    }
  }
  return out;
}

interface CsvRow {
  t: number;
  name: string;
  cells: string[];
}

function parseCsv(text: string, nameColumn = "robot"): { cols: Map<string, number>; rows: CsvRow[] } {
  const lines = text.split("\n");
  const head = (lines[0] ?? "").trim().split(",");
  const cols = new Map(head.map((h, i) => [h, i]));
  const ti = cols.get("t") ?? 0;
  const ri = cols.get(nameColumn) ?? 1;
  const rows: CsvRow[] = [];
  for (let i = 1; i < lines.length; i++) {
    const line = lines[i];
    if (!line) continue;
    const cells = line.split(",");
    if (cells.length < head.length) continue;
    rows.push({ t: parseFloat(cells[ti]), name: cells[ri], cells });
  }
  return { cols, rows };
}

function newTrack(n: number): Track {
  const f = () => new Float64Array(n).fill(NaN);
  return {
    x: f(),
    z: f(),
    heading: f(),
    targetX: f(),
    targetZ: f(),
    error: f(),
    formation: new Array<string | null>(n).fill(null),
  };
}

function uniqueTimes(rows: CsvRow[]): Float64Array {
  const ts: number[] = [];
  for (const r of rows) if (ts.length === 0 || ts[ts.length - 1] !== r.t) ts.push(r.t);
  ts.sort((a, b) => a - b);
  const out: number[] = [];
  for (const t of ts) if (out.length === 0 || out[out.length - 1] !== t) out.push(t);
  return Float64Array.from(out);
}

function cell(cells: string[], i: number | undefined): number {
  if (i === undefined || cells[i] === undefined || cells[i] === "") return NaN;
  return parseFloat(cells[i]);
}

/** obstacles.csv's rows on the robots' times (each at the last robot time at or before it). */
function addObstacleRows(csv: { cols: Map<string, number>; rows: CsvRow[] }, times: Float64Array, into: Map<string, Track>) {
  const c = (k: string) => csv.cols.get(k);
  for (const row of csv.rows) {
    let tr = into.get(row.name);
    if (!tr) into.set(row.name, (tr = newTrack(times.length)));
    const i = indexAt(times, row.t + 1e-9);
    tr.x[i] = cell(row.cells, c("x"));
    tr.z[i] = cell(row.cells, c("z"));
    tr.heading[i] = cell(row.cells, c("heading"));
  }
}

export function parseRun(texts: RunTexts): Recording {
  const { cols, rows } = parseCsv(texts.trajectory);
  const rawHeader = texts.run ? (JSON.parse(texts.run) as Record<string, unknown>) : {};
  const seen: string[] = [];
  for (const r of rows) if (!seen.includes(r.name)) seen.push(r.name);
  const header = normaliseHeader(rawHeader, seen);
  const times = uniqueTimes(rows);
  const index = new Map<number, number>();
  times.forEach((t, i) => index.set(t, i));
  const robotIndex = new Map(header.robots.map((r, i) => [r.name, i]));
  const robots = header.robots.map(() => newTrack(times.length));
  const obstacles = new Map<string, Track>();
  const c = (k: string) => cols.get(k);
  for (const row of rows) {
    const i = index.get(row.t)!;
    const ri = robotIndex.get(row.name);
    let tr: Track | undefined = ri === undefined ? obstacles.get(row.name) : robots[ri];
    if (!tr) {
      tr = newTrack(times.length);
      obstacles.set(row.name, tr);
    }
    tr.x[i] = cell(row.cells, c("x"));
    tr.z[i] = cell(row.cells, c("z"));
    tr.heading[i] = cell(row.cells, c("heading"));
    tr.targetX[i] = cell(row.cells, c("target_x"));
    tr.targetZ[i] = cell(row.cells, c("target_z"));
    tr.error[i] = cell(row.cells, c("error"));
    const fi = c("formation");
    tr.formation[i] = fi !== undefined && row.cells[fi] ? row.cells[fi] : null;
  }
  if (texts.obstacles) addObstacleRows(parseCsv(texts.obstacles, "obstacle"), times, obstacles);
  if (!header.duration && times.length) header.duration = times[times.length - 1];
  return {
    name: texts.name,
    header,
    times,
    robots,
    obstacles,
    events: parseJsonLines(texts.events).sort((a, b) => a.t - b.t),
    summary: texts.summary ? (JSON.parse(texts.summary) as Record<string, unknown>) : null,
    inputs: parseJsonLines(texts.inputs),
  };
}

/** The index of the last time <= t (0 before the first). */
export function indexAt(times: Float64Array, t: number): number {
  let lo = 0;
  let hi = times.length - 1;
  if (hi < 0 || t <= times[0]) return 0;
  if (t >= times[hi]) return hi;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (times[mid] <= t) lo = mid;
    else hi = mid;
  }
  return lo;
}

export function lerpAngle(a: number, b: number, f: number): number {
  let d = b - a;
  while (d > Math.PI) d -= 2 * Math.PI;
  while (d < -Math.PI) d += 2 * Math.PI;
  return a + d * f;
}

const orNull = (v: number) => (isNaN(v) ? null : v);

function poseAt(tr: Track, i: number, j: number, f: number) {
  const mix = (a: Float64Array) => (isNaN(a[j]) ? a[i] : a[i] + (a[j] - a[i]) * f);
  return {
    x: mix(tr.x),
    z: mix(tr.z),
    heading: isNaN(tr.heading[j]) ? tr.heading[i] : lerpAngle(tr.heading[i], tr.heading[j], f),
    target_x: orNull(tr.targetX[i]),
    target_z: orNull(tr.targetZ[i]),
    error: orNull(tr.error[i]),
    formation: tr.formation[i],
  };
}

/** What the live stream would have sent at time t, interpolated between recorded rows. */
export function frameAt(rec: Recording, t: number): Frame {
  const i = indexAt(rec.times, t);
  const j = Math.min(i + 1, rec.times.length - 1);
  const span = rec.times[j] - rec.times[i];
  const f = span > 0 ? Math.min(1, Math.max(0, (t - rec.times[i]) / span)) : 0;
  const obstacles = [...rec.obstacles.entries()].map(([name, tr]) => {
    const p = poseAt(tr, i, j, f);
    return { name, x: p.x, z: p.z, heading: p.heading };
  });
  return {
    t,
    rtf: 0,
    state: "paused",
    speed: 1,
    robots: rec.robots.map((tr) => poseAt(tr, i, j, f)),
    obstacles,
    laser: null,
    wires: null,
  };
}
