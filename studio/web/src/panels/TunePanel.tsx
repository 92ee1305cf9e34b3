// Tuning a running robot: its root diagram's parameters, and the parameters of the block
// picked in its diagram (POST /api/runs/ID/edit, kind "param"). The edit takes effect at
// the next wave boundary and is recorded in inputs.jsonl; the file is not changed.
import { useEffect, useState } from "react";
import * as api from "../api";

export interface TunedBlock {
  /** The block path: ids joined by "/" through sub-diagrams. */
  path: string;
  type: string;
  params: Record<string, unknown>;
}

interface Decl {
  name: string;
  type: string;
  value: string;
  unit?: string;
  doc?: string;
}

/** A typed value: a number, true/false, JSON, else the text as a string. */
function parseValue(text: string): unknown {
  try {
    return JSON.parse(text);
  } catch {
    return text;
  }
}

function Row({ d, onSet }: { d: Decl; onSet(v: unknown): void }) {
  const [text, setText] = useState(d.value);
  useEffect(() => setText(d.value), [d.value]);
  return (
    <div className="tune-row" title={d.doc}>
      <code>{d.name}</code>
      <input value={text} onChange={(e) => setText(e.target.value)} onKeyDown={(e) => e.key === "Enter" && onSet(parseValue(text))} data-testid={`tune-${d.name}`} />
      {d.unit && <span className="hint">{d.unit}</span>}
      <button className="small" onClick={() => onSet(parseValue(text))} data-testid={`tune-set-${d.name}`}>
        Set
      </button>
    </div>
  );
}

export function TunePanel({ runId, robot, diagram, block }: { runId: number; robot: string; diagram: string | null; block: TunedBlock | null }) {
  const [decls, setDecls] = useState<Decl[]>([]);
  const [result, setResult] = useState<{ ok: boolean; text: string } | null>(null);
  // The declarations (type, unit, doc) from the file; the values this run uses (the
  // scenario's per-robot params, and edits made so far) from the run's diagram view.
  const [edits, setEdits] = useState(0);
  useEffect(() => {
    setDecls([]);
    if (!diagram) return;
    Promise.all([api.getFile(diagram), api.getRunDiagram(runId, robot).catch(() => null)])
      .then(([t, view]) => {
        const params = (JSON.parse(t).params ?? {}) as Record<string, { type?: string; default?: unknown; unit?: string; doc?: string }>;
        const running = (view?.params ?? {}) as Record<string, unknown>;
        setDecls(
          Object.entries(params).map(([name, p]) => ({
            name,
            type: p.type ?? "",
            value: JSON.stringify(name in running ? running[name] : (p.default ?? "")),
            unit: p.unit,
            doc: p.doc,
          })),
        );
      })
      .catch(() => setDecls([]));
  }, [diagram, runId, robot, edits]);
  const send = async (edit: api.RunEdit, what: string) => {
    try {
      const r = await api.editRun(runId, edit);
      setResult({ ok: true, text: `${what}: takes effect at t = ${(r.t_ns / 1e9).toFixed(3)} s` });
      setEdits((n) => n + 1);
    } catch (e) {
      setResult({ ok: false, text: `${what} refused: ${(e as Error).message ?? e}` });
    }
  };
  return (
    <div className="tune" data-testid="tune">
      <h4>
        Tune {robot} <span className="hint">while it runs: at the next wave, recorded for replay; the file is not changed</span>
      </h4>
      {decls.length > 0 && <div className="hint">its diagram's parameters, as this run has them</div>}
      {decls.map((d) => (
        <Row key={d.name} d={d} onSet={(v) => void send({ robot, kind: "param", name: d.name, value: v }, `${robot} ${d.name} = ${JSON.stringify(v)}`)} />
      ))}
      {block ? (
        <div data-testid="tune-block" data-block={block.path}>
          <div className="hint">
            block <code>{block.path}</code> ({block.type})
          </div>
          {Object.keys(block.params).length === 0 && <div className="hint">it has no parameters set in the file</div>}
          {Object.entries(block.params).map(([name, v]) => (
            <Row key={`${block.path}/${name}`} d={{ name, type: "", value: JSON.stringify(v) }} onSet={(x) => void send({ robot, kind: "param", block: block.path, name, value: x }, `${block.path}.${name} = ${JSON.stringify(x)}`)} />
          ))}
        </div>
      ) : (
        <div className="hint">click a block in the diagram above to tune its parameters</div>
      )}
      {result && (
        <div className={result.ok ? "apply ok" : "error"} data-testid="tune-result">
          {result.text}
        </div>
      )}
    </div>
  );
}
