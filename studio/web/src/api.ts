// Every request the studio makes goes through this module (docs/studio-api.md), so a
// change of the server's API is a change here only.
import type {
  Breakpoint,
  FinishedInfo,
  Frame,
  Laser,
  Header,
  PausedInfo,
  Project,
  RunEvent,
} from "./types";
import type { RunTexts } from "./replay";

/** The access token from the page's URL: the server's cookie covers the page's own
 *  requests, the header covers a server that set no cookie (the dev mock). */
function token(): string | null {
  return new URLSearchParams(window.location.search).get("token");
}

function headers(json: boolean): HeadersInit {
  const h: Record<string, string> = {};
  const t = token();
  if (t) h["X-Formica-Token"] = t;
  if (json) h["Content-Type"] = "application/json";
  return h;
}

export class ApiError extends Error {
  constructor(
    message: string,
    public status: number,
    public body: Record<string, unknown> | null,
  ) {
    super(message);
  }
}

async function request(method: string, url: string, body?: unknown): Promise<Response> {
  const res = await fetch(url, {
    method,
    headers: headers(body !== undefined),
    body: body === undefined ? undefined : JSON.stringify(body),
    credentials: "same-origin",
  });
  if (!res.ok) {
    let parsed: Record<string, unknown> | null = null;
    try {
      parsed = (await res.json()) as Record<string, unknown>;
    } catch {
      parsed = null;
    }
    const what = parsed && typeof parsed.error === "string" ? parsed.error : res.statusText;
    throw new ApiError(`${method} ${url}: ${res.status} ${what}`, res.status, parsed);
  }
  return res;
}

async function json<T>(method: string, url: string, body?: unknown): Promise<T> {
  const res = await request(method, url, body);
  const text = await res.text();
  return (text ? JSON.parse(text) : null) as T;
}

const q = encodeURIComponent;

export const getProject = () => json<Project>("GET", "api/project");

/** Files inlined in the page (report.html has no server): looked up before the server. */
let inlined: Record<string, string> | null = null;
export function setInlinedFiles(files: Record<string, string>) {
  inlined = files;
}

/** A project file's address for an <img> or a link (the token as the stream's, for a server
 *  that set no cookie). */
export function fileUrl(path: string): string {
  const t = token();
  return `api/file?path=${q(path)}${t ? `&token=${q(t)}` : ""}`;
}

export async function getFile(path: string): Promise<string> {
  if (inlined) {
    if (path in inlined) return inlined[path];
    throw new ApiError(`${path}: not in this page`, 404, null);
  }
  return (await request("GET", `api/file?path=${q(path)}`)).text();
}

export async function createRun(scenario: string, play = false, speed = 1): Promise<number> {
  const r = await json<{ id: number }>("POST", "api/runs", { scenario, speed, play });
  return r.id;
}

export interface RunListing {
  id: number;
  scenario: string;
  state: string;
  t: number;
  duration: number;
}
export const listRuns = () => json<RunListing[]>("GET", "api/runs");

export type ControlAction = "play" | "pause" | "step_wave" | "step" | "speed" | "stop";

export function control(id: number, action: ControlAction, value?: number): Promise<unknown> {
  const body: Record<string, unknown> = { action };
  if (value !== undefined) body.value = value;
  return json("POST", `api/runs/${id}/control`, body);
}

export interface OperatorInput {
  axes?: Record<string, number>;
  buttons?: Record<string, boolean>;
}
export const sendOperator = (id: number, input: OperatorInput) =>
  json("POST", `api/runs/${id}/operator`, input);

export const deleteRun = (id: number) => json("DELETE", `api/runs/${id}`);

/** The robot's diagram as the server draws it (docs/studio-api.md): a probe on every wire,
 *  each sub-diagram block with its own view. */
export const getRunDiagram = (id: number, robot: string) =>
  json<Record<string, unknown>>("GET", `api/runs/${id}/diagram?robot=${q(robot)}`);

export interface BreakpointAdded {
  index: number;
  id?: number | string;
  breakpoints: Breakpoint[];
}
export const addBreakpoint = (id: number, bp: Breakpoint) =>
  json<BreakpointAdded>("POST", `api/runs/${id}/breakpoints`, bp);
