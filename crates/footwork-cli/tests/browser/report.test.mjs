// A report.html written by `footwork run`, opened from disk (file://) in Debian's headless
// Chromium as a person would: no console error, one 3D player (its GLB animates every character
// of summary.json's animation.animated_characters) whose canvas is not blank and moves (the
// animation plays), and every plot image loaded.
//
//   FOOTWORK_REPORTS=/tmp/r1/report.html:/tmp/r2/report.html node --test report.test.mjs
//
// Screenshots go to $FOOTWORK_SHOTS (default: a temporary folder), named after the report's
// folder.
import { test, after } from "node:test";
import assert from "node:assert/strict";
import { existsSync, mkdirSync, mkdtempSync, readFileSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { basename, dirname, join, resolve } from "node:path";
import { pathToFileURL } from "node:url";
import { chromium } from "playwright-core";

const CHROMIUM = process.env.CHROMIUM ?? "/usr/bin/chromium";
const reports = (process.env.FOOTWORK_REPORTS ?? "").split(":").filter((p) => p !== "");
const shots = process.env.FOOTWORK_SHOTS ?? mkdtempSync(join(tmpdir(), "footwork-report-shots-"));
mkdirSync(shots, { recursive: true });

let browser;
let profile;

async function context() {
  if (!browser) {
    profile = mkdtempSync(join(tmpdir(), "footwork-cli-chromium-"));
    browser = await chromium.launchPersistentContext(profile, {
      executablePath: CHROMIUM,
      headless: true,
      viewport: { width: 1200, height: 900 },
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
        // file:// pages may read the plots beside them (images load anyway; this is for the
        // canvas read-back of the player).
        "--allow-file-access-from-files",
      ],
    });
  }
  return browser;
}

after(async () => {
  await browser?.close();
  if (profile) rmSync(profile, { recursive: true, force: true });
});

test("FOOTWORK_REPORTS names at least one existing report.html", () => {
  assert.ok(reports.length > 0, "set FOOTWORK_REPORTS to report.html paths separated by ':'");
  for (const r of reports) assert.ok(existsSync(r), `${r} does not exist`);
});

// Luminance variance of a canvas (0 for a blank one), read in the page.
function canvasVariance(page, index) {
  return page.evaluate((i) => {
    const c = document.querySelectorAll(".player canvas")[i];
    const t = document.createElement("canvas");
    t.width = c.width;
    t.height = c.height;
    const g = t.getContext("2d");
    g.drawImage(c, 0, 0);
    const d = g.getImageData(0, 0, t.width, t.height).data;
    let sum = 0;
    let sq = 0;
    let n = 0;
    for (let k = 0; k < d.length; k += 4) {
      const y = 0.299 * d[k] + 0.587 * d[k + 1] + 0.114 * d[k + 2];
      sum += y;
      sq += y * y;
      n++;
    }
    return sq / n - (sum / n) ** 2;
  }, index);
}

for (const report of reports) {
  const name = basename(dirname(resolve(report)));
  test(`${name}: report.html from file:// plays its 3D animation and shows its plots`, async () => {
    const summary = JSON.parse(readFileSync(join(dirname(report), "summary.json"), "utf8"));
    const ctx = await context();
    const page = await ctx.newPage();
    const errors = [];
    page.on("console", (m) => m.type() === "error" && errors.push(`console: ${m.text()}`));
    page.on("pageerror", (e) => errors.push(`page error: ${e.message}`));
    page.on("requestfailed", (r) => errors.push(`request failed: ${r.url()}`));
    await page.goto(pathToFileURL(resolve(report)).href, { waitUntil: "load" });

    // One player, with a canvas, for the one animation.glb of every animated character.
    assert.ok(summary.animation.animated_characters.length > 0, "no character animated");
    assert.ok(summary.files.includes("animation.glb"), "no animation.glb listed");
    const players = page.locator(".player");
    assert.equal(await players.count(), 1, "one player");
    await page.waitForFunction(() => document.querySelectorAll(".player canvas").length === 1, null, {
      timeout: 30000,
    });
    const failedText = await page.evaluate(() =>
      [...document.querySelectorAll(".player")].map((p) => p.textContent).filter((t) => t.includes("failed")),
    );
    assert.deepEqual(failedText, [], "the player reported a failure");

    // Not blank, and moving: the canvas changes between two screenshots.
    await page.waitForTimeout(1500);
    const v = await canvasVariance(page, 0);
    assert.ok(v > 50, `canvas luminance variance ${v.toFixed(1)} (blank?)`);
    const first = players.first();
    await first.scrollIntoViewIfNeeded();
    const shot1 = await first.screenshot({ path: join(shots, `${name}-player.png`) });
    await page.waitForTimeout(700);
    const shot2 = await first.screenshot();
    assert.notDeepEqual(shot1, shot2, "the animation does not move");

    // Every plot image loaded (decoded with a size), and there is at least the speed plot.
    const images = await page.evaluate(() =>
      [...document.querySelectorAll("img")].map((img) => ({
        src: img.getAttribute("src"),
        ok: img.complete && img.naturalWidth > 0 && img.naturalHeight > 0,
      })),
    );
    assert.ok(images.some((i) => i.src === "plots/speed.svg"), "no speed plot");
    assert.deepEqual(images.filter((i) => !i.ok).map((i) => i.src), [], "plots that did not load");

    await page.screenshot({ path: join(shots, `${name}-page.png`), fullPage: true });
    assert.deepEqual(errors, []);
    await page.close();
  });
}
