// The editor's nodes: a block (id, type, doc, parameters, typed ports as handles, its
// diagnostics as a badge), a note (flow.comment), and the diagram's own inputs / outputs.
import { Handle, Position, useStore, type Node, type NodeHandle, type NodeProps, type ReactFlowState } from "@xyflow/react";
import { memo } from "react";
import type { Diagnostic } from "../types";
import { typeColour, worst, type NodePorts, type Port } from "./model";

export const kWidth = 160;
export const kRow = 17;

export interface EditNodeData extends Record<string, unknown> {
  id: string;
  type: string;
  doc?: string;
  /** Each parameter as "name value", short. */
  params: string[];
  ports: NodePorts;
  sub: boolean;
  diagnostics: Diagnostic[];
  text?: string;
}
export type EditNode = Node<EditNodeData>;

/** A block's drawing has fixed sizes (styles.css: .eblock, .block-title, .block-params), so
 *  that each node's size and handles are known before it is drawn: React Flow then needs
 *  no measurement round trip, and a 1,000-block diagram opens, pans and zooms without
 *  one. The title is two lines; at most 3 parameters and a "… more" line. */
export const kTitle = 30;
const kParamRow = 13;
const kHandle = 9;
const paramRows = (n: number) => (n > 3 ? 4 : n);
const paramsHeight = (n: number) => (n ? paramRows(n) * kParamRow + 5 : 0);
const rowsOf = (p: NodePorts) => Math.max(p.inputs.length, p.outputs.length, 1);
/** The width of a block's border: 2 px for a sub-diagram and a block with a diagnostic. */
const borderOf = (d: Pick<EditNodeData, "sub" | "diagnostics">) => (d.sub || worst(d.diagnostics) === "error" || worst(d.diagnostics) === "warning" ? 2 : 1);

export const nodeHeight = (p: NodePorts, params: number) => 2 + kTitle + paramsHeight(params) + kRow * rowsOf(p);

/** Below this zoom a block is drawn as its box, id and badge only (its handles kept, bare,
 *  where `geometry` puts them, for React Flow's own measurement), and wires have no labels. */
export const kFarZoom = 0.4;
const farSelector = (s: ReactFlowState) => s.transform[2] < kFarZoom;
export const useFar = () => useStore(farSelector);

/** A block node's (or the diagram's own ports') size and handles, from its ports as drawn. */
export function geometry(data: EditNodeData, selected: boolean, own: boolean): { width: number; height: number; handles: NodeHandle[] } {
  const ports = shown(data.ports, selected);
  const b = own ? 1 : borderOf(data);
  const width = own ? kOwnWidth : kWidth;
  const top = b + kTitle + (own ? 0 : paramsHeight(data.params.length));
  const height = top + kRow * rowsOf(ports) + b;
  const y = (i: number) => top + i * kRow + kRow / 2 - kHandle / 2;
  const handles: NodeHandle[] = [
    ...ports.inputs.map((p, i) => ({ id: p.name, type: "target" as const, position: Position.Left, x: b - kHandle / 2, y: y(i), width: kHandle, height: kHandle })),
    ...ports.outputs.map((p, i) => ({ id: p.name, type: "source" as const, position: Position.Right, x: width - b - kHandle / 2, y: y(i), width: kHandle, height: kHandle })),
  ];
  return { width, height, handles };
}
const kOwnWidth = 150;

function PortRow({ p, side, i }: { p: Port; side: "in" | "out"; i: number }) {
  const colour = typeColour(p.type);
  return (
    <div className={`port ${side}${p.fault ? " fault" : ""}`} style={{ top: i * kRow }} title={`${p.name}: ${p.type}${p.doc ? " — " + p.doc : ""}`}>
      {side === "in" && <Handle type="target" position={Position.Left} id={p.name} style={{ background: colour }} data-type={p.type} />}
      {p.name}
      {side === "out" && <Handle type="source" position={Position.Right} id={p.name} style={{ background: colour }} data-type={p.type} />}
    </div>
  );
}

