// three.js objects for the static terrain, the bridge's planks and the boxes.
import * as THREE from "three";
import type { Sim, WorldInfo, WorldState, TerrainPiece, PlankState, BoxState, Vec3 } from "./sim";

/** Half-size of the drawn extent of infinite pieces (flat ground, ramps, stairs), m. */
const EXTENT = 40;

const groundMat = new THREE.MeshStandardMaterial({ color: 0x6f7a68, roughness: 0.95 });
const blockMat = new THREE.MeshStandardMaterial({ color: 0x8d8477, roughness: 0.9 });
const stairMat = new THREE.MeshStandardMaterial({ color: 0x9c9285, roughness: 0.85 });
const hillMat = new THREE.MeshStandardMaterial({ color: 0x71815f, roughness: 0.95, flatShading: false });
const plankMat = new THREE.MeshStandardMaterial({ color: 0x9a6b3f, roughness: 0.8 });
const boxMat = new THREE.MeshStandardMaterial({ color: 0xb08a4a, roughness: 0.7 });

/** Rotation about +Y for a heading (0 = +Z, pi/2 = +X), as in the core. */
function headingQuat(heading: number): THREE.Quaternion {
  return new THREE.Quaternion().setFromAxisAngle(new THREE.Vector3(0, 1, 0), heading);
}

/** A box spanning [y0, y1] vertically, centred at (x, z) in the heading frame. */
function slab(
  mat: THREE.Material,
  width: number,
  depth: number,
  y0: number,
  y1: number,
): THREE.Mesh {
  const h = Math.max(y1 - y0, 0.001);
  const m = new THREE.Mesh(new THREE.BoxGeometry(width, h, depth), mat);
  m.position.y = (y0 + y1) / 2;
  m.castShadow = true;
  m.receiveShadow = true;
  return m;
}

function heightfield(
  heights: ArrayLike<number>,
  x0: number,
  z0: number,
  cell: number,
  nx: number,
  nz: number,
  mat: THREE.Material,
): THREE.Mesh {
  const g = new THREE.PlaneGeometry((nx - 1) * cell, (nz - 1) * cell, nx - 1, nz - 1);
  // PlaneGeometry lies in XY with rows from +Y down; lay it in XZ with rows along +Z.
  g.rotateX(-Math.PI / 2);
  const pos = g.attributes.position as THREE.BufferAttribute;
  for (let j = 0; j < nz; j++) {
    for (let i = 0; i < nx; i++) {
      const k = j * nx + i;
      pos.setXYZ(k, x0 + i * cell, Math.max(heights[k], -50), z0 + j * cell);
    }
  }
  g.computeVertexNormals();
  const m = new THREE.Mesh(g, mat);
  m.receiveShadow = true;
  return m;
}

/** The static terrain as a group of solids whose union's top is the terrain's height
 * (the terrain is the maximum of its pieces, so drawing every piece as a solid from below
 * shows exactly that maximum). */
export function buildTerrain(sim: Sim, info: WorldInfo, focus: THREE.Vector3): THREE.Group {
  const group = new THREE.Group();
  group.name = "terrain";
  const flats = info.terrain.filter((p) => p.kind === "flat").map((p) => (p as { height: number }).height);
  const floor = flats.length > 0 ? Math.min(...flats) : null;
  const bottomFor = (top: number): number => (floor !== null ? Math.min(floor, top) - 0.02 : top - 3);
  const needSampled = info.terrain.length === 0 ? false : info.terrain.some((p) => p.kind === "unknown");

  if (info.terrain.length === 0) {
    addFlat(group, 0, focus);
  }
  for (const p of info.terrain) addPiece(group, p, bottomFor, focus, sim);
  if (needSampled) {
    const cell = 0.1;
    const n = 201;
    const x0 = focus.x - (n - 1) * cell * 0.5;
    const z0 = focus.z - (n - 1) * cell * 0.5;
    group.add(heightfield(sim.heights(x0, z0, cell, n, n), x0, z0, cell, n, n, hillMat));
  }
  return group;
}

function addFlat(group: THREE.Group, height: number, focus: THREE.Vector3): void {
  const g = new THREE.PlaneGeometry(2 * EXTENT, 2 * EXTENT);
  g.rotateX(-Math.PI / 2);
  const m = new THREE.Mesh(g, groundMat);
  m.position.set(focus.x, height, focus.z);
  m.receiveShadow = true;
  group.add(m);
  const grid = new THREE.GridHelper(2 * EXTENT, 2 * EXTENT, 0x4f5848, 0x616d59);
  grid.position.set(Math.round(focus.x), height + 0.002, Math.round(focus.z));
  // Lines are hit within a 1 m threshold: the grid must not catch the clicks meant for the
  // ground under it.
  grid.raycast = () => {};
  group.add(grid);
}

