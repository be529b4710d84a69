// The user's own character in the viewer, in headless Chromium: sample rigs of two
// conventions (footwork_anim::rig::sample, written by `cargo run -p footwork-anim --example
// rig_samples -- DIR`; FOOTWORK_RIG_DIR names DIR), one picked with the button and one
// dropped onto the page. Each walks (and runs, and is pushed) with its skinned mesh drawn
// where the retargeting puts its bones, the soles on the simulated contacts; a truncated file
// and a rig missing a foot show the rig module's message and change nothing.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { copyFileSync, existsSync, mkdirSync, readFileSync, rmSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";
import { serve, launch, openViewer } from "./helpers.mjs";

const here = dirname(fileURLToPath(import.meta.url));
const results = join(here, "..", "test-results");
mkdirSync(results, { recursive: true });

const RIGS = process.env.FOOTWORK_RIG_DIR;

/** How far the drawn bones may be from the retargeted pose, m (f32 on the GPU path is not
 * involved: both are three.js doubles from the same numbers; 0.1 mm covers the interpolation
 * being off by rounding of the accumulator). */
const DRAWN_TOLERANCE_M = 1e-4;
/** A flat stance foot's sole from its simulated contact, m: the 1 cm (tests/rig.rs
 * holds every frame to it), plus the sampling: the flattest sampled frame of a stretch
 * (every 3 to 4 steps) may be up to a step of heel rise away from flat. */
const FLAT_SOLE_TOLERANCE_M = 0.015;
/** A planted ball of the foot's horizontal drift through stance, m (the 1 cm). */
const PLANTED_BALL_TOLERANCE_M = 0.01;
/** The lowest skinned vertex under a stance foot below the contact, m: the sample meshes'
 * feet are lifted onto the balls of the feet, where the retargeting puts the soles; 1 cm is
 * the issue's bound on the soles. */
const SOLE_MESH_SINK_TOLERANCE_M = 0.01;
/** ... and above it once the foot is flat, m: the sample foot is a tube from the ankle to
 * the ball, its lowest point up to a tube's diameter (3.75 cm for a 1 m leg) above the sole
 * point. (At heel strike, toes up, the heel-less tube is higher still: not checked there.) */
const SOLE_MESH_LIFT_TOLERANCE_M = 0.04;

let srv;
let chrome;

before(async () => {
  assert.ok(RIGS && existsSync(join(RIGS, "mixamo.glb")), `FOOTWORK_RIG_DIR (${RIGS}) holds the sample rigs: scripts/test-viewer.sh writes them`);
  srv = await serve();
  chrome = await launch();
});

after(async () => {
  await chrome?.close();
  srv?.server.close();
});

/** Opens the viewer on a scenario (`openViewer`), with `rig()` (the page's rig state) and
 * `settled()` (waits for the next file given to be taken or refused). */
async function open(scenario) {
  const o = await openViewer(chrome, srv.url, scenario);
  const rig = () => o.page.evaluate(() => window.footwork.rig());
  let attempts = 0;
  const settled = () => {
    attempts++;
    return o.page.waitForFunction((n) => window.footwork.rig().attempts >= n, attempts, { timeout: 30000, polling: 50 });
  };
  return { ...o, rig, settled };
}

/** Drops `bytes` as a file named `name` onto the page, as a user dragging it from a folder. */
async function drop(page, name, bytes) {
  const dt = await page.evaluateHandle(
    ({ b64, name }) => {
      const data = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
      const dt = new DataTransfer();
      dt.items.add(new File([data], name));
      return dt;
    },
    { b64: Buffer.from(bytes).toString("base64"), name },
  );
  await page.dispatchEvent("#view canvas", "dragover", { dataTransfer: dt });
  await page.dispatchEvent("#view canvas", "drop", { dataTransfer: dt });
}

const dist = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);

/** Single-steps `count` times (paused), reading the drawn rig after each `every` steps. */
async function sample(o, count, every) {
  const out = [];
  for (let k = 0; k < count; k++) {
    for (let i = 0; i < every; i++) await o.page.keyboard.press(".");
    await o.drawn();
    out.push({ state: await o.state(), rig: await o.rig() });
  }
  return out;
}

/** The checks every drawn frame of a rig passes. For each foot's stretch of stance frames:
 * once flat (its sole nearest the contact, within FLAT_SOLE_TOLERANCE_M), the ball of the
 * foot stays put (within PLANTED_BALL_TOLERANCE_M) while the heel rises. */
