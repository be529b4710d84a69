// The interactive viewer: the footwork core (WebAssembly) stepped at its fixed dt with an
// accumulator, drawn with three.js with interpolation between the last two steps.
import * as THREE from "three";
import { OrbitControls } from "three/examples/jsm/controls/OrbitControls.js";
import {
  CODES,
  Footwork,
  Sim,
  type CharacterState,
  type ControllerState,
  type GovernedState,
  limitText,
  type Phase,
  type WorldState,
  type CharacterParams,
  type FootstepEvent,
  type Gait,
  type PoseState,
  type RigNodes,
  type RigSummary,
  type Vec3,
} from "./sim";
import { RigModel } from "./rig-view";
import { buildTerrain, Bodies, Ropes, type RopeInfo } from "./world-view";
import { BearingMarks, CharacterView, Footprints, type BearingInfo, type FootprintInfo } from "./character-view";
import { SpeedPlot } from "./plot";

/** Largest number of fixed steps per rendered frame (beyond it the simulation slows down). */
const MAX_STEPS_PER_FRAME = 25;
/** Impulse per metre of drag, N s / m, and its cap, N s: a short drag is a push the character
 * steps out of, a long one (past about 300 N s on 70 kg) knocks it down, and it gets up. */
const DRAG_IMPULSE_PER_M = 100;
const MAX_DRAG_IMPULSE = 400;
/** Pushes act over this long, s. */
const PUSH_DURATION = 0.1;
/** Speed the speed control starts at, m/s (a walk); the control reaches the selected
 * character's max_speed_mps, where the core's gait is running. */
const DEFAULT_COMMAND_SPEED = 1.2;

const $ = <T extends HTMLElement>(id: string): T => {
  const e = document.getElementById(id);
  if (!e) throw new Error(`#${id} missing`);
  return e as T;
};

interface DebugCharacter {
  com: Vec3;
  vel: Vec3;
  steps: number;
  slips: number;
  fallen: boolean;
  phase: Phase;
  swingFoot: number;
  gait: Gait;
  /** The commanded (desired) horizontal velocity, m/s. */
  desiredVel: Vec3;
  /** The gait controller's state, its detail and phase. */
  controller: ControllerState;
  /** The command governor's speed, limit and reason. */
  governed: GovernedState;
}

/** What the read-only debug hook `window.footwork` returns. */
interface DebugState {
  scenario: string;
  time: number;
  stepIndex: number;
  paused: boolean;
  error: string | null;
  touchdowns: number;
  pushes: number;
  /** The impulse of the last push the viewer gave, N s (0: none yet). */
  lastPushImpulse: number;
  timeScale: number;
  /** Characters drawn with the skinned body. */
  skinned: number;
  /** The selected character's interactive parameters. */
  params: CharacterParams | null;
  /** The speed control: the speed keys and clicks command, and its top (the selected
   * character's max_speed_mps), m/s. */
  commandSpeed: number;
  maxCommandSpeed: number;
  /** Speed of the last command the viewer gave the selected character (keys, click), m/s;
   * 0 for stand, null before any (the scenario's own commands). */
  lastCommandSpeed: number | null;
  characters: DebugCharacter[];
  /** The boxes (bottom centre, half extents), current step. */
  boxes: { pos: Vec3; halfExtents: Vec3 }[];
}

/** A character on the user's rig, as drawn in the last frame. */
interface DebugRigCharacter {
  /** Each bone's world position as drawn (null: a bone without a node), m. */
  bones: (Vec3 | null)[];
  /** The soles, balls and ankles where the retargeting put them (wasm), m. */
  soles: [Vec3, Vec3];
  balls: [Vec3, Vec3];
  ankles: [Vec3, Vec3];
  /** The ankle (foot) bones as drawn, m. */
  drawnAnkles: [Vec3 | null, Vec3 | null];
  /** The simulated feet: contact point and contact state. */
  feet: { pos: Vec3; contact: string }[];
  /** The skinned vertices as drawn: bounding box, count, and the lowest one within
   * `SOLE_SEARCH_RADIUS_M` of each foot's midpoint (ankle to ball), m. */
  mesh: { min: Vec3; max: Vec3; vertices: number; lowestUnderFeet: (number | null)[] };
}

/** The user's rig as the viewer holds it. */
interface DebugRig {
  /** The rig file loaded (null: footwork's own body). */
  file: string | null;
  /** The bone map file given with it. */
  boneMap: string | null;
  /** The message shown for the last file refused. */
  error: string | null;
  /** A file being read or parsed. */
  loading: boolean;
  /** Files (or pairs of rig and bone map) taken or refused so far. */
  attempts: number;
  summary: RigSummary | null;
  names: string[];
  characters: DebugRigCharacter[];
}

/** Skinned vertices this close (m, horizontally) to a foot's midpoint between ankle and ball
 * count as under that foot (a foot is about 0.25 m long). */
const SOLE_SEARCH_RADIUS_M = 0.1;