function Badge({ list }: { list: Diagnostic[] }) {
  if (!list.length) return null;
  const w = worst(list);
  return (
    <span className={`diag-badge ${w}`} data-testid="diag-badge" title={list.map((d) => `${d.severity}[${d.code}] ${d.message}`).join("\n")}>
      {list.length} {list[0].code}
    </span>
  );
}

/** A block's ports as drawn: its fault output only when wired or while it is selected. */
export const shown = (p: NodePorts, selected: boolean): NodePorts => ({ inputs: p.inputs, outputs: p.outputs.filter((x) => !x.fault || x.wired || selected) });

export const BlockNode = memo(function BlockNode({ data, selected }: NodeProps<EditNode>) {
  const far = useFar();
  const ports = shown(data.ports, !!selected);
  const rows = rowsOf(ports);
  const w = worst(data.diagnostics);
  const cls = `eblock${data.sub ? " sub" : ""}${w ? " has-" + w : ""}${selected ? " selected" : ""}`;
  if (far)
    return (
      <div className={cls + " far"} title={data.doc} data-block={data.id}>
        <b>{data.id}</b>
        <Badge list={data.diagnostics} />
        <div className="far-ports" style={{ top: kTitle + paramsHeight(data.params.length) }}>
          {ports.inputs.map((p, i) => (
            <Handle key={`i${p.name}`} type="target" position={Position.Left} id={p.name} style={{ top: i * kRow + kRow / 2 }} />
          ))}
          {ports.outputs.map((p, i) => (
            <Handle key={`o${p.name}`} type="source" position={Position.Right} id={p.name} style={{ top: i * kRow + kRow / 2 }} />
          ))}
        </div>
      </div>
    );
  return (
    <div className={cls} title={data.doc} data-block={data.id}>
      <div className="block-title">
        <b>{data.id}</b>
        <Badge list={data.diagnostics} />
        <span className="block-type">{data.sub ? `▸ ${data.type.replace(/\.diagram\.json$/, "")} (double-click opens)` : data.type}</span>
      </div>
      {data.params.length > 0 && (
        <div className="block-params" style={{ height: paramsHeight(data.params.length) }}>
          {data.params.slice(0, 3).map((p) => (
            <div key={p}>{p}</div>
          ))}
          {data.params.length > 3 && <div>… {data.params.length - 3} more</div>}
        </div>
      )}
      <div className="block-ports" style={{ height: rows * kRow }}>
        {ports.inputs.map((p, i) => (
          <PortRow key={`i${p.name}`} p={p} side="in" i={i} />
        ))}
        {ports.outputs.map((p, i) => (
          <PortRow key={`o${p.name}`} p={p} side="out" i={i} />
        ))}
      </div>
    </div>
  );
});

export const NoteNode = memo(function NoteNode({ data, selected }: NodeProps<EditNode>) {
  return (
    <div className={`enote${selected ? " selected" : ""}`} data-block={data.id} title={`${data.id} (flow.comment)`}>
      <Badge list={data.diagnostics} />
      {data.text || <i>an empty note</i>}
    </div>
  );
});

/** The diagram's own inputs (a source of wires) or outputs (their end). */
export const PortsNode = memo(function PortsNode({ data, selected }: NodeProps<EditNode>) {
  const { ports } = data;
  const rows = rowsOf(ports);
  return (
    <div className={`eblock own${selected ? " selected" : ""}`} data-block={data.id}>
      <div className="block-title">
        <b>{data.id === "inputs" ? "diagram inputs" : "diagram outputs"}</b>
      </div>
      <div className="block-ports" style={{ height: rows * kRow }}>
        {ports.inputs.map((p, i) => (
          <PortRow key={`i${p.name}`} p={p} side="in" i={i} />
        ))}
        {ports.outputs.map((p, i) => (
          <PortRow key={`o${p.name}`} p={p} side="out" i={i} />
        ))}
      </div>
    </div>
  );
});

export const nodeTypes = { block: BlockNode, note: NoteNode, own: PortsNode };