function checkFrames(frames, label) {
  let worstSole = 0;
  let worstDrift = 0;
  let worstSink = 0;
  let worstLift = 0;
  let stretches = 0;
  const feet = new Map();
  // A stretch already in stance when the sampling starts, or still in it when it ends, is
  // cut: its flat part may be outside the window, so only its drift from its flattest frame
  // on counts.
  const close = (key, whole) => {
    const run = feet.get(key);
    feet.delete(key);
    if (!run || run.length < 2) return;
    stretches++;
    let flat = 0;
    run.forEach((f, k) => {
      if (f.sole < run[flat].sole) flat = k;
    });
    if (whole && !run.cut && run.length >= 3) worstSole = Math.max(worstSole, run[flat].sole);
    for (const f of run.slice(flat)) {
      worstDrift = Math.max(worstDrift, Math.hypot(f.ball[0] - run[flat].ball[0], f.ball[2] - run[flat].ball[2]));
      // Above the ground only once flat: before it, at heel strike (toes up), the sample
      // foot has no heel and its lowest point is the tube under the ankle, well above the
      // heel's contact.
      worstLift = Math.max(worstLift, f.lift);
    }
  };
  frames.forEach(({ state, rig }, frame) => {
    assert.equal(rig.characters.length, state.characters.length, `${label}: every character drawn on the rig`);
    rig.characters.forEach((c, i) => {
      for (let s = 0; s < 2; s++) {
        assert.ok(c.drawnAnkles[s], `${label}: ankle ${s} drawn`);
        const e = dist(c.drawnAnkles[s], c.ankles[s]);
        assert.ok(e < DRAWN_TOLERANCE_M, `${label}: drawn ankle ${s} ${e} m from the retargeted one`);
        const key = `${i}/${s}`;
        if (c.feet[s].contact !== "stance") {
          close(key, true);
          continue;
        }
        const sole = dist(c.soles[s], c.feet[s].pos);
        if (process.env.RIG_DEBUG) console.log(label, state.time.toFixed(2), key, sole.toFixed(4), (c.mesh.lowestUnderFeet[s] - c.feet[s].pos[1]).toFixed(4));
        if (!feet.has(key)) feet.set(key, Object.assign([], { cut: frame === 0 }));
        const low = c.mesh.lowestUnderFeet[s];
        assert.ok(low !== null, `${label}: mesh under foot ${s}`);
        feet.get(key).push({ sole, ball: c.balls[s], lift: low - c.feet[s].pos[1] });
        worstSink = Math.max(worstSink, c.feet[s].pos[1] - low);
      }
    });
  });
  for (const key of [...feet.keys()]) close(key, false);
  assert.ok(stretches > 0, `${label}: stance stretches sampled`);
  assert.ok(worstSole < FLAT_SOLE_TOLERANCE_M, `${label}: a flat stance sole ${worstSole} m from its contact`);
  assert.ok(worstDrift < PLANTED_BALL_TOLERANCE_M, `${label}: a planted ball drifts ${worstDrift} m`);
  assert.ok(worstSink < SOLE_MESH_SINK_TOLERANCE_M, `${label}: the mesh under a stance foot ${worstSink} m into the ground`);
  assert.ok(worstLift < SOLE_MESH_LIFT_TOLERANCE_M, `${label}: the mesh under a stance foot ${worstLift} m above the ground`);
  return { worstSole, worstDrift, worstSink, worstLift };
}

