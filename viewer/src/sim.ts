// The footwork core compiled to WebAssembly, behind the plain C ABI of crates/footwork-wasm.
// This file mirrors the buffer layouts of crates/footwork-wasm/src/lib.rs (LAYOUT_VERSION)
// and is used by the viewer in the browser and by the digest test under Node. The codes in the
// buffers (phase, foot, gait, contact, support, event kind, controller state and its detail,
// the command governor's limit) are footwork_embed::codes', in ./codes.ts (generated; checked
// against the module's own table when it loads).

import { CODES } from "./codes";

export { CODES };
export const LAYOUT_VERSION = 8;
const STATE_HEADER = 8;
const CHAR_STRIDE = 87;
const FOOT_OFFSET = 13;
const FOOT_STRIDE = 15;
const ROPE_OFFSET = FOOT_OFFSET + 2 * FOOT_STRIDE + 14;
const ROPE_LEN = 6;
const GAIT_OFFSET = ROPE_OFFSET + ROPE_LEN;
const SWING_FOOT_OFFSET = GAIT_OFFSET + 1;
const CONTROLLER_OFFSET = SWING_FOOT_OFFSET + 1;
const CONTACTS_OFFSET = CONTROLLER_OFFSET + 3;
/** The hands' and knees' points (left hand, right hand, left knee, right knee: 3 each)... */
const CONTACT_POINTS_LEN = 4 * 3;
/** ...then whether each bears weight (4). */
const CONTACTS_LEN = CONTACT_POINTS_LEN + 4;
/** The controller's state, its detail and phase (3), then the contacts. */
const CONTROLLER_LEN = 3 + CONTACTS_LEN;
const GOVERNED_OFFSET = CONTROLLER_OFFSET + CONTROLLER_LEN;
const PLANK_STRIDE = 7;
const BOX_STRIDE = 6;
const EVENT_STRIDE = 8;

interface Exports {
  memory: WebAssembly.Memory;
  ff_layout_version(): number;
  ff_codes(): number;
  ff_input(len: number): number;
  ff_text_ptr(): number;
  ff_text_len(): number;
  ff_builtin_names(): number;
  ff_new_builtin(len: number): number;
  ff_new_toml(len: number): number;
  ff_free(h: number): void;
  ff_step(h: number, n: number): number;
  ff_error(h: number): number;
  ff_digest(h: number): bigint;
  ff_state(h: number): number;
  ff_state_len(h: number): number;
  ff_info(h: number): number;
  ff_info_len(h: number): number;
  ff_events(h: number): number;
  ff_events_len(h: number): number;
  ff_heights(h: number, x0: number, z0: number, cell: number, nx: number, nz: number): number;
  ff_set_velocity(h: number, id: number, vx: number, vz: number): number;
  ff_set_path(h: number, id: number, x: number, z: number, speed: number): number;
  ff_stand(h: number, id: number): number;
  ff_push(
    h: number,
    id: number,
    fx: number,
    fy: number,
    fz: number,
    duration: number,
    px: number,
    py: number,
    pz: number,
  ): number;
  ff_set_pull(h: number, id: number, fx: number, fy: number, fz: number): number;
  ff_set_params(
    h: number,
    id: number,
    spring: number,
    restitution: number,
    kneeBias: number,
    friction: number,
    pullBias: number,
  ): number;
  ff_params(h: number, id: number): number;
  ff_step_count(h: number): number;
  ff_scratch_len(h: number): number;
  ff_skeleton(h: number, id: number): number;
  ff_pose(h: number, id: number): number;
  ff_body_glb(h: number, id: number): number;
  ff_bytes_len(): number;
  ff_new_builtin_rig(nameLen: number, rigLen: number, mapLen: number): number;
  ff_rig_nodes(h: number, id: number): number;
}

export type Vec3 = [number, number, number];
export type Quat = [number, number, number, number];

