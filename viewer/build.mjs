// Builds the viewer into dist/ (and, with --player, the report player into the CLI's assets).
//
//   node build.mjs            dist/: index.html, style.css, main.js, sim.mjs, footwork.wasm
//   node build.mjs --player   ../crates/footwork-output/generated/report-player.js (IIFE, minified,
//                             with the PLAYER_BANNER header saying how it is made)
//
// The wasm comes from $FOOTWORK_WASM, else from the cargo target dir
// ($CARGO_TARGET_DIR or ../target)/wasm32-unknown-unknown/release/footwork_wasm.wasm;
// scripts/serve-viewer.sh and scripts/test-viewer.sh build it first.
import { build } from "esbuild";
import { copyFileSync, existsSync, mkdirSync, statSync } from "node:fs";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath } from "node:url";

const here = dirname(fileURLToPath(import.meta.url));
const repo = resolve(here, "..");
const dist = join(here, "dist");

// The first line of the generated bundle: what it is and how to make it again.
const PLAYER_BANNER =
  "/* GENERATED FILE, do not edit: the report player bundle, built from viewer/src/report-player.ts " +
  "by `node build.mjs --player` in viewer/ (npm run build:player); scripts/test-viewer.sh checks " +
  "that it is its source's build. */";

async function buildPlayer() {
  const out = process.env.FOOTWORK_PLAYER_OUT ?? join(repo, "crates/footwork-output/generated/report-player.js");
  mkdirSync(dirname(out), { recursive: true });
  await build({
    entryPoints: [join(here, "src/report-player.ts")],
    bundle: true,
    format: "iife",
    minify: true,
    target: "es2020",
    legalComments: "eof",
    banner: { js: PLAYER_BANNER },
    outfile: out,
    logLevel: "warning",
  });
  const size = statSync(out).size;
  console.log(`report player: ${out} (${(size / 1024).toFixed(0)} KiB)`);
  if (size > 1.5 * 1024 * 1024) throw new Error("report player exceeds 1.5 MB");
}

async function buildViewer() {
  mkdirSync(dist, { recursive: true });
  const targetDir = process.env.CARGO_TARGET_DIR
    ? resolve(process.env.CARGO_TARGET_DIR)
    : join(repo, "target");
  const wasm =
    process.env.FOOTWORK_WASM ?? join(targetDir, "wasm32-unknown-unknown/release/footwork_wasm.wasm");
  if (!existsSync(wasm)) {
    throw new Error(`${wasm} is missing: build it with viewer/build.sh (or set FOOTWORK_WASM)`);
  }
  copyFileSync(wasm, join(dist, "footwork.wasm"));
  await build({
    entryPoints: [join(here, "src/main.ts")],
    bundle: true,
    format: "esm",
    minify: true,
    sourcemap: true,
    target: "es2020",
    outfile: join(dist, "main.js"),
    logLevel: "warning",
  });
  // The same wrapper for Node (digest test).
  await build({
    entryPoints: [join(here, "src/sim.ts")],
    bundle: true,
    format: "esm",
    platform: "neutral",
    target: "es2020",
    outfile: join(dist, "sim.mjs"),
    logLevel: "warning",
  });
  for (const f of ["index.html", "style.css"]) copyFileSync(join(here, "static", f), join(dist, f));
  console.log(`viewer: ${dist} (wasm from ${wasm})`);
}

if (process.argv.includes("--player")) await buildPlayer();
else await buildViewer();
