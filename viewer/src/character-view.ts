// A character drawn as the model sees it: the pendulum body (an oriented box around the
// CoM), its two legs as lines from hip to foot contact, the feet, the planned foothold.
import * as THREE from "three";
import { GLTFLoader } from "three/examples/jsm/loaders/GLTFLoader.js";
import { CODES } from "./codes";
import type { BearingContact, CharacterInfo, CharacterState, PlankState, PoseState, RigNodes, SkeletonInfo, Vec3 } from "./sim";
import type { RigBody } from "./rig-view";

const COLORS = {
  stance: 0x4cd07d,
  swing: 0x5aa9ff,
  flight: 0xd0d0d0,
  slipping: 0xff4d4d,
};

function lerp3(a: Vec3, b: Vec3, t: number): THREE.Vector3 {
  return new THREE.Vector3(a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t, a[2] + (b[2] - a[2]) * t);
}

const UP = new THREE.Vector3(0, 1, 0);
const unitCylinder = new THREE.CylinderGeometry(1, 1, 1, 12);
const unitSphere = new THREE.SphereGeometry(1, 16, 10);

/** The body of footwork_anim's skeleton: a sphere per joint and a cylinder per bone, posed
 * from the world transforms of pose_from_frame (interpolated between two steps). */
class SkeletonBody {
  readonly group = new THREE.Group();
  readonly meshes: THREE.Mesh[] = [];
  private joints: THREE.Mesh[] = [];
  private bones: { mesh: THREE.Mesh; from: number; to: number | null; end: THREE.Vector3 | null }[] = [];
  private pos: THREE.Vector3[] = [];
  private rot: THREE.Quaternion[] = [];

  constructor(
    private readonly info: SkeletonInfo,
    mat: THREE.Material,
    jointMat: THREE.Material,
  ) {
    const n = info.parents.length;
    for (let j = 0; j < n; j++) {
      const r = info.radii[j];
      const m = new THREE.Mesh(unitSphere, jointMat);
      m.scale.setScalar(r * 1.05);
      m.castShadow = true;
      this.joints.push(m);
      this.pos.push(new THREE.Vector3());
      this.rot.push(new THREE.Quaternion());
      const p = info.parents[j];
      if (p >= 0) this.bones.push({ mesh: new THREE.Mesh(unitCylinder, mat), from: p, to: j, end: null });
      const e = info.endSites[j];
      if (e) this.bones.push({ mesh: new THREE.Mesh(unitCylinder, mat), from: j, to: null, end: new THREE.Vector3(...e) });
    }
    for (const b of this.bones) b.mesh.castShadow = true;
    this.meshes.push(...this.joints, ...this.bones.map((b) => b.mesh));
    this.group.add(...this.meshes);
  }

  update(a: PoseState, b: PoseState, t: number): void {
    const qa = new THREE.Quaternion();
    const qb = new THREE.Quaternion();
    for (let j = 0; j < this.joints.length; j++) {
      const i3 = 3 * j;
      const i4 = 4 * j;
      this.pos[j].set(
        a.positions[i3] + (b.positions[i3] - a.positions[i3]) * t,
        a.positions[i3 + 1] + (b.positions[i3 + 1] - a.positions[i3 + 1]) * t,
        a.positions[i3 + 2] + (b.positions[i3 + 2] - a.positions[i3 + 2]) * t,
      );
      qa.set(a.rotations[i4], a.rotations[i4 + 1], a.rotations[i4 + 2], a.rotations[i4 + 3]);
      qb.set(b.rotations[i4], b.rotations[i4 + 1], b.rotations[i4 + 2], b.rotations[i4 + 3]);
      this.rot[j].slerpQuaternions(qa, qb, t);
      this.joints[j].position.copy(this.pos[j]);
    }
    const dir = new THREE.Vector3();
    const to = new THREE.Vector3();
    for (const bone of this.bones) {
      const from = this.pos[bone.from];
      if (bone.to !== null) to.copy(this.pos[bone.to]);
      else to.copy(bone.end ?? new THREE.Vector3()).applyQuaternion(this.rot[bone.from]).add(from);
      dir.subVectors(to, from);
      const len = dir.length();
      const r = this.info.radii[bone.from] * 0.8;
      bone.mesh.visible = len > 1e-4;
      if (!bone.mesh.visible) continue;
      bone.mesh.position.addVectors(from, to).multiplyScalar(0.5);
      bone.mesh.quaternion.setFromUnitVectors(UP, dir.divideScalar(len));
      bone.mesh.scale.set(r, len, r);
    }
  }
}

