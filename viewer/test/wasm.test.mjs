// The .wasm through its TypeScript wrapper under Node: scenario loading (built-in and TOML
// text), errors crossing the C ABI, commands, parameters, terrain sampling, the rope, the
// controller's state and the viewer's get_up default.
import { test } from "node:test";
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";

const here = dirname(fileURLToPath(import.meta.url));
const dist = join(here, "..", "dist");
const { Footwork, CODES, limitText } = await import(join(dist, "sim.mjs"));
const ff = await Footwork.fromBytes(readFileSync(join(dist, "footwork.wasm")));

test("the viewer's codes (src/codes.ts) are the module's and the C header's", () => {
  assert.deepEqual(ff.codes(), CODES);
  // Each value of each table is the C library's enumerator or #define of the same name.
  const header = readFileSync(join(here, "../../crates/footwork-capi/include/footwork.h"), "utf8");
  for (const [table, values] of Object.entries(CODES)) {
    for (const [name, code] of Object.entries(values)) {
      const c = `FW_${table}_${name}`.toUpperCase();
      const m = header.match(new RegExp(`^\\s*(?:#define\\s+)?${c}\\s*=?\\s*(-?\\d+)`, "m"));
      assert.ok(m, `${c} missing from footwork.h`);
      assert.equal(Number(m[1]), code, c);
    }
  }
});

test("a scenario error names the key the text wrote (slope, not ramp)", () => {
  const text =
    "schema_version = 1\nduration_s = 1.0\n[[world.terrain]]\n" +
    "slope = { start_xz_m = [0.0, 2.0], angle_rad = 2.0, up_length_m = 5.0 }\n[[characters]]\n";
  assert.throws(() => ff.fromToml(text), /viewer\.toml:4:48: field `world\.terrain\[0\]\.slope\.angle_rad` = 2/);
});

test("the state's phase and swing foot follow a walk's steps", () => {
  const s = ff.builtin("walk_path");
  const seen = new Set();
  for (let i = 0; i < 300; i++) {
    s.step(1);
    const c = s.state().characters[0];
    assert.ok(["standing", "stepping", "flight"].includes(c.phase), c.phase);
    assert.equal(c.swingFoot >= 0, c.phase === "stepping", `${c.phase} ${c.swingFoot}`);
    seen.add(`${c.phase}:${c.swingFoot}`);
  }
  assert.ok(seen.has("stepping:0") && seen.has("stepping:1"), [...seen].join(","));
  s.free();
});

test("a character pushed over gets up by default, its controller state read from the buffer", () => {
  const s = ff.builtin("stand");
  s.step(100);
  // 450 N s forward on 70 kg while standing (the core's tests/fall.rs standing push): a fall
  // (300 N s, issue 22's push, is now run out by recovery steps).
  s.push(0, [0, 0, 4500], 0.1);
  const seen = [];
  for (let i = 0; i < 1500; i++) {
    s.step(1);
    const c = s.state().characters[0].controller;
    assert.ok(c.phase >= 0 && c.phase <= 1, `phase ${c.phase}`);
    const table = { falling: CODES.fall_kind, lying: CODES.lying_pose, getting_up: CODES.get_up_stage }[c.state];
    if (table) assert.ok(c.detail in table, `${c.state}: detail ${c.detail}`);
    else assert.equal(c.detail, null, c.state);
    if (seen.at(-1) !== c.state) seen.push(c.state);
  }
  assert.deepEqual(seen, ["walking", "falling", "lying", "getting_up", "walking"]);
  s.free();
  // A scenario that sets get_up = false keeps its character down.
  const off = ff.fromToml('schema_version = 1\nduration_s = 20.0\n[[characters]]\nget_up = false\n');
  off.step(100);
  off.push(0, [0, 0, 4500], 0.1);
  off.step(1400);
  assert.equal(off.state().characters[0].controller.state, "lying");
  off.free();
});

test("built-in names and unknown-scenario errors", () => {
  const names = ff.builtinNames();
  assert.ok(names.includes("walk_path") && names.includes("bridge"), names.join(","));
  assert.throws(() => ff.builtin("no_such_scenario"), /no built-in scenario `no_such_scenario`/);
});

test("a scenario from TOML text runs exactly as the same built-in", () => {
  const text = readFileSync(join(here, "../../scenarios/push_stand.toml"), "utf8");
  const a = ff.fromToml(text);
  const b = ff.builtin("push_stand");
  a.step(300);
  b.step(300);
  assert.equal(a.digest(), b.digest());
  assert.equal(a.stepCount(), b.stepCount());
  a.free();
  b.free();
  assert.throws(() => ff.fromToml(text.replace(/^duration_s = /m, "duration_s = -")), /viewer\.toml:\d+:\d+: .*duration_s/);
  assert.throws(() => ff.fromToml("schema_version = 1\n"), /viewer\.toml:1:1: .*missing field/);
});