function addPiece(
  group: THREE.Group,
  p: TerrainPiece,
  bottomFor: (top: number) => number,
  focus: THREE.Vector3,
  sim: Sim,
): void {
  switch (p.kind) {
    case "flat":
      addFlat(group, p.height, focus);
      break;
    case "block": {
      const m = slab(blockMat, p.maxX - p.minX, p.maxZ - p.minZ, bottomFor(p.top), p.top);
      m.position.x = (p.minX + p.maxX) / 2;
      m.position.z = (p.minZ + p.maxZ) / 2;
      group.add(m);
      break;
    }
    case "stairs": {
      const frame = new THREE.Group();
      frame.position.set(p.startX, 0, p.startZ);
      frame.quaternion.copy(headingQuat(p.heading));
      const topH = p.stepsUp * p.rise;
      const bottom = bottomFor(p.rise);
      for (let k = 0; k < p.stepsUp; k++) {
        const m = slab(stairMat, 2 * EXTENT, p.run, bottom, (k + 1) * p.rise);
        m.position.z = (k + 0.5) * p.run;
        frame.add(m);
      }
      const upLen = p.stepsUp * p.run;
      if (p.top > 0) {
        const m = slab(stairMat, 2 * EXTENT, p.top, bottom, topH);
        m.position.z = upLen + p.top / 2;
        frame.add(m);
      }
      for (let k = 0; k < p.stepsDown; k++) {
        const h = topH - (k + 1) * p.rise;
        if (h <= bottom) break;
        const m = slab(stairMat, 2 * EXTENT, p.run, bottom, h);
        m.position.z = upLen + p.top + (k + 0.5) * p.run;
        frame.add(m);
      }
      group.add(frame);
      break;
    }
    case "ramp": {
      // Profile in the (s, y) plane along the uphill heading, extruded sideways.
      const slope = Math.tan(p.angle);
      const top = slope * p.up;
      const bottom = bottomFor(0);
      const shape = new THREE.Shape();
      shape.moveTo(0, bottom);
      shape.lineTo(0, 0);
      shape.lineTo(p.up, top);
      shape.lineTo(p.up + p.top, top);
      shape.lineTo(p.up + p.top + p.down, top - slope * p.down);
      shape.lineTo(p.up + p.top + p.down, bottom);
      shape.closePath();
      const g = new THREE.ExtrudeGeometry(shape, { depth: 2 * EXTENT, bevelEnabled: false });
      // Shape x -> along s (+Z of the heading frame), shape y -> up, extrusion -> across.
      g.translate(0, 0, -EXTENT);
      g.rotateY(-Math.PI / 2);
      const m = new THREE.Mesh(g, blockMat);
      m.castShadow = true;
      m.receiveShadow = true;
      const frame = new THREE.Group();
      frame.position.set(p.startX, 0, p.startZ);
      frame.quaternion.copy(headingQuat(p.heading));
      frame.add(m);
      group.add(frame);
      break;
    }
    case "hills": {
      const cell = Math.min(0.1, p.wavelength / 16);
      const n = Math.min(401, Math.ceil((2 * 12) / cell) + 1);
      const x0 = focus.x - ((n - 1) * cell) / 2;
      const z0 = focus.z - ((n - 1) * cell) / 2;
      const hs = new Float64Array(n * n);
      const k = (2 * Math.PI) / p.wavelength;
      for (let j = 0; j < n; j++)
        for (let i = 0; i < n; i++)
          hs[j * n + i] = p.offset + p.amplitude * Math.sin(k * (x0 + i * cell)) * Math.sin(k * (z0 + j * cell));
      group.add(heightfield(hs, x0, z0, cell, n, n, hillMat));
      break;
    }
    case "grid": {
      group.add(heightfield(p.heights, p.originX, p.originZ, p.cell, p.nx, p.nz, hillMat));
      break;
    }
    case "unknown":
      void sim;
      break;
  }
}

/** Meshes for the planks and boxes, updated from interpolated states. */
export class Bodies {
  readonly group = new THREE.Group();
  private planks: THREE.Mesh[] = [];
  private boxes: THREE.Mesh[] = [];

  constructor(info: WorldInfo, state: WorldState) {
    const h = info.plankHalfExtents;
    for (let i = 0; i < state.planks.length; i++) {
      const m = new THREE.Mesh(new THREE.BoxGeometry(2 * h[0], 2 * h[1], 2 * h[2]), plankMat);
      m.castShadow = true;
      m.receiveShadow = true;
      m.name = `plank-${i}`;
      this.planks.push(m);
      this.group.add(m);
    }
    for (const b of state.boxes) {
      const e = b.halfExtents;
      const m = new THREE.Mesh(new THREE.BoxGeometry(2 * e[0], 2 * e[1], 2 * e[2]), boxMat);
      m.castShadow = true;
      this.boxes.push(m);
      this.group.add(m);
    }
  }

  /** Meshes the pointer can click to walk on. */
  pickables(): THREE.Object3D[] {
    return this.planks;
  }

  /** The plank meshes, in plank order (posed by update; footprints ride on them). */
  plankMeshes(): readonly THREE.Object3D[] {
    return this.planks;
  }

