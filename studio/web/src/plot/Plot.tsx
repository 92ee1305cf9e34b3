// Wires over time in one uPlot chart: every picked wire is a series, each on its own
// time samples (aligned on the union of their times).
import { useEffect, useRef } from "react";
import uPlot from "uplot";
import "uplot/dist/uPlot.min.css";
import type { WireSeries } from "../model";
import { align } from "./align";

const kColours = ["#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b"];

interface Props {
  keys: string[];
  series: () => Map<string, WireSeries>;
  onRemove(key: string): void;
}

export function Plot({ keys, series, onRemove }: Props) {
  const box = useRef<HTMLDivElement>(null);
  useEffect(() => {
    const el = box.current;
    if (!el || !keys.length) return;
    const opts: uPlot.Options = {
      width: Math.max(200, el.clientWidth),
      height: 170,
      scales: { x: { time: false } },
      axes: [{ label: "t (s)" }, {}],
      series: [{ label: "t" }, ...keys.map((k, i) => ({ label: k, stroke: kColours[i % kColours.length], width: 1.5, spanGaps: true }))],
      legend: { live: true },
    };
    const data = () => align(keys.map((k) => series().get(k) ?? { t: [], v: [] }));
    const u = new uPlot(opts, data(), el);
    const h = setInterval(() => u.setData(data()), 250);
    return () => {
      clearInterval(h);
      u.destroy();
    };
    // eslint-disable-next-line react-hooks/exhaustive-deps
  }, [keys.join("|")]);
  if (!keys.length) return <div className="plot-empty">No wire plotted yet: click a wire or an output port of the diagram.</div>;
  return (
    <div className="plot">
      <div className="plot-keys">
        {keys.map((k) => (
          <button key={k} className="chip" onClick={() => onRemove(k)} title="remove from the plot">
            {k} ✕
          </button>
        ))}
      </div>
      <div ref={box} data-testid="plot" />
    </div>
  );
}