/** The names of a code table's values, by code (`names[code]`; codes are 0, 1, ...). */
function byCode<K extends string>(table: Readonly<Record<K, number>>): K[] {
  const names: K[] = [];
  for (const [name, code] of Object.entries(table) as [K, number][]) names[code] = name;
  return names;
}

/** Foot contact: stance, swing or flight. */
export type Contact = keyof typeof CODES.contact;
const CONTACTS = byCode(CODES.contact);

/** A character's phase: standing, stepping (see `swingFoot`) or flight. */
export type Phase = keyof typeof CODES.phase;
const PHASES = byCode(CODES.phase);

/** The gait a character is in, chosen by the core from the commanded speed (Froude number:
 * running above 0.5, 2.21 m/s for a 1 m leg; walking again below 0.42). */
export type Gait = keyof typeof CODES.gait;
/** The gaits by their code in the state buffer. */
export const GAITS: readonly Gait[] = byCode(CODES.gait);

/** The gait controller's state: walking, running, falling, lying or getting up. */
export type ControllerStateName = keyof typeof CODES.state;
const STATES = byCode(CODES.state);
const FALL_KINDS = byCode(CODES.fall_kind);
const LYING_POSES = byCode(CODES.lying_pose);
const GET_UP_STAGES = byCode(CODES.get_up_stage);

/** Why the command governor asks for less speed than the command (footwork_core::CommandLimit). */
export type Limit = Exclude<keyof typeof CODES.limit, "none">;
const LIMITS = byCode(CODES.limit);

/** What the command governor made of the command (footwork_core::GovernedCommand). */
export interface GovernedState {
  /** The speed asked of the gait along the heading, m/s: the command's, or less when limited. */
  speed: number;
  /** The fastest speed the governor allows now, m/s. */
  limit: number;
  /** Why `speed` is below the command; null when it is the command's. */
  limitedBy: Limit | null;
}

/** A governor record: the speed, the limit and the reason's code (0: none). */
function governedState(speed: number, limit: number, reason: number): GovernedState {
  const name = LIMITS[reason];
  if (name === undefined) throw new Error(`footwork.wasm limit code ${reason}: not in CODES.limit`);
  return { speed, limit, limitedBy: name === "none" ? null : name };
}

/** The viewer readout's limit: why the command governor asks the gait for less than the command,
 * with the speed it asks for ("limited by stairs (0.61 m/s)"), or "none". */
export function limitText(g: GovernedState): string {
  if (g.limitedBy === null) return "none";
  return `limited by ${g.limitedBy.replace(/_/g, " ")} (${g.speed.toFixed(2)} m/s)`;
}

/** The gait controller's state (footwork_core::ControllerFrame) as the state buffer holds it. */
export interface ControllerState {
  state: ControllerStateName;
  /** Falling: the fall's kind; lying: the pose; getting up: the stage; null walking or running. */
  detail: string | null;
  /** Progress through the fall, the lying or the stage, 0 to 1 (0 walking or running). */
  phase: number;
}

/** A controller record: its state code, detail code (-1: none) and phase. */
function controllerState(state: number, detail: number, phase: number): ControllerState {
  const name = STATES[state];
  if (name === undefined) throw new Error(`footwork.wasm state code ${state}: not in CODES.state`);
  const details: Partial<Record<ControllerStateName, readonly string[]>> = {
    falling: FALL_KINDS,
    lying: LYING_POSES,
    getting_up: GET_UP_STAGES,
  };
  const table = details[name];
  return { state: name, detail: table ? (table[detail] ?? null) : null, phase };
}

export interface FootState {
  pos: Vec3;
  hip: Vec3;
  contact: Contact;
  slipping: boolean;
  /** -1: the ground; k: plank k. */
  support: number;
  yaw: number;
  legLength: number;
  normal: Vec3;
  /** Magnitude of the impulse through the foot in the last step, N s. */
  impulse: number;
}

/** A rope tying a character to a box: from the character's CoM to `end`, the point where the
 * core attaches it to the box (bottom centre raised by the half height). */