export const listBreakpoints = (id: number) => json<Breakpoint[]>("GET", `api/runs/${id}/breakpoints`);
/** Removes breakpoint number `index` (its place in the list). */
export const removeBreakpoint = (id: number, index: number) => json("DELETE", `api/runs/${id}/breakpoints/${index}`);
export const clearBreakpoints = (id: number) => json("DELETE", `api/runs/${id}/breakpoints`);

export interface StreamHandlers {
  header(h: Header): void;
  frame(f: Frame): void;
  event(e: RunEvent): void;
  paused(p: PausedInfo): void;
  finished(f: FinishedInfo): void;
  error(message: string): void;
}

/** The scan as the server sends it ({first_angle, angle_step, max_range, ranges}, or the
 *  doc's {angles: [min, max], ranges}) in the doc's shape. */
function laserOf(raw: Record<string, unknown> | null | undefined): Laser | null {
  if (!raw || !Array.isArray(raw.ranges)) return null;
  const ranges = raw.ranges as number[];
  let angles = raw.angles as [number, number] | undefined;
  if (!angles && typeof raw.first_angle === "number") {
    const step = typeof raw.angle_step === "number" ? raw.angle_step : 0;
    angles = [raw.first_angle, raw.first_angle + step * Math.max(0, ranges.length - 1)];
  }
  if (!angles) return null;
  const max = typeof raw.max_range === "number" ? raw.max_range : undefined;
  return { robot: String(raw.robot ?? ""), angles, ranges, max_range: max };
}

function frameOf(raw: Frame): Frame {
  return { ...raw, laser: laserOf(raw.laser as unknown as Record<string, unknown>), wires: raw.wires ?? null };
}

/** Opens the run's event stream; returns the function that closes it. */
export function openStream(id: number, robot: string | null, on: StreamHandlers): () => void {
  const params = new URLSearchParams();
  if (robot) params.set("robot", robot);
  const t = token();
  if (t) params.set("token", t);
  const es = new EventSource(`api/runs/${id}/stream?${params}`);
  const parse = <T>(fn: (v: T) => void) => (m: MessageEvent) => fn(JSON.parse(m.data) as T);
  es.addEventListener("header", parse(on.header));
  es.addEventListener("frame", parse((f: Frame) => on.frame(frameOf(f))));
  es.addEventListener("event", parse(on.event));
  es.addEventListener("paused", parse(on.paused));
  es.addEventListener("finished", parse(on.finished));
  es.onerror = () => {
    if (es.readyState === EventSource.CLOSED) on.error("the stream closed");
  };
  return () => es.close();
}

export interface RunFolder {
  path: string;
  /** Whether it holds a summary.json: a run that finished or was stopped. */
  finished?: boolean;
  scenario?: string;
}

/** Folders under the project that hold a run (a trajectory.csv), newest first. The
 *  server's listing; a server without one: the folders `formica studio` writes runs to. */
export async function listRunFolders(project: Project): Promise<RunFolder[]> {
  try {
    return await json<RunFolder[]>("GET", "api/run-folders");
  } catch (e) {
    if (!(e instanceof ApiError) || e.status !== 404) throw e;
  }
  const names = project.files.filter((f) => f.kind === "scenario").map((f) => f.name);
  const found: RunFolder[] = [];
  await Promise.all(
    names.map(async (n) => {
      const path = `out/studio/${n}`;
      try {
        await getFile(`${path}/trajectory.csv`);
        found.push({ path, scenario: n });
      } catch {
        /* no run of this scenario on disk */
      }
    }),
  );
  return found.sort((a, b) => a.path.localeCompare(b.path));
}

async function optionalFile(path: string): Promise<string | null> {
  try {
    return await getFile(path);
  } catch (e) {
    if (e instanceof ApiError && e.status === 404) return null;
    throw e;
  }
}

