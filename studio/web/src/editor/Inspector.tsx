// The inspector of the selected block: its id and doc, and each parameter with its unit,
// range and doc from the catalog; a `$name` picker for the diagram's own parameters; an
// expression (flow.calculate, flow.if) in a monospace field with its diagnostic's column
// marked.
import { useEffect, useRef, useState } from "react";
import type { CatalogParam } from "../api";
import type { Diagnostic } from "../types";
import { block, declared, isNum, jsonText, parseDoc, renameBlock, setBlockDoc, setParam, setTop as withKeyOf, valueOf, type Doc, type Json, type Obj } from "./doc";
import type { Entry } from "./model";

interface Props {
  doc: Doc;
  id: string;
  entry: Entry | undefined;
  diagnostics: Diagnostic[];
  edit(f: (d: Doc) => Doc): void;
}

/** A field's text for a value: a string as itself, anything else as its JSON. */
const textOf = (v: Json | undefined) => (v === undefined ? "" : typeof v === "string" ? v : jsonText(v));

/** A text field that commits on Enter, on leaving it, and after a pause in typing. */
function Field({ value, onCommit, className, mono, testid, placeholder }: { value: string; onCommit(v: string): void; className?: string; mono?: boolean; testid?: string; placeholder?: string }) {
  const [text, setText] = useState(value);
  const timer = useRef<number | null>(null);
  const latest = useRef(onCommit);
  latest.current = onCommit;
  useEffect(() => setText(value), [value]);
  const commit = (v: string) => {
    if (timer.current) window.clearTimeout(timer.current);
    timer.current = null;
    if (v !== value) latest.current(v);
  };
  return (
    <input
      className={`${className ?? ""}${mono ? " mono" : ""}`}
      value={text}
      placeholder={placeholder}
      data-testid={testid}
      spellCheck={false}
      onChange={(e) => {
        const v = e.target.value;
        setText(v);
        if (timer.current) window.clearTimeout(timer.current);
        timer.current = window.setTimeout(() => commit(v), 400);
      }}
      onBlur={(e) => commit(e.target.value)}
      onKeyDown={(e) => e.key === "Enter" && commit((e.target as HTMLInputElement).value)}
    />
  );
}

/** An expression with its diagnostics: the code and message under it, a caret at the column. */
function ExprMarks({ text, list }: { text: string; list: Diagnostic[] }) {
  return (
    <>
      {list.map((d, i) => {
        const col = d.expr_column ?? 0;
        return (
          <div key={i} className={`expr-diag ${d.severity}`} data-testid="expr-diag" data-column={col || undefined}>
            {col > 0 && (
              <pre className="expr-caret">
                {text}
                {"\n"}
                {" ".repeat(Math.max(0, col - 1))}^
              </pre>
            )}
            <b>
              {d.severity}[{d.code}]
            </b>
            {col > 0 ? ` at column ${col}` : ""}: {d.message}
            {d.hint && <div className="hint">hint: {d.hint}</div>}
          </div>
        );
      })}
    </>
  );
}

function ParamRow({ p, value, refs, diags, onSet }: { p: CatalogParam; value: Json | undefined; refs: string[]; diags: Diagnostic[]; onSet(v: Json | undefined): void }) {
  const text = textOf(value);
  const isRef = typeof value === "string" && value.startsWith("$");
  const expr = !!p.expression && !isRef;
  const field = (() => {
    if (p.type === "bool" && !isRef)
      return (
        <select value={value === undefined ? "" : String(value)} onChange={(e) => onSet(e.target.value === "" ? undefined : e.target.value === "true")} data-testid={`param-${p.name}`}>
          <option value="">default ({p.default_text || "none"})</option>
          <option value="true">true</option>
          <option value="false">false</option>
        </select>
      );
    if (p.values?.length && !isRef)
      return (
        <select value={text} onChange={(e) => onSet(e.target.value || undefined)} data-testid={`param-${p.name}`}>
          <option value="">default</option>
          {p.values.map((v) => (
            <option key={v}>{v}</option>
          ))}
        </select>
      );
    return (
      <Field
        value={text}
        mono={expr}
        className={expr ? "expr" : ""}
        testid={`param-${p.name}`}
        placeholder={p.default_text ? `default ${p.default_text}` : p.required ? "required" : ""}
        onCommit={(v) => onSet(v === "" ? undefined : valueOf(v, p.type))}
      />
    );
  })();
  return (
    <div className={`param${diags.some((d) => d.severity === "error") ? " bad" : ""}`}>
      <div className="param-head" title={p.doc}>
        <b>{p.name}</b> <span className="hint">{p.type}</span>
        {p.unit && <span className="unit">[{p.unit}]</span>}
        {p.range?.text && <span className="hint"> in {p.range.text}</span>}
        {p.required && <span className="hint"> required</span>}
      </div>
      <div className="param-field">
        {field}
        {refs.length > 0 && (
          <select className="ref-picker" value={isRef ? value : ""} title="use a parameter of this diagram" onChange={(e) => e.target.value && onSet(e.target.value)} data-testid={`ref-${p.name}`}>
            <option value="">$…</option>
            {refs.map((r) => (
              <option key={r} value={`$${r}`}>
                ${r}
              </option>
            ))}
          </select>
        )}
      </div>
      {p.doc && <div className="param-doc">{p.doc}</div>}
      {diags.length > 0 && <ExprMarks text={text} list={diags} />}
    </div>
  );
}

