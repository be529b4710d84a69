// Times the footwork WASM probe in node: node bench/wasm_probe.mjs PROBE.wasm N STEPS ROUNDS
// Prints one JSON line, like the probe's native binary does for the same work.
import { readFileSync } from "node:fs";
import { performance } from "node:perf_hooks";

const [path, n, steps, rounds] = process.argv.slice(2);
const N = Number(n), K = Number(steps), R = Number(rounds);
const { instance } = await WebAssembly.instantiate(readFileSync(path), {});
const e = instance.exports;
const ns = [];
let digest = 0n, fallen = 0;
for (let r = 0; r < R; r++) {
  e.probe_init(N);
  const t0 = performance.now();
  if (e.probe_step(K) !== 1) throw new Error("step failed");
  ns.push(((performance.now() - t0) * 1e6) / (K * N));
  digest = BigInt.asUintN(64, e.probe_digest());
  fallen = Math.max(fallen, e.probe_fallen());
}
ns.sort((a, b) => a - b);
console.log(JSON.stringify({
  side: "wasm", characters: N, steps: K,
  best_ns_per_char_step: ns[0], median_ns_per_char_step: ns[Math.floor(ns.length / 2)],
  digest: digest.toString(16).padStart(16, "0"), fallen,
}));
