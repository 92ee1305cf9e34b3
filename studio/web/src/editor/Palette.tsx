// The palette: the server's catalog (`formica blocks --json`, and the project's diagrams
// that declare inputs or outputs), grouped by family, searchable. Click a block to add it
// in the middle of the canvas, or drag it to where it goes.
import { useMemo, useState } from "react";
import type { Entry } from "./model";
import { typeColour } from "./model";

export const kDragType = "application/x-formica-block";

function Tip({ e }: { e: Entry }) {
  const ports = (l: Entry["inputs"]) =>
    l
      .filter((p) => !p.fault)
      .map((p) => (
        <span key={p.name} className="tip-port">
          <i style={{ background: typeColour(p.type) }} />
          {p.name}: <code>{p.type}</code>
        </span>
      ));
  return (
    <div className="palette-tip">
      <b>{e.type}</b>
      <div>{e.doc}</div>
      {e.inputs.length > 0 && <div>in: {ports(e.inputs)}</div>}
      {e.outputs.filter((p) => !p.fault).length > 0 && <div>out: {ports(e.outputs)}</div>}
      {e.params.length > 0 && (
        <div>
          params:{" "}
          {e.params.map((p) => (
            <code key={p.name}>
              {p.name}
              {p.unit ? ` [${p.unit}]` : ""}{" "}
            </code>
          ))}
        </div>
      )}
    </div>
  );
}

export function Palette({ entries, error, onAdd }: { entries: Map<string, Entry>; error: string | null; onAdd(type: string): void }) {
  const [search, setSearch] = useState("");
  const [hover, setHover] = useState<Entry | null>(null);
  const groups = useMemo(() => {
    const s = search.trim().toLowerCase();
    const m = new Map<string, Entry[]>();
    for (const e of entries.values()) {
      if (s && !e.type.toLowerCase().includes(s) && !e.doc.toLowerCase().includes(s)) continue;
      const list = m.get(e.family) ?? [];
      list.push(e);
      m.set(e.family, list);
    }
    return [...m.entries()].sort(([a], [b]) => (a === "project diagrams" ? 1 : b === "project diagrams" ? -1 : a.localeCompare(b)));
  }, [entries, search]);
  return (
    <div className="palette" data-testid="palette" onMouseLeave={() => setHover(null)}>
      <input className="palette-search" placeholder="search blocks…" value={search} onChange={(e) => setSearch(e.target.value)} data-testid="palette-search" />
      <div className="hint">click to add, or drag onto the canvas</div>
      {error && <div className="error">{error}</div>}
      {!error && entries.size === 0 && <div className="hint">loading the catalog…</div>}
      <div className="palette-list">
        {groups.map(([family, list]) => (
          <details key={family} open={!!search || family === "math" || family === "flow"}>
            <summary>
              {family} <span className="hint">{list.length}</span>
            </summary>
            {list.map((e) => (
              <div
                key={e.type}
                className="palette-item"
                data-type={e.type}
                draggable
                onDragStart={(ev) => {
                  ev.dataTransfer.setData(kDragType, e.type);
                  ev.dataTransfer.effectAllowed = "copy";
                }}
                onClick={() => onAdd(e.type)}
                onMouseEnter={() => setHover(e)}
              >
                {e.diagram ? e.diagram.name : e.type.replace(`${family}.`, "")}
              </div>
            ))}
          </details>
        ))}
      </div>
      {hover && <Tip e={hover} />}
    </div>
  );
}
