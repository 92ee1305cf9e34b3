// `window.__formica`: what the page shows, for the browser tests (studio/web/tests/).
// The views write into it as they draw; nothing in the app reads it.

export interface HookRobot {
  name: string;
  x: number;
  z: number;
  heading: number;
  formation: string | null;
  /** Where the robot is drawn, in CSS pixels from the world canvas's top-left corner. */
  px: number;
  py: number;
}

export interface Hook {
  mode: "none" | "live" | "replay";
  state: string;
  t: number;
  rtf: number;
  runId: number | null;
  robots: HookRobot[];
  formation: Record<string, string | null>;
  events: unknown[];
  paused: unknown;
  selected: string | null;
  /** The header's operator: {robot, live, buttons}, or null. */
  operator: unknown;
  wires: Record<string, unknown>;
  /** The last 120 intervals between drawn frames, ms. */
  frameTimes: number[];
  drawn: number;
  /** Frames received from the stream. */
  received: number;
}

export const hook: Hook = {
  mode: "none",
  state: "none",
  t: 0,
  rtf: 0,
  runId: null,
  robots: [],
  formation: {},
  events: [],
  paused: null,
  selected: null,
  operator: null,
  wires: {},
  frameTimes: [],
  drawn: 0,
  received: 0,
};

declare global {
  interface Window {
    __formica: Hook;
  }
}

window.__formica = hook;
