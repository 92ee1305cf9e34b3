// A robot's diagram in React Flow, read-only: every wire labelled with its last value,
// sub-diagrams opened on a click (with a breadcrumb back), a click on a wire or an output
// port picks it for the plot and the breakpoint form.
import {
  Background,
  Controls,
  Handle,
  Position,
  ReactFlow,
  type Edge,
  type Node,
  type NodeProps,
} from "@xyflow/react";
import "@xyflow/react/dist/style.css";
import { memo, useEffect, useMemo, useRef, useState } from "react";
import type { WireValues } from "../types";
import { formatValue, member, wireKey } from "./values";
import {
  isSubDiagram,
  kNodeWidth,
  layout,
  loadDiagram,
  parsePort,
  portsOf,
  subDiagramFile,
  type DiagramFile,
  type WireSpec,
  type NodePorts,
} from "./load";

interface BlockData extends Record<string, unknown> {
  id: string;
  type: string;
  doc?: string;
  ports: NodePorts;
  sub: boolean;
  onPort(port: string): void;
}

const BlockNode = memo(function BlockNode({ data }: NodeProps<Node<BlockData>>) {
  const { ports } = data;
  const rows = Math.max(ports.inputs.length, ports.outputs.length, 1);
  return (
    <div className={`block${data.sub ? " sub" : ""}`} title={data.doc} style={{ width: kNodeWidth }}>
      <div className="block-title">
        <b>{data.id}</b>
        <span className="block-type">{data.sub ? `▸ ${data.type.replace(/\.diagram\.json$/, "")}` : data.type}</span>
      </div>
      <div className="block-ports" style={{ height: rows * 18 }}>
        {ports.inputs.map((p, i) => (
          <div key={`i${p}`} className="port in" style={{ top: i * 18 }}>
            <Handle type="target" position={Position.Left} id={p} />
            {p}
          </div>
        ))}
        {ports.outputs.map((p, i) => (
          <div
            key={`o${p}`}
            className="port out"
            style={{ top: i * 18 }}
            title="click: plot this output"
            onClick={(e) => {
              e.stopPropagation();
              data.onPort(p);
            }}
          >
            {p}
            <Handle type="source" position={Position.Right} id={p} />
          </div>
        ))}
      </div>
    </div>
  );
});

const nodeTypes = { block: BlockNode };
/** The whole diagram in its panel, never larger than life. */
const kFit = { padding: 0.04, minZoom: 0.05, maxZoom: 1 };

interface Level {
  path: string[];
  file: string;
  /** For a sub-diagram: the key of the parent's wire into each of its inputs. */
  inputKeys: Record<string, string>;
}

interface Props {
  root: string;
  values: () => WireValues;
  selectedWire: string | null;
  /** The wire a breakpoint stopped at (its probe), drawn highlighted. */
  hitWire?: string | null;
  onWire(key: string): void;
  onPlot(key: string): void;
  /** A block clicked: its path (ids joined by "/" through sub-diagrams), for tuning. */
  onBlock?(path: string, block: { type: string; params: Record<string, unknown> }): void;
}

function useDiagram(file: string) {
  const [state, setState] = useState<{ d: DiagramFile; pos: Map<string, [number, number]>; ports: Map<string, NodePorts> } | { error: string } | null>(null);
  useEffect(() => {
    let live = true;
    setState(null);
    loadDiagram(file)
      .then(async (d) => {
        const ports = portsOf(d);
        const pos = await layout(d, ports);
        if (live) setState({ d, pos, ports });
      })
      .catch((e) => live && setState({ error: String(e) }));
    return () => {
      live = false;
    };
  }, [file]);
  return state;
}

function useTick(ms: number) {
  const [, set] = useState(0);
  useEffect(() => {
    const h = setInterval(() => set((n) => n + 1), ms);
    return () => clearInterval(h);
  }, [ms]);
}

