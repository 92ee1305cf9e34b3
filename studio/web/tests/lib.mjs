// Helpers of the browser tests: start `formica studio DIR --port 0 --no-open` on a copy
// of the shipped diagrams, read the URL it prints, and drive Debian's Chromium headless
// through playwright-core (no browser is downloaded).
import { spawn } from "node:child_process";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { fileURLToPath } from "node:url";
import { chromium } from "playwright-core";

const here = path.dirname(fileURLToPath(import.meta.url));
export const repo = path.resolve(here, "..", "..", "..");
export const buildDir = process.env.FORMICA_BUILD_DIR ?? path.join(repo, "build");
export const formica = process.env.FORMICA_BIN ?? path.join(buildDir, "cli", "formica");
/** The built bundle: where the build puts it for `formica studio`, else studio/web/dist. */
export const dist =
  process.env.FORMICA_STUDIO_DIST ??
  [path.join(buildDir, "studio", "web-dist"), path.join(repo, "studio", "web", "dist")].find((d) => fs.existsSync(path.join(d, "assets", "studio.js"))) ??
  path.join(repo, "studio", "web", "dist");
export const screens = process.env.FORMICA_SCREENS ?? path.join(buildDir, "studio-screens");
const chromiumPath = process.env.CHROMIUM ?? "/usr/bin/chromium";

/** A fresh project folder: a copy of diagrams/, so runs write their out/ there. */
export function projectCopy() {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), "formica-studio-test-"));
  fs.cpSync(path.join(repo, "diagrams"), path.join(dir, "diagrams"), { recursive: true });
  return dir;
}

/** Starts the studio on the bundle `dist` (FORMICA_STUDIO_WEB: a binary built elsewhere would
 *  serve its own build's bundle); resolves with {url, stop} once it printed its URL. */
export function startStudio(dir, extra = []) {
  const env = { ...process.env, FORMICA_STUDIO_WEB: dist };
  const child = spawn(formica, ["studio", dir, "--port", "0", "--no-open", ...extra], { stdio: ["ignore", "pipe", "pipe"], env });
  let out = "";
  return new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error(`formica studio printed no URL in 20 s:\n${out}`)), 20000);
    const look = (chunk) => {
      out += chunk;
      const m = out.match(/http:\/\/127\.0\.0\.1:\d+\/\?token=[A-Za-z0-9_-]+/);
      if (m) {
        clearTimeout(timer);
        resolve({
          url: m[0],
          output: () => out,
          stop: () =>
            new Promise((done) => {
              if (child.exitCode !== null) return done(child.exitCode);
              child.once("exit", (code) => done(code));
              child.kill("SIGINT");
            }),
        });
      }
    };
    child.stdout.on("data", look);
    child.stderr.on("data", look);
    child.once("exit", (code) => {
      clearTimeout(timer);
      reject(new Error(`formica studio exited (${code}) before printing its URL:\n${out}`));
    });
  });
}

export async function openBrowser() {
  return chromium.launch({ executablePath: chromiumPath, headless: true, args: ["--no-sandbox", "--disable-gpu"] });
}

/** A page of the studio at `url`, 1600 x 950, with console errors collected. */
export async function openStudioPage(browser, url, { initScript } = {}) {
  const page = await browser.newPage({ viewport: { width: 1600, height: 950 } });
  if (initScript) await page.addInitScript(initScript);
  const errors = [];
  page.on("pageerror", (e) => errors.push(String(e)));
  // A 404 is an answer the page handles (a file that is not there), not an error.
  page.on("console", (m) => m.type() === "error" && !/status of 404/.test(m.text()) && errors.push(m.text()));
  const requests = [];
  page.on("request", (r) => requests.push(r.url()));
  await page.goto(url);
  return { page, errors, requests };
}

export async function screenshot(page, name) {
  fs.mkdirSync(screens, { recursive: true });
  const file = path.join(screens, `${name}.png`);
  await page.screenshot({ path: file });
  return file;
}

/** window.__formica, the page's state for tests. */
export const state = (page) => page.evaluate(() => JSON.parse(JSON.stringify(window.__formica)));

export async function waitFor(page, fn, arg, timeout = 30000) {
  await page.waitForFunction(fn, arg, { timeout, polling: 100 });
}

/** Clicks a scenario in the project panel by its name; waits for the run's header. */
export async function runScenario(page, name) {
  await page.locator(`.file.scenario .file-name`, { hasText: new RegExp(`^▶ ${name}$`) }).click();
  await waitFor(page, () => window.__formica.mode === "live" && window.__formica.robots.length > 0);
}

export async function speedMaxAndPlay(page) {
  await page.getByRole("button", { name: "max" }).click();
  await page.getByRole("button", { name: "▶ Play" }).click();
}
