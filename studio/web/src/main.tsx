import { StrictMode } from "react";
import { createRoot } from "react-dom/client";
import { setInlinedFiles } from "./api";
import { App } from "./App";
import type { RunTexts } from "./replay";
import "./styles.css";
import "./testhook";

/** report.html inlines one run's texts and the diagram files it used; the studio
 *  served by `formica studio` has neither and talks to its server. */
interface Inlined {
  run: RunTexts;
  files?: Record<string, string>;
}

declare global {
  interface Window {
    __FORMICA_REPORT__?: Inlined;
  }
}

const inlined = window.__FORMICA_REPORT__;
if (inlined) setInlinedFiles(inlined.files ?? {});

createRoot(document.getElementById("root")!).render(
  <StrictMode>
    <App inlined={inlined?.run} />
  </StrictMode>,
);
