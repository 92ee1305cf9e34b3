// The centre's tabs: the world (the run) and one editor tab per open diagram file, with a
// dirty marker; and the new-diagram dialog (a name and a template of the server's).
import { useEffect, useState } from "react";
import * as api from "../api";

export function TabBar({ tabs, active, dirty, onActive, onClose, onNew }: { tabs: string[]; active: string; dirty: Record<string, boolean>; onActive(t: string): void; onClose(t: string): void; onNew(): void }) {
  return (
    <div className="tabs" data-testid="tabs">
      <span className={`tab${active === "" ? " on" : ""}`} onClick={() => onActive("")} data-tab="">
        World
      </span>
      {tabs.map((t) => (
        <span key={t} className={`tab${active === t ? " on" : ""}`} onClick={() => onActive(t)} data-tab={t} title={t}>
          {t.endsWith(".md") ? `${t.split("/").slice(-2, -1)[0] ?? "."}/${t.split("/").pop()}` : `✎ ${t.split("/").pop()!.replace(/\.diagram\.json$/, "")}`}
          {dirty[t] && (
            <b className="dirty" data-testid="dirty" title="changed since saved">
              {" "}
              •
            </b>
          )}
          <a
            className="tab-close"
            title="close"
            onClick={(e) => {
              e.stopPropagation();
              if (!dirty[t] || window.confirm(`${t} has changes that are not saved. Close it?`)) onClose(t);
            }}
          >
            ✕
          </a>
        </span>
      ))}
      <button className="small new-diagram" onClick={onNew} data-testid="new-diagram">
        + New diagram
      </button>
    </div>
  );
}

export function NewDiagram({ onDone, onCancel }: { onDone(path: string): void; onCancel(): void }) {
  const [templates, setTemplates] = useState<api.Template[]>([]);
  const [name, setName] = useState("my_diagram");
  const [folder, setFolder] = useState("diagrams");
  const [template, setTemplate] = useState("empty");
  const [error, setError] = useState<string | null>(null);
  useEffect(() => {
    api
      .getTemplates()
      .then((t) => {
        setTemplates(t);
        if (t.length && !t.some((x) => x.name === "empty")) setTemplate(t[0].name);
      })
      .catch((e) => setError(`no templates: ${e.message ?? e}`));
  }, []);
  const path = `${folder.replace(/\/+$/, "")}/${name}.diagram.json`;
  const create = async () => {
    try {
      await api.newFile(path, template, name);
      onDone(path);
    } catch (e) {
      setError((e as Error).message ?? String(e));
    }
  };
  return (
    <div className="dialog-back">
      <div className="dialog" data-testid="new-dialog">
        <h4>New diagram</h4>
        <label>
          name <input value={name} onChange={(e) => setName(e.target.value.replace(/[^A-Za-z0-9_-]/g, "_"))} data-testid="new-name" />
        </label>
        <label>
          folder <input value={folder} onChange={(e) => setFolder(e.target.value)} data-testid="new-folder" />
        </label>
        <div className="hint">creates {path}</div>
        <div className="templates">
          {templates.map((t) => (
            <label key={t.name} className={`template${template === t.name ? " on" : ""}`}>
              <input type="radio" name="template" checked={template === t.name} onChange={() => setTemplate(t.name)} data-template={t.name} />
              <b>{t.title || t.name}</b>
              <div className="hint">{t.doc}</div>
            </label>
          ))}
        </div>
        {error && <div className="error">{error}</div>}
        <div className="dialog-buttons">
          <button onClick={() => void create()} disabled={!name} data-testid="new-create">
            Create and open
          </button>
          <button onClick={onCancel}>Cancel</button>
        </div>
      </div>
    </div>
  );
}
