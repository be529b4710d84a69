// The viewer in a real headless Chromium (Debian's), served by the project's own server:
// no console errors, the character walks, a drag-push makes it step, a click makes it walk
// there, keys steer it, every built-in scenario loads, and the screenshot is not blank.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { mkdirSync, readFileSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";
import { serve, launch } from "./helpers.mjs";

const here = dirname(fileURLToPath(import.meta.url));
const results = join(here, "..", "test-results");
mkdirSync(results, { recursive: true });

let srv;
let chrome;

before(async () => {
  srv = await serve();
  chrome = await launch();
});

after(async () => {
  await chrome?.close();
  srv?.server.close();
});

/** Opens the viewer on a scenario; collects console errors and uncaught exceptions. */
async function open(scenario) {
  const page = await chrome.context.newPage();
  const errors = [];
  page.on("console", (m) => {
    if (m.type() === "error") errors.push(`console: ${m.text()}`);
  });
  page.on("pageerror", (e) => errors.push(`pageerror: ${e.message}`));
  page.on("requestfailed", (r) => errors.push(`request failed: ${r.url()}`));
  await page.goto(`${srv.url}?scenario=${scenario}`);
  await page.waitForFunction(() => window.footfall?.ready === true, null, { timeout: 30000 });
  const state = () => page.evaluate(() => window.footfall.state());
  /** Waits until simulated time passes t (the page runs in real time, slower if rendering is). */
  const until = (t) =>
    page.waitForFunction((t) => window.footfall.state().time >= t, t, { timeout: 120000, polling: 100 });
  return { page, errors, state, until };
}

const horizontal = (a, b) => Math.hypot(a[0] - b[0], a[2] - b[2]);

test("walk_path: no console errors, the CoM moves along the path, steps are taken", async () => {
  const { page, errors, state, until } = await open("walk_path");
  const s0 = await state();
  assert.equal(s0.scenario, "walk_path");
  assert.equal(s0.characters.length, 1);
  await until(3.0);
  const s1 = await state();
  const c0 = s0.characters[0];
  const c1 = s1.characters[0];
  // The first waypoint is (0, 4): the walk heads along +Z.
  assert.ok(c1.com[2] - c0.com[2] > 1.2, `CoM z ${c0.com[2]} -> ${c1.com[2]}`);
  assert.ok(Math.abs(c1.com[0] - c0.com[0]) < 0.5, `stays on the path (x ${c1.com[0]})`);
  assert.ok(c1.steps >= 3, `${c1.steps} steps`);
  assert.ok(s1.touchdowns >= 3, `${s1.touchdowns} touchdown events`);
  assert.equal(s1.error, null);
  assert.equal(s1.skinned, 1, "drawn with footfall-anim's skinned body");
  await page.screenshot({ path: join(results, "viewer.png") });
  assert.deepEqual(errors, []);
  await page.close();
});

test("the screenshot is not blank", async () => {
  const png = readFileSync(join(results, "viewer.png"));
  const page = await chrome.context.newPage();
  await page.goto(`${srv.url}index.html`);
  // Decode the saved PNG with the browser's decoder and measure its pixel variance.
  const stats = await page.evaluate(async (b64) => {
    const img = new Image();
    img.src = `data:image/png;base64,${b64}`;
    await img.decode();
    const c = document.createElement("canvas");
    c.width = img.width;
    c.height = img.height;
    const ctx = c.getContext("2d");
    ctx.drawImage(img, 0, 0);
    // The 3D view only (left of the panel).
    const w = Math.floor(img.width * 0.7);
    const d = ctx.getImageData(0, 0, w, img.height).data;
    let n = 0, sum = 0, sq = 0;
    const colors = new Set();
    for (let i = 0; i < d.length; i += 4) {
      const y = 0.299 * d[i] + 0.587 * d[i + 1] + 0.114 * d[i + 2];
      sum += y;
      sq += y * y;
      n++;
      if (i % 64 === 0) colors.add((d[i] >> 3) * 1024 + (d[i + 1] >> 3) * 32 + (d[i + 2] >> 3));
    }
    const mean = sum / n;
    return { width: img.width, height: img.height, variance: sq / n - mean * mean, colors: colors.size };
  }, png.toString("base64"));
  await page.close();
  assert.equal(stats.width, 1280);
  assert.ok(stats.variance > 100, `luminance variance ${stats.variance}`);
  assert.ok(stats.colors > 50, `${stats.colors} distinct colours`);
});

test("stand: a drag on the character pushes it and it steps to recover", async () => {
  const { page, errors, state, until } = await open("stand");
  await until(1.0);
  const before = await state();
  assert.equal(before.characters[0].steps, 0, "standing still takes no step");
  const p = await page.evaluate(() => window.footfall.screenPos(0));
  await page.mouse.move(p.x, p.y);
  await page.mouse.down();
  await page.mouse.move(p.x + 40, p.y, { steps: 4 });
  await page.mouse.move(p.x + 70, p.y, { steps: 4 });
  await page.mouse.up();
  const pushed = await state();
  assert.equal(pushed.pushes, 1, "the drag became a push");
  await until(pushed.time + 2.0);
  const after = await state();
  assert.ok(after.characters[0].steps > 0, `a corrective step: ${after.characters[0].steps} steps`);
  assert.ok(after.touchdowns > 0, "a touchdown event");
  assert.ok(horizontal(after.characters[0].com, before.characters[0].com) > 0.05, "the push moved it");
  assert.deepEqual(errors, []);
  await page.close();
});