export function Inspector({ doc, id, entry, diagnostics, edit }: Props) {
  const b = block(doc, id);
  if (!b) return null;
  const params = (b.params && typeof b.params === "object" && !Array.isArray(b.params) ? b.params : {}) as Obj;
  const known = entry?.params ?? [];
  const extra = Object.keys(params)
    .filter((n) => !known.some((p) => p.name === n))
    .map((n) => ({ name: n, type: "any", doc: entry ? "not a parameter of this block" : "" }) as CatalogParam);
  const refs = declared(doc, "params");
  const paramOf = (d: Diagnostic) => /^\/blocks\/\d+\/params\/([^/]+)/.exec(d.pointer ?? "")?.[1];
  const general = diagnostics.filter((d) => !paramOf(d));
  return (
    <div className="inspector" data-testid="inspector">
      <div className="param">
        <div className="param-head">
          <b>id</b> <span className="hint">renames its wires too</span>
        </div>
        <Field value={b.id} onCommit={(v) => edit((d) => renameBlock(d, id, v.trim()))} testid="block-id" />
      </div>
      <div className="insp-type">
        <code>{b.type}</code> <span className="hint">{entry?.doc ?? "not in the catalog"}</span>
      </div>
      <div className="param">
        <div className="param-head">
          <b>doc</b> <span className="hint">what this block is for</span>
        </div>
        <Field value={typeof b.doc === "string" ? b.doc : ""} onCommit={(v) => edit((d) => setBlockDoc(d, id, v))} testid="block-doc" />
      </div>
      {known.length + extra.length === 0 && <div className="hint">{entry ? "This block has no parameters." : ""}</div>}
      {[...known, ...extra].map((p) => (
        <ParamRow key={p.name} p={p} value={params[p.name]} refs={refs} diags={diagnostics.filter((d) => paramOf(d) === p.name)} onSet={(v) => edit((d) => setParam(d, id, p.name, v))} />
      ))}
      {general.length > 0 && <ExprMarks text="" list={general} />}
    </div>
  );
}

/** A JSON text area that commits what parses (lossless-json) on leaving it; the error
 *  under it otherwise. */
function JsonArea({ value, onCommit, testid }: { value: string; onCommit(v: Json): void; testid: string }) {
  const [text, setText] = useState(value);
  const [error, setError] = useState<string | null>(null);
  useEffect(() => setText(value), [value]);
  const commit = () => {
    if (text === value) return setError(null);
    try {
      const v = parseDoc(text.trim() ? text : "{}");
      setError(null);
      onCommit(v);
    } catch (e) {
      setError((e as Error).message);
    }
  };
  return (
    <>
      <textarea className="mono decl" value={text} rows={Math.min(8, Math.max(2, text.split("\n").length))} onChange={(e) => setText(e.target.value)} onBlur={commit} data-testid={testid} spellCheck={false} />
      {error && <div className="error">{error}</div>}
    </>
  );
}

/** A value on one line as the canonical form writes it: a space after each `:` and `,`. */
function inline(v: Json): string {
  if (Array.isArray(v)) return `[${v.map(inline).join(", ")}]`;
  if (v && typeof v === "object" && !isNum(v)) return `{${Object.entries(v).map(([k, x]) => `${jsonText(k)}: ${inline(x)}`).join(", ")}}`;
  return jsonText(v);
}

/** One declaration a line, as the canonical form writes them. */
const declText = (v: Json | undefined) => {
  if (!v || typeof v !== "object" || Array.isArray(v) || isNum(v) || !Object.keys(v).length) return "";
  const lines = Object.entries(v).map(([k, x]) => `  ${jsonText(k)}: ${inline(x)}`);
  return `{\n${lines.join(",\n")}\n}`;
};

/** With no block selected: the diagram's own name, doc and declarations. */
export function DiagramInspector({ doc, edit }: { doc: Doc; edit(f: (d: Doc) => Doc): void }) {
  const set = (key: string, v: Json | undefined) => edit((d) => withKeyOf(d, key, v));
  return (
    <div className="inspector" data-testid="diagram-inspector">
      <div className="param">
        <div className="param-head">
          <b>name</b>
        </div>
        <Field value={typeof doc.name === "string" ? doc.name : ""} onCommit={(v) => set("name", v)} testid="diagram-name" />
      </div>
      <div className="param">
        <div className="param-head">
          <b>doc</b> <span className="hint">what the diagram does</span>
        </div>
        <Field value={typeof doc.doc === "string" ? doc.doc : ""} onCommit={(v) => set("doc", v || undefined)} testid="diagram-doc" />
      </div>
      {(["params", "inputs", "outputs", "variables"] as const).map((k) => (
        <div className="param" key={k}>
          <div className="param-head">
            <b>{k}</b> <span className="hint">{kDeclHints[k]}</span>
          </div>
          <JsonArea value={declText(doc[k])} onCommit={(v) => set(k, v && typeof v === "object" && !Array.isArray(v) && Object.keys(v).length ? v : undefined)} testid={`decl-${k}`} />
        </div>
      ))}
    </div>
  );
}

const kDeclHints = {
  params: '"gain": {"type": "number", "default": 0.8, "unit": "1/s"}',
  inputs: '"pose": {"type": "pose"}: a sub-diagram\'s input',
  outputs: '"target": {"type": "vec2"}',
  variables: '"count": {"type": "int", "initial": 0}: state.count',
};