export interface RopeState {
  box: number;
  /** Rest length, m. */
  length: number;
  /** Tension at the current state, N; 0 while slack. */
  tension: number;
  /** The box end, world. */
  end: Vec3;
}

export interface CharacterState {
  com: Vec3;
  vel: Vec3;
  /** Body to world, (x, y, z, w). */
  orientation: Quat;
  angVel: Vec3;
  feet: [FootState, FootState];
  phase: Phase;
  /** The foot that steps while stepping (0 left, 1 right), else -1. */
  swingFoot: number;
  gait: Gait;
  heading: number;
  legRestLength: number;
  steps: number;
  slips: number;
  /** Fall time, s, or null while upright. */
  fallTime: number | null;
  /** Planned foothold of the swing foot, if swinging. */
  foothold: Vec3 | null;
  desiredVel: Vec3;
  goalReached: boolean;
  /** The rope to a box, or null. */
  rope: RopeState | null;
  /** The gait controller's state and its phase. */
  controller: ControllerState;
  /** The command governor's speed, limit and why it holds the command back. */
  governed: GovernedState;
  /** While down (falling, lying, getting up): the hands, knees and feet that bear weight on
   * the ground, where the core has put them (they stay there while they bear weight). */
  bearing: BearingContact[];
}

/** A hand, a knee or a foot bearing weight on the ground while the character is down. */
export interface BearingContact {
  part: "hand" | "knee" | "foot";
  /** 0 left, 1 right. */
  side: 0 | 1;
  /** The ground contact point, world. */
  pos: Vec3;
}

/** The weight-bearing contacts of a character record at `o` (see CONTACTS_OFFSET in
 * crates/footwork-wasm/src/lib.rs): loaded hands and knees, and feet in stance, while down. */
function bearingContacts(b: Float64Array, o: number, controller: ControllerState, feet: FootState[]): BearingContact[] {
  if (controller.state !== "falling" && controller.state !== "lying" && controller.state !== "getting_up") return [];
  const out: BearingContact[] = [];
  const c = o + CONTACTS_OFFSET;
  for (const [k, part] of [[0, "hand"], [1, "hand"], [2, "knee"], [3, "knee"]] as const) {
    if (b[c + CONTACT_POINTS_LEN + k] !== 0) out.push({ part, side: (k % 2) as 0 | 1, pos: v3(b, c + 3 * k) });
  }
  feet.forEach((f, side) => {
    if (f.contact === "stance") out.push({ part: "foot", side: side as 0 | 1, pos: [...f.pos] as Vec3 });
  });
  return out;
}

export interface PlankState {
  pos: Vec3;
  orientation: Quat;
}

export interface BoxState {
  pos: Vec3;
  halfExtents: Vec3;
}

export interface WorldState {
  time: number;
  stepIndex: number;
  dt: number;
  /** True once the simulation stopped on an error (see Sim.error()). */
  stopped: boolean;
  characters: CharacterState[];
  planks: PlankState[];
  boxes: BoxState[];
}

export interface FootstepEvent {
  time: number;
  character: number;
  foot: 0 | 1;
  kind: keyof typeof CODES.event_kind;
  pos: Vec3;
  support: number;
}

export type TerrainPiece =
  | { kind: "flat"; height: number }
  | { kind: "block"; minX: number; minZ: number; maxX: number; maxZ: number; top: number }
  | {
      kind: "ramp";
      startX: number;
      startZ: number;
      heading: number;
      angle: number;
      up: number;
      top: number;
      down: number;
    }
  | {
      kind: "stairs";
      startX: number;
      startZ: number;
      heading: number;
      rise: number;
      run: number;
      stepsUp: number;
      top: number;
      stepsDown: number;
    }
  | { kind: "hills"; amplitude: number; wavelength: number; offset: number }
  | { kind: "grid"; originX: number; originZ: number; cell: number; nx: number; nz: number; heights: number[] }
  | { kind: "unknown" };

export interface CharacterInfo {
  mass: number;
  legRestLength: number;
  hipHalfWidth: number;
  bodyHeight: number;
  footLength: number;
  footWidth: number;
  orientedBody: boolean;
  maxSpeed: number;
}

