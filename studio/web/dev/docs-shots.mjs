// DEV ONLY: the screenshots in docs/img/ (1400 x 850), against build/cli/formica studio
// on a copy of diagrams/:
//   node dev/docs-shots.mjs [OUT_DIR]        (default docs/img)
// studio-live.png: the paper run, paused at t 20 s, the leader's diagram with its wire
// values (zoomed in 6 steps from the fit) and its forward plotted; studio-replay.png: the replay of that run at t 40 s.
import path from "node:path";
import fs from "node:fs";
import { openBrowser, projectCopy, repo, runScenario, startStudio, waitFor } from "../tests/lib.mjs";

const out = path.resolve(process.argv[2] ?? path.join(repo, "docs", "img"));
const dir = projectCopy();
const studio = await startStudio(dir);
const browser = await openBrowser();
try {
  const page = await browser.newPage({ viewport: { width: 1400, height: 850 } });
  await page.goto(studio.url);
  await page.locator(".file.scenario").first().waitFor();
  await runScenario(page, "paper");
  await page.locator("[data-robot=leader]").click();
  await page.locator(".react-flow__node").nth(10).waitFor();
  await page.locator(".port.out", { hasText: "forward" }).first().dispatchEvent("click");
  await page.getByRole("button", { name: "×10" }).click();
  await page.getByRole("button", { name: "▶ Play" }).click();
  await waitFor(page, () => window.__formica.t > 20, undefined, 60000);
  await page.getByRole("button", { name: "‖ Pause" }).click();
  await waitFor(page, () => window.__formica.state === "paused");
  // The whole diagram fits its panel; closer, so that the wire values read.
  for (let i = 0; i < 6; i++) await page.locator(".react-flow__controls-zoomin").click();
  await page.waitForTimeout(600);
  await page.screenshot({ path: path.join(out, "studio-live.png") });
  await page.getByRole("button", { name: "max" }).click();
  await page.getByRole("button", { name: "▶ Play" }).click();
  await waitFor(page, () => window.__formica.state === "finished", undefined, 120000);
  await page.locator("[data-run]", { hasText: "paper" }).first().click();
  await waitFor(page, () => window.__formica.mode === "replay" && window.__formica.robots.length === 4);
  await page.locator("[data-testid=timeline]").evaluate((el) => {
    Object.getOwnPropertyDescriptor(HTMLInputElement.prototype, "value").set.call(el, "40");
    el.dispatchEvent(new Event("input", { bubbles: true }));
  });
  await page.waitForTimeout(600);
  await page.screenshot({ path: path.join(out, "studio-replay.png") });
  for (const f of ["studio-live.png", "studio-replay.png"]) console.log(f, fs.statSync(path.join(out, f)).size, "bytes");
} finally {
  await browser.close();
  await studio.stop();
  fs.rmSync(dir, { recursive: true, force: true });
}