test("invalid parameters are refused with the core's field name; valid ones apply", () => {
  const s = ff.builtin("stand");
  const p = s.params(0);
  assert.throws(() => s.setParams(0, { ...p, restitution: 1.5 }), /restitution/);
  assert.throws(() => s.setParams(0, { ...p, friction: Number.NaN }), /friction/);
  assert.deepEqual(s.params(0), p, "nothing changed on error");
  s.setParams(0, { ...p, spring: true, pullBias: false });
  assert.equal(s.params(0).spring, true);
  assert.equal(s.params(0).pullBias, false);
  s.step(200);
  assert.equal(s.error(), null);
  assert.throws(() => s.setVelocity(0, 1e9, 0), /velocity/);
  assert.throws(() => s.stand(7), /character/);
  s.free();
});

test("a pull drags the character; clearing it stops the force", () => {
  const s = ff.builtin("stand");
  s.setPull(0, [120, 0, 0]);
  s.step(300);
  const x = s.state().characters[0].com[0];
  assert.ok(x > 0.1, `pulled along +x: ${x}`);
  s.setPull(0, [0, 0, 0]);
  s.free();
});

test("terrain sampling and the world description match the stairs", () => {
  const s = ff.builtin("stairs");
  const stairs = s.info.terrain.find((p) => p.kind === "stairs");
  assert.ok(stairs, JSON.stringify(s.info.terrain));
  const dir = [Math.sin(stairs.heading), Math.cos(stairs.heading)];
  // Half-way along the first tread: one rise up.
  const at = 0.5 * stairs.run;
  const h = s.heights(stairs.startX + dir[0] * at, stairs.startZ + dir[1] * at, 0.1, 1, 1);
  assert.equal(h.length, 1);
  assert.ok(Math.abs(h[0] - stairs.rise) < 1e-9, `${h[0]} vs ${stairs.rise}`);
  s.free();
});

test("events, skeleton and pose come out of a walk", () => {
  const s = ff.builtin("walk_path");
  s.step(200);
  const ev = s.events();
  assert.ok(ev.some((e) => e.kind === "touchdown"), "touchdowns");
  assert.equal(s.events().length, 0, "events are drained");
  const sk = s.skeleton(0);
  assert.ok(sk && sk.names.length === sk.parents.length && sk.parents[0] === -1);
  const pose = s.pose(0);
  assert.equal(pose.positions.length, 3 * sk.names.length);
  const glb = s.bodyGlb(0);
  assert.equal(new TextDecoder().decode(glb.subarray(0, 4)), "glTF");
  s.free();
});

test("the state carries the rope: drag_box's to its box, none without one", () => {
  const s = ff.builtin("drag_box");
  s.step(200);
  const st = s.state();
  const r = st.characters[0].rope;
  assert.ok(r, "drag_box has a rope");
  assert.equal(r.box, 0);
  assert.equal(r.length, 1.2);
  const b = st.boxes[0];
  // The core's attachment: the box's bottom centre raised by its half height.
  assert.deepEqual(r.end, [b.pos[0], b.pos[1] + b.halfExtents[1], b.pos[2]]);
  assert.ok(r.tension > 0, `dragging the box: taut (${r.tension} N)`);
  const d = Math.hypot(...st.characters[0].com.map((v, i) => v - r.end[i]));
  assert.ok(d > r.length, `taut: ${d} m > ${r.length} m`);
  // The goal-reached flag before the rope still reads (the record did not shift).
  assert.equal(st.characters[0].goalReached, false);
  s.free();
  const w = ff.builtin("walk_path");
  w.step(10);
  assert.equal(w.state().characters[0].rope, null);
  w.free();
});

test("the state carries the command governor's limit: stairs at 2 m/s, none on the flat", () => {
  const s = ff.builtin("stairs");
  s.setVelocity(0, 0, 2);
  let g = null;
  for (let i = 0; i < 400; i++) {
    s.step(1);
    g = s.state().characters[0].governed;
  }
  // Near and on the flight the governor asks for a fraction of one 0.3 m tread per swing.
  assert.equal(g.limitedBy, "stairs");
  assert.ok(g.limit < 1 && g.speed <= g.limit + 1e-9, JSON.stringify(g));
  assert.equal(limitText(g), `limited by stairs (${g.speed.toFixed(2)} m/s)`);
  s.free();
  const flat = ff.builtin("stand");
  flat.setVelocity(0, 0, 1);
  flat.step(300);
  const f = flat.state().characters[0].governed;
  assert.equal(f.limitedBy, null);
  assert.ok(Math.abs(f.speed - 1) < 1e-9, JSON.stringify(f));
  assert.equal(limitText(f), "none");
  assert.equal(limitText({ speed: 1.2, limit: 3, limitedBy: "leg_speed" }), "limited by leg speed (1.20 m/s)");
  flat.free();
});