/** footwork-anim's skinned body (the GLB a CLI report shows), its bones driven by the
 * pose's local rotations and root translation (interpolated between two steps). */
class SkinnedBody {
  readonly group = new THREE.Group();
  /** Bone of each skeleton joint (by name), or null if the GLB lacks it. */
  private bones: (THREE.Object3D | null)[] = [];
  private root: THREE.Object3D | null = null;

  static load(glb: Uint8Array, names: string[]): Promise<SkinnedBody> {
    return new Promise((ok, fail) => {
      const buf = glb.buffer.slice(glb.byteOffset, glb.byteOffset + glb.byteLength) as ArrayBuffer;
      try {
        new GLTFLoader().parse(buf, "", (gltf) => ok(new SkinnedBody(gltf.scene, names)), fail);
      } catch (e) {
        fail(e);
      }
    });
  }

  private constructor(scene: THREE.Group, names: string[]) {
    let mesh: THREE.SkinnedMesh | null = null;
    scene.traverse((o) => {
      if (!mesh && o instanceof THREE.SkinnedMesh) mesh = o;
    });
    const body = mesh as THREE.SkinnedMesh | null;
    if (!body) throw new Error("the body GLB has no skinned mesh");
    const byName = new Map(body.skeleton.bones.map((b) => [b.name, b] as const));
    this.bones = names.map((n) => byName.get(n) ?? null);
    this.root = this.bones[0] ?? null;
    // Keep the character only: the exporter's ground goes, the viewer draws the world.
    for (const child of [...scene.children]) {
      let keep = child === body;
      child.traverse((o) => {
        if (o === body || o instanceof THREE.Bone) keep = true;
      });
      if (!keep) scene.remove(child);
    }
    body.frustumCulled = false;
    body.castShadow = true;
    this.group.add(scene);
  }

  update(a: PoseState, b: PoseState, t: number): void {
    const qa = new THREE.Quaternion();
    const qb = new THREE.Quaternion();
    this.bones.forEach((bone, j) => {
      if (!bone) return;
      const i = 4 * j;
      qa.set(a.localRotations[i], a.localRotations[i + 1], a.localRotations[i + 2], a.localRotations[i + 3]);
      qb.set(b.localRotations[i], b.localRotations[i + 1], b.localRotations[i + 2], b.localRotations[i + 3]);
      bone.quaternion.slerpQuaternions(qa, qb, t);
    });
    this.root?.position.set(
      a.root[0] + (b.root[0] - a.root[0]) * t,
      a.root[1] + (b.root[1] - a.root[1]) * t,
      a.root[2] + (b.root[2] - a.root[2]) * t,
    );
  }
}

export class CharacterView {
  readonly group = new THREE.Group();
  /** Meshes the pointer grabs to push. */
  readonly grabbables: THREE.Object3D[] = [];
  private body: THREE.Mesh;
  private head: THREE.Mesh;
  private com: THREE.Mesh;
  private legs: THREE.LineSegments;
  private legColors: THREE.BufferAttribute;
  private feet: THREE.Mesh[] = [];
  private foothold: THREE.Mesh;
  private bodyMat: THREE.MeshStandardMaterial;
  private readonly hue: number;
  /** Interpolated CoM of the last update. */
  readonly comPos = new THREE.Vector3();
  private skeleton: SkeletonBody | null = null;
  private skinned: SkinnedBody | null = null;
  /** The user's rig, drawn instead of the skinned body when set. */
  rig: RigBody | null = null;