test("stand: a click on the ground walks there, keys steer", async () => {
  const { page, errors, state, until } = await open("stand");
  await until(0.5);
  const s0 = await state();
  const c = s0.characters[0].com;
  const goal = [c[0] + 0.5, 0, c[2] + 2.5];
  const q = await page.evaluate((g) => window.footfall.project(g), goal);
  await page.mouse.click(q.x, q.y);
  await until(s0.time + 6.0);
  const s1 = await state();
  const d0 = horizontal(s0.characters[0].com, goal);
  const d1 = horizontal(s1.characters[0].com, goal);
  // Walks to the clicked ground point and stops there (goal radius 0.3 m).
  assert.ok(d1 < 0.5, `reached the clicked point: ${d0.toFixed(2)} -> ${d1.toFixed(2)} m`);

  // Hold W: walk along the camera's horizontal view direction. The key goes down while the
  // simulation is paused, so a slow (loaded) browser cannot let simulated time run before
  // the key is seen.
  await page.click("#pause");
  await page.keyboard.down("w");
  const t0 = (await state()).time;
  const before = (await state()).characters[0].com;
  await page.click("#pause");
  await until(t0 + 3.5);
  await page.keyboard.up("w");
  const afterW = (await state()).characters[0].com;
  // From standing at 1.2 m/s: the first step starts it, then it cruises.
  assert.ok(horizontal(afterW, before) > 1.5, `W walked ${horizontal(afterW, before).toFixed(2)} m`);
  assert.deepEqual(errors, []);
  await page.close();
});

test("every built-in scenario loads and runs from the picker", async () => {
  const { page, errors, state } = await open("stand");
  const names = await page.evaluate(() => window.footfall.scenarios);
  assert.ok(names.length >= 5, names.join(","));
  for (const name of names) {
    await page.selectOption("#scenario", name);
    await page.waitForFunction((n) => window.footfall.state().scenario === n && window.footfall.state().time > 0.3, name, {
      timeout: 60000,
    });
    const s = await state();
    assert.equal(s.error, null, `${name}: ${s.error}`);
    if (name === "stairs" || name === "bridge") await page.screenshot({ path: join(results, `viewer-${name}.png`) });
  }
  assert.deepEqual(errors, []);
  await page.close();
});

test("pause, single step, slow motion, reset, and the model controls", async () => {
  const { page, errors, state, until } = await open("walk_path");
  await until(0.5);
  await page.click("#pause");
  const p0 = await state();
  assert.equal(p0.paused, true);
  await page.waitForTimeout(400);
  const p1 = await state();
  assert.equal(p1.stepIndex, p0.stepIndex, "paused: no step");
  await page.click("#step");
  await page.click("#step");
  assert.equal((await state()).stepIndex, p0.stepIndex + 2, "two single steps");
  await page.click("#pause");
  await page.selectOption("#timescale", "0.25");
  assert.equal((await state()).timeScale, 0.25);
  // Spring-damper leg, friction, restitution, knee bias, Eq 8 bias and pull reach the core.
  await page.check("input[name=leg][value=spring]");
  let s = await state();
  assert.equal(s.params.spring, true);
  await page.check("input[name=leg][value=impulse]");
  await page.locator("#friction").fill("1.2");
  await page.locator("#restitution").fill("0.2");
  await page.locator("#kneebias").fill("8");
  await page.uncheck("#bias");
  await page.locator("#pullx").fill("60");
  s = await state();
  assert.deepEqual(
    { spring: s.params.spring, friction: s.params.friction, e: s.params.restitution, kb: s.params.kneeBiasRate, bias: s.params.pullBias },
    { spring: false, friction: 1.2, e: 0.2, kb: 8, bias: false },
  );
  const t = s.time;
  await until(t + 0.3);
  assert.equal((await state()).error, null);
  await page.click("#reset");
  s = await state();
  assert.ok(s.time < t, `reset to the start: ${s.time}`);
  assert.equal(s.params.friction, 0.8, "reset restores the scenario's parameters");
  assert.deepEqual(errors, []);
  await page.close();
});

test("the random push button pushes", async () => {
  const { page, errors, state, until } = await open("stand");
  await until(0.5);
  await page.click("#randompush");
  const s = await state();
  assert.equal(s.pushes, 1);
  await until(s.time + 0.5);
  const c = (await state()).characters[0];
  assert.ok(Math.hypot(c.vel[0], c.vel[2]) > 0.05 || c.steps > 0, "it moved");
  assert.deepEqual(errors, []);
  await page.close();
});
