// The report player: three.js + GLTFLoader + OrbitControls in one IIFE bundle that a
// report.html opened from disk (file://: no ES modules, no fetch) loads with a plain
// <script> tag. It exposes
//
//   window.FootworkPlayer.play(container, glbBase64) -> PlayerHandle
//
// which parses the GLB (skinned body + world), frames it, and plays its animation clips in a
// loop with orbit controls. Built by `npm run build:player` into
// crates/footwork-output/generated/report-player.js.
import * as THREE from "three";
import { GLTFLoader } from "three/examples/jsm/loaders/GLTFLoader.js";
import { OrbitControls } from "three/examples/jsm/controls/OrbitControls.js";

/** What play() returns. */
export interface PlayerHandle {
  /** Resolves once the GLB is parsed and playing (rejects on a bad GLB). */
  ready: Promise<void>;
  /** Names of the clips being played (after ready). */
  clipNames(): string[];
  /** Current animation time, s. */
  time(): number;
  /** Length of the longest clip, s (after ready). */
  duration(): number;
  /** Pauses or resumes the animation. */
  setPaused(paused: boolean): void;
  /** Stops rendering and frees the GPU resources. */
  dispose(): void;
}

function decodeBase64(b64: string): ArrayBuffer {
  const clean = b64.replace(/^data:[^,]*,/, "").replace(/\s+/g, "");
  const bin = atob(clean);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
  return bytes.buffer;
}

function play(container: HTMLElement, glbBase64: string): PlayerHandle {
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
  renderer.shadowMap.enabled = true;
  container.appendChild(renderer.domElement);
  renderer.domElement.style.display = "block";
  renderer.domElement.style.width = "100%";
  renderer.domElement.style.height = "100%";

  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xdde6ee);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x666055, 1.8));
  const sun = new THREE.DirectionalLight(0xffffff, 1.6);
  sun.position.set(4, 10, -3);
  scene.add(sun);
  const camera = new THREE.PerspectiveCamera(45, 1, 0.05, 2000);
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.enableDamping = true;

  const clock = new THREE.Clock();
  let mixer: THREE.AnimationMixer | null = null;
  let clips: THREE.AnimationClip[] = [];
  let paused = false;
  /** The skinned body's root bone, followed by the camera. */
  let follow: THREE.Object3D | null = null;
  const followPos = new THREE.Vector3();
  let disposed = false;
  let frame = 0;

  const resize = (): void => {
    const w = Math.max(container.clientWidth, 1);
    const h = Math.max(container.clientHeight, 1);
    renderer.setSize(w, h, false);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
  };
  const observer = typeof ResizeObserver !== "undefined" ? new ResizeObserver(resize) : null;
  observer?.observe(container);
  resize();

  const loop = (): void => {
    if (disposed) return;
    const dt = clock.getDelta();
    if (mixer && !paused) mixer.update(Math.min(dt, 0.1));
    if (follow) {
      follow.getWorldPosition(followPos);
      const delta = followPos.sub(controls.target).multiplyScalar(0.1);
      controls.target.add(delta);
      camera.position.add(delta);
    }
    controls.update();
    renderer.render(scene, camera);
    frame = requestAnimationFrame(loop);
  };

  let resolveReady: () => void = () => {};
  const ready = new Promise<void>((resolve, reject) => {
    resolveReady = resolve;
    let data: ArrayBuffer;
    try {
      data = decodeBase64(glbBase64);
    } catch (e) {
      reject(new Error(`footwork player: the GLB is not base64 (${String(e)})`));
      return;
    }
    const fail = (err: unknown): void =>
      reject(new Error(`footwork player: cannot load the GLB: ${err instanceof Error ? err.message : String(err)}`));
    try {
      parse(data, fail);
    } catch (e) {
      fail(e);
    }
  });
  function parse(data: ArrayBuffer, fail: (e: unknown) => void): void {
    new GLTFLoader().parse(
      data,
      "",
      (gltf) => {
        const root = gltf.scene;
        root.traverse((o) => {
          if (o instanceof THREE.Mesh) {
            o.castShadow = true;
            o.receiveShadow = true;
            // Skinned meshes move away from their bind-pose bounds.
            if (o instanceof THREE.SkinnedMesh) o.frustumCulled = false;
          }
        });
        scene.add(root);
        clips = gltf.animations;
        if (clips.length > 0) {
          mixer = new THREE.AnimationMixer(root);
          for (const clip of clips) mixer.clipAction(clip).setLoop(THREE.LoopRepeat, Infinity).play();
        }
        let body: THREE.SkinnedMesh | null = null;
        root.traverse((o) => {
          if (!body && o instanceof THREE.SkinnedMesh) body = o;
        });
        const bones = (body as THREE.SkinnedMesh | null)?.skeleton.bones ?? [];
        follow = bones.find((b) => !(b.parent instanceof THREE.Bone)) ?? bones[0] ?? null;
        if (mixer) mixer.update(0);
        frameCamera(root, follow, camera, controls);
        resolveReady();
      },
      fail,
    );
  }
  frame = requestAnimationFrame(loop);

  return {
    ready,
    clipNames: () => clips.map((c) => c.name),
    time: () => mixer?.time ?? 0,
    duration: () => clips.reduce((m, c) => Math.max(m, c.duration), 0),
    setPaused: (p: boolean) => {
      paused = p;
    },
    dispose: () => {
      disposed = true;
      cancelAnimationFrame(frame);
      observer?.disconnect();
      controls.dispose();
      scene.traverse((o) => {
        if (o instanceof THREE.Mesh) o.geometry.dispose();
      });
      renderer.dispose();
      renderer.domElement.remove();
    },
  };
}

/** Points the camera at the scene from the side and behind, at a distance that shows it. */
function frameCamera(
  root: THREE.Object3D,
  follow: THREE.Object3D | null,
  camera: THREE.PerspectiveCamera,
  controls: OrbitControls,
): void {
  root.updateMatrixWorld(true);
  if (follow) {
    // The character at a distance that shows it whole with some of the world around it.
    const c = follow.getWorldPosition(new THREE.Vector3());
    const dist = 2.2 / Math.sin((camera.fov * Math.PI) / 360);
    controls.target.copy(c);
    camera.position.copy(c).add(new THREE.Vector3(0.7, 0.35, -0.6).normalize().multiplyScalar(dist));
    camera.near = 0.05;
    camera.far = 2000;
    camera.updateProjectionMatrix();
    return;
  }
  const box = new THREE.Box3().setFromObject(root);
  if (box.isEmpty()) {
    camera.position.set(4, 3, -5);
    controls.target.set(0, 1, 0);
    return;
  }
  const size = box.getSize(new THREE.Vector3());
  const center = box.getCenter(new THREE.Vector3());
  // Large worlds (terrain) would make a tiny character: cap the framed size.
  const r = Math.min(Math.max(size.length() / 2, 1.5), 12);
  const dist = r / Math.sin((camera.fov * Math.PI) / 360);
  controls.target.copy(center);
  camera.position.copy(center).add(new THREE.Vector3(0.6, 0.45, -0.65).normalize().multiplyScalar(dist));
  camera.near = Math.max(dist / 500, 0.01);
  camera.far = dist * 50;
  camera.updateProjectionMatrix();
}

declare global {
  interface Window {
    FootworkPlayer: { play: typeof play; version: string };
  }
}

window.FootworkPlayer = { play, version: "1" };