/** What the drawn scene holds, as drawn (interpolated) in the last frame. */
interface DebugScene {
  ropes: RopeInfo[];
  footprints: FootprintInfo[];
  /** The hands, knees and feet drawn bearing weight while a character is down. */
  bearing: BearingInfo[];
  /** The drawn plank poses and the planks' half extents. */
  planks: { pos: Vec3; quaternion: [number, number, number, number] }[];
  plankHalfExtents: Vec3;
}

declare global {
  interface Window {
    footwork?: {
      ready: boolean;
      scenarios: string[];
      state(): DebugState;
      /** Screen (client) coordinates of a character's CoM. */
      screenPos(id: number): { x: number; y: number };
      /** Screen (client) coordinates of a world point. */
      project(p: Vec3): { x: number; y: number };
      /** Ropes, footprints and planks as drawn. */
      scene(): DebugScene;
      /** The user's rig, as drawn. */
      rig(): DebugRig;
    };
  }
}

class App {
  private readonly renderer: THREE.WebGLRenderer;
  private readonly scene = new THREE.Scene();
  private readonly camera: THREE.PerspectiveCamera;
  private readonly controls: OrbitControls;
  private readonly plot: SpeedPlot;
  private readonly raycaster = new THREE.Raycaster();
  private readonly sun: THREE.DirectionalLight;

