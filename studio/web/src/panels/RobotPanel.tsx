// Inside a robot: the robot list with each one's formation, the selected robot's diagram
// with live wire values, the plot of picked wires, and wire breakpoints.
import { useEffect, useState } from "react";
import { DiagramView } from "../diagram/DiagramView";
import { formatValue } from "../diagram/values";
import type { WireSeries } from "../model";
import { Plot } from "../plot/Plot";
import type { BreakCondition, Breakpoint, Frame, Header, PausedInfo, WireValues } from "../types";

export function RobotList({ header, frame, selected, onSelect }: { header: Header; frame: Frame | null; selected: string | null; onSelect(n: string): void }) {
  return (
    <ul className="robots" data-testid="robots">
      {header.robots.map((r, i) => {
        const p = frame?.robots[i];
        return (
          <li key={r.name} className={r.name === selected ? "selected" : ""} onClick={() => onSelect(r.name)} data-robot={r.name}>
            <span className="swatch" style={{ background: r.colour }} />
            <span className="name">{r.name}</span>
            {p?.formation && (
              <span className="badge formation" data-testid={`formation-${r.name}`}>
                {p.formation}
              </span>
            )}
            {p?.error !== null && p?.error !== undefined && <span className="err">err {p.error.toFixed(2)} m</span>}
          </li>
        );
      })}
    </ul>
  );
}

interface BreakpointProps {
  /** The wire picked in the diagram. */
  wire: string | null;
  /** Every wire's probe name of the selected robot's diagram, to pick from. */
  probes: string[];
  list: Breakpoint[];
  onAdd(bp: { wire: string; condition: BreakCondition; value?: number }): void;
  onRemove(index: number): void;
  enabled: boolean;
}

export function BreakpointForm({ wire, probes, list, onAdd, onRemove, enabled }: BreakpointProps) {
  const [condition, setCondition] = useState<BreakCondition>("becomes_true");
  const [value, setValue] = useState("0");
  const [chosen, setChosen] = useState<string>("");
  useEffect(() => setChosen(wire ?? ""), [wire]);
  const needsValue = condition === "above" || condition === "below" || condition === "equals";
  const names = chosen && !probes.includes(chosen) ? [chosen, ...probes] : probes;
  return (
    <div className="breakpoints" data-testid="breakpoints">
      <h4>Breakpoints</h4>
      <div className="bp-form">
        <select value={chosen} onChange={(e) => setChosen(e.target.value)} data-testid="bp-wire" className="wire-name" title="the wire (click one in the diagram, or pick it here)">
          <option value="">pick a wire…</option>
          {names.map((n) => (
            <option key={n} value={n}>
              {n}
            </option>
          ))}
        </select>
        <select value={condition} onChange={(e) => setCondition(e.target.value as BreakCondition)} data-testid="bp-condition">
          <option value="becomes_true">becomes true</option>
          <option value="changes">changes</option>
          <option value="above">above</option>
          <option value="below">below</option>
          <option value="equals">equals</option>
        </select>
        {needsValue && <input type="number" step="any" value={value} onChange={(e) => setValue(e.target.value)} data-testid="bp-value" />}
        <button
          disabled={!chosen || !enabled}
          data-testid="bp-add"
          onClick={() => chosen && onAdd({ wire: chosen, condition, ...(needsValue ? { value: parseFloat(value) } : {}) })}
        >
          Add
        </button>
      </div>
      <ul data-testid="bp-list">
        {list.map((b, i) => (
          <li key={`${i}-${b.robot}-${b.wire}`}>
            <code>
              {b.robot} {b.wire}
            </code>{" "}
            {b.condition.replace("_", " ")} {b.operand !== undefined && b.operand !== null ? formatValue(b.operand) : ""}{" "}
            <button className="small" onClick={() => onRemove(i)} title="remove">
              ✕
            </button>
          </li>
        ))}
      </ul>
    </div>
  );
}

/** What the run stopped at: a breakpoint's hit (the wire, its value, the time, and the
 *  wires of that wave, those that emitted first), or the wave step_wave ran. */
export function PausedBanner({ paused }: { paused: PausedInfo }) {
  if (paused.reason === "wave") {
    return (
      <div className="paused wave" data-testid="paused-banner">
        <b data-testid="paused-wave">
          paused: wave of {paused.robot || "no robot"} at t = {paused.t.toFixed(3)} s
        </b>
        {paused.wave !== undefined && ` (wave ${paused.wave}, microstep ${paused.microstep ?? 0})`}
      </div>
    );
  }
  if (paused.reason !== "breakpoint") return null;
  const values = (paused.wires && typeof paused.wires === "object" ? paused.wires : {}) as WireValues;
  const emitted = new Set(paused.emitted ?? []);
  const rows = Object.entries(values).sort(([a], [b]) => Number(emitted.has(b)) - Number(emitted.has(a)));
  const operand = paused.operand ?? null;
  return (
    <div className="paused" data-testid="paused-banner">
      <b>Stopped at a breakpoint</b> at t = <span data-testid="bp-hit-t">{paused.t.toFixed(3)}</span> s:{" "}
      <code data-testid="bp-hit-wire">
        {paused.robot ?? ""} {paused.wire ?? "?"}
      </code>{" "}
      {String(paused.condition ?? "").replace("_", " ")}
      {operand !== null && ` ${formatValue(operand)}`}
      {"value" in paused && (
        <span>
          {" "}
          — value <b data-testid="bp-hit-value">{formatValue(paused.value)}</b>
        </span>
      )}
      <table className="hit-wires">
        <tbody>
          {rows.slice(0, 60).map(([k, v]) => (
            <tr key={k} className={k === paused.wire ? "hit" : emitted.has(k) ? "emitted" : ""}>
              <td>
                <code>{k}</code>
              </td>
              <td>{formatValue(v, 48)}</td>
            </tr>
          ))}
        </tbody>
      </table>
    </div>
  );
}

interface DiagramPanelProps {
  diagram: string | null;
  error: string | null;
  values: () => WireValues;
  series: () => Map<string, WireSeries>;
  plotted: string[];
  setPlotted(k: string[]): void;
  selectedWire: string | null;
  hitWire: string | null;
  setSelectedWire(k: string): void;
  onBlock?(path: string, block: { type: string; params: Record<string, unknown> }): void;
}

export function DiagramPanel(p: DiagramPanelProps) {
  if (p.error) return <div className="error">{p.error}</div>;
  if (!p.diagram) return <div className="hint">Select a robot (click it in the world or in the list) to see its diagram.</div>;
  return (
    <>
      <DiagramView
        root={p.diagram}
        values={p.values}
        selectedWire={p.selectedWire}
        hitWire={p.hitWire}
        onWire={p.setSelectedWire}
        onPlot={(k) => !p.plotted.includes(k) && p.setPlotted([...p.plotted, k])}
        onBlock={p.onBlock}
      />
      <Plot keys={p.plotted} series={p.series} onRemove={(k) => p.setPlotted(p.plotted.filter((x) => x !== k))} />
    </>
  );
}