  constructor(info: CharacterInfo, index: number) {
    this.group.name = `character-${index}`;
    const hue = (0.58 + index * 0.17) % 1;
    this.hue = hue;
    this.bodyMat = new THREE.MeshStandardMaterial({
      color: new THREE.Color().setHSL(hue, 0.45, 0.55),
      roughness: 0.6,
    });
    const h = info.bodyHeight;
    this.body = new THREE.Mesh(new THREE.BoxGeometry(0.35, h, 0.2), this.bodyMat);
    this.body.castShadow = true;
    this.head = new THREE.Mesh(new THREE.SphereGeometry(0.11, 20, 14), this.bodyMat);
    this.head.position.y = h / 2 + 0.14;
    this.head.castShadow = true;
    // A nose on the head shows the facing (+Z of the body frame).
    const nose = new THREE.Mesh(new THREE.ConeGeometry(0.035, 0.08, 10), this.bodyMat);
    nose.rotation.x = Math.PI / 2;
    nose.position.set(0, 0, 0.12);
    this.head.add(nose);
    this.body.add(this.head);
    this.com = new THREE.Mesh(
      new THREE.SphereGeometry(0.05, 12, 8),
      new THREE.MeshBasicMaterial({ color: 0xffd34d, depthTest: false }),
    );
    this.com.renderOrder = 2;
    this.group.add(this.body, this.com);

    const g = new THREE.BufferGeometry();
    g.setAttribute("position", new THREE.BufferAttribute(new Float32Array(12), 3));
    this.legColors = new THREE.BufferAttribute(new Float32Array(12), 3);
    g.setAttribute("color", this.legColors);
    this.legs = new THREE.LineSegments(g, new THREE.LineBasicMaterial({ vertexColors: true }));
    this.legs.frustumCulled = false;
    this.group.add(this.legs);

    for (let k = 0; k < 2; k++) {
      const foot = new THREE.Mesh(
        new THREE.BoxGeometry(info.footWidth, 0.04, info.footLength),
        new THREE.MeshStandardMaterial({ color: 0x30343a, roughness: 0.7 }),
      );
      foot.castShadow = true;
      this.feet.push(foot);
      this.group.add(foot);
    }
    this.foothold = new THREE.Mesh(
      new THREE.RingGeometry(0.06, 0.09, 24).rotateX(-Math.PI / 2),
      new THREE.MeshBasicMaterial({ color: 0x5aa9ff, transparent: true, opacity: 0.8 }),
    );
    this.group.add(this.foothold);
    this.grabbables.push(this.body, this.head);
    for (const m of this.grabbables) m.userData.character = index;
  }

  /** Draws footwork_anim's posed skeleton as the body (the pendulum's legs stay drawn as
   * lines over it, the box body and feet hide). */
  setSkeleton(info: SkeletonInfo, index: number): void {
    const jointMat = new THREE.MeshStandardMaterial({ color: 0x2f3540, roughness: 0.6 });
    this.skeleton = new SkeletonBody(info, this.bodyMat, jointMat);
    this.group.add(this.skeleton.group);
    this.body.visible = false;
    for (const f of this.feet) f.visible = false;
    this.grabbables.length = 0;
    this.grabbables.push(...this.skeleton.meshes);
    for (const m of this.grabbables) m.userData.character = index;
    // Legs as lines drawn over the body.
    (this.legs.material as THREE.LineBasicMaterial).depthTest = false;
    this.legs.renderOrder = 3;
  }

  /** Replaces the drawn skeleton by the skinned body of `glb` (its joints named as in
   * `info`); the skeleton's meshes stay as invisible pick targets. */
  async setSkinnedBody(glb: Uint8Array, info: SkeletonInfo): Promise<void> {
    const body = await SkinnedBody.load(glb, info.names);
    this.skinned = body;
    this.group.add(body.group);
    body.group.visible = this.rig === null;
    const hidden = new THREE.MeshBasicMaterial({ visible: false });
    for (const m of this.skeleton?.meshes ?? []) {
      m.material = hidden;
      m.castShadow = false;
    }
  }

  /** Whether the skinned body is drawn. */
  hasSkinnedBody(): boolean {
    return this.skinned !== null && this.rig === null;
  }

  /** Draws the user's rig instead of footwork's body (the skeleton's meshes stay as
   * invisible pick targets: the pose they follow is the rig's size). */
  setRigBody(body: RigBody): void {
    this.rig = body;
    this.group.add(body.group);
    if (this.skinned) this.skinned.group.visible = false;
    const hidden = new THREE.MeshBasicMaterial({ visible: false });
    for (const m of this.skeleton?.meshes ?? []) {
      m.material = hidden;
      m.castShadow = false;
    }
  }

  /** Poses the user's rig (no-op without one). */
  updateRig(a: RigNodes | null, b: RigNodes | null, t: number): void {
    if (b) this.rig?.update(a ?? b, b, t);
  }

