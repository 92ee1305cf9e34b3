// The project's files with their doc and diagnostics, and the run folders to replay.
import { useState } from "react";
import type { RunFolder } from "../api";
import type { Diagnostic, Project, ProjectFile } from "../types";
import { groupByFolder, matchesFilter } from "./folders";

interface Props {
  project: Project | null;
  error: string | null;
  runFolders: RunFolder[];
  active: string | null;
  onScenario(f: ProjectFile): void;
  onDiagram(f: ProjectFile): void;
  onReadme(path: string): void; // a folder's README.md, in a tab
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
  const [filter, setFilter] = useState("");
  // Folders the user folded or unfolded, by section and folder: "scenario:diagrams/parts".
  const [toggled, setToggled] = useState<Record<string, boolean>>({});
  const files = (p.project?.files ?? []).filter((f) => matchesFilter(f, filter));
  const readmes = new Set(p.project?.readmes ?? []);
  const readmeOf = (folder: string) => {
    const path = folder === "." ? "README.md" : `${folder}/README.md`;
    return readmes.has(path) ? path : null;
  };
  const section = (title: string, kind: string, hint: string, open: (f: ProjectFile) => void) => {
    const list = files.filter((f) => f.kind === kind);
    if (!list.length) return null;
    const mine: Record<string, boolean> = {};
    for (const [k, v] of Object.entries(toggled)) {
      if (k.startsWith(`${kind}:`)) mine[k.slice(kind.length + 1)] = v;
    }
    const groups = groupByFolder(list, { active: p.active, filtering: filter.trim() !== "", toggled: mine });
    return (
      <section>
        <h3>
          {title} <span className="hint">{hint}</span>
        </h3>
        {groups.map((g) => {
          const errors = g.files.reduce((n, f) => n + f.errors, 0);
          const flip = () => setToggled({ ...toggled, [`${kind}:${g.folder}`]: !g.open });
          return (
            <div key={g.folder} className={`folder${g.open ? " open" : ""}`} data-folder={g.folder}>
              <div className="folder-name" onClick={flip} title={g.open ? "click to fold" : "click to unfold"}>
                {g.open ? "▾" : "▸"} {g.folder === "." ? "(top)" : `${g.folder}/`}
                <span className="hint"> {g.files.length}</span>
                {errors > 0 && <span className="badge error">{errors}</span>}
                {readmeOf(g.folder) && (
                  <a
                    className="readme-link"
                    title={`open ${readmeOf(g.folder)}`}
                    onClick={(e) => {
                      e.stopPropagation();
                      p.onReadme(readmeOf(g.folder)!);
                    }}
                  >
                    README
                  </a>
                )}
              </div>
              {g.open && (
                <ul className="files">
                  {g.files.map((f) => (
                    <FileItem key={f.path} f={f} active={p.active === f.path} onOpen={() => open(f)} />
                  ))}
                </ul>
              )}
            </div>
          );
        })}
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
      <input
        className="file-filter"
        type="search"
        placeholder="filter: name, folder or doc"
        aria-label="filter the files"
        value={filter}
        onChange={(e) => setFilter(e.target.value)}
      />
      {filter.trim() !== "" && files.length === 0 && <div className="hint">no file matches “{filter}”</div>}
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
