// The editor's nodes: a block (id, type, doc, parameters, typed ports as handles, its
// diagnostics as a badge), a note (flow.comment), and the diagram's own inputs / outputs.
import { Handle, Position, type Node, type NodeProps } from "@xyflow/react";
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

export const nodeHeight = (p: NodePorts, params: number) => 40 + Math.min(params, 4) * 13 + kRow * Math.max(p.inputs.length, p.outputs.length, 1);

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
const shown = (p: NodePorts, selected: boolean): NodePorts => ({ inputs: p.inputs, outputs: p.outputs.filter((x) => !x.fault || x.wired || selected) });

export const BlockNode = memo(function BlockNode({ data, selected }: NodeProps<EditNode>) {
  const ports = shown(data.ports, !!selected);
  const rows = Math.max(ports.inputs.length, ports.outputs.length, 1);
  const w = worst(data.diagnostics);
  return (
    <div className={`eblock${data.sub ? " sub" : ""}${w ? " has-" + w : ""}${selected ? " selected" : ""}`} style={{ width: kWidth }} title={data.doc} data-block={data.id}>
      <div className="block-title">
        <b>{data.id}</b>
        <Badge list={data.diagnostics} />
        <span className="block-type">{data.sub ? `▸ ${data.type.replace(/\.diagram\.json$/, "")} (double-click opens)` : data.type}</span>
      </div>
      {data.params.length > 0 && (
        <div className="block-params">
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
  const rows = Math.max(ports.inputs.length, ports.outputs.length, 1);
  return (
    <div className={`eblock own${selected ? " selected" : ""}`} style={{ width: 150 }} data-block={data.id}>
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