  /** Poses the skeleton and skinned bodies (no-op without them). */
  updatePose(a: PoseState | null, b: PoseState | null, t: number): void {
    if (!b) return;
    this.skeleton?.update(a ?? b, b, t);
    this.skinned?.update(a ?? b, b, t);
  }

  update(a: CharacterState, b: CharacterState, t: number): void {
    const com = lerp3(a.com, b.com, t);
    this.comPos.copy(com);
    const q = new THREE.Quaternion()
      .set(...a.orientation)
      .slerp(new THREE.Quaternion().set(...b.orientation), t);
    this.body.position.copy(com);
    this.body.quaternion.copy(q);
    this.com.position.copy(com);
    this.bodyMat.color.setHSL(this.hue, b.fallTime !== null ? 0.08 : 0.45, 0.55);

    const pos = this.legs.geometry.attributes.position as THREE.BufferAttribute;
    for (let k = 0; k < 2; k++) {
      const fa = a.feet[k];
      const fb = b.feet[k];
      const hip = lerp3(fa.hip, fb.hip, t);
      const foot = lerp3(fa.pos, fb.pos, t);
      pos.setXYZ(2 * k, hip.x, hip.y, hip.z);
      pos.setXYZ(2 * k + 1, foot.x, foot.y, foot.z);
      const c = new THREE.Color(fb.slipping ? COLORS.slipping : COLORS[fb.contact]);
      this.legColors.setXYZ(2 * k, c.r, c.g, c.b);
      this.legColors.setXYZ(2 * k + 1, c.r, c.g, c.b);
      const m = this.feet[k];
      m.position.set(foot.x, foot.y + 0.02, foot.z);
      m.rotation.set(0, fb.yaw, 0);
    }
    pos.needsUpdate = true;
    this.legColors.needsUpdate = true;
    if (b.foothold) {
      this.foothold.visible = true;
      this.foothold.position.set(b.foothold[0], b.foothold[1] + 0.005, b.foothold[2]);
    } else {
      this.foothold.visible = false;
    }
  }

  dispose(): void {
    this.group.traverse((o) => {
      if (o instanceof THREE.Mesh || o instanceof THREE.LineSegments) o.geometry.dispose();
    });
  }
}

/** A footprint as the test hook reports it. */
export interface FootprintInfo {
  /** Serial number (touchdowns drawn since the scenario loaded). */
  id: number;
  /** -1 the ground, k plank k. */
  support: number;
  /** Position in the support's frame (the world for the ground). */
  local: Vec3;
  /** Position in the world as drawn. */
  world: Vec3;
}

const noRaycast = (): void => {};

/** Footprints left at touchdowns (the most recent `max`). A footprint on plank k is a child of
 * that plank's mesh, placed in the plank's frame as it was when the foot touched down (where
 * the core anchors the foot), so it rides with the plank. */
export class Footprints {
  readonly group = new THREE.Group();
  private next = 0;
  private count = 0;
  private readonly marks: { mesh: THREE.Mesh; id: number; support: number }[] = [];

  constructor(
    private readonly footLength: number,
    private readonly footWidth: number,
    /** The plank meshes, posed every frame (see Bodies). */
    private readonly planks: readonly THREE.Object3D[] = [],
    private readonly max = 160,
  ) {}

