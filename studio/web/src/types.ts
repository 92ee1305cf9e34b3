// The data the studio shows, as docs/studio-api.md defines it. The live stream and the
// replay of a run folder both end up in these shapes, so every view draws either.

export interface Diagnostic {
  code: string;
  severity: "error" | "warning" | "note" | string;
  file?: string;
  line?: number;
  column?: number;
  pointer?: string;
  block?: string;
  message: string;
  hint?: string;
  /** An expression's diagnostic: the 1-based column inside the expression string. */
  expr_column?: number;
}

export interface ProjectFile {
  path: string;
  kind: "scenario" | "diagram" | "cases" | string;
  name: string;
  doc: string;
  errors: number;
  warnings: number;
  diagnostics: Diagnostic[];
}

export interface Project {
  dir: string;
  files: ProjectFile[];
  readmes?: string[]; // every README.md, by path: a folder's text (a tutorial's step)
}

export interface RobotInfo {
  name: string;
  colour: string;
  diagram: string;
}

export interface ObstacleInfo {
  name: string;
  shape: "box" | "cylinder" | string;
  length: number;
  width: number;
  radius: number;
  x: number;
  z: number;
  heading: number;
  movable: boolean;
}

export interface OperatorInfo {
  robot: string;
  live: boolean;
  buttons: string[];
  axes?: string[];
}

export interface Header {
  scenario: string;
  /** The scenario file (run.json's file_absolute or file; the stream's header may lack it). */
  file?: string;
  duration: number;
  control_period: number;
  robots: RobotInfo[];
  obstacles: ObstacleInfo[];
  operator: OperatorInfo | null;
}

export type RunState = "paused" | "running" | "finished";

export interface RobotPose {
  x: number;
  z: number;
  heading: number;
  formation: string | null;
  target_x: number | null;
  target_z: number | null;
  error: number | null;
  killed?: boolean;
}

export interface ObstaclePose {
  name: string;
  x: number;
  z: number;
  heading: number;
}

/** The selected robot's scan: bearings from `angles[0]` to `angles[1]` (radians, + left),
 *  evenly spaced over the ranges (m); a miss reads `max_range`. */
export interface Laser {
  robot: string;
  angles: [number, number];
  ranges: number[];
  max_range?: number;
}

export type WireValues = Record<string, unknown>;

export interface Frame {
  t: number;
  rtf: number;
  state: RunState;
  speed: number;
  robots: RobotPose[];
  obstacles: ObstaclePose[];
  laser: Laser | null;
  wires: WireValues | null;
}

export interface RunEvent {
  t: number;
  kind: string;
  robot?: string;
  [field: string]: unknown;
}

/** The stream's `finished`: the run reached its end or was stopped; its summary.json. */
export interface FinishedInfo {
  t: number;
  reason: string;
  summary: Record<string, unknown> | null;
}

/** The stream's `paused`: for a breakpoint, its hit (sim/breakpoints.h) at the top level:
 *  breakpoint (its index), robot, wire, condition, operand, value, wires, emitted, wave;
 *  for step_wave ("wave"): robot, wave, microstep. */
export interface PausedInfo {
  t: number;
  reason: "breakpoint" | "wave" | string;
  breakpoint?: number;
  robot?: string;
  wire?: string;
  condition?: string;
  operand?: unknown;
  value?: unknown;
  wires?: WireValues | null;
  emitted?: string[];
  wave?: number;
  microstep?: number;
}

export type BreakCondition = "becomes_true" | "changes" | "above" | "below" | "equals";

export interface Breakpoint {
  id?: number | string;
  robot: string;
  wire: string;
  condition: BreakCondition;
  /** X of above / below / equals: "value" in a request, "operand" in the server's list. */
  value?: number;
  operand?: unknown;
}
