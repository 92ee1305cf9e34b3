import type uPlot from "uplot";
import type { WireSeries } from "../model";

/** One table for uPlot: the union of the series' times, null where a series has none. */
export function align(series: WireSeries[]): uPlot.AlignedData {
  const all = new Set<number>();
  for (const s of series) for (const t of s.t) all.add(t);
  const ts = [...all].sort((a, b) => a - b);
  const at = new Map(ts.map((t, i) => [t, i]));
  const cols = series.map((s) => {
    const c: (number | null)[] = new Array(ts.length).fill(null);
    s.t.forEach((t, i) => (c[at.get(t)!] = s.v[i]));
    return c;
  });
  return [ts, ...cols] as uPlot.AlignedData;
}
