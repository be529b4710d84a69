// Shared test helpers: the project's own server on a free loopback port, and Debian's
// Chromium driven by playwright-core with the flags this machine's closed network needs.
import { mkdtempSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { chromium } from "playwright-core";
import { startServer } from "../server.mjs";

export const CHROMIUM = process.env.CHROMIUM ?? "/usr/bin/chromium";

export async function serve() {
  const server = await startServer(0);
  const { address, port } = server.address();
  return { server, url: `http://${address}:${port}/`, port };
}

export async function launch() {
  const profile = mkdtempSync(join(tmpdir(), "footwork-chromium-"));
  // A fresh, empty profile per launch (playwright passes it as --user-data-dir).
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM,
    headless: true,
    viewport: { width: 1280, height: 720 },
    args: [
      "--headless",
      "--no-sandbox",
      "--disable-gpu",
      "--disable-quic",
      "--no-first-run",
      "--disable-background-networking",
      "--disable-component-update",
      "--disable-sync",
      "--use-angle=swiftshader",
      "--enable-unsafe-swiftshader",
    ],
  });
  return {
    context,
    async close() {
      await context.close();
      rmSync(profile, { recursive: true, force: true });
    },
  };
}

/** Opens the viewer served at `url` on `scenario` in a new page of `chrome` (from `launch`)
 * and waits until it is ready. Collects console errors and uncaught exceptions in `errors`
 * (and failed requests when `requestFailures`). Returns the page, the errors, and `state()`
 * (the page's `window.footwork.state()`), `until(t)` (waits until simulated time passes t: the
 * page runs in real time, slower if rendering is) and `drawn()` (waits until the page has
 * drawn at least one frame since now: the app draws first in a frame, its callback queued by
 * the previous one). */
export async function openViewer(chrome, url, scenario, { requestFailures = false } = {}) {
  const page = await chrome.context.newPage();
  const errors = [];
  page.on("console", (m) => {
    if (m.type() === "error") errors.push(`console: ${m.text()}`);
  });
  page.on("pageerror", (e) => errors.push(`pageerror: ${e.message}`));
  if (requestFailures) page.on("requestfailed", (r) => errors.push(`request failed: ${r.url()}`));
  await page.goto(`${url}?scenario=${scenario}`);
  await page.waitForFunction(() => window.footwork?.ready === true, null, { timeout: 30000 });
  const state = () => page.evaluate(() => window.footwork.state());
  const until = (t) =>
    page.waitForFunction((t) => window.footwork.state().time >= t, t, { timeout: 120000, polling: 100 });
  const drawn = () => page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  return { page, errors, state, until, drawn };
}
