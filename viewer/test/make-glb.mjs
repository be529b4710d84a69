// A small GLB for testing the report player: a skinned two-joint column (its child joint
// swings, its root slides) over a ground quad, with one looping animation clip. Built by
// hand so the test depends on nothing but the glTF 2.0 format.

function f32(a) {
  return Buffer.from(new Float32Array(a).buffer);
}

export function makeTestGlb() {
  const views = [];
  const accessors = [];
  let bin = Buffer.alloc(0);
  const add = (buf, { type, componentType, count, min, max, target }) => {
    const pad = (4 - (bin.length % 4)) % 4;
    bin = Buffer.concat([bin, Buffer.alloc(pad)]);
    views.push({ buffer: 0, byteOffset: bin.length, byteLength: buf.length, ...(target ? { target } : {}) });
    bin = Buffer.concat([bin, buf]);
    accessors.push({ bufferView: views.length - 1, componentType, count, type, ...(min ? { min, max } : {}) });
    return accessors.length - 1;
  };
  // Column: rings of 4 vertices at y = 0, 0.5, 1.
  const pos = [];
  const joints = [];
  const weights = [];
  const s = 0.08;
  [0, 0.5, 1].forEach((y, ring) => {
    for (const [x, z] of [[-s, -s], [s, -s], [s, s], [-s, s]]) {
      pos.push(x, y, z);
      joints.push(0, 1, 0, 0);
      const w1 = ring / 2;
      weights.push(1 - w1, w1, 0, 0);
    }
  });
  const idx = [];
  for (let r = 0; r < 2; r++)
    for (let k = 0; k < 4; k++) {
      const a = r * 4 + k, b = r * 4 + ((k + 1) % 4), c = a + 4, d = b + 4;
      idx.push(a, b, d, a, d, c);
    }
  const FLOAT = 5126, USHORT = 5123, UBYTE = 5121;
  const aPos = add(f32(pos), { type: "VEC3", componentType: FLOAT, count: 12, min: [-s, 0, -s], max: [s, 1, s], target: 34962 });
  const aJ = add(Buffer.from(new Uint8Array(joints)), { type: "VEC4", componentType: UBYTE, count: 12, target: 34962 });
  const aW = add(f32(weights), { type: "VEC4", componentType: FLOAT, count: 12, target: 34962 });
  const aIdx = add(Buffer.from(new Uint16Array(idx).buffer), { type: "SCALAR", componentType: USHORT, count: idx.length, target: 34963 });
  const ident = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1];
  const inv2 = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -0.5, 0, 1];
  const aIbm = add(f32([...ident, ...inv2]), { type: "MAT4", componentType: FLOAT, count: 2 });
  const g = 2;
  const aGround = add(f32([-g, 0, -g, g, 0, -g, g, 0, g, -g, 0, g]), { type: "VEC3", componentType: FLOAT, count: 4, min: [-g, 0, -g], max: [g, 0, g], target: 34962 });
  const aGroundIdx = add(Buffer.from(new Uint16Array([0, 2, 1, 0, 3, 2]).buffer), { type: "SCALAR", componentType: USHORT, count: 6, target: 34963 });
  const aT = add(f32([0, 0.5, 1]), { type: "SCALAR", componentType: FLOAT, count: 3, min: [0], max: [1] });
  const q = Math.sin(Math.PI / 6);
  const aRot = add(f32([0, 0, 0, 1, 0, 0, q, Math.cos(Math.PI / 6), 0, 0, 0, 1]), { type: "VEC4", componentType: FLOAT, count: 3 });
  const aTr = add(f32([0, 0, 0, 0.8, 0, 0, 0, 0, 0]), { type: "VEC3", componentType: FLOAT, count: 3 });
  const gltf = {
    asset: { version: "2.0", generator: "footwork viewer test" },
    scene: 0,
    scenes: [{ nodes: [0, 1, 3] }],
    nodes: [
      { name: "body", mesh: 0, skin: 0 },
      { name: "Hips", children: [2] },
      { name: "Spine", translation: [0, 0.5, 0] },
      { name: "ground", mesh: 1 },
    ],
    meshes: [
      { primitives: [{ attributes: { POSITION: aPos, JOINTS_0: aJ, WEIGHTS_0: aW }, indices: aIdx, material: 0 }] },
      { primitives: [{ attributes: { POSITION: aGround }, indices: aGroundIdx, material: 1 }] },
    ],
    materials: [
      { pbrMetallicRoughness: { baseColorFactor: [0.2, 0.45, 0.8, 1], metallicFactor: 0 }, doubleSided: true },
      { pbrMetallicRoughness: { baseColorFactor: [0.45, 0.5, 0.4, 1], metallicFactor: 0 }, doubleSided: true },
    ],
    skins: [{ joints: [1, 2], inverseBindMatrices: aIbm, skeleton: 1 }],
    animations: [
      {
        name: "walk",
        samplers: [
          { input: aT, output: aRot, interpolation: "LINEAR" },
          { input: aT, output: aTr, interpolation: "LINEAR" },
        ],
        channels: [
          { sampler: 0, target: { node: 2, path: "rotation" } },
          { sampler: 1, target: { node: 1, path: "translation" } },
        ],
      },
    ],
    accessors,
    bufferViews: views,
    buffers: [{ byteLength: bin.length }],
  };
  let json = Buffer.from(JSON.stringify(gltf));
  json = Buffer.concat([json, Buffer.alloc((4 - (json.length % 4)) % 4, 0x20)]);
  bin = Buffer.concat([bin, Buffer.alloc((4 - (bin.length % 4)) % 4)]);
  const header = Buffer.alloc(12);
  const total = 12 + 8 + json.length + 8 + bin.length;
  header.write("glTF", 0, "latin1");
  header.writeUInt32LE(2, 4);
  header.writeUInt32LE(total, 8);
  const chunk = (buf, type) => {
    const h = Buffer.alloc(8);
    h.writeUInt32LE(buf.length, 0);
    h.write(type, 4, "latin1");
    return Buffer.concat([h, buf]);
  };
  return Buffer.concat([header, chunk(json, "JSON"), chunk(bin, "BIN\0")]);
}
