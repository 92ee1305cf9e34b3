// A folder's README.md (a tutorial's step) as a tab beside the world and the editors: the
// text a student follows while changing the diagram. Markdown by marked, made safe by
// DOMPurify (a README is the project's, not the studio's); its pictures come from the
// project, its links to diagrams and other READMEs open them in the studio.
import DOMPurify from "dompurify";
import { marked } from "marked";
import { useEffect, useRef, useState } from "react";
import { fileUrl, getFile } from "../api";
import { anchorOf, pictureDiagram, readmeTarget } from "./folders";

// A link to a heading of another README: the tab, opened or already open, scrolls there.
const kAnchorEvent = "formica-readme-anchor";

// The heading a README opened by a link should show, until it has drawn.
const pending = new Map<string, string>();

interface Props {
  path: string;
  onOpen(path: string): void; // a diagram or another README, in its tab
  diagrams: string[]; // the project's diagram files: a picture of one (X.diagram.svg) opens it
  onRun(scenario: string): void; // a link to a scenario runs it in the world
}

export function Readme({ path, onOpen, diagrams, onRun }: Props) {
  const [html, setHtml] = useState<string | null>(null);
  const [error, setError] = useState<string | null>(null);
  const box = useRef<HTMLDivElement>(null);

  useEffect(() => {
    let gone = false;
    getFile(path)
      .then((text) => {
        if (gone) return;
        const raw = marked.parse(text, { async: false, gfm: true }) as string;
        setHtml(DOMPurify.sanitize(raw));
      })
      .catch((e: Error) => !gone && setError(e.message));
    return () => {
      gone = true;
    };
  }, [path]);

  // Pictures from the project; links marked with where they go.
  useEffect(() => {
    const el = box.current;
    if (!el || html === null) return;
    for (const h of el.querySelectorAll("h1, h2, h3, h4, h5, h6")) h.id = anchorOf(h.textContent ?? "");
    for (const img of el.querySelectorAll("img")) {
      const t = readmeTarget(path, img.getAttribute("src") ?? "");
      if (!t || !("project" in t)) continue;
      img.src = fileUrl(t.project);
      // The picture formica graph drew of a diagram: a click opens the diagram in the editor.
      const diagram = pictureDiagram(path, t.project, diagrams);
      if (diagram) {
        img.dataset.open = diagram;
        img.title = `click to open ${diagram} in the editor`;
        img.classList.add("opens");
      }
    }
    for (const a of el.querySelectorAll("a")) {
      const t = readmeTarget(path, a.getAttribute("href") ?? "");
      if (!t) continue;
      if ("outside" in t) {
        a.target = "_blank";
        a.rel = "noopener noreferrer";
      } else {
        a.dataset.open = t.project;
        a.dataset.anchor = t.anchor;
      }
    }
    scrollTo(pending.get(path));
    pending.delete(path);
  }, [html, path, diagrams]);

  const scrollTo = (anchor: string | undefined) => {
    if (!anchor) return;
    box.current?.querySelector(`[id="${CSS.escape(anchor)}"]`)?.scrollIntoView();
  };
  useEffect(() => {
    const on = (e: Event) => {
      const { path: p, anchor } = (e as CustomEvent<{ path: string; anchor: string }>).detail;
      if (p === path) scrollTo(anchor);
    };
    window.addEventListener(kAnchorEvent, on);
    return () => window.removeEventListener(kAnchorEvent, on);
  }, [path]);

  const click = (e: React.MouseEvent) => {
    const picture = (e.target as HTMLElement).closest("img")?.dataset.open;
    if (picture && !(e.target as HTMLElement).closest("a")) {
      onOpen(picture);
      return;
    }
    const a = (e.target as HTMLElement).closest("a");
    if (!a) return;
    if ((a.getAttribute("href") ?? "").startsWith("#")) {
      e.preventDefault();
      scrollTo(decodeURIComponent(a.getAttribute("href")!.slice(1)));
      return;
    }
    const target = a.dataset.open;
    if (!target) return;
    e.preventDefault();
    if (target.endsWith(".md")) {
      const anchor = a.dataset.anchor ?? "";
      pending.set(target, anchor);
      onOpen(target);
      window.dispatchEvent(new CustomEvent(kAnchorEvent, { detail: { path: target, anchor } }));
    } else if (target.endsWith(".diagram.json")) {
      onOpen(target);
    } else if (target.endsWith(".scenario.json")) {
      onRun(target);
    } else {
      window.open(fileUrl(target), "_blank", "noopener");
    }
  };

  return (
    <div className="readme" data-testid="readme" data-path={path}>
      <div className="readme-path">{path}</div>
      {error && <div className="problem">{error}</div>}
      {html !== null && <div className="readme-text" ref={box} onClick={click} dangerouslySetInnerHTML={{ __html: html }} />}
    </div>
  );
}