/** The texts of a run folder, for the replay viewer (which also takes them inlined). */
export async function loadRunFolder(dir: string): Promise<RunTexts> {
  const [run, trajectory, events, summary, inputs, obstacles] = await Promise.all([
    optionalFile(`${dir}/run.json`),
    getFile(`${dir}/trajectory.csv`),
    optionalFile(`${dir}/events.jsonl`),
    optionalFile(`${dir}/summary.json`),
    optionalFile(`${dir}/inputs.jsonl`),
    optionalFile(`${dir}/obstacles.csv`),
  ]);
  return { name: dir, run, trajectory, events, summary, inputs, obstacles };
}

// ---- The editor (docs/studio-api.md, "Editor") ----

/** A file's text and its stamp (X-Formica-Stamp: the sha256 of its bytes; the ETag where
 *  the server gives no stamp). */
export async function getFileStamped(path: string): Promise<{ text: string; stamp: string | null }> {
  const res = await request("GET", `api/file?path=${q(path)}`);
  const stamp = res.headers.get("X-Formica-Stamp") ?? res.headers.get("ETag")?.replace(/^W\/|"/g, "") ?? null;
  return { text: await res.text(), stamp };
}

export interface SaveReply {
  stamp: string;
  changed: boolean;
}
/** Writes the canonical form of `text` (the server formats it, keeping `base`'s spelling
 *  of the values it did not change). 409 (an ApiError) when the file changed on disk. */
export const putFile = (body: { path: string; text: string; base?: string; expect_stamp?: string | null; force?: boolean }) =>
  json<SaveReply>("PUT", "api/file", body);

export interface CheckReply {
  ok: boolean;
  ms: number;
  diagnostics: import("./types").Diagnostic[];
  view: Record<string, unknown> | null;
}
export const check = (path: string, text: string) => json<CheckReply>("POST", "api/check", { path, text });

export interface CatalogPort {
  name: string;
  type: string;
  doc?: string;
  optional?: boolean;
  fault?: boolean;
}
export interface CatalogParam {
  name: string;
  type: string;
  required?: boolean;
  default?: unknown;
  default_text?: string;
  unit?: string;
  range?: { text?: string } | null;
  expression?: boolean;
  doc?: string;
  /** A diagram's declared parameter: its default. */
  values?: string[];
}
export interface CatalogBlock {
  type: string;
  family: string;
  doc: string;
  layout_only?: boolean;
  inputs: CatalogPort[];
  outputs: CatalogPort[];
  params: CatalogParam[];
  dynamic_ports?: { from: string[]; with_defaults: { inputs: CatalogPort[]; outputs: CatalogPort[] } | null } | null;
}
export interface CatalogDiagram {
  type: string;
  file: string;
  name: string;
  doc: string;
  params: (CatalogParam | Record<string, unknown>)[] | Record<string, unknown>;
  inputs: CatalogPort[];
  outputs: CatalogPort[];
}
export interface Catalog {
  blocks: CatalogBlock[];
  diagrams?: CatalogDiagram[];
  types?: { name: string; fields: { name: string; type: string }[] }[];
}
export const getCatalog = (forPath: string) => json<Catalog>("GET", `api/catalog?for=${q(forPath)}`);

export interface Assignable {
  ok: boolean;
  reason?: string;
  code?: string;
}
export const assignable = (from: string, to: string[]) =>
  json<{ results: Assignable[] }>("POST", "api/assignable", { from, to }).then((r) => r.results);

export interface Template {
  name: string;
  title: string;
  doc: string;
  text: string;
}
export const getTemplates = () => json<Template[]>("GET", "api/templates");
export const newFile = (path: string, template: string, name?: string) =>
  json<Record<string, unknown>>("POST", "api/file/new", { path, template, ...(name ? { name } : {}) });

export type RunEdit =
  | { robot: string; kind: "param"; name: string; value: unknown; block?: string }
  | { robot: string; kind: "diagram"; file: string; text: string };
export interface RunEditReply {
  t_ns: number;
  kept?: Record<string, unknown>;
}
/** A change to a running robot (a parameter, or a diagram's text: "apply to the run"). */
export const editRun = (id: number, edit: RunEdit) => json<RunEditReply>("POST", `api/runs/${id}/edit`, edit);
