// The report player bundle, as a report.html opened from disk uses it: a classic <script>
// from file:// (no ES modules, no fetch), FootworkPlayer.play(container, glbBase64).
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { mkdirSync, mkdtempSync, readFileSync, rmSync, statSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath, pathToFileURL } from "node:url";
import { launch } from "./helpers.mjs";
import { makeTestGlb } from "./make-glb.mjs";

const here = dirname(fileURLToPath(import.meta.url));
const player = resolve(here, "../../crates/footwork-output/generated/report-player.js");
const results = join(here, "..", "test-results");
mkdirSync(results, { recursive: true });
let chrome;
let dir;

before(async () => {
  chrome = await launch();
  dir = mkdtempSync(join(tmpdir(), "footwork-report-"));
});
after(async () => {
  await chrome?.close();
  rmSync(dir, { recursive: true, force: true });
});

function page(b64) {
  const html = `<!doctype html><html><head><meta charset="utf-8"><link rel="icon" href="data:,"></head>
<body style="margin:0"><div id="player" style="width:640px;height:400px"></div>
<script src="${pathToFileURL(player)}"></script>
<script>
  window.handle = FootworkPlayer.play(document.getElementById("player"), "${b64}");
  window.handle.ready.then(() => { window.loaded = true; }, (e) => { window.loadError = String(e); });
</script></body></html>`;
  const file = join(dir, `report-${Math.random().toString(36).slice(2)}.html`);
  writeFileSync(file, html);
  return pathToFileURL(file).href;
}

test("the bundle is an IIFE under 1.5 MB", () => {
  assert.ok(statSync(player).size < 1.5 * 1024 * 1024);
});

test("plays a skinned GLB from file:// in a loop with no console errors", async () => {
  const p = await chrome.context.newPage({ viewport: { width: 640, height: 400 } });
  const errors = [];
  p.on("console", (m) => m.type() === "error" && errors.push(m.text()));
  p.on("pageerror", (e) => errors.push(e.message));
  await p.goto(page(makeTestGlb().toString("base64")));
  await p.waitForFunction(() => window.loaded || window.loadError, null, { timeout: 30000 });
  assert.equal(await p.evaluate(() => window.loadError ?? null), null);
  assert.deepEqual(await p.evaluate(() => window.handle.clipNames()), ["walk"]);
  assert.equal(await p.evaluate(() => window.handle.duration()), 1);
  // The clip loops: its time wraps and keeps going past the clip length.
  await p.waitForFunction(() => window.handle.time() > 1.2, null, { timeout: 30000 });
  const shot1 = await p.screenshot({ path: join(results, "report-player.png") });
  await p.waitForTimeout(250);
  const shot2 = await p.screenshot();
  assert.notDeepEqual(shot1, shot2, "the animation moves the body");
  const stats = await p.evaluate(() => {
    const c = document.querySelector("#player canvas");
    const t = document.createElement("canvas");
    t.width = c.width;
    t.height = c.height;
    const ctx = t.getContext("2d");
    ctx.drawImage(c, 0, 0);
    const d = ctx.getImageData(0, 0, t.width, t.height).data;
    let sum = 0, sq = 0, n = 0;
    for (let i = 0; i < d.length; i += 4) {
      const y = 0.299 * d[i] + 0.587 * d[i + 1] + 0.114 * d[i + 2];
      sum += y; sq += y * y; n++;
    }
    return sq / n - (sum / n) ** 2;
  });
  assert.ok(stats > 50, `canvas luminance variance ${stats}`);
  assert.deepEqual(errors, []);
  await p.close();
});

test("plays the GLB footwork-anim exports for a report (skinned body, bridge, clip)", async () => {
  // scripts/test-viewer.sh writes it with the report_glb example of crates/footwork-wasm.
  const path = process.env.FOOTWORK_REPORT_GLB;
  assert.ok(path, "FOOTWORK_REPORT_GLB is not set: run scripts/test-viewer.sh");
  const p = await chrome.context.newPage();
  const errors = [];
  p.on("console", (m) => m.type() === "error" && errors.push(m.text()));
  p.on("pageerror", (e) => errors.push(e.message));
  await p.goto(page(readFileSync(path).toString("base64")));
  await p.waitForFunction(() => window.loaded || window.loadError, null, { timeout: 60000 });
  assert.equal(await p.evaluate(() => window.loadError ?? null), null);
  assert.ok((await p.evaluate(() => window.handle.clipNames())).length >= 1, "an animation clip");
  const duration = await p.evaluate(() => window.handle.duration());
  assert.ok(duration > 1, `clip of ${duration} s`);
  const t0 = await p.evaluate(() => window.handle.time());
  await p.waitForFunction((t0) => window.handle.time() > t0 + 0.3, t0, { timeout: 30000 });
  const a = await p.screenshot({ path: join(results, "report-player-bridge.png") });
  await p.waitForTimeout(300);
  assert.notDeepEqual(a, await p.screenshot(), "the body moves");
  assert.deepEqual(errors, []);
  await p.close();
});

test("a broken GLB is reported, not thrown", async () => {
  const p = await chrome.context.newPage();
  await p.goto(page(Buffer.from("not a glb at all").toString("base64")));
  await p.waitForFunction(() => window.loaded || window.loadError, null, { timeout: 30000 });
  assert.match(await p.evaluate(() => window.loadError), /cannot load the GLB/);
  await p.close();
});
