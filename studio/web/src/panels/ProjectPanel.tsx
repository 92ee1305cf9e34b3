// The project's files with their doc and diagnostics, and the run folders to replay.
import { useState } from "react";
import type { RunFolder } from "../api";
import type { Diagnostic, Project, ProjectFile } from "../types";

interface Props {
  project: Project | null;
  error: string | null;
  runFolders: RunFolder[];
  active: string | null;
  onScenario(f: ProjectFile): void;
  onDiagram(f: ProjectFile): void;
  onRunFolder(dir: string): void;
  onRefresh(): void;
}

export function DiagnosticList({ list }: { list: Diagnostic[] }) {
  return (
    <ul className="diagnostics">
      {list.map((d, i) => (
        <li key={i} className={d.severity}>
          <code>
            {d.file ?? ""}
            {d.line ? `:${d.line}:${d.column ?? 0}` : ""}
          </code>{" "}
          <b>
            {d.severity}[{d.code}]
          </b>
          : {d.message}
          {d.hint && <div className="hint">hint: {d.hint}</div>}
        </li>
      ))}
    </ul>
  );
}

function FileItem({ f, active, onOpen }: { f: ProjectFile; active: boolean; onOpen(): void }) {
  const [open, setOpen] = useState(f.errors > 0);
  const cls = `file ${f.kind}${active ? " active" : ""}${f.errors ? " has-errors" : ""}`;
  return (
    <li className={cls}>
      <div className="file-row">
        <a className="file-name" onClick={onOpen} title={f.path} data-path={f.path}>
          {f.kind === "scenario" ? "▶ " : ""}
          {f.name}
        </a>
        {f.errors > 0 && (
          <span className="badge error" onClick={() => setOpen(!open)}>
            {f.errors} error{f.errors > 1 ? "s" : ""}
          </span>
        )}
        {f.warnings > 0 && (
          <span className="badge warning" onClick={() => setOpen(!open)}>
            {f.warnings} warning{f.warnings > 1 ? "s" : ""}
          </span>
        )}
      </div>
      {f.doc && (
        <div className="doc" title={f.doc}>
          {f.doc}
        </div>
      )}
      {open && f.diagnostics.length > 0 && <DiagnosticList list={f.diagnostics} />}
    </li>
  );
}

export function ProjectPanel(p: Props) {
  const files = p.project?.files ?? [];
  const group = (kind: string) => files.filter((f) => f.kind === kind);
  const section = (title: string, kind: string, hint: string, open: (f: ProjectFile) => void) => {
    const list = group(kind);
    if (!list.length) return null;
    return (
      <section>
        <h3>
          {title} <span className="hint">{hint}</span>
        </h3>
        <ul className="files">
          {list.map((f) => (
            <FileItem key={f.path} f={f} active={p.active === f.path} onOpen={() => open(f)} />
          ))}
        </ul>
      </section>
    );
  };
  return (
    <div className="project">
      <div className="project-head">
        <b title={p.project?.dir}>{p.project?.dir.split("/").pop() ?? "project"}</b>
        <button className="small" onClick={p.onRefresh} title="check the files again">
          ⟳
        </button>
      </div>
      {p.error && <div className="error">{p.error}</div>}
      {section("Scenarios", "scenario", "click to run", p.onScenario)}
      {section("Diagrams", "diagram", "click to view", p.onDiagram)}
      {section("Test cases", "cases", "", () => undefined)}
      <section>
        <h3>
          Recorded runs <span className="hint">click to replay</span>
        </h3>
        {p.runFolders.length === 0 && <div className="hint">none yet: a run of a scenario writes one</div>}
        <ul className="files">
          {p.runFolders.map((d) => (
            <li key={d.path} className={`file run${p.active === d.path ? " active" : ""}`}>
              <a className="file-name" data-run={d.path} onClick={() => p.onRunFolder(d.path)}>
                ▷ {d.path}
              </a>
              {d.finished === false && <span className="hint"> (not finished)</span>}
            </li>
          ))}
        </ul>
      </section>
    </div>
  );
}