export interface WorldInfo {
  dt: number;
  gravity: number;
  plankHalfExtents: Vec3;
  plankCount: number;
  boxCount: number;
  characters: CharacterInfo[];
  terrain: TerrainPiece[];
}

/** A character's skeleton (footwork_anim::Skeleton::humanoid). */
export interface SkeletonInfo {
  names: string[];
  /** Parent joint, -1 for the root. */
  parents: number[];
  /** Display radius of each joint's bone, m. */
  radii: number[];
  /** End-site offset of a leaf joint (in its own frame), or null. */
  endSites: (Vec3 | null)[];
}

/** A pose (footwork_anim::Pose): every joint's world position (3 each), world rotation and
 * rotation in its parent's frame (x, y, z, w; 4 each), and the root's world translation. */
export interface PoseState {
  root: Vec3;
  positions: Float64Array;
  rotations: Float64Array;
  localRotations: Float64Array;
}

/** Values at the start of the rig node buffer, and per bone (`RIG_NODES_HEADER`,
 * `RIG_NODE_STRIDE` in crates/footwork-wasm/src/lib.rs). */
export const RIG_NODES_HEADER = 23;
export const RIG_NODE_STRIDE = 8;

/** A user's rig bound to the characters of a simulation (`Footwork.builtinWithRig`). */
export interface RigSummary {
  /** The naming convention its bones were found by ("bone map" when a map gave them). */
  convention: string;
  bones: number;
  /** Leg rest length measured on the rig (the characters are sized to it), m. */
  legLength: number;
  /** Standing height (head joint above the soles), m. */
  height: number;
}

/** A character's rig pose as the rig file's nodes take it (`ff_rig_nodes`). */
export interface RigNodes {
  /** Metres per unit of the file's scene. */
  metresPerUnit: number;
  /** The bone whose translation moves. */
  hipsBone: number;
  /** Each bone's name, in the rig's order. */
  names: string[];
  /** glTF node of each bone (-1: none). */
  nodes: Int32Array;
  /** Each bone's rotation relative to its node's parent (x, y, z, w). */
  rotations: Float64Array;
  /** Each bone's translation relative to its node's parent, the file's unit. */
  translations: Float64Array;
  /** Soles, [left, right], world m: where the retargeting put them. */
  soles: [Vec3, Vec3];
  /** Balls of the feet (toe bones), [left, right], world m. */
  balls: [Vec3, Vec3];
  /** Ankle (foot) bones, [left, right], world m. */
  ankles: [Vec3, Vec3];
  /** The foot bones' indices, [left, right]. */
  footBones: [number, number];
}

export interface CharacterParams {
  spring: boolean;
  restitution: number;
  kneeBiasRate: number;
  friction: number;
  pullBias: boolean;
}

const v3 = (b: Float64Array, i: number): Vec3 => [b[i], b[i + 1], b[i + 2]];

/** The loaded WebAssembly module. */
export class Footwork {
  readonly ex: Exports;

  private constructor(instance: WebAssembly.Instance) {
    this.ex = instance.exports as unknown as Exports;
    const v = this.ex.ff_layout_version();
    if (v !== LAYOUT_VERSION) {
      throw new Error(`footwork.wasm layout ${v}, viewer expects ${LAYOUT_VERSION}`);
    }
    const codes = this.codes();
    if (JSON.stringify(codes) !== JSON.stringify(CODES)) {
      throw new Error(`footwork.wasm codes ${JSON.stringify(codes)}, viewer expects ${JSON.stringify(CODES)}`);
    }
  }

  /** The module's code tables (footwork_embed::codes), as `ff_codes` writes them. */
  codes(): unknown {
    this.ex.ff_codes();
    return JSON.parse(this.text());
  }

  /** Instantiates the module from its bytes (Node, or a fetched ArrayBuffer). */
  static async fromBytes(bytes: BufferSource): Promise<Footwork> {
    const { instance } = await WebAssembly.instantiate(bytes, {});
    return new Footwork(instance);
  }