test("a Mixamo character (centimetres under a scaled Armature, 1 m off the origin) picked with the button walks the path", async () => {
  const o = await open("walk_path");
  const { page, errors } = o;
  await o.until(2.0);
  const tLoad = (await o.state()).time;
  await page.setInputFiles("#character-file", join(RIGS, "mixamo.glb"));
  await o.settled();
  const r0 = await o.rig();
  assert.equal(r0.error, null);
  assert.equal(r0.file, "mixamo.glb");
  assert.match(r0.summary.convention, /Mixamo/);
  assert.ok(r0.names.includes("mixamorig:LeftUpLeg"), "the rig's own bone names");
  assert.match(await page.textContent("#character-info"), /mixamo\.glb: Mixamo .*27 bones/);
  const s0 = await o.state();
  assert.equal(s0.skinned, 0, "footwork's body is not drawn");
  assert.ok(s0.time < tLoad, `the scenario restarted on the rig (${tLoad} s -> ${s0.time} s)`);
  const hips0 = r0.characters[0].bones[r0.names.indexOf("mixamorig:Hips")];
  await o.until(1.5);
  await page.click("#pause");
  const frames = await sample(o, 40, 4);
  const { worstSole, worstDrift, worstSink, worstLift } = checkFrames(frames, "mixamo");
  // The bones move: the hips along the path (+Z), the feet about the hips (the legs swing).
  const hipsIndex = r0.names.indexOf("mixamorig:Hips");
  const footIndex = r0.names.indexOf("mixamorig:LeftFoot");
  const last = frames.at(-1).rig.characters[0];
  assert.ok(last.bones[hipsIndex][2] - hips0[2] > 1.0, `hips z ${hips0[2]} -> ${last.bones[hipsIndex][2]}`);
  const swing = frames.map((f) => f.rig.characters[0].bones[footIndex][2] - f.rig.characters[0].bones[hipsIndex][2]);
  assert.ok(Math.max(...swing) - Math.min(...swing) > 0.2, `the left foot swings about the hips: ${Math.min(...swing)} to ${Math.max(...swing)} m`);
  // The skin deforms: the mesh's length along the walk changes as the legs open and close.
  const spread = frames.map((f) => f.rig.characters[0].mesh.max[2] - f.rig.characters[0].mesh.min[2]);
  assert.ok(Math.max(...spread) - Math.min(...spread) > 0.1, `mesh depth ${Math.min(...spread)} to ${Math.max(...spread)} m`);
  // A person's size in metres (1.55 m to the head joint, the mesh above it).
  const m = last.mesh;
  assert.ok(m.max[1] - m.min[1] > 1.4 && m.max[1] - m.min[1] < 2.0, `mesh height ${m.max[1] - m.min[1]} m`);
  console.log(`mixamo: flat sole ${worstSole.toFixed(4)} m from its contact, ball drift ${worstDrift.toFixed(4)} m, mesh under a stance foot ${worstSink.toFixed(4)} m into / ${worstLift.toFixed(4)} m above the ground`);
  await page.screenshot({ path: join(results, "character-mixamo.png") });
  assert.deepEqual(errors, []);
  await page.close();
});

test("an Unreal mannequin (+X bones, centimetres, a root bone) dropped onto the page runs and is pushed", async () => {
  const o = await open("stand");
  const { page, errors } = o;
  await drop(page, "unreal.glb", readFileSync(join(RIGS, "unreal.glb")));
  await o.settled();
  const r0 = await o.rig();
  assert.equal(r0.error, null);
  assert.equal(r0.file, "unreal.glb");
  assert.match(r0.summary.convention, /Unreal/);
  await o.until(1.0);
  // Shift+W: the character's top speed, a run.
  await page.keyboard.down("Shift");
  await page.keyboard.down("w");
  await page.waitForFunction(() => window.footwork.state().characters[0].gait === "running", null, { timeout: 60000, polling: 100 });
  await page.click("#pause");
  const running = await sample(o, 30, 3);
  checkFrames(running, "unreal running");
  // Back to a walk before the stop (Shift up, W held): a stand straight from the top speed
  // is a stop from a run, which the gait takes over several steps.
  await page.keyboard.up("Shift");
  await page.click("#pause");
  await page.waitForFunction(() => window.footwork.state().characters[0].gait === "walking", null, { timeout: 60000, polling: 100 });
  await page.keyboard.up("w");
  await o.until((await o.state()).time + 3.0);
  assert.equal((await o.state()).characters[0].fallen, false, "it stopped from the run without falling");
  // A drag on the character: a push; it steps.
  const before = await o.state();
  const p = await page.evaluate(() => window.footwork.screenPos(0));
  await page.mouse.move(p.x, p.y);
  await page.mouse.down();
  // Far enough for the capped impulse (140 N s) wherever the camera has got to.
  await page.mouse.move(p.x + 100, p.y, { steps: 4 });
  await page.mouse.move(p.x + 250, p.y, { steps: 4 });
  await page.mouse.up();
  const pushed = await o.state();
  assert.equal(pushed.pushes, 1, "the drag on the rig became a push");
  await o.until(pushed.time + 2.0);
  const after = await o.state();
  assert.ok(after.characters[0].steps > before.characters[0].steps, "it steps after the push");
  await page.click("#pause");
  checkFrames(await sample(o, 30, 3), "unreal after a push");
  await page.screenshot({ path: join(results, "character-unreal.png") });
  // Back to footwork's own body.
  await page.click("#character-default");
  await page.waitForFunction(() => window.footwork.state().skinned === 1, null, { timeout: 30000 });
  assert.equal((await o.rig()).file, null);
  assert.deepEqual(errors, []);
  await page.close();
});

