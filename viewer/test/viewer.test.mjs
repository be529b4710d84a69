// The viewer in a real headless Chromium (Debian's), served by the project's own server:
// no console errors, the character walks, a drag-push makes it step, a long one knocks it
// down and the readout's state follows it getting up, a click makes it walk
// there, keys steer it, the readout names the gait and the speed control commands a run,
// every built-in scenario loads, the screenshot is not blank, the rope
// of drag_box is drawn between the character and the box, and footprints ride on the planks.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { mkdirSync, readFileSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";
import { serve, launch, openViewer } from "./helpers.mjs";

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

/** Opens the viewer on a scenario (`openViewer`, failed requests counted as errors), with
 * `scene()` too. */
async function open(scenario) {
  const o = await openViewer(chrome, srv.url, scenario, { requestFailures: true });
  const scene = () => o.page.evaluate(() => window.footwork.scene());
  return { ...o, scene };
}

/** Asserts |a - b| <= tol componentwise. */
function near(a, b, tol, what) {
  assert.equal(a.length, b.length, what);
  for (let i = 0; i < a.length; i++) {
    assert.ok(Math.abs(a[i] - b[i]) <= tol, `${what}: [${a.join(", ")}] vs [${b.join(", ")}] (tolerance ${tol})`);
  }
}

/** q v q^-1 for a unit quaternion q = [x, y, z, w]. */
function rotate(q, v) {
  const [x, y, z, w] = q;
  // t = 2 (q.xyz x v); v' = v + w t + q.xyz x t
  const t = [2 * (y * v[2] - z * v[1]), 2 * (z * v[0] - x * v[2]), 2 * (x * v[1] - y * v[0])];
  return [
    v[0] + w * t[0] + (y * t[2] - z * t[1]),
    v[1] + w * t[1] + (z * t[0] - x * t[2]),
    v[2] + w * t[2] + (x * t[1] - y * t[0]),
  ];
}

/** A plank pose applied to a point of its frame. */
const onPlank = (plank, local) => rotate(plank.quaternion, local).map((v, i) => v + plank.pos[i]);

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
  assert.equal(s1.skinned, 1, "drawn with footwork-anim's skinned body");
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
  const p = await page.evaluate(() => window.footwork.screenPos(0));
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