  update(prev: WorldState, cur: WorldState, alpha: number): void {
    const qa = new THREE.Quaternion();
    const qb = new THREE.Quaternion();
    this.planks.forEach((m, i) => {
      const a: PlankState = prev.planks[i] ?? cur.planks[i];
      const b: PlankState = cur.planks[i];
      m.position.set(...a.pos).lerp(new THREE.Vector3(...b.pos), alpha);
      qa.set(...a.orientation);
      qb.set(...b.orientation);
      m.quaternion.slerpQuaternions(qa, qb, alpha);
    });
    this.boxes.forEach((m, i) => {
      const a: BoxState = prev.boxes[i] ?? cur.boxes[i];
      const b: BoxState = cur.boxes[i];
      m.position.set(...a.pos).lerp(new THREE.Vector3(...b.pos), alpha);
      m.position.y += b.halfExtents[1];
    });
  }
}

/** Points of a drawn rope (a straight line when taut, a sag when slack). */
const ROPE_POINTS = 17;
const ROPE_TAUT = 0x2b1a0c;
const ROPE_SLACK = 0xc8a46a;

/** A rope as the test hook reports it (as drawn). */
export interface RopeInfo {
  character: number;
  box: number;
  /** The character's end (its interpolated CoM) and the box's end. */
  from: Vec3;
  to: Vec3;
  taut: boolean;
  tension: number;
  color: number;
}

/** The ropes tying characters to boxes: a line from the character's CoM to the point where the
 * core attaches the rope to the box (both interpolated as the bodies are), dark and straight
 * while taut, light and sagging to its rest length while slack. */
export class Ropes {
  readonly group = new THREE.Group();
  private lines: (THREE.Line | null)[] = [];
  private taut: boolean[] = [];

  constructor(state: WorldState) {
    this.lines = state.characters.map((c, i) => {
      if (!c.rope) return null;
      const g = new THREE.BufferGeometry();
      g.setAttribute("position", new THREE.BufferAttribute(new Float32Array(3 * ROPE_POINTS), 3));
      const line = new THREE.Line(g, new THREE.LineBasicMaterial({ color: ROPE_TAUT }));
      line.name = `rope-${i}`;
      line.frustumCulled = false;
      line.raycast = () => {};
      this.group.add(line);
      return line;
    });
    this.taut = this.lines.map(() => false);
  }

  update(prev: WorldState, cur: WorldState, alpha: number): void {
    const from = new THREE.Vector3();
    const to = new THREE.Vector3();
    const p = new THREE.Vector3();
    this.lines.forEach((line, i) => {
      if (!line) return;
      const b = cur.characters[i];
      const a = prev.characters[i] ?? b;
      const rb = b?.rope;
      line.visible = !!rb;
      if (!b || !rb) return;
      const ra = a.rope ?? rb;
      from.set(...a.com).lerp(p.set(...b.com), alpha);
      to.set(...ra.end).lerp(p.set(...rb.end), alpha);
      const taut = rb.tension > 0;
      this.taut[i] = taut;
      (line.material as THREE.LineBasicMaterial).color.setHex(taut ? ROPE_TAUT : ROPE_SLACK);
      // Slack: a parabola hanging so its length is about the rest length
      // (length of a shallow parabola: d + 8 s^2 / (3 d)).
      const d = from.distanceTo(to);
      const sag = !taut && d > 1e-6 && d < rb.length ? Math.sqrt((3 * d * (rb.length - d)) / 8) : 0;
      const pos = line.geometry.attributes.position as THREE.BufferAttribute;
      for (let k = 0; k < ROPE_POINTS; k++) {
        const u = k / (ROPE_POINTS - 1);
        p.lerpVectors(from, to, u);
        p.y -= 4 * sag * u * (1 - u);
        pos.setXYZ(k, p.x, p.y, p.z);
      }
      // The ends exactly (not through the lerp's rounding).
      pos.setXYZ(0, from.x, from.y, from.z);
      pos.setXYZ(ROPE_POINTS - 1, to.x, to.y, to.z);
      pos.needsUpdate = true;
    });
  }

  /** The drawn ropes. */
  info(cur: WorldState): RopeInfo[] {
    const out: RopeInfo[] = [];
    this.lines.forEach((line, i) => {
      const r = cur.characters[i]?.rope;
      if (!line || !line.visible || !r) return;
      const pos = line.geometry.attributes.position as THREE.BufferAttribute;
      const n = ROPE_POINTS - 1;
      out.push({
        character: i,
        box: r.box,
        from: [pos.getX(0), pos.getY(0), pos.getZ(0)],
        to: [pos.getX(n), pos.getY(n), pos.getZ(n)],
        taut: this.taut[i],
        tension: r.tension,
        color: (line.material as THREE.LineBasicMaterial).color.getHex(),
      });
    });
    return out;
  }

  dispose(): void {
    for (const l of this.lines) l?.geometry.dispose();
  }
}