  /** Fetches and instantiates the module (browser). */
  static async fromUrl(url: string): Promise<Footwork> {
    const res = await fetch(url);
    if (!res.ok) throw new Error(`fetch ${url}: ${res.status}`);
    return Footwork.fromBytes(await res.arrayBuffer());
  }

  /** The text buffer as a string. */
  text(): string {
    const p = this.ex.ff_text_ptr();
    const n = this.ex.ff_text_len();
    return new TextDecoder().decode(new Uint8Array(this.ex.memory.buffer, p, n));
  }

  private input(s: string): number {
    const bytes = new TextEncoder().encode(s);
    const p = this.ex.ff_input(bytes.length);
    new Uint8Array(this.ex.memory.buffer, p, bytes.length).set(bytes);
    return bytes.length;
  }

  /** Names of the built-in scenarios. */
  builtinNames(): string[] {
    this.ex.ff_builtin_names();
    return this.text()
      .split("\n")
      .filter((s) => s.length > 0);
  }

  /** A simulation of a built-in scenario. */
  builtin(name: string): Sim {
    const h = this.ex.ff_new_builtin(this.input(name));
    if (h === 0) throw new Error(`scenario ${name}: ${this.text()}`);
    return new Sim(this, h, name);
  }

  /** A simulation of a built-in scenario with a user's rig (the bytes of a .glb, a .gltf
   * with embedded buffers or a .bvh; `boneMap` a bone map's TOML text) on every character,
   * sized from it. Throws the rig module's message for a bad file or a rig missing bones. */
  builtinWithRig(name: string, rig: Uint8Array, boneMap = ""): { sim: Sim; rig: RigSummary } {
    const enc = new TextEncoder();
    const parts = [enc.encode(name), rig, enc.encode(boneMap)];
    const total = parts.reduce((n, p) => n + p.length, 0);
    let at = this.ex.ff_input(total);
    for (const p of parts) {
      new Uint8Array(this.ex.memory.buffer, at, p.length).set(p);
      at += p.length;
    }
    const h = this.ex.ff_new_builtin_rig(parts[0].length, parts[1].length, parts[2].length);
    if (h === 0) throw new Error(this.text());
    const kv = new Map(this.text().split("\n").map((l) => l.split("\t") as [string, string]));
    const summary: RigSummary = {
      convention: kv.get("convention") ?? "",
      bones: Number(kv.get("bones")),
      legLength: Number(kv.get("leg_m")),
      height: Number(kv.get("height_m")),
    };
    return { sim: new Sim(this, h, name), rig: summary };
  }

  /** A simulation of a scenario given as TOML text. */
  fromToml(text: string, name = "custom"): Sim {
    const h = this.ex.ff_new_toml(this.input(text));
    if (h === 0) throw new Error(`scenario: ${this.text()}`);
    return new Sim(this, h, name);
  }

  f64(ptr: number, len: number): Float64Array {
    // Copy: the view is invalidated when the memory grows.
    return new Float64Array(this.ex.memory.buffer, ptr, len).slice();
  }
}

/** One simulation (a handle into the module). */
export class Sim {
  readonly info: WorldInfo;

  constructor(
    private readonly ff: Footwork,
    private handle: number,
    readonly name: string,
  ) {
    this.info = this.readInfo();
  }

  private get ex(): Exports {
    return this.ff.ex;
  }

  private check(rc: number): void {
    if (rc !== 0) throw new Error(this.ff.text());
  }

  /** Frees the simulation. */
  free(): void {
    if (this.handle !== 0) this.ex.ff_free(this.handle);
    this.handle = 0;
  }

  /** Steps up to n fixed steps; returns how many were taken. */
  step(n = 1): number {
    return this.ex.ff_step(this.handle, n);
  }

  /** The scenario's length in steps. */
  stepCount(): number {
    return this.ex.ff_step_count(this.handle);
  }

