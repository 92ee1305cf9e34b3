// Wire values as the diagram view shows them: the stream's name of a wire's source, and
// a short text of a value for an edge label.
import { parsePort } from "./load";

/** The name a wire's source has in the stream's `wires`: the block path inside the
 *  robot's flattened diagram ("me/gps", as diagnostics write it), a dot, the port. */
export function wireKey(path: string[], from: string): string {
  const p = parsePort(from);
  return [...path, p.block].join("/") + "." + p.port;
}

const num = (v: number) => (Number.isInteger(v) ? String(v) : v.toPrecision(3).replace(/(\.\d*?)0+($|e)/, "$1$2").replace(/\.($|e)/, "$1"));

/** A value as an edge label: short and readable. Numbers to 3 significant digits, a record
 *  as its first fields ("{x 1.2, z -3.4, …}"), a list as its length and first items. */
export function formatValue(v: unknown, max = 32): string {
  if (v === undefined) return "";
  if (typeof v === "number") return num(v);
  if (typeof v === "string") return JSON.stringify(v);
  if (typeof v === "boolean" || v === null) return String(v);
  const cut = (s: string) => (s.length > max ? s.slice(0, max - 1) + "…" : s);
  if (Array.isArray(v)) return cut(`[${v.length}: ${v.slice(0, 4).map((x) => formatValue(x, 12)).join(", ")}${v.length > 4 ? ", …" : ""}]`);
  const parts = Object.entries(v as Record<string, unknown>).map(([k, x]) => `${k} ${formatValue(x, 12)}`);
  let s = "{";
  for (let i = 0; i < parts.length; i++) {
    const next = (i ? ", " : "") + parts[i];
    if (s.length + next.length > max - 2) return s + (i ? ", …}" : "…}");
    s += next;
  }
  return s + "}";
}

export function member(v: unknown, path: string[]): unknown {
  let x = v;
  for (const k of path) x = x && typeof x === "object" ? (x as Record<string, unknown>)[k] : undefined;
  return x;
}
