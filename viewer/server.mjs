// A tiny static server for the built viewer (viewer/dist), no dependencies.
//
//   node server.mjs [PORT] [ROOT]     (PORT default 8080, 0 = any free port; ROOT default dist/)
//
// Binds 127.0.0.1 only. Serves regular files under ROOT and nothing else: the request path
// is decoded, normalised and resolved against ROOT, and anything that resolves outside it
// (.., encoded ..%2f, absolute paths, NUL bytes, symlinks out of ROOT) is refused with 403.
// Only GET and HEAD. Prints "serving http://127.0.0.1:PORT/" once listening; a port in use
// (or any other failure to listen) is one line on stderr saying how to pick another, exit 1.
import { createServer } from "node:http";
import { createReadStream, realpathSync, statSync } from "node:fs";
import { extname, join, resolve, sep } from "node:path";
import { fileURLToPath } from "node:url";

const TYPES = {
  ".html": "text/html; charset=utf-8",
  ".js": "text/javascript; charset=utf-8",
  ".mjs": "text/javascript; charset=utf-8",
  ".css": "text/css; charset=utf-8",
  ".wasm": "application/wasm",
  ".map": "application/json",
  ".json": "application/json",
  ".png": "image/png",
  ".glb": "model/gltf-binary",
};

/** The file under `root` a request path names, or null if it is outside or malformed. */
export function resolveUnder(root, urlPath) {
  let p;
  try {
    p = decodeURIComponent(urlPath.split("?")[0].split("#")[0]);
  } catch {
    return null;
  }
  if (p.includes("\0") || p.includes("\\")) return null;
  if (p.endsWith("/")) p += "index.html";
  const full = resolve(root, "." + (p.startsWith("/") ? p : "/" + p));
  if (full !== root && !full.startsWith(root + sep)) return null;
  return full;
}

export function startServer(port = 8080, root = join(fileURLToPath(new URL(".", import.meta.url)), "dist")) {
  const realRoot = realpathSync(resolve(root));
  const server = createServer((req, res) => {
    const send = (code, text) => {
      res.writeHead(code, { "content-type": "text/plain; charset=utf-8" });
      res.end(req.method === "HEAD" ? undefined : text + "\n");
    };
    if (req.method !== "GET" && req.method !== "HEAD") return send(405, "method not allowed");
    const raw = req.url ?? "/";
    if (!raw.startsWith("/")) return send(400, "bad request");
    const file = resolveUnder(realRoot, raw);
    if (file === null) return send(403, "forbidden");
    let real;
    try {
      real = realpathSync(file);
    } catch {
      return send(404, "not found");
    }
    if (real !== realRoot && !real.startsWith(realRoot + sep)) return send(403, "forbidden");
    let st;
    try {
      st = statSync(real);
    } catch {
      return send(404, "not found");
    }
    if (!st.isFile()) return send(404, "not found");
    res.writeHead(200, {
      "content-type": TYPES[extname(real)] ?? "application/octet-stream",
      "content-length": st.size,
      "cache-control": "no-cache",
      "x-content-type-options": "nosniff",
    });
    if (req.method === "HEAD") return res.end();
    createReadStream(real).pipe(res);
  });
  return new Promise((ok, fail) => {
    server.once("error", fail);
    server.listen(port, "127.0.0.1", () => ok(server));
  });
}

if (process.argv[1] && resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  const port = Number(process.argv[2] ?? process.env.PORT ?? 8080);
  if (!Number.isInteger(port) || port < 0 || port > 65535) {
    console.error(`bad port ${process.argv[2]}`);
    process.exit(2);
  }
  let server;
  try {
    server = await startServer(port, process.argv[3]);
  } catch (e) {
    // One line the user can act on, not a stack trace.
    if (e.code === "EADDRINUSE") {
      console.error(
        `port ${port} on 127.0.0.1 is already in use (another server?): pick another one, e.g. make demo PORT=9000 (or scripts/serve-viewer.sh 9000)`,
      );
    } else if (e.code === "EACCES") {
      console.error(`port ${port} needs more privileges: pick one above 1023, e.g. make demo PORT=9000`);
    } else if (e.code === "ENOENT") {
      console.error(`cannot serve ${e.path ?? process.argv[3]}: no such folder (build the viewer with viewer/build.sh)`);
    } else {
      console.error(`cannot serve on 127.0.0.1:${port}: ${e.message}`);
    }
    process.exit(1);
  }
  const addr = server.address();
  console.log(`serving http://${addr.address}:${addr.port}/`);
}