  /** Character id's skeleton, or null if it has none. */
  skeleton(id: number): SkeletonInfo | null {
    const p = this.ex.ff_skeleton(this.handle, id);
    const b = this.ff.f64(p, this.ex.ff_scratch_len(this.handle));
    const names = this.ff.text().split("\n");
    const n = b.length / 6;
    if (n === 0) return null;
    const info: SkeletonInfo = { names, parents: [], radii: [], endSites: [] };
    for (let j = 0; j < n; j++) {
      info.parents.push(b[6 * j]);
      info.radii.push(b[6 * j + 1]);
      info.endSites.push(b[6 * j + 2] !== 0 ? v3(b, 6 * j + 3) : null);
    }
    return info;
  }

  /** Character id's current pose (footwork_anim::pose_from_frame), or null. */
  pose(id: number): PoseState | null {
    const p = this.ex.ff_pose(this.handle, id);
    const b = this.ff.f64(p, this.ex.ff_scratch_len(this.handle));
    const n = (b.length - 3) / 11;
    if (!(n > 0)) return null;
    const positions = new Float64Array(3 * n);
    const rotations = new Float64Array(4 * n);
    const localRotations = new Float64Array(4 * n);
    for (let j = 0; j < n; j++) {
      const o = 3 + 11 * j;
      positions.set(b.subarray(o, o + 3), 3 * j);
      rotations.set(b.subarray(o + 3, o + 7), 4 * j);
      localRotations.set(b.subarray(o + 7, o + 11), 4 * j);
    }
    return { root: v3(b, 0), positions, rotations, localRotations };
  }

  /** Character id's skinned body as GLB bytes (footwork_anim::to_glb), or null. */
  bodyGlb(id: number): Uint8Array | null {
    const p = this.ex.ff_body_glb(this.handle, id);
    if (p === 0) return null;
    return new Uint8Array(this.ex.memory.buffer, p, this.ex.ff_bytes_len()).slice();
  }

  /** Character id's rig pose as the file's nodes take it, or null without a rig. */
  rigNodes(id: number): RigNodes | null {
    const p = this.ex.ff_rig_nodes(this.handle, id);
    if (p === 0) return null;
    const b = this.ff.f64(p, this.ex.ff_scratch_len(this.handle));
    const names = this.ff.text().split("\n");
    const n = b[1];
    if (b.length !== RIG_NODES_HEADER + RIG_NODE_STRIDE * n) throw new Error(`rig node buffer of ${b.length} values for ${n} bones`);
    const nodes = new Int32Array(n);
    const rotations = new Float64Array(4 * n);
    const translations = new Float64Array(3 * n);
    for (let i = 0; i < n; i++) {
      const o = RIG_NODES_HEADER + RIG_NODE_STRIDE * i;
      nodes[i] = b[o];
      rotations.set(b.subarray(o + 1, o + 5), 4 * i);
      translations.set(b.subarray(o + 5, o + 8), 3 * i);
    }
    return {
      metresPerUnit: b[0],
      hipsBone: b[2],
      names,
      nodes,
      rotations,
      translations,
      soles: [v3(b, 3), v3(b, 6)],
      balls: [v3(b, 9), v3(b, 12)],
      ankles: [v3(b, 15), v3(b, 18)],
      footBones: [b[21], b[22]],
    };
  }

  /** The error that stopped the simulation, or null. */
  error(): string | null {
    return this.ex.ff_error(this.handle) > 0 ? this.ff.text() : null;
  }

  /** footwork_core::world_digest as 16 hex digits. */
  digest(): string {
    return BigInt.asUintN(64, this.ex.ff_digest(this.handle)).toString(16).padStart(16, "0");
  }

