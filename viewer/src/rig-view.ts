// A user's own character: their glTF (its meshes, materials, textures and skin as the file
// has them, three.js's GLTFLoader), its nodes posed every frame from the wasm's rig pose
// (ff_rig_nodes: each bone's rotation relative to its node's parent, the hips' translation),
// so the skinned mesh deforms as footwork's pose drives the rig.
import * as THREE from "three";
import { GLTFLoader } from "three/examples/jsm/loaders/GLTFLoader.js";
import { clone as cloneSkinned } from "three/examples/jsm/utils/SkeletonUtils.js";
import type { RigNodes, Vec3 } from "./sim";

/** A parsed rig file: its scene and the three.js object of each glTF node. */
export class RigModel {
  private constructor(
    private readonly scene: THREE.Group,
    /** glTF node index -> object of `scene`. */
    private readonly nodeObjects: Map<number, THREE.Object3D>,
  ) {}

  /** Parses a .glb or a .gltf with embedded buffers (rejects with three.js's message). */
  static parse(bytes: Uint8Array): Promise<RigModel> {
    return new Promise((ok, fail) => {
      const buf = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength) as ArrayBuffer;
      try {
        new GLTFLoader().parse(
          buf,
          "",
          (gltf) => {
            const nodes = new Map<number, THREE.Object3D>();
            gltf.scene.traverse((o) => {
              const n = gltf.parser.associations.get(o)?.nodes;
              if (n !== undefined && !nodes.has(n)) nodes.set(n, o);
            });
            ok(new RigModel(gltf.scene, nodes));
          },
          (e) => fail(e instanceof Error ? e : new Error(String(e))),
        );
      } catch (e) {
        fail(e instanceof Error ? e : new Error(String(e)));
      }
    });
  }

  /** One drawn copy of the character, with its own skeleton (the parsed scene stays the
   * template). */
  instance(): RigBody {
    const copy = cloneSkinned(this.scene) as THREE.Group;
    // The clone has the source's tree shape: walk both together to map the nodes over.
    const toCopy = new Map<THREE.Object3D, THREE.Object3D>();
    const a: THREE.Object3D[] = [];
    const b: THREE.Object3D[] = [];
    this.scene.traverse((o) => a.push(o));
    copy.traverse((o) => b.push(o));
    a.forEach((o, i) => toCopy.set(o, b[i]));
    const nodes = new Map<number, THREE.Object3D>();
    for (const [n, o] of this.nodeObjects) {
      const c = toCopy.get(o);
      if (c) nodes.set(n, c);
    }
    return new RigBody(copy, nodes);
  }
}

/** One character drawn on the user's rig. */
export class RigBody {
  /** Scaled by the rig's metres per unit: the file's scene units to footwork's metres. */
  readonly group = new THREE.Group();
  readonly meshes: THREE.SkinnedMesh[] = [];
  /** The object of each bone (rig order), null for a bone without a glTF node. */
  private bones: (THREE.Object3D | null)[] | null = null;

  constructor(
    private readonly scene: THREE.Group,
    private readonly nodeObjects: Map<number, THREE.Object3D>,
  ) {
    scene.traverse((o) => {
      if (o instanceof THREE.SkinnedMesh) {
        o.frustumCulled = false;
        o.castShadow = true;
        this.meshes.push(o);
      } else if (o instanceof THREE.Mesh) {
        o.castShadow = true;
      }
    });
    this.group.add(scene);
  }

  /** Poses the nodes from two rig poses, a fraction `t` of the way from `a` to `b`. */
  update(a: RigNodes, b: RigNodes, t: number): void {
    if (!this.bones) {
      this.bones = Array.from(b.nodes, (n) => (n >= 0 ? (this.nodeObjects.get(n) ?? null) : null));
      this.group.scale.setScalar(b.metresPerUnit);
    }
    const qa = new THREE.Quaternion();
    const qb = new THREE.Quaternion();
    this.bones.forEach((bone, i) => {
      if (!bone) return;
      const k = 4 * i;
      qa.set(a.rotations[k], a.rotations[k + 1], a.rotations[k + 2], a.rotations[k + 3]);
      qb.set(b.rotations[k], b.rotations[k + 1], b.rotations[k + 2], b.rotations[k + 3]);
      bone.quaternion.slerpQuaternions(qa, qb, t);
      if (i === b.hipsBone) {
        const j = 3 * i;
        bone.position.set(
          a.translations[j] + (b.translations[j] - a.translations[j]) * t,
          a.translations[j + 1] + (b.translations[j + 1] - a.translations[j + 1]) * t,
          a.translations[j + 2] + (b.translations[j + 2] - a.translations[j + 2]) * t,
        );
      }
    });
  }

  /** World position (m) of bone `i` as drawn, or null. */
  boneWorld(i: number): Vec3 | null {
    const bone = this.bones?.[i];
    if (!bone) return null;
    this.group.updateMatrixWorld(true);
    const p = bone.getWorldPosition(new THREE.Vector3());
    return [p.x, p.y, p.z];
  }

  /** The skinned meshes' vertices as drawn (world, m): the bounding box, and for each of
   * `points` the lowest vertex within `radius` (m) of it horizontally (null: none). */
  skinnedExtent(points: Vec3[], radius: number): { min: Vec3; max: Vec3; lowestNear: (number | null)[]; vertices: number } {
    this.group.updateMatrixWorld(true);
    const min = new THREE.Vector3(Infinity, Infinity, Infinity);
    const max = new THREE.Vector3(-Infinity, -Infinity, -Infinity);
    const lowest: (number | null)[] = points.map(() => null);
    const v = new THREE.Vector3();
    let count = 0;
    for (const m of this.meshes) {
      m.skeleton.update();
      const pos = m.geometry.getAttribute("position");
      for (let i = 0; i < pos.count; i++) {
        m.getVertexPosition(i, v);
        v.applyMatrix4(m.matrixWorld);
        min.min(v);
        max.max(v);
        count++;
        points.forEach((a, k) => {
          if (Math.hypot(v.x - a[0], v.z - a[2]) < radius) {
            const l = lowest[k];
            if (l === null || v.y < l) lowest[k] = v.y;
          }
        });
      }
    }
    return { min: [min.x, min.y, min.z], max: [max.x, max.y, max.z], lowestNear: lowest, vertices: count };
  }

  dispose(): void {
    this.scene.traverse((o) => {
      if (o instanceof THREE.Mesh) o.geometry.dispose();
    });
  }
}
