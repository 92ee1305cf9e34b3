// report.html as the studio's viewer makes it possible: one self-contained page, the
// viewer bundle (dist/assets/studio.js and studio.css, fixed names) and a run's texts
// inlined, no server and no network. The report writer follows this recipe; the browser
// test uses it to check that the viewer replays from a file:// URL.
import fs from "node:fs";
import path from "node:path";

/** `run`: {name, run, trajectory, events, summary} texts; `files`: path -> text of the
 *  diagram files the viewer may open (as the run's header names them). */
export function reportHtml(distDir, run, files = {}) {
  const js = fs.readFileSync(path.join(distDir, "assets", "studio.js"), "utf8");
  const css = fs.readFileSync(path.join(distDir, "assets", "studio.css"), "utf8");
  // "<" escaped so that no text of the run can close the script element.
  const data = JSON.stringify({ run, files }).replace(/</g, "\\u003c");
  return `<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>Formica run: ${run.name.replace(/[<&]/g, "")}</title>
<style>${css}</style></head>
<body><div id="root"></div>
<script>window.__FORMICA_REPORT__ = ${data};</script>
<script type="module">${js}</script>
</body></html>
`;
}
