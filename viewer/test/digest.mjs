// The .wasm under Node: for each line "NAME STEP DIGEST" of the native run on stdin (or in
// the file given), builds the same built-in scenario in the WebAssembly build, steps it to
// STEP and prints "NAME STEP DIGEST" of its own. scripts/test-viewer.sh compares the two.
//
//   node test/digest.mjs native.txt [dist/footwork.wasm]
import { readFileSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";

const here = dirname(fileURLToPath(import.meta.url));
const dist = join(here, "..", "dist");
const { Footwork } = await import(join(dist, "sim.mjs"));
const input = readFileSync(process.argv[2] ?? 0, "utf8");
const wasm = readFileSync(process.argv[3] ?? join(dist, "footwork.wasm"));
const ff = await Footwork.fromBytes(wasm);
const lines = input.split("\n").filter((l) => l.trim().length > 0);
if (lines.length === 0) throw new Error("no native digests given");
const names = ff.builtinNames();
for (const line of lines) {
  const [name, stepText] = line.trim().split(/\s+/);
  if (!names.includes(name)) throw new Error(`wasm build has no scenario ${name}`);
  const target = Number(stepText);
  const sim = ff.builtin(name);
  let done = 0;
  while (done < target) {
    const n = sim.step(Math.min(1000, target - done));
    if (n === 0) break;
    done += n;
  }
  const st = sim.state();
  console.log(`${name} ${st.stepIndex} ${sim.digest()}`);
  sim.free();
}
