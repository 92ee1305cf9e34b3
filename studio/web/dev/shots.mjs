// DEV ONLY: screenshots of the app against a running server URL (the mock or the real one).
//   node dev/shots.mjs URL
import { openBrowser, openStudioPage, screenshot, waitFor, state } from "../tests/lib.mjs";
const url = process.argv[2];
const browser = await openBrowser();
const { page, errors } = await openStudioPage(browser, url);
await page.locator(".file.scenario").first().waitFor();
await screenshot(page, "dev-1-project");
await page.locator(".file.scenario .file-name", { hasText: /^▶ paper$/ }).click();
await waitFor(page, () => window.__formica.robots.length > 0);
await page.getByRole("button", { name: "×10" }).click();
await page.getByRole("button", { name: "▶ Play" }).click();
await page.waitForTimeout(2500);
await page.locator("[data-robot=leader]").click();
await page.waitForTimeout(1500);
await screenshot(page, "dev-2-live");
console.log(JSON.stringify((await state(page)).robots), errors);
await browser.close();
{
  const b2 = await openBrowser();
  const { page: p2, errors: e2 } = await openStudioPage(b2, url);
  await p2.locator(".file.scenario").first().waitFor();
  await p2.locator(".file.scenario .file-name", { hasText: /^▶ paper$/ }).click();
  await waitFor(p2, () => window.__formica.robots.length > 0);
  await p2.locator("[data-robot=leader]").click();
  await p2.getByRole("button", { name: "▶ Play" }).click();
  await p2.locator(".port.out", { hasText: "forward" }).first().dispatchEvent("click");
  await p2.locator(".react-flow__node", { hasText: "own_pose" }).first().dispatchEvent("click");
  await p2.waitForTimeout(3000);
  await screenshot(p2, "dev-3-sub");
  const folder = p2.locator("[data-run]", { hasText: "paper" });
  await folder.waitFor();
  await folder.click();
  await waitFor(p2, () => window.__formica.mode === "replay");
  await p2.waitForTimeout(500);
  await screenshot(p2, "dev-4-replay");
  console.log(e2.filter((e) => !e.includes("404")));
  await b2.close();
}