export function DiagramView({ root, values, selectedWire, hitWire, onWire, onPlot, onBlock }: Props) {
  const [stack, setStack] = useState<Level[]>([{ path: [], file: root, inputKeys: {} }]);
  useEffect(() => setStack([{ path: [], file: root, inputKeys: {} }]), [root]);
  const level = stack[stack.length - 1];
  const state = useDiagram(level.file);
  useTick(200);
  const cb = useRef({ onWire, onPlot });
  cb.current = { onWire, onPlot };

  /** The wire's name: the server's probe, else as wire_probe.h gives it ("me/inputs.tick"
   *  inside sub-diagram me). */
  const keyOf = (from: string, probe?: string | null) => probe ?? wireKey(level.path, from);
  const wireOf = (w: WireSpec) => keyOf(w.from, w.probe);
  /** Its value: by that name, else its source port's value (a field of it), else (a
   *  sub-diagram's input) the parent's wire into it. */
  const valueOf = (v: WireValues, w: WireSpec) => {
    const p = parsePort(w.from);
    if (w.probe && w.probe in v) return v[w.probe];
    const key = wireKey(level.path, w.from);
    if (key in v) return member(v[key], p.member);
    const port = wireKey(level.path, `${p.block}.${p.port}`);
    if (port in v) return member(v[port], p.member);
    return p.block === "inputs" ? member(v[level.inputKeys[p.port] ?? ""], p.member) : undefined;
  };
  /** An output port's name: the probe of a wire that leaves it as a whole. */
  const portKey = (d: DiagramFile, from: string) => {
    const w = d.wires.find((x) => x.from === from && x.probe);
    return keyOf(from, w?.probe);
  };

  const open = (d: DiagramFile, blockId: string, type: string) => {
    const inputKeys: Record<string, string> = {};
    for (const w of d.wires) {
      const t = parsePort(w.to);
      if (t.block === blockId) inputKeys[t.port] = wireOf(w);
    }
    const file = d.subs?.[blockId]?.path ?? subDiagramFile(type, level.file);
    setStack([...stack, { path: [...level.path, blockId], file, inputKeys }]);
  };

  const nodes = useMemo<Node<BlockData>[]>(() => {
    if (!state || "error" in state) return [];
    const { d, pos, ports } = state;
    const types = new Map(d.blocks.map((b) => [b.id, b]));
    return [...ports.keys()].map((id) => {
      const b = types.get(id);
      const [x, y] = pos.get(id) ?? [0, 0];
      return {
        id,
        type: "block",
        position: { x: x * 1.1, y: y * 1.1 },
        data: {
          id,
          type: b?.type ?? (id === "inputs" ? "diagram inputs" : "diagram outputs"),
          doc: b?.doc,
          ports: ports.get(id)!,
          sub: b ? isSubDiagram(b) || !!d.subs?.[id] : false,
          onPort: (port: string) => {
            const key = portKey(d, `${id}.${port}`);
            cb.current.onWire(key);
            cb.current.onPlot(key);
          },
        },
        draggable: false,
        connectable: false,
      };
    });
    // eslint-disable-next-line react-hooks/exhaustive-deps
  }, [state, level]);

  const v = values();
  const edges: Edge[] =
    !state || "error" in state
      ? []
      : state.d.wires.map((w, i) => {
          const f = parsePort(w.from);
          const t = parsePort(w.to);
          const key = wireOf(w);
          const label = formatValue(valueOf(v, w));
          const selected = key === selectedWire;
          const hit = !!hitWire && key === hitWire;
          return {
            id: `w${i}`,
            source: f.block,
            sourceHandle: f.port,
            target: t.block,
            targetHandle: t.port,
            label: label || undefined,
            data: { key },
            className: `wire${selected ? " selected" : ""}${hit ? " hit" : ""}`,
            labelBgPadding: [3, 1] as [number, number],
            labelStyle: { fontSize: 10 },
            labelBgStyle: hit ? { fill: "#ffe27a" } : undefined,
            animated: selected || hit,
          };
        });

  return (
    <div className="diagram">
      <div className="breadcrumb">
        {stack.map((l, i) => (
          <span key={i}>
            {i > 0 && " › "}
            <a onClick={() => setStack(stack.slice(0, i + 1))}>{i === 0 ? (state && !("error" in state) && i === stack.length - 1 ? state.d.name : root.split("/").pop()) : l.path[l.path.length - 1]}</a>
          </span>
        ))}
        <span className="hint"> — click a wire or an output port to plot it; a ▸ block opens</span>
      </div>
      {state && "error" in state && <div className="error">{state.error}</div>}
      <div className="flow">
        {nodes.length > 0 && (
        <ReactFlow
          key={level.path.join("/") + "@" + level.file}
          nodes={nodes}
          edges={edges}
          nodeTypes={nodeTypes}
          nodesDraggable={false}
          nodesConnectable={false}
          elementsSelectable={true}
          fitView
          fitViewOptions={kFit}
          onInit={(flow) => requestAnimationFrame(() => void flow.fitView(kFit))}
          minZoom={0.1}
          proOptions={{ hideAttribution: true }}
          onEdgeClick={(_, e) => {
            const key = (e.data as { key: string }).key;
            onWire(key);
            onPlot(key);
          }}
          onNodeClick={(_, n) => {
            const b = state && !("error" in state) ? state.d.blocks.find((x) => x.id === n.id) : undefined;
            if (b) onBlock?.([...level.path, b.id].join("/"), { type: b.type, params: b.params ?? {} });
            if (b && state && !("error" in state) && (isSubDiagram(b) || state.d.subs?.[b.id])) open(state.d, b.id, b.type);
          }}
        >
          <Background />
          <Controls showInteractive={false} />
        </ReactFlow>
        )}
      </div>
    </div>
  );
}
