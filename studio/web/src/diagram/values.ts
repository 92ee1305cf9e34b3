// Wire values as the diagram view shows them: the stream's name of a wire's source, and
// a short text of a value for an edge label.
import { parsePort } from "./load";

/** The name a wire's source has in the stream's `wires`: the block path inside the
 *  robot's flattened diagram ("me/gps", as diagnostics write it), a dot, the port. */
export function wireKey(path: string[], from: string): string {
  const p = parsePort(from);
  return [...path, p.block].join("/") + "." + p.port;
}

export function formatValue(v: unknown): string {
  if (v === undefined) return "";
  if (typeof v === "number") return Number.isInteger(v) ? String(v) : v.toPrecision(4).replace(/\.?0+$/, "");
  if (typeof v === "string") return JSON.stringify(v);
  if (typeof v === "boolean" || v === null) return String(v);
  const s = JSON.stringify(v, (_, x) => (typeof x === "number" && !Number.isInteger(x) ? Number(x.toFixed(3)) : x));
  return s.length > 48 ? s.slice(0, 46) + "…" : s;
}

export function member(v: unknown, path: string[]): unknown {
  let x = v;
  for (const k of path) x = x && typeof x === "object" ? (x as Record<string, unknown>)[k] : undefined;
  return x;
}
