// The lines of events.jsonl as they happen, newest at the bottom.
import { useEffect, useRef } from "react";
import type { RunEvent } from "../types";

const kKnown = new Set(["t", "kind", "robot"]);

function detail(e: RunEvent): string {
  return Object.entries(e)
    .filter(([k]) => !kKnown.has(k))
    .map(([k, v]) => `${k}: ${typeof v === "number" ? Number(v.toFixed(3)) : typeof v === "string" ? v : JSON.stringify(v)}`)
    .join("  ");
}

export function EventsLog({ events }: { events: RunEvent[] }) {
  const box = useRef<HTMLDivElement>(null);
  const stick = useRef(true);
  const shown = events.slice(-500);
  useEffect(() => {
    const el = box.current;
    if (el && stick.current) el.scrollTop = el.scrollHeight;
  }, [events.length]);
  return (
    <div
      className="events"
      ref={box}
      data-testid="events"
      onScroll={(e) => {
        const el = e.currentTarget;
        stick.current = el.scrollHeight - el.scrollTop - el.clientHeight < 24;
      }}
    >
      {events.length === 0 && <div className="hint">Events of the run appear here as they happen.</div>}
      {events.length > shown.length && <div className="hint">{events.length - shown.length} earlier events not shown</div>}
      {shown.map((e, i) => (
        <div key={events.length - shown.length + i} className={`event ev-${e.kind}`}>
          <span className="t">{e.t.toFixed(2)}</span>
          <span className="kind">{e.kind}</span>
          {e.robot && <span className="robot">{e.robot}</span>}
          <span className="detail">{detail(e)}</span>
        </div>
      ))}
    </div>
  );
}
