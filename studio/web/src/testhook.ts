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

/** An editor tab as the tests see it. */
export interface HookEditorTab {
  path: string;
  dirty: boolean;
  nodes: number;
  edges: number;
  /** How the canvas is drawn: React Flow's nodes, or one canvas (a large diagram zoomed out). */
  drawing?: "nodes" | "canvas";
  selected: string[];
  diagnostics: unknown[];
  /** How much wider and taller than the file's `view` the canvas draws it (Editor.tsx). */
  viewScale?: [number, number];
  /** How many check replies arrived; `checkMs` the last one's time on the server. */
  checked: number;
  checkMs?: number;
  /** Steps that undo and redo can take. */
  undo: number;
  redo: number;
  /** The document serialised (what a save sends), and the text as opened or last saved. */
  text?: string;
  opened?: string;
  status?: string;
  lastSave?: unknown;
  /** The last wire refused while dragging: the server's reason. */
  refusal?: string;
  assignable?: unknown;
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
  /** The editor: its open tabs, the active one ("" for the world). */
  editor: { active: string; tabs: HookEditorTab[] };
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
  editor: { active: "", tabs: [] },
};

declare global {
  interface Window {
    __formica: Hook;
  }
}

window.__formica = hook;