  /** The current state. */
  state(): WorldState {
    const p = this.ex.ff_state(this.handle);
    const b = this.ff.f64(p, this.ex.ff_state_len(this.handle));
    const nc = b[2];
    const np = b[3];
    const nb = b[4];
    const characters: CharacterState[] = [];
    let o = STATE_HEADER;
    for (let c = 0; c < nc; c++, o += CHAR_STRIDE) {
      const foot = (k: number): FootState => {
        const f = o + FOOT_OFFSET + k * FOOT_STRIDE;
        return {
          pos: v3(b, f),
          hip: v3(b, f + 3),
          contact: CONTACTS[b[f + 6]] ?? "flight",
          slipping: b[f + 7] !== 0,
          support: b[f + 8],
          yaw: b[f + 9],
          legLength: b[f + 10],
          normal: v3(b, f + 11),
          impulse: b[f + 14],
        };
      };
      const rope = (r: number): RopeState | null =>
        b[r] >= 0 ? { box: b[r], length: b[r + 1], tension: b[r + 2], end: v3(b, r + 3) } : null;
      const q = o + FOOT_OFFSET + 2 * FOOT_STRIDE;
      const feet: [FootState, FootState] = [foot(0), foot(1)];
      const controller = controllerState(b[o + CONTROLLER_OFFSET], b[o + CONTROLLER_OFFSET + 1], b[o + CONTROLLER_OFFSET + 2]);
      characters.push({
        com: v3(b, o),
        vel: v3(b, o + 3),
        orientation: [b[o + 6], b[o + 7], b[o + 8], b[o + 9]],
        angVel: v3(b, o + 10),
        feet,
        phase: PHASES[b[q]] ?? "flight",
        swingFoot: b[o + SWING_FOOT_OFFSET],
        gait: GAITS[b[o + GAIT_OFFSET]] ?? "standing",
        heading: b[q + 1],
        legRestLength: b[q + 2],
        steps: b[q + 3],
        slips: b[q + 4],
        fallTime: b[q + 5] >= 0 ? b[q + 5] : null,
        foothold: b[q + 9] !== 0 ? v3(b, q + 6) : null,
        desiredVel: v3(b, q + 10),
        goalReached: b[q + 13] !== 0,
        rope: rope(o + ROPE_OFFSET),
        controller,
        governed: governedState(b[o + GOVERNED_OFFSET], b[o + GOVERNED_OFFSET + 1], b[o + GOVERNED_OFFSET + 2]),
        bearing: bearingContacts(b, o, controller, feet),
      });
    }
    const planks: PlankState[] = [];
    for (let i = 0; i < np; i++, o += PLANK_STRIDE) {
      planks.push({ pos: v3(b, o), orientation: [b[o + 3], b[o + 4], b[o + 5], b[o + 6]] });
    }
    const boxes: BoxState[] = [];
    for (let i = 0; i < nb; i++, o += BOX_STRIDE) {
      boxes.push({ pos: v3(b, o), halfExtents: v3(b, o + 3) });
    }
    return { time: b[0], stepIndex: b[1], dt: b[5], stopped: b[6] !== 0, characters, planks, boxes };
  }

  /** Footstep events since the last call. */
  events(): FootstepEvent[] {
    const p = this.ex.ff_events(this.handle);
    const b = this.ff.f64(p, this.ex.ff_scratch_len(this.handle));
    const out: FootstepEvent[] = [];
    for (let o = 0; o + EVENT_STRIDE <= b.length; o += EVENT_STRIDE) {
      out.push({
        time: b[o],
        character: b[o + 1],
        foot: b[o + 2] === CODES.foot.left ? 0 : 1,
        kind: b[o + 3] === CODES.event_kind.touchdown ? "touchdown" : "lift_off",
        pos: v3(b, o + 4),
        support: b[o + 7],
      });
    }
    return out;
  }

  /** Terrain heights (no bridge) on a grid, x fastest. */
  heights(x0: number, z0: number, cell: number, nx: number, nz: number): Float64Array {
    const p = this.ex.ff_heights(this.handle, x0, z0, cell, nx, nz);
    return this.ff.f64(p, this.ex.ff_scratch_len(this.handle));
  }

  /** Walk at (vx, vz) m/s; (0, 0) stands. */
  setVelocity(id: number, vx: number, vz: number): void {
    this.check(this.ex.ff_set_velocity(this.handle, id, vx, vz));
  }