test("stand: a long drag knocks the character down, the readout follows it falling, lying, getting up and standing", async () => {
  const { page, errors, state, until, drawn } = await open("stand");
  await until(1.0);
  await drawn();
  assert.equal(await page.textContent("#r-state"), "walking", "standing is the walking state");
  assert.equal((await state()).characters[0].controller.state, "walking");
  // Every text the readout's state row shows from now on, in order (the row is rewritten each
  // drawn frame; a change is kept), so that no state is missed between two polls of a slow page.
  await page.evaluate(() => {
    const row = document.getElementById("r-state");
    window.stateTexts = [row.textContent];
    new MutationObserver(() => {
      if (window.stateTexts.at(-1) !== row.textContent) window.stateTexts.push(row.textContent);
    }).observe(row, { childList: true, characterData: true, subtree: true });
  });
  // Slow motion through the fall (a frame of a loaded page may step up to 25 steps).
  await page.selectOption("#timescale", "0.25");
  // A drag across the screen: its impulse past 300 N s (issue 22's 300 N s push while standing
  // ends in a fall; 250 N s is caught by recovery steps), the viewer's cap 400 N s.
  const p = await page.evaluate(() => window.footwork.screenPos(0));
  await page.mouse.move(p.x, p.y);
  await page.mouse.down();
  for (let dx = 60; dx <= 600; dx += 60) await page.mouse.move(p.x + dx, p.y, { steps: 2 });
  await page.mouse.up();
  const pushed = await state();
  assert.equal(pushed.pushes, 1, "the drag became a push");
  assert.ok(pushed.lastPushImpulse > 300, `a strong push: ${pushed.lastPushImpulse.toFixed(0)} N s`);
  const downState = async () => (await state()).characters[0].controller;
  await page.waitForFunction(() => window.footwork.state().characters[0].controller.state === "lying", null, {
    timeout: 120000,
    polling: 50,
  });
  const lying = await downState();
  assert.ok(lying.detail !== null && lying.phase >= 0 && lying.phase <= 1, JSON.stringify(lying));
  await page.selectOption("#timescale", "1");
  // Getting up, the hands, knees and feet that bear weight are drawn on the ground where the
  // core has them, and stay there while they bear weight.
  await page.waitForFunction(
    () => window.footwork.state().characters[0].controller.state === "getting_up" && window.footwork.scene().bearing.length > 0,
    null,
    { timeout: 60000, polling: 20 },
  );
  const bearingState = await state();
  const bearing = await page.evaluate(() => window.footwork.scene().bearing);
  const parts = bearing.map((b) => b.part);
  assert.ok(parts.every((p) => ["hand", "knee", "foot"].includes(p)), JSON.stringify(bearing));
  for (const b of bearing) {
    assert.equal(b.character, 0);
    // On the stand scenario's flat ground (y = 0), a few millimetres over it.
    assert.ok(b.world[1] >= 0 && b.world[1] < 0.02, `a ${b.part} marker at ${b.world[1].toFixed(3)} m`);
  }
  console.log(`bearing weight while getting up (${bearingState.characters[0].controller.detail}): ${parts.join(", ")}`);
  // Lying 0.8 s, getting up 2-5 s (issue 22): standing again well within 10 s.
  await page.waitForFunction(
    (t) => {
      const s = window.footwork.state();
      return s.characters[0].controller.state === "walking" || s.time > t + 10;
    },
    pushed.time,
    { timeout: 180000, polling: 100 },
  );
  await drawn();
  const texts = await page.evaluate(() => window.stateTexts);
  for (const text of texts) {
    if (text === "walking" || text === "running") continue;
    assert.match(text, /^(falling|lying|getting up:) .+ \(phase [01]\.\d\d\)$/, `the readout shows the detail and phase: ${text}`);
  }
  const seen = [];
  for (const text of texts) {
    const name = text.replace(/ \(phase.*$/, "").replace(/:.*$/, "").replace(/^(falling|lying) .*/, "$1");
    if (seen.at(-1) !== name) seen.push(name);
  }
  console.log(`readout after a ${pushed.lastPushImpulse.toFixed(0)} N s drag: ${texts.filter((t, i) => i === 0 || t.replace(/ \(phase.*$/, "") !== texts[i - 1].replace(/ \(phase.*$/, "")).join(" -> ")}`);
  assert.deepEqual(seen, ["walking", "falling", "lying", "getting up", "walking"], `readout sequence: ${seen.join(" -> ")}`);
  const after = (await state()).characters[0];
  assert.ok(after.fallen, "the fall is still counted");
  assert.equal(after.gait, "standing", "back on its feet, standing as commanded");
  assert.deepEqual(await page.evaluate(() => window.footwork.scene().bearing), [], "no contact marker once it stands");
  assert.deepEqual(errors, []);
  await page.close();
});

test("stand: a click on the ground walks there, keys steer", async () => {
  const { page, errors, state, until } = await open("stand");
  await until(0.5);
  const s0 = await state();
  const c = s0.characters[0].com;
  const goal = [c[0] + 0.5, 0, c[2] + 2.5];
  const q = await page.evaluate((g) => window.footwork.project(g), goal);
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

test("stand: the readout names the gait, and the speed control commands a run up to max_speed_mps", async () => {
  const { page, errors, state, until, drawn } = await open("stand");
  await until(0.3);
  await drawn();
  assert.equal(await page.textContent("#r-gait"), "standing");
  assert.equal((await state()).characters[0].gait, "standing");
  // The control reaches the character's max_speed_mps (3 m/s by default) and starts at a walk.
  const s0 = await state();
  assert.equal(s0.maxCommandSpeed, 3);
  assert.equal(s0.commandSpeed, 1.2);
  assert.equal(s0.lastCommandSpeed, null);
  assert.equal(await page.getAttribute("#cmdspeed", "max"), "3");
  /** The selected character after `n` single steps: its gait, its desired speed, the
   * viewer's last command speed, and the readout's gait as drawn. */
  const after = async (n) => {
    // The single-step button's own click, n times in the page (Playwright's click waits for
    // the button to be visible and stable each time, most of this test's time).
    await page.evaluate((k) => {
      const b = document.querySelector("#step");
      for (let i = 0; i < k; i++) b.click();
    }, n);
    await drawn();
    const s = await state();
    const c = s.characters[0];
    return {
      gait: c.gait,
      desired: Math.hypot(c.desiredVel[0], c.desiredVel[2]),
      command: s.lastCommandSpeed,
      readout: await page.textContent("#r-gait"),
    };
  };

  /** `after` ten steps at a time until the gait is `gait`, at most about `n` steps (the
   * command governor brings a run's speed at a bounded acceleration and slows a stop from
   * it). Each check waits for a drawn frame, so checking after every step made this test
   * the slowest of make test (over 600 s on a loaded 2-core machine). */
  const afterUntil = async (gait, n) => {
    const chunk = 10;
    let g = await after(1);
    for (let i = 1; i < n && g.gait !== gait; i += chunk) g = await after(chunk);
    return g;
  };

  // Hold W at the control's walking speed (keys go down while paused, as above). The core
  // slows the desired speed while the heading turns to the camera's view direction.
  await page.click("#pause");
  await page.keyboard.down("w");
  let g = await after(2);
  assert.equal(g.command, 1.2);
  assert.ok(g.desired > 0.5 && g.desired <= 1.2 + 1e-9, `desired ${g.desired} m/s`);
  assert.deepEqual([g.gait, g.readout], ["walking", "walking"]);

  // Turn the control to its top, 3 m/s, with W still held: the command follows at once and
  // so does the character's gait: a command that asks for a run (Froude number above 0.5 on
  // its 1 m leg: 2.21 m/s) runs at once, its desired speed rising in the run at the command
  // governor's bounded acceleration (0.76 s from a walk to 2.21 m/s).
  await page.locator("#cmdspeed").fill("3");
  await page.evaluate(() => document.activeElement?.blur());
  assert.equal(await page.textContent("#cmdspeed-out"), "3.0");
  g = await afterUntil("running", 150);
  assert.equal(g.command, 3);
  assert.ok(g.desired > 0 && g.desired < 2.21, `desired ${g.desired} m/s`);
  assert.deepEqual([g.gait, g.readout], ["running", "running"]);
  await page.keyboard.up("w");
  g = await after(1);
  assert.equal(g.command, 0);
  g = await afterUntil("standing", 400);
  assert.deepEqual([g.gait, g.readout], ["standing", "standing"], "released, it stands");

  // Shift commands the top speed whatever the control says.
  await page.locator("#cmdspeed").fill("1");
  await page.evaluate(() => document.activeElement?.blur());
  await page.keyboard.down("Shift");
  await page.keyboard.down("w");
  g = await afterUntil("running", 150);
  assert.equal(g.command, 3);
  assert.deepEqual([g.gait, g.readout], ["running", "running"]);
  await page.keyboard.up("w");
  await page.keyboard.up("Shift");
  assert.deepEqual(errors, []);
  await page.close();
});

test("stairs: the readout says the command governor holds the climb to the stairs' limit", async () => {
  const { page, errors, state, until, drawn } = await open("stairs");
  // Standing at the start (paused and reset there: on a loaded machine the run is seconds in
  // before a read right after loading, and the climb is already governed).
  await page.click("#pause");
  await page.click("#reset");
  await drawn();
  assert.equal((await state()).time, 0);
  assert.equal(await page.textContent("#r-limit"), "none", "standing: the command's speed");
  await page.click("#pause");
  // The climber's path asks for 0.8 m/s; near and on the flight the governor asks for a
  // fraction of one 0.3 m tread per swing instead.
  let g = null;
  for (let t = 0.5; t <= 8 && g?.limitedBy !== "stairs"; t += 0.5) {
    await until(t);
    g = (await state()).characters[0].governed;
  }
  assert.equal(g.limitedBy, "stairs", JSON.stringify(g));
  await page.click("#pause");
  await drawn();
  g = (await state()).characters[0].governed;
  assert.equal(g.limitedBy, "stairs", JSON.stringify(g));
  assert.ok(g.limit < 0.8 && g.speed <= g.limit + 1e-9, JSON.stringify(g));
  assert.equal(await page.textContent("#r-limit"), `limited by stairs (${g.speed.toFixed(2)} m/s)`);
  assert.deepEqual(errors, []);
  await page.close();
});

test("every built-in scenario loads and runs from the picker", async () => {
  const { page, errors, state } = await open("stand");
  const names = await page.evaluate(() => window.footwork.scenarios);
  assert.ok(names.length >= 5, names.join(","));
  for (const name of names) {
    await page.selectOption("#scenario", name);
    await page.waitForFunction((n) => window.footwork.state().scenario === n && window.footwork.state().time > 0.3, name, {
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

test("drag_box: the rope runs from the character's CoM to the box's attachment, dark while taut", async () => {
  const { page, errors, state, until, scene, drawn } = await open("drag_box");
  let tautSeen = 0;
  for (const t of [0.5, 1.5, 3.0]) {
    await until(t);
    // Paused, the frame drawn is the current step (no interpolation left).
    await page.click("#pause");
    await drawn();
    const s = await state();
    const { ropes } = await scene();
    assert.equal(ropes.length, 1, JSON.stringify(ropes));
    const r = ropes[0];
    assert.equal(r.character, 0);
    assert.equal(r.box, 0);
    near(r.from, s.characters[0].com, 1e-4, `t=${s.time}: the rope's character end is the CoM`);
    // Where the core attaches it: the box's bottom centre raised by its half height.
    const b = s.boxes[r.box];
    near(r.to, [b.pos[0], b.pos[1] + b.halfExtents[1], b.pos[2]], 1e-4, `t=${s.time}: the rope's box end`);
    assert.equal(r.taut, r.tension > 0);
    assert.equal(r.color, r.taut ? 0x2b1a0c : 0xc8a46a, "dark when taut, light when slack");
    if (r.taut) {
      tautSeen++;
      const d = Math.hypot(...r.from.map((v, i) => v - r.to[i]));
      assert.ok(d > 1.2, `taut: stretched beyond its 1.2 m rest length (${d.toFixed(3)} m)`);
    }
    await page.click("#pause");
  }
  // Dragging a 20 kg box (about 98 N of friction): taut at some of the samples.
  assert.ok(tautSeen > 0, "the rope was taut at none of the samples");
  assert.deepEqual(errors, []);
  await page.close();

  // A scenario without a rope draws none.
  const other = await open("walk_path");
  await other.until(0.2);
  assert.deepEqual((await other.scene()).ropes, []);
  assert.deepEqual(other.errors, []);
  await other.page.close();
});

test("bridge: a footprint on a plank rides with the plank, one on the ground stays", async () => {
  const { page, errors, state, until, scene, drawn } = await open("bridge");
  await page.waitForFunction(() => window.footwork.scene().footprints.some((f) => f.support >= 0), null, {
    timeout: 120000,
    polling: 100,
  });
  await page.click("#pause");
  await drawn();
  const a = await scene();
  const h = a.plankHalfExtents;
  const onPlanks = a.footprints.filter((f) => f.support >= 0);
  const onGround = a.footprints.filter((f) => f.support < 0);
  assert.ok(onPlanks.length > 0 && onGround.length > 0, `${onPlanks.length} on planks, ${onGround.length} on the ground`);
  for (const f of onPlanks) {
    // Drawn at the plank's pose applied to its position in the plank's frame...
    near(f.world, onPlank(a.planks[f.support], f.local), 1e-6, `footprint ${f.id} on plank ${f.support}`);
    // ... which is on the plank's top face (lifted 4 mm): the frame of the plank as it was
    // when the foot touched down (a later pose is off by up to millimetres).
    assert.ok(Math.abs(f.local[1] - (h[1] + 0.004)) < 1e-6, `footprint ${f.id}: local y ${f.local[1]}, top ${h[1]}`);
    assert.ok(Math.abs(f.local[0]) <= h[0] && Math.abs(f.local[2]) <= h[2], `footprint ${f.id} on the plank: ${f.local}`);
  }
  for (const f of onGround) near(f.world, f.local, 0, `footprint ${f.id} on the ground`);

  // Let the planks move (the walker goes on, the planks it left spring back), then compare.
  const t = (await state()).time;
  await page.click("#pause");
  await until(t + 0.6);
  await page.click("#pause");
  await drawn();
  const b = await scene();
  const byId = new Map(b.footprints.map((f) => [f.id, f]));
  let moved = 0;
  for (const fa of onPlanks) {
    const fb = byId.get(fa.id);
    assert.ok(fb, `footprint ${fa.id} still drawn`);
    assert.equal(fb.support, fa.support);
    assert.deepEqual(fb.local, fa.local, `footprint ${fa.id} keeps its place on the plank`);
    near(fb.world, onPlank(b.planks[fb.support], fb.local), 1e-6, `footprint ${fb.id} follows plank ${fb.support}`);
    moved = Math.max(moved, Math.hypot(...fb.world.map((v, i) => v - fa.world[i])));
  }
  assert.ok(moved > 1e-4, `a footprint on a plank moved with it: ${moved} m`);
  for (const fa of onGround) near(byId.get(fa.id).world, fa.world, 0, `footprint ${fa.id} on the ground stays`);
  assert.deepEqual(errors, []);
  await page.close();
});
