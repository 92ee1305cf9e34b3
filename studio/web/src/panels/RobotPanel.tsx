// Inside a robot: the robot list with each one's formation, the selected robot's diagram
// with live wire values, the plot of picked wires, and wire breakpoints.
import { useState } from "react";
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
  wire: string | null;
  list: Breakpoint[];
  onAdd(bp: { wire: string; condition: BreakCondition; operand?: number }): void;
  onRemove(bp: Breakpoint): void;
  enabled: boolean;
}

export function BreakpointForm({ wire, list, onAdd, onRemove, enabled }: BreakpointProps) {
  const [condition, setCondition] = useState<BreakCondition>("becomes_true");
  const [value, setValue] = useState("0");
  const needsValue = condition === "above" || condition === "below";
  return (
    <div className="breakpoints" data-testid="breakpoints">
      <h4>Breakpoints</h4>
      <div className="bp-form">
        <span className="wire-name">{wire ?? "pick a wire in the diagram"}</span>
        <select value={condition} onChange={(e) => setCondition(e.target.value as BreakCondition)} data-testid="bp-condition">
          <option value="becomes_true">becomes true</option>
          <option value="changes">changes</option>
          <option value="above">above</option>
          <option value="below">below</option>
        </select>
        {needsValue && <input type="number" step="any" value={value} onChange={(e) => setValue(e.target.value)} data-testid="bp-value" />}
        <button
          disabled={!wire || !enabled}
          data-testid="bp-add"
          onClick={() => wire && onAdd({ wire, condition, ...(needsValue ? { operand: parseFloat(value) } : {}) })}
        >
          Add
        </button>
      </div>
      <ul>
        {list.map((b, i) => (
          <li key={String(b.id ?? i)}>
            <code>{b.wire}</code> {b.condition.replace("_", " ")} {b.operand ?? ""}{" "}
            <button className="small" onClick={() => onRemove(b)} title="remove">
              ✕
            </button>
          </li>
        ))}
      </ul>
    </div>
  );
}

export function PausedBanner({ paused }: { paused: PausedInfo }) {
  if (paused.reason !== "breakpoint") return null;
  const bp = (paused.breakpoint ?? {}) as Record<string, unknown>;
  // The hit (sim/breakpoints.h): wire, condition, operand, value, and every wire's value
  // in that wave ("wires"), those that emitted in it first.
  const values = (paused.values ?? bp.wires ?? bp.values ?? {}) as WireValues;
  const emitted = new Set((bp.emitted as string[] | undefined) ?? []);
  const rows = Object.entries(values).sort(([a], [b]) => Number(emitted.has(b)) - Number(emitted.has(a)));
  const operand = bp.operand ?? null;
  return (
    <div className="paused" data-testid="paused-banner">
      <b>Stopped at a breakpoint</b> at t = {paused.t.toFixed(3)} s: <code>{String(bp.robot ?? "")} {String(bp.wire ?? "?")}</code> {String(bp.condition ?? "").replace("_", " ")}
      {operand !== null && ` ${formatValue(operand)}`}
      {"value" in bp && (
        <span>
          {" "}
          — value <b data-testid="bp-hit-value">{formatValue(bp.value)}</b>
        </span>
      )}
      <table>
        <tbody>
          {rows.slice(0, 60).map(([k, v]) => (
              <tr key={k} className={k === bp.wire ? "hit" : emitted.has(k) ? "emitted" : ""}>
                <td>
                  <code>{k}</code>
                </td>
                <td>{formatValue(v)}</td>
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
  setSelectedWire(k: string): void;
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
        onWire={p.setSelectedWire}
        onPlot={(k) => !p.plotted.includes(k) && p.setPlotted([...p.plotted, k])}
      />
      <Plot keys={p.plotted} series={p.series} onRemove={(k) => p.setPlotted(p.plotted.filter((x) => x !== k))} />
    </>
  );
}