  private sim!: Sim;
  private prev!: WorldState;
  private cur!: WorldState;
  private prevPoses: (PoseState | null)[] = [];
  private curPoses: (PoseState | null)[] = [];
  private prevRig: (RigNodes | null)[] = [];
  private curRig: (RigNodes | null)[] = [];
  /** The user's character file (and bone map), read and parsed; null: footwork's body. */
  private rig: { file: string; bytes: Uint8Array; boneMap: string; mapFile: string | null; model: RigModel; summary: RigSummary } | null = null;
  private rigError: string | null = null;
  private rigLoading = false;
  private rigAttempts = 0;
  private worldGroup = new THREE.Group();
  private terrain = new THREE.Group();
  private bodies!: Bodies;
  private ropes!: Ropes;
  private views: CharacterView[] = [];
  private footprints!: Footprints;
  private bearing = new BearingMarks();
  private target = new THREE.Mesh(
    new THREE.RingGeometry(0.18, 0.25, 32).rotateX(-Math.PI / 2),
    new THREE.MeshBasicMaterial({ color: 0xffd34d }),
  );
  private arrow = new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(), 1, 0xff6a3d, 0.2, 0.12);

  private acc = 0;
  private last = performance.now();
  private paused = false;
  private timeScale = 1;
  private selected = 0;
  private touchdowns = 0;
  private pushes = 0;
  private lastPushImpulse = 0;
  private error: string | null = null;
  private keys = new Set<string>();
  private keyDriven = false;
  /** See `DebugState.lastCommandSpeed`. */
  private lastCommandSpeed: number | null = null;
  private drag: { id: number; plane: THREE.Plane; start: THREE.Vector3; now: THREE.Vector3 } | null = null;
  private down: { x: number; y: number; t: number } | null = null;
  /** The last push, drawn as an arrow at the CoM for a moment (wall-clock ms). */
  private lastPush: { id: number; dir: THREE.Vector3; length: number; until: number } | null = null;

  constructor(
    private readonly ff: Footwork,
    private scenario: string,
  ) {
    const view = $("view");
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
    this.renderer.shadowMap.enabled = true;
    this.renderer.shadowMap.type = THREE.PCFShadowMap;
    view.appendChild(this.renderer.domElement);
    this.camera = new THREE.PerspectiveCamera(50, 1, 0.05, 400);
    this.camera.position.set(4, 3, -4);
    this.scene.background = new THREE.Color(0xaec6d8);
    this.scene.fog = new THREE.Fog(0xaec6d8, 25, 60);
    this.scene.add(new THREE.HemisphereLight(0xdfefff, 0x4a4438, 1.6));
    this.sun = new THREE.DirectionalLight(0xffffff, 2.0);
    this.sun.castShadow = true;
    this.sun.shadow.mapSize.set(1024, 1024);
    const sc = this.sun.shadow.camera;
    sc.left = sc.bottom = -8;
    sc.right = sc.top = 8;
    sc.far = 40;
    this.scene.add(this.sun, this.sun.target, this.worldGroup);
    this.target.visible = false;
    this.arrow.visible = false;
    this.scene.add(this.target, this.arrow);

    // Our pointer handler runs before OrbitControls' (capture phase, registered first).
    const el = this.renderer.domElement;
    el.addEventListener("pointerdown", (e) => this.onPointerDown(e), { capture: true });
    this.controls = new OrbitControls(this.camera, el);
    this.controls.enableDamping = true;
    this.controls.maxPolarAngle = Math.PI * 0.49;
    this.controls.minDistance = 1.5;
    this.controls.maxDistance = 40;
    window.addEventListener("pointermove", (e) => this.onPointerMove(e));
    window.addEventListener("pointerup", (e) => this.onPointerUp(e));
    window.addEventListener("keydown", (e) => this.onKey(e, true));
    window.addEventListener("keyup", (e) => this.onKey(e, false));
    window.addEventListener("blur", () => {
      this.keys.clear();
      this.applyKeys();
    });
    window.addEventListener("resize", () => this.resize());
    this.plot = new SpeedPlot($<HTMLCanvasElement>("plot"));
    this.setupPanel();
    this.load(scenario);
    this.resize();
    requestAnimationFrame((t) => this.frame(t));
  }

  // ---- scenario lifecycle ----

  /** Loads built-in scenario `name`, on the user's rig if one is loaded (a rig the scenario
   * cannot take is dropped, with its message shown). */
  private load(name: string): void {
    let sim: Sim | null = null;
    if (this.rig) {
      try {
        sim = this.ff.builtinWithRig(name, this.rig.bytes, this.rig.boneMap).sim;
      } catch (e) {
        this.showRigError(`${this.rig.file}: ${errorText(e)}`);
        this.rig = null;
      }
    }
    this.install(name, sim ?? this.ff.builtin(name));
  }

  /** Draws and runs `sim` (of built-in scenario `name`) in place of the current one. */
  private install(name: string, sim: Sim): void {
    this.sim?.free();
    this.views.forEach((v) => v.dispose());
    this.ropes?.dispose();
    this.bearing.dispose();
    this.worldGroup.clear();
    this.scenario = name;
    this.sim = sim;
    this.cur = this.sim.state();
    this.prev = this.cur;
    this.acc = 0;
    this.touchdowns = 0;
    this.pushes = 0;
    this.lastPushImpulse = 0;
    this.error = null;
    this.selected = 0;
    this.keyDriven = false;
    this.lastCommandSpeed = null;
    this.target.visible = false;
    this.lastPush = null;
    const info = this.sim.info;
    const c0 = this.cur.characters[0];
    const focus = new THREE.Vector3(...(c0 ? c0.com : ([0, 0, 0] as Vec3)));
    this.terrain = buildTerrain(this.sim, info, focus);
    this.bodies = new Bodies(info, this.cur);
    this.ropes = new Ropes(this.cur);
    this.views = info.characters.map((ci, i) => {
      const v = new CharacterView(ci, i);
      const sk = this.sim.skeleton(i);
      if (sk) {
        v.setSkeleton(sk, i);
        const glb = this.sim.bodyGlb(i);
        const sim = this.sim;
        if (glb) {
          v.setSkinnedBody(glb, sk).catch((e: unknown) => {
            // The posed skeleton stays drawn.
            if (this.sim === sim) $("status").textContent = `skinned body unavailable: ${String(e)}`;
          });
        }
      }
      if (this.rig) v.setRigBody(this.rig.model.instance());
      return v;
    });
    this.curPoses = this.poses();
    this.prevPoses = this.curPoses;
    this.curRig = this.rigPoses();
    this.prevRig = this.curRig;
    this.showRigInfo();
    const ci0 = info.characters[0];
    this.footprints = new Footprints(
      ci0?.footLength ?? 0.2,
      Math.max(ci0?.footWidth ?? 0.08, 0.06),
      this.bodies.plankMeshes(),
    );
    this.worldGroup.add(
      this.terrain,
      this.bodies.group,
      this.ropes.group,
      this.footprints.group,
      this.bearing.group,
      ...this.views.map((v) => v.group),
    );
    this.controls.target.copy(focus);
    this.camera.position.copy(focus).add(new THREE.Vector3(3.5, 2.2, -4.5));
    this.plot.clear();
    this.syncPanelFromSim();
    $("status").textContent = "";
    const sel = $<HTMLSelectElement>("scenario");
    sel.value = name;
  }

  private setupPanel(): void {
    const sel = $<HTMLSelectElement>("scenario");
    for (const n of this.ff.builtinNames()) sel.add(new Option(n, n));
    sel.addEventListener("change", () => this.load(sel.value));
    $("reset").addEventListener("click", () => this.load(this.scenario));
    $("pause").addEventListener("click", () => this.togglePause());
    $("step").addEventListener("click", () => this.singleStep());
    const ts = $<HTMLSelectElement>("timescale");
    ts.addEventListener("change", () => (this.timeScale = Number(ts.value)));
    $("randompush").addEventListener("click", () => this.randomPush());
    for (const id of ["friction", "restitution", "kneebias"]) {
      $(id).addEventListener("input", () => this.applyParams());
    }
    for (const id of ["bias"]) $(id).addEventListener("change", () => this.applyParams());
    for (const r of document.querySelectorAll<HTMLInputElement>("input[name=leg]")) {
      r.addEventListener("change", () => this.applyParams());
    }
    for (const id of ["pullx", "pullz"]) $(id).addEventListener("input", () => this.applyPull());
    const picker = $<HTMLInputElement>("character-file");
    $("character-pick").addEventListener("click", () => picker.click());
    picker.addEventListener("change", () => {
      const files = [...(picker.files ?? [])];
      picker.value = "";
      void this.useFiles(files);
    });
    $("character-default").addEventListener("click", () => this.dropRig());
    // A file dropped anywhere on the page.
    window.addEventListener("dragover", (e) => {
      e.preventDefault();
      document.body.classList.add("dropping");
    });
    window.addEventListener("dragleave", (e) => {
      if (e.relatedTarget === null) document.body.classList.remove("dropping");
    });
    window.addEventListener("drop", (e) => {
      e.preventDefault();
      document.body.classList.remove("dropping");
      void this.useFiles([...(e.dataTransfer?.files ?? [])]);
    });
    $("cmdspeed").addEventListener("input", () => {
      this.showSliderValues();
      if (this.keyDriven) this.applyKeys();
    });
  }

  /** The speed keys and clicks command, m/s (the speed control). */
  private commandSpeed(): number {
    return Number($<HTMLInputElement>("cmdspeed").value);
  }

  /** Lets the speed control reach the selected character's top speed (max_speed_mps, 3 m/s
   * by default: a run), keeping its value within it. */
  private syncSpeedControl(): void {
    const control = $<HTMLInputElement>("cmdspeed");
    const top = this.sim.info.characters[this.selected]?.maxSpeed ?? DEFAULT_COMMAND_SPEED;
    control.max = String(top);
    control.value = String(Math.min(DEFAULT_COMMAND_SPEED, top));
  }

  private syncPanelFromSim(): void {
    if (this.cur.characters.length === 0) return;
    this.syncSpeedControl();
    const p = this.sim.params(this.selected);
    $<HTMLInputElement>("friction").value = String(p.friction);
    $<HTMLInputElement>("restitution").value = String(p.restitution);
    $<HTMLInputElement>("kneebias").value = String(p.kneeBiasRate);
    $<HTMLInputElement>("bias").checked = p.pullBias;
    for (const r of document.querySelectorAll<HTMLInputElement>("input[name=leg]")) {
      r.checked = r.value === (p.spring ? "spring" : "impulse");
    }
    $<HTMLInputElement>("pullx").value = "0";
    $<HTMLInputElement>("pullz").value = "0";
    this.showSliderValues();
  }

  private showSliderValues(): void {
    for (const id of ["friction", "restitution", "kneebias", "pullx", "pullz"]) {
      $(`${id}-out`).textContent = $<HTMLInputElement>(id).value;
    }
    $("cmdspeed-out").textContent = this.commandSpeed().toFixed(1);
    const spring = document.querySelector<HTMLInputElement>("input[name=leg][value=spring]")?.checked ?? false;
    $<HTMLInputElement>("restitution").disabled = spring;
    $<HTMLInputElement>("kneebias").disabled = spring;
  }

  private applyParams(): void {
    this.showSliderValues();
    const p: CharacterParams = {
      spring: document.querySelector<HTMLInputElement>("input[name=leg][value=spring]")?.checked ?? false,
      restitution: Number($<HTMLInputElement>("restitution").value),
      kneeBiasRate: Number($<HTMLInputElement>("kneebias").value),
      friction: Number($<HTMLInputElement>("friction").value),
      pullBias: $<HTMLInputElement>("bias").checked,
    };
    for (let id = 0; id < this.cur.characters.length; id++) this.guard(() => this.sim.setParams(id, p));
  }

  private applyPull(): void {
    this.showSliderValues();
    const f: Vec3 = [Number($<HTMLInputElement>("pullx").value), 0, Number($<HTMLInputElement>("pullz").value)];
    this.guard(() => this.sim.setPull(this.selected, f));
  }

  private guard(f: () => void): void {
    try {
      f();
    } catch (e) {
      $("status").textContent = String(e instanceof Error ? e.message : e);
    }
  }

  private togglePause(): void {
    this.paused = !this.paused;
    $("pause").textContent = this.paused ? "Play" : "Pause";
  }

  private singleStep(): void {
    if (!this.paused) this.togglePause();
    this.advance(1);
    this.acc = 0;
  }

  private randomPush(): void {
    if (this.cur.characters.length === 0) return;
    const a = Math.random() * 2 * Math.PI;
    const j = 40 + Math.random() * 50;
    const f = j / PUSH_DURATION;
    this.push(this.selected, [Math.sin(a) * f, 0, Math.cos(a) * f]);
  }

  private push(id: number, force: Vec3): void {
    this.guard(() => {
      this.sim.push(id, force, PUSH_DURATION);
      this.pushes++;
      const d = new THREE.Vector3(...force);
      const impulse = d.length() * PUSH_DURATION;
      this.lastPushImpulse = impulse;
      this.lastPush = { id, dir: d.normalize(), length: 0.3 + impulse / DRAG_IMPULSE_PER_M, until: performance.now() + 700 };
    });
  }

  // ---- simulation ----

  private advance(n: number): void {
    if (n <= 0 || this.error) return;
    // With planks, one step at a time: a footprint on a plank goes into that plank's frame
    // as it was before the step of the touchdown (the pose the core anchors the foot in).
    const stride = this.cur.planks.length > 0 ? 1 : Math.max(n - 1, 1);
    let before = this.cur;
    let beforePoses = this.curPoses;
    let beforeRig = this.curRig;
    for (let left = n; left > 1; ) {
      const k = Math.min(stride, left - 1);
      this.sim.step(k);
      left -= k;
      const s = this.sim.state();
      this.footprintsFrom(this.sim.events(), before, s);
      before = s;
      if (left === 1) {
        beforePoses = this.poses();
        beforeRig = this.rigPoses();
      }
    }
    this.prev = before;
    this.prevPoses = beforePoses;
    this.prevRig = beforeRig;
    this.sim.step(1);
    this.cur = this.sim.state();
    this.curPoses = this.poses();
    this.curRig = this.rigPoses();
    this.footprintsFrom(this.sim.events(), before, this.cur);
    if (this.cur.stopped) {
      this.error = this.sim.error();
      $("status").textContent = `simulation stopped: ${this.error ?? "error"}`;
    }
    const c = this.cur.characters[this.selected];
    if (c) this.plot.add(this.cur.time, Math.hypot(c.vel[0], c.vel[2]), Math.hypot(c.desiredVel[0], c.desiredVel[2]));
  }

  /** Footprints of the touchdowns among `events`, stepped from `before` to `after`. */
  private footprintsFrom(events: FootstepEvent[], before: WorldState, after: WorldState): void {
    for (const e of events) {
      if (e.kind !== "touchdown") continue;
      this.touchdowns++;
      const yaw = after.characters[e.character]?.feet[e.foot].yaw ?? 0;
      this.footprints.add(e.pos, yaw, e.foot, e.support, before.planks[e.support]);
    }
  }

  private poses(): (PoseState | null)[] {
    return this.cur.characters.map((_, i) => this.sim.pose(i));
  }

  /** Each character's rig pose (empty without a rig). */
  private rigPoses(): (RigNodes | null)[] {
    if (!this.rig) return [];
    return this.cur.characters.map((_, i) => this.sim.rigNodes(i));
  }

  // ---- the user's character ----

  /** Reads dropped or picked files: a rig (.glb, .gltf with embedded buffers) and a bone
   * map (.toml), either or both (a bone map alone applies to the rig already loaded). */
  private async useFiles(files: File[]): Promise<void> {
    const map = files.find((f) => f.name.toLowerCase().endsWith(".toml")) ?? null;
    const rigFile = files.find((f) => f !== map) ?? null;
    if (!rigFile && !map) return;
    this.rigLoading = true;
    try {
      if (!rigFile && !this.rig) {
        this.showRigError(`${map?.name}: a bone map goes with a character: drop it together with the .glb`);
        return;
      }
      const boneMap = map ? await map.text() : rigFile ? "" : (this.rig?.boneMap ?? "");
      const mapFile = map ? map.name : rigFile ? null : (this.rig?.mapFile ?? null);
      const file = rigFile?.name ?? this.rig?.file ?? "";
      const bytes = rigFile ? new Uint8Array(await rigFile.arrayBuffer()) : (this.rig?.bytes ?? new Uint8Array());
      await this.useRig(file, bytes, boneMap, mapFile);
    } finally {
      this.rigLoading = false;
      this.rigAttempts++;
    }
  }

  /** Loads the character at `url` (and the bone map at `mapUrl`), as `?character=` asks
   * (`make demo CHARACTER=hero.glb` serves the file beside the page). */
  async useUrls(url: string, mapUrl: string | null): Promise<void> {
    this.rigLoading = true;
    const name = (u: string) => u.split("/").pop() ?? u;
    try {
      const get = async (u: string) => {
        const res = await fetch(u);
        if (!res.ok) throw new Error(`${u}: HTTP ${res.status}`);
        return new Uint8Array(await res.arrayBuffer());
      };
      const bytes = await get(url);
      const map = mapUrl ? new TextDecoder().decode(await get(mapUrl)) : "";
      await this.useRig(name(url), bytes, map, mapUrl ? name(mapUrl) : null);
    } catch (e) {
      this.showRigError(errorText(e));
    } finally {
      this.rigLoading = false;
      this.rigAttempts++;
    }
  }

  /** Restarts the scenario on the rig of `bytes` (file name `file`), or shows why not and
   * keeps what runs. */
  private async useRig(file: string, bytes: Uint8Array, boneMap: string, mapFile: string | null): Promise<void> {
    let made: { sim: Sim; rig: RigSummary };
    try {
      made = this.ff.builtinWithRig(this.scenario, bytes, boneMap);
    } catch (e) {
      const where = mapFile ? `${file} with ${mapFile}` : file;
      const message = errorText(e);
      // The rig module names the CLI's flag; here the bone map is a file dropped with the rig.
      const here = message.includes("--bone-map") ? "; here: drop the .toml together with the .glb" : "";
      this.showRigError(`${where}: ${message}${here}`);
      return;
    }
    if (bytes.length >= 9 && new TextDecoder().decode(bytes.subarray(0, 9)) === "HIERARCHY") {
      made.sim.free();
      this.showRigError(`${file}: a BVH is a skeleton without a mesh: the viewer draws a glTF character (.glb, or .gltf with its buffers embedded)`);
      return;
    }
    let model: RigModel;
    try {
      model = await RigModel.parse(bytes);
    } catch (e) {
      made.sim.free();
      this.showRigError(`${file}: three.js cannot draw it: ${errorText(e)}`);
      return;
    }
    this.rig = { file, bytes, boneMap, mapFile, model, summary: made.rig };
    this.rigError = null;
    $("character-error").textContent = "";
    this.install(this.scenario, made.sim);
  }

  /** Back to footwork's own body. */
  private dropRig(): void {
    if (!this.rig) return;
    this.rig = null;
    this.load(this.scenario);
  }

  private showRigError(message: string): void {
    this.rigError = message;
    $("character-error").textContent = message;
  }

  private showRigInfo(): void {
    const r = this.rig;
    $("character-info").textContent = r
      ? `${r.file}${r.mapFile ? ` (bones from ${r.mapFile})` : ""}: ${r.summary.convention}, ${r.summary.bones} bones, ` +
        `${r.summary.height.toFixed(2)} m tall, leg ${r.summary.legLength.toFixed(2)} m`
      : "footwork's own body";
    $<HTMLButtonElement>("character-default").disabled = r === null;
  }

  private frame(now: number): void {
    const dtReal = Math.min((now - this.last) / 1000, MAX_STEPS_PER_FRAME * this.cur.dt);
    this.last = now;
    const dt = this.cur.dt;
    if (!this.paused) {
      this.acc += dtReal * this.timeScale;
      let n = Math.floor(this.acc / dt);
      this.acc -= n * dt;
      if (n > MAX_STEPS_PER_FRAME) n = MAX_STEPS_PER_FRAME;
      this.advance(n);
    }
    const alpha = this.paused ? 1 : Math.min(this.acc / dt, 1);
    this.draw(alpha);
    requestAnimationFrame((t) => this.frame(t));
  }

  private draw(alpha: number): void {
    this.bodies.update(this.prev, this.cur, alpha);
    this.ropes.update(this.prev, this.cur, alpha);
    // Weight-bearing contacts do not move while they bear weight: drawn where they are now.
    this.bearing.update(this.cur.characters);
    this.views.forEach((v, i) => {
      const a = this.prev.characters[i] ?? this.cur.characters[i];
      v.update(a, this.cur.characters[i], alpha);
      v.updatePose(this.prevPoses[i] ?? null, this.curPoses[i] ?? null, alpha);
      v.updateRig(this.prevRig[i] ?? null, this.curRig[i] ?? null, alpha);
    });
    const sel = this.views[this.selected];
    if (sel) {
      // Follow the selected character, keeping the user's orbit offset.
      const goal = sel.comPos.clone();
      const delta = goal.sub(this.controls.target).multiplyScalar(0.08);
      this.controls.target.add(delta);
      this.camera.position.add(delta);
      this.sun.position.copy(sel.comPos).add(new THREE.Vector3(4, 9, -3));
      this.sun.target.position.copy(sel.comPos);
    }
    if (this.drag) {
      const d = this.drag.now.clone().sub(this.drag.start);
      d.y = 0;
      const len = d.length();
      this.arrow.visible = len > 0.02;
      if (len > 0.02) {
        this.arrow.position.copy(sel?.comPos ?? this.drag.start);
        this.arrow.setDirection(d.clone().normalize());
        this.arrow.setLength(Math.min(len, MAX_DRAG_IMPULSE / DRAG_IMPULSE_PER_M), 0.2, 0.12);
      }
    } else if (this.lastPush && performance.now() < this.lastPush.until && this.views[this.lastPush.id]) {
      const p = this.lastPush;
      this.arrow.visible = true;
      this.arrow.position.copy(this.views[p.id].comPos).addScaledVector(p.dir, -p.length);
      this.arrow.setDirection(p.dir);
      this.arrow.setLength(p.length, 0.2, 0.12);
    } else {
      this.arrow.visible = false;
      this.lastPush = null;
    }
    const c = this.cur.characters[this.selected];
    if (c?.goalReached) this.target.visible = false;
    this.controls.update();
    this.renderer.render(this.scene, this.camera);
    this.plot.draw();
    this.readout();
  }

  private readout(): void {
    const c = this.cur.characters[this.selected];
    const falls = this.cur.characters.filter((x) => x.fallTime !== null).length;
    $("r-time").textContent = `${this.cur.time.toFixed(2)} s (step ${this.cur.stepIndex})`;
    $("r-speed").textContent = c ? `${Math.hypot(c.vel[0], c.vel[2]).toFixed(2)} m/s` : "-";
    $("r-steps").textContent = c ? String(c.steps) : "-";
    $("r-slips").textContent = c ? String(c.slips) : "-";
    $("r-falls").textContent = `${falls} of ${this.cur.characters.length}`;
    $("r-phase").textContent = c ? phaseText(c) : "-";
    $("r-gait").textContent = c ? c.gait : "-";
    $("r-state").textContent = c ? stateText(c.controller) : "-";
    $("r-limit").textContent = c ? limitText(c.governed) : "-";
  }

  private resize(): void {
    const view = $("view");
    const w = Math.max(view.clientWidth, 1);
    const h = Math.max(view.clientHeight, 1);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
  }

  // ---- pointer and keys ----

  private ndc(e: { clientX: number; clientY: number }): THREE.Vector2 {
    const r = this.renderer.domElement.getBoundingClientRect();
    return new THREE.Vector2(((e.clientX - r.left) / r.width) * 2 - 1, -((e.clientY - r.top) / r.height) * 2 + 1);
  }

  private onPointerDown(e: PointerEvent): void {
    if (e.button !== 0) return;
    this.raycaster.setFromCamera(this.ndc(e), this.camera);
    const grabbables = this.views.flatMap((v) => v.grabbables);
    const hit = this.raycaster.intersectObjects(grabbables, false)[0];
    if (hit) {
      const id = hit.object.userData.character as number;
      this.selected = id;
      const com = this.views[id].comPos;
      const plane = new THREE.Plane(new THREE.Vector3(0, 1, 0), -com.y);
      const p = new THREE.Vector3();
      if (this.raycaster.ray.intersectPlane(plane, p)) {
        this.drag = { id, plane, start: p.clone(), now: p.clone() };
        e.stopImmediatePropagation();
        e.preventDefault();
        return;
      }
    }
    this.down = { x: e.clientX, y: e.clientY, t: performance.now() };
  }

  private onPointerMove(e: PointerEvent): void {
    if (!this.drag) return;
    this.raycaster.setFromCamera(this.ndc(e), this.camera);
    this.raycaster.ray.intersectPlane(this.drag.plane, this.drag.now);
  }

  private onPointerUp(e: PointerEvent): void {
    if (this.drag) {
      const d = this.drag.now.clone().sub(this.drag.start);
      d.y = 0;
      const j = Math.min(d.length() * DRAG_IMPULSE_PER_M, MAX_DRAG_IMPULSE);
      if (j > 1) {
        const f = d.normalize().multiplyScalar(j / PUSH_DURATION);
        this.push(this.drag.id, [f.x, 0, f.z]);
      }
      this.drag = null;
      return;
    }
    const down = this.down;
    this.down = null;
    if (!down || Math.hypot(e.clientX - down.x, e.clientY - down.y) > 5 || performance.now() - down.t > 600) return;
    // A click on the ground: walk there.
    this.raycaster.setFromCamera(this.ndc(e), this.camera);
    const hit = this.raycaster.intersectObjects([this.terrain, ...this.bodies.pickables()], true)[0];
    if (!hit || this.cur.characters.length === 0) return;
    const p = hit.point;
    this.guard(() => {
      this.sim.setPath(this.selected, p.x, p.z, this.commandSpeed());
      this.lastCommandSpeed = this.commandSpeed();
      this.keyDriven = false;
      this.target.position.set(p.x, p.y + 0.01, p.z);
      this.target.visible = true;
    });
  }

  private onKey(e: KeyboardEvent, down: boolean): void {
    if (e.target instanceof HTMLInputElement || e.target instanceof HTMLSelectElement) {
      if (e.key !== " ") return;
    }
    const k = e.key.toLowerCase();
    if (down && k === " ") {
      this.togglePause();
      e.preventDefault();
      return;
    }
    if (down && k === ".") return this.singleStep();
    if (down && k === "r") return this.load(this.scenario);
    const steer = ["w", "a", "s", "d", "arrowup", "arrowdown", "arrowleft", "arrowright", "shift"];
    if (!steer.includes(k)) return;
    e.preventDefault();
    if (down) this.keys.add(k);
    else this.keys.delete(k);
    this.applyKeys();
  }

  private applyKeys(): void {
    if (this.cur.characters.length === 0) return;
    const k = this.keys;
    const fwd = (k.has("w") || k.has("arrowup") ? 1 : 0) - (k.has("s") || k.has("arrowdown") ? 1 : 0);
    const right = (k.has("d") || k.has("arrowright") ? 1 : 0) - (k.has("a") || k.has("arrowleft") ? 1 : 0);
    if (fwd === 0 && right === 0) {
      if (this.keyDriven) {
        this.guard(() => this.sim.stand(this.selected));
        this.lastCommandSpeed = 0;
      }
      this.keyDriven = false;
      return;
    }
    // Relative to the camera's horizontal view direction.
    const f = new THREE.Vector3();
    this.camera.getWorldDirection(f);
    f.y = 0;
    f.normalize();
    const r = new THREE.Vector3().crossVectors(f, new THREE.Vector3(0, 1, 0));
    const v = f.multiplyScalar(fwd).add(r.multiplyScalar(right)).normalize();
    // Shift: the character's top speed (a run at the default 3 m/s).
    const speed = k.has("shift") ? Number($<HTMLInputElement>("cmdspeed").max) : this.commandSpeed();
    this.guard(() => {
      this.sim.setVelocity(this.selected, v.x * speed, v.z * speed);
      this.lastCommandSpeed = speed;
    });
    this.keyDriven = true;
    this.target.visible = false;
  }

  // ---- debug hook (read-only, for tests) ----

  debugState(): DebugState {
    return {
      scenario: this.scenario,
      time: this.cur.time,
      stepIndex: this.cur.stepIndex,
      paused: this.paused,
      error: this.error,
      touchdowns: this.touchdowns,
      pushes: this.pushes,
      lastPushImpulse: this.lastPushImpulse,
      timeScale: this.timeScale,
      skinned: this.views.filter((v) => v.hasSkinnedBody()).length,
      params: this.cur.characters.length > 0 ? this.sim.params(this.selected) : null,
      commandSpeed: this.commandSpeed(),
      maxCommandSpeed: Number($<HTMLInputElement>("cmdspeed").max),
      lastCommandSpeed: this.lastCommandSpeed,
      characters: this.cur.characters.map((c) => ({
        com: [...c.com] as Vec3,
        vel: [...c.vel] as Vec3,
        steps: c.steps,
        slips: c.slips,
        fallen: c.fallTime !== null,
        phase: c.phase,
        swingFoot: c.swingFoot,
        gait: c.gait,
        desiredVel: [...c.desiredVel] as Vec3,
        controller: { ...c.controller },
        governed: { ...c.governed },
      })),
      boxes: this.cur.boxes.map((b) => ({ pos: [...b.pos] as Vec3, halfExtents: [...b.halfExtents] as Vec3 })),
    };
  }

  debugScene(): DebugScene {
    return {
      ropes: this.ropes.info(this.cur),
      footprints: this.footprints.info(),
      bearing: this.bearing.info(),
      planks: this.bodies.plankMeshes().map((m) => ({
        pos: [m.position.x, m.position.y, m.position.z] as Vec3,
        quaternion: [m.quaternion.x, m.quaternion.y, m.quaternion.z, m.quaternion.w] as [number, number, number, number],
      })),
      plankHalfExtents: [...this.sim.info.plankHalfExtents] as Vec3,
    };
  }

  debugRig(): DebugRig {
    const names = this.curRig.find((r) => r)?.names ?? [];
    return {
      file: this.rig?.file ?? null,
      boneMap: this.rig?.mapFile ?? null,
      error: this.rigError,
      loading: this.rigLoading,
      attempts: this.rigAttempts,
      summary: this.rig?.summary ?? null,
      names,
      characters: this.views.flatMap((v, i) => {
        const r = this.curRig[i];
        const body = v.rig;
        if (!r || !body) return [];
        const mid = r.ankles.map((a, k) => a.map((x, c) => 0.5 * (x + r.balls[k][c])) as Vec3);
        const mesh = body.skinnedExtent(mid, SOLE_SEARCH_RADIUS_M);
        return [
          {
            bones: r.names.map((_, b) => body.boneWorld(b)),
            soles: r.soles,
            balls: r.balls,
            ankles: r.ankles,
            drawnAnkles: [body.boneWorld(r.footBones[0]), body.boneWorld(r.footBones[1])],
            feet: this.cur.characters[i].feet.map((f) => ({ pos: [...f.pos] as Vec3, contact: f.contact })),
            mesh: { min: mesh.min, max: mesh.max, vertices: mesh.vertices, lowestUnderFeet: mesh.lowestNear },
          },
        ];
      }),
    };
  }

  project(p: Vec3): { x: number; y: number } {
    const v = new THREE.Vector3(...p).project(this.camera);
    const r = this.renderer.domElement.getBoundingClientRect();
    return { x: r.left + ((v.x + 1) / 2) * r.width, y: r.top + ((1 - v.y) / 2) * r.height };
  }

  screenPos(id: number): { x: number; y: number } {
    const v = this.views[id];
    if (!v) throw new Error(`no character ${id}`);
    const c = v.comPos;
    return this.project([c.x, c.y, c.z]);
  }
}