  /** A footprint at `pos` (world) facing `yaw`; `support` -1 the ground, k plank k, whose
   * pose `plank` is the one it had when the foot touched down. */
  add(pos: Vec3, yaw: number, foot: 0 | 1, support: number = CODES.support.ground, plank?: PlankState): void {
    let mark = this.marks[this.next];
    if (!mark) {
      const mesh = new THREE.Mesh(
        new THREE.PlaneGeometry(this.footWidth, this.footLength).rotateX(-Math.PI / 2),
        new THREE.MeshBasicMaterial({ color: 0x222222, transparent: true, opacity: 0.45, depthWrite: false }),
      );
      // Clicks go to the ground or the plank under it.
      mesh.raycast = noRaycast;
      mark = { mesh, id: 0, support: CODES.support.ground };
      this.marks.push(mark);
    }
    const m = mark.mesh;
    (m.material as THREE.MeshBasicMaterial).color.setHex(foot === CODES.foot.left ? 0x3a2a1a : 0x1a2a3a);
    const yawQ = new THREE.Quaternion().setFromAxisAngle(UP, yaw);
    const mesh = support >= 0 && plank ? this.planks[support] : undefined;
    if (mesh && plank) {
      // Into the plank's frame: local = q^-1 (pos - p), then lifted off its top face.
      const inv = new THREE.Quaternion(...plank.orientation).invert();
      m.position.set(pos[0] - plank.pos[0], pos[1] - plank.pos[1], pos[2] - plank.pos[2]).applyQuaternion(inv);
      m.position.y += 0.004;
      m.quaternion.multiplyQuaternions(inv, yawQ);
      mesh.add(m);
      mark.support = support;
    } else {
      m.position.set(pos[0], pos[1] + 0.004, pos[2]);
      m.quaternion.copy(yawQ);
      this.group.add(m);
      mark.support = CODES.support.ground;
    }
    mark.id = this.count++;
    this.next = (this.next + 1) % this.max;
  }

  /** The footprints, oldest first. */
  info(): FootprintInfo[] {
    const out: FootprintInfo[] = [];
    const w = new THREE.Vector3();
    for (let i = 0; i < this.marks.length; i++) {
      const mark = this.marks[(this.next + i) % this.marks.length];
      mark.mesh.getWorldPosition(w);
      const p = mark.mesh.position;
      out.push({ id: mark.id, support: mark.support, local: [p.x, p.y, p.z], world: [w.x, w.y, w.z] });
    }
    return out;
  }

  clear(): void {
    for (const m of this.marks) {
      m.mesh.geometry.dispose();
      m.mesh.removeFromParent();
    }
    this.marks.length = 0;
    this.next = 0;
    this.count = 0;
  }
}

/** A weight-bearing contact as drawn, for the test hook. */
export interface BearingInfo {
  character: number;
  part: BearingContact["part"];
  side: 0 | 1;
  /** The marker's position, world (a few millimetres over the contact point). */
  world: Vec3;
}

/** Marker colours of the weight-bearing contacts while down, by part. */
const BEARING_COLORS: Record<BearingContact["part"], number> = {
  hand: 0xff9f40,
  knee: 0xd05ad0,
  foot: 0x4cd07d,
};

/** Radius of a weight-bearing contact's marker, m. */
const BEARING_MARKER_RADIUS_M = 0.06;

/** The hands, knees and feet that bear weight while a character is down (falling, lying,
 * getting up), drawn as discs on the ground where the core has put them, like the
 * footprints the touchdowns leave: a disc stays still while its contact bears weight. */
export class BearingMarks {
  readonly group = new THREE.Group();
  private readonly discs: THREE.Mesh[] = [];
  private shown: BearingInfo[] = [];

  /** Shows the weight-bearing contacts of every character of `characters` now. */
  update(characters: readonly CharacterState[]): void {
    this.shown = [];
    characters.forEach((c, character) => {
      for (const b of c.bearing) {
        this.shown.push({ character, part: b.part, side: b.side, world: [b.pos[0], b.pos[1] + 0.005, b.pos[2]] });
      }
    });
    this.shown.forEach((b, i) => {
      let disc = this.discs[i];
      if (!disc) {
        disc = new THREE.Mesh(
          new THREE.CircleGeometry(BEARING_MARKER_RADIUS_M, 20).rotateX(-Math.PI / 2),
          new THREE.MeshBasicMaterial({ transparent: true, opacity: 0.7, depthWrite: false }),
        );
        disc.raycast = noRaycast;
        this.discs.push(disc);
        this.group.add(disc);
      }
      (disc.material as THREE.MeshBasicMaterial).color.setHex(BEARING_COLORS[b.part]);
      disc.position.set(...b.world);
      disc.visible = true;
    });
    for (let i = this.shown.length; i < this.discs.length; i++) this.discs[i].visible = false;
  }

  /** The contacts drawn now. */
  info(): BearingInfo[] {
    return this.shown.map((b) => ({ ...b, world: [...b.world] as Vec3 }));
  }

  dispose(): void {
    for (const d of this.discs) {
      d.geometry.dispose();
      (d.material as THREE.Material).dispose();
    }
    this.discs.length = 0;
    this.group.clear();
    this.shown = [];
  }
}