test("a rig on a scenario of two characters: both drawn on it; a scenario change keeps it", async () => {
  const o = await open("push_stand");
  const { page, errors } = o;
  await page.setInputFiles("#character-file", join(RIGS, "rigify.glb"));
  await o.settled();
  assert.equal((await o.rig()).error, null);
  await o.until(0.5);
  await page.click("#pause");
  const frames = await sample(o, 3, 5);
  assert.equal(frames[0].rig.characters.length, 2);
  checkFrames(frames, "rigify, two characters");
  await page.selectOption("#scenario", "walk_path");
  await page.waitForFunction(() => window.footwork.state().scenario === "walk_path");
  const r = await o.rig();
  assert.equal(r.file, "rigify.glb");
  assert.equal(r.characters.length, 1);
  assert.deepEqual(errors, []);
  await page.close();
});

/** A GLB with one bone renamed (same length, so the chunk lengths hold). */
function renamed(glb, from, to) {
  assert.equal(from.length, to.length);
  const b = Buffer.from(glb);
  const at = b.indexOf(Buffer.from(`"${from}"`));
  assert.ok(at > 0, `${from} in the file`);
  b.write(`"${to}"`, at, "latin1");
  return b;
}

test("a truncated file and a rig missing a foot show the rig module's message; what runs is kept", async () => {
  const o = await open("walk_path");
  const { page, errors } = o;
  const glb = readFileSync(join(RIGS, "mixamo.glb"));
  await drop(page, "hero.glb", glb.subarray(0, 200));
  await o.settled();
  let r = await o.rig();
  assert.equal(r.file, null, "nothing was loaded");
  assert.match(r.error, /^hero\.glb: /);
  assert.equal(await page.textContent("#character-error"), r.error);
  assert.ok(await page.isVisible("#character-error"));
  const t = (await o.state()).time;
  await o.until(t + 0.5);
  assert.equal((await o.state()).skinned, 1, "footwork's body still drawn");

  await drop(page, "nofoot.glb", renamed(glb, "mixamorig:LeftFoot", "mixamorig:LeftFooX"));
  await o.settled();
  r = await o.rig();
  assert.equal(r.file, null);
  assert.match(r.error, /^nofoot\.glb: the rig's humanoid bones could not all be found .*missing: .*LeftFoot/);
  assert.match(r.error, /\[bones\] table .*; here: drop the \.toml together with the \.glb$/, "says how to map it");
  console.log(`shown: ${r.error}`);
  await page.screenshot({ path: join(results, "character-error.png") });

  // With a bone map naming the renamed bone, the same file loads.
  const map = '[bones]\nLeftFoot = "mixamorig:LeftFooX"\n';
  await page.setInputFiles("#character-file", [
    { name: "nofoot.glb", mimeType: "model/gltf-binary", buffer: renamed(glb, "mixamorig:LeftFoot", "mixamorig:LeftFooX") },
    { name: "map.toml", mimeType: "text/plain", buffer: Buffer.from(map) },
  ]);
  await o.settled();
  r = await o.rig();
  assert.equal(r.error, null);
  assert.equal(r.file, "nofoot.glb");
  assert.equal(r.boneMap, "map.toml");
  assert.equal(r.summary.convention, "bone map");
  assert.equal(await page.textContent("#character-error"), "");
  assert.deepEqual(errors, []);
  await page.close();
});

test("?character= opens the viewer on a character served beside the page (make demo CHARACTER=...)", async () => {
  const served = join(here, "..", "dist", "character");
  mkdirSync(served, { recursive: true });
  copyFileSync(join(RIGS, "vrm.glb"), join(served, "avatar.glb"));
  try {
    const page = await chrome.context.newPage();
    const errors = [];
    page.on("console", (m) => {
      if (m.type() === "error") errors.push(`console: ${m.text()}`);
    });
    await page.goto(`${srv.url}?scenario=walk_path&character=character/avatar.glb`);
    await page.waitForFunction(() => window.footwork?.ready && window.footwork.rig().attempts >= 1, null, { timeout: 30000 });
    const r = await page.evaluate(() => window.footwork.rig());
    assert.equal(r.error, null);
    assert.equal(r.file, "avatar.glb");
    assert.match(r.summary.convention, /VRM/);
    // The VRM sample's legs are 0.8 m: the character is sized to it.
    assert.ok(Math.abs(r.summary.legLength - 0.8) < 0.01, `leg ${r.summary.legLength} m`);
    await page.goto(`${srv.url}?scenario=walk_path&character=character/missing.glb`);
    await page.waitForFunction(() => window.footwork?.ready && window.footwork.rig().attempts >= 1, null, { timeout: 30000 });
    assert.match((await page.evaluate(() => window.footwork.rig())).error, /missing\.glb: HTTP 404/);
    assert.deepEqual(errors.filter((e) => !e.includes("404")), []);
    await page.close();
  } finally {
    rmSync(served, { recursive: true, force: true });
  }
});