  /** Walk to the ground point (x, z). */
  setPath(id: number, x: number, z: number, speed: number): void {
    this.check(this.ex.ff_set_path(this.handle, id, x, z, speed));
  }

  /** Stand. */
  stand(id: number): void {
    this.check(this.ex.ff_stand(this.handle, id));
  }

  /** Push from now: force (N, world) for duration s at a point in the body frame. */
  push(id: number, force: Vec3, duration: number, pointBody: Vec3 = [0, 0, 0]): void {
    this.check(
      this.ex.ff_push(this.handle, id, force[0], force[1], force[2], duration, ...pointBody),
    );
  }

  /** A constant pull (N, world) from now; zero removes it. */
  setPull(id: number, force: Vec3): void {
    this.check(this.ex.ff_set_pull(this.handle, id, force[0], force[1], force[2]));
  }

  /** The interactive parameters of a character. */
  params(id: number): CharacterParams {
    const p = this.ex.ff_params(this.handle, id);
    if (p === 0) throw new Error(`no character ${id}`);
    const b = this.ff.f64(p, 5);
    return { spring: b[0] !== 0, restitution: b[1], kneeBiasRate: b[2], friction: b[3], pullBias: b[4] !== 0 };
  }

  /** Sets the interactive parameters (validated by the core; throws on error). */
  setParams(id: number, p: CharacterParams): void {
    this.check(
      this.ex.ff_set_params(
        this.handle,
        id,
        p.spring ? 1 : 0,
        p.restitution,
        p.kneeBiasRate,
        p.friction,
        p.pullBias ? 1 : 0,
      ),
    );
  }

  private readInfo(): WorldInfo {
    const p = this.ex.ff_info(this.handle);
    const b = this.ff.f64(p, this.ex.ff_info_len(this.handle));
    const pieceCount = b[3];
    const nc = b[9];
    let o = 10;
    const characters: CharacterInfo[] = [];
    for (let c = 0; c < nc; c++, o += 8) {
      characters.push({
        mass: b[o],
        legRestLength: b[o + 1],
        hipHalfWidth: b[o + 2],
        bodyHeight: b[o + 3],
        footLength: b[o + 4],
        footWidth: b[o + 5],
        orientedBody: b[o + 6] !== 0,
        maxSpeed: b[o + 7],
      });
    }
    const terrain: TerrainPiece[] = [];
    for (let i = 0; i < pieceCount; i++) {
      const kind = b[o];
      const n = b[o + 1];
      const a = Array.from(b.subarray(o + 2, o + 2 + n));
      o += 2 + n;
      switch (kind) {
        case 0:
          terrain.push({ kind: "flat", height: a[0] });
          break;
        case 1:
          terrain.push({ kind: "block", minX: a[0], minZ: a[1], maxX: a[2], maxZ: a[3], top: a[4] });
          break;
        case 2:
          terrain.push({
            kind: "ramp",
            startX: a[0],
            startZ: a[1],
            heading: a[2],
            angle: a[3],
            up: a[4],
            top: a[5],
            down: a[6],
          });
          break;
        case 3:
          terrain.push({
            kind: "stairs",
            startX: a[0],
            startZ: a[1],
            heading: a[2],
            rise: a[3],
            run: a[4],
            stepsUp: a[5],
            top: a[6],
            stepsDown: a[7],
          });
          break;
        case 4:
          terrain.push({ kind: "hills", amplitude: a[0], wavelength: a[1], offset: a[2] });
          break;
        case 5:
          terrain.push({
            kind: "grid",
            originX: a[0],
            originZ: a[1],
            cell: a[2],
            nx: a[3],
            nz: a[4],
            heights: a.slice(5),
          });
          break;
        default:
          terrain.push({ kind: "unknown" });
      }
    }
    return {
      dt: b[1],
      gravity: b[2],
      plankCount: b[4],
      boxCount: b[5],
      plankHalfExtents: v3(b, 6),
      characters,
      terrain,
    };
  }
}