async function main(): Promise<void> {
  const ff = await Footwork.fromUrl("footwork.wasm");
  const names = ff.builtinNames();
  const want = new URLSearchParams(location.search).get("scenario");
  const first = want && names.includes(want) ? want : names[0];
  if (!first) throw new Error("no built-in scenarios");
  const app = new App(ff, first);
  const character = new URLSearchParams(location.search).get("character");
  if (character) void app.useUrls(character, new URLSearchParams(location.search).get("bone_map"));
  window.footwork = Object.freeze({
    ready: true,
    scenarios: [...names],
    state: () => app.debugState(),
    screenPos: (id: number) => app.screenPos(id),
    project: (p: Vec3) => app.project(p),
    scene: () => app.debugScene(),
    rig: () => app.debugRig(),
  });
}

main().catch((e: unknown) => {
  const s = document.getElementById("status");
  if (s) s.textContent = `failed to start: ${String(e)}`;
  console.error(e);
});

/** An error's message. */
function errorText(e: unknown): string {
  return e instanceof Error ? e.message : String(e);
}

/** The readout's state: the controller's state with its detail ("falling forward", "lying
 * face down", "getting up: push up") and, while down, its phase (progress through the fall,
 * the lying or the get-up stage). */
function stateText(c: ControllerState): string {
  const words = (s: string): string => s.replace(/_/g, " ");
  if (c.detail === null) return words(c.state);
  const sep = c.state === "getting_up" ? ": " : " ";
  return `${words(c.state)}${sep}${words(c.detail)} (phase ${c.phase.toFixed(2)})`;
}

/** The readout's phase: a step whose foot is still down is the double support that starts a
 * walking step (that trailing foot pushes off, then swings). */
function phaseText(c: Pick<CharacterState, "phase" | "swingFoot" | "feet">): string {
  const foot = c.feet[c.swingFoot];
  if (c.phase === "stepping" && foot) {
    const side = c.swingFoot === CODES.foot.left ? "left" : "right";
    return foot.contact === "stance" ? `double support (${side} pushes off)` : `stepping (${side} swings)`;
  }
  return c.phase;
}
