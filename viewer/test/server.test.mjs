// The static server binds loopback only and serves nothing outside its root.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { connect } from "node:net";
import { spawn } from "node:child_process";
import { mkdtempSync, writeFileSync, symlinkSync, mkdirSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join, dirname } from "node:path";
import { fileURLToPath } from "node:url";
import { startServer } from "../server.mjs";

const here = dirname(fileURLToPath(import.meta.url));
let root;
let server;
let port;

/** Sends a raw request line (no client-side path normalisation) and returns status + body. */
function raw(requestLine, host = "127.0.0.1") {
  return new Promise((ok, fail) => {
    const s = connect({ host, port }, () => {
      s.write(`${requestLine}\r\nHost: localhost\r\nConnection: close\r\n\r\n`);
    });
    let data = "";
    s.setEncoding("latin1");
    s.on("data", (d) => (data += d));
    s.on("end", () => {
      const m = /^HTTP\/1\.1 (\d{3})/.exec(data);
      ok({ status: m ? Number(m[1]) : 0, body: data.slice(data.indexOf("\r\n\r\n") + 4) });
    });
    s.on("error", fail);
  });
}

before(async () => {
  root = mkdtempSync(join(tmpdir(), "footwork-serve-"));
  writeFileSync(join(root, "index.html"), "<p>viewer</p>");
  mkdirSync(join(root, "sub"));
  writeFileSync(join(root, "sub", "a.js"), "1");
  symlinkSync("/etc/passwd", join(root, "leak.txt"));
  symlinkSync("/etc", join(root, "etc"));
  writeFileSync(join(dirname(root), "footwork-outside.txt"), "secret");
  server = await startServer(0, root);
  port = server.address().port;
});

after(() => {
  server.close();
  rmSync(root, { recursive: true, force: true });
  rmSync(join(dirname(root), "footwork-outside.txt"), { force: true });
});

test("serves files under its root", async () => {
  const index = await raw("GET / HTTP/1.1");
  assert.equal(index.status, 200);
  assert.match(index.body, /viewer/);
  assert.equal((await raw("GET /sub/a.js HTTP/1.1")).status, 200);
  assert.equal((await raw("GET /missing.js HTTP/1.1")).status, 404);
  assert.equal((await raw("GET /sub HTTP/1.1")).status, 404, "directories are not listed");
  assert.equal((await raw("POST / HTTP/1.1")).status, 405);
});

test("refuses every path outside its root", async () => {
  const attempts = [
    "/../../etc/passwd",
    "/../footwork-outside.txt",
    "/%2e%2e/%2e%2e/etc/passwd",
    "/..%2f..%2f..%2fetc%2fpasswd",
    "/sub/../../footwork-outside.txt",
    "/%2e%2e%5cfootwork-outside.txt",
    "/..\\footwork-outside.txt",
    "//etc/passwd",
    "/leak.txt",
    "/etc/passwd",
    "/index.html%00.js",
    "/%ZZ",
    "http://127.0.0.1/../../etc/passwd",
  ];
  for (const p of attempts) {
    const r = await raw(`GET ${p} HTTP/1.1`);
    assert.ok([400, 403, 404].includes(r.status), `${p} gave ${r.status}`);
    assert.doesNotMatch(r.body, /root:|secret/, `${p} leaked a file`);
  }
  assert.equal((await raw("GET /../../etc/passwd HTTP/1.1")).status, 403);
});

test("binds 127.0.0.1 only", async () => {
  assert.equal(server.address().address, "127.0.0.1");
  // Another loopback address reaches a wildcard bind but not a 127.0.0.1 one.
  await assert.rejects(raw("GET / HTTP/1.1", "127.0.0.2"), /ECONNREFUSED/);
});

test("the command prints its loopback address and serves the built viewer", async () => {
  const child = spawn(process.execPath, [join(here, "..", "server.mjs"), "0"], { stdio: ["ignore", "pipe", "inherit"] });
  try {
    const line = await new Promise((ok, fail) => {
      let out = "";
      child.stdout.on("data", (d) => {
        out += d;
        if (out.includes("\n")) ok(out.trim());
      });
      child.on("exit", (c) => fail(new Error(`server exited ${c}`)));
    });
    const m = /^serving http:\/\/127\.0\.0\.1:(\d+)\/$/.exec(line);
    assert.ok(m, line);
    const res = await fetch(`http://127.0.0.1:${m[1]}/footwork.wasm`);
    assert.equal(res.status, 200);
    assert.equal(res.headers.get("content-type"), "application/wasm");
    const bytes = new Uint8Array(await res.arrayBuffer());
    assert.deepEqual([...bytes.subarray(0, 4)], [0, 0x61, 0x73, 0x6d], "a wasm module");
  } finally {
    child.kill();
  }
});

test("a port in use is one line saying how to pick another, not a stack trace", async () => {
  // `server` (from before()) holds `port` on 127.0.0.1.
  const child = spawn(process.execPath, [join(here, "..", "server.mjs"), String(port), root], {
    stdio: ["ignore", "pipe", "pipe"],
  });
  let out = "";
  let err = "";
  child.stdout.on("data", (d) => (out += d));
  child.stderr.on("data", (d) => (err += d));
  const code = await new Promise((ok) => child.on("exit", ok));
  assert.equal(code, 1);
  assert.equal(out, "", "nothing on stdout");
  const lines = err.trim().split("\n");
  assert.equal(lines.length, 1, err);
  assert.match(lines[0], new RegExp(`^port ${port} on 127\\.0\\.0\\.1 is already in use`));
  assert.match(lines[0], /make demo PORT=9000/);
  assert.doesNotMatch(err, /at |EADDRINUSE/, "no stack trace");
});
