#!/usr/bin/env bash
# The publishable crates package and build on their own, and the manifest's rust-version is
# the true minimum. Run by `make test`; the stage counts as one test.
#
#  1. rust-version: no dependency of a workspace crate (normal, build and dev, direct or
#     not, on every platform, from `cargo metadata`'s resolve graph) declares a
#     `rust-version` above that crate's own (the workspace's 1.88; footwork-bevy's 1.95,
#     Bevy's).
#  2. The README example of footwork-core, -scenes and -anim is the crate's doctest, word
#     for word (so the README shows code `cargo test` runs; footwork-embed's and
#     footwork-bevy's READMEs are doctests themselves, footwork-capi's C example is compiled
#     by scripts/test-capi.sh).
#  3. `cargo package` of footwork-core, footwork-scenes, footwork-anim, footwork-embed,
#     footwork-capi and footwork-bevy: each .crate is built on its own from what it contains (none is on
#     crates.io yet, so cargo resolves them against each other through a local registry
#     overlay, cargo >= 1.90); the scenes package carries its built-in scenarios and the C
#     library its header.
#
# Respects CARGO_TARGET_DIR (default target/).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
fail() { echo "test-package: FAILED: $*" >&2; exit 1; }
command -v python3 >/dev/null || fail "python3 not found"

echo "== rust-version against every dependency's"
cargo metadata --format-version 1 --locked >"${TMPDIR:-/tmp}/footwork-metadata.$$.json"
python3 - "${TMPDIR:-/tmp}/footwork-metadata.$$.json" <<'PY' || { rm -f "${TMPDIR:-/tmp}/footwork-metadata.$$.json"; fail "a dependency needs a newer Rust than rust-version"; }
import json, sys

def version(v):
    # "1.95" and "1.95.0" are the same version.
    parts = [int(x) for x in v.split(".")]
    return tuple(parts + [0] * (3 - len(parts)))

def show(r):
    return ".".join(map(str, r))

meta = json.load(open(sys.argv[1]))
members = set(meta["workspace_members"])
packages = {p["id"]: p for p in meta["packages"]}
ours = {i: packages[i] for i in members}
missing = sorted(p["name"] for p in ours.values() if not p.get("rust_version"))
if missing:
    print("workspace crates without rust-version:", ", ".join(missing))
    sys.exit(1)
deps_of = {n["id"]: [d["pkg"] for d in n["deps"]] for n in meta["resolve"]["nodes"]}
bad = False
for i, p in sorted(ours.items(), key=lambda kv: kv[1]["name"]):
    # Everything this crate builds with (its dev-dependencies included), through our crates.
    seen, todo = set(), list(deps_of.get(i, []))
    while todo:
        d = todo.pop()
        if d not in seen:
            seen.add(d)
            todo.extend(deps_of.get(d, []))
    floor = version(p["rust_version"])
    deps = sorted(((version(packages[d]["rust_version"]), packages[d]["name"], packages[d]["version"])
                   for d in seen if packages[d].get("rust_version")), reverse=True)
    over = [d for d in deps if d[0] > floor]
    print("%s: rust-version %s; newest dependencies: %s" % (p["name"], show(floor),
          ", ".join("%s %s (%s)" % (n, v, show(r)) for r, n, v in deps[:3])))
    for r, n, v in over:
        print("  %s %s needs Rust %s" % (n, v, show(r)))
        bad = True
sys.exit(1 if bad else 0)
PY
rm -f "${TMPDIR:-/tmp}/footwork-metadata.$$.json"

echo "== README examples are the crates' doctests"
for c in footwork-core footwork-scenes footwork-anim; do
  python3 - "crates/$c/README.md" "crates/$c/src/lib.rs" <<'PY' || fail "crates/$c/README.md: its example is not the doctest of src/lib.rs"
import re, sys
readme = open(sys.argv[1]).read()
blocks = re.findall(r"^```rust\n(.*?)^```$", readme, re.S | re.M)
doc = "".join(l[4:] if l.startswith("//! ") else l[3:] for l in open(sys.argv[2])
                if l.startswith("//!"))
if not blocks:
    print(sys.argv[1], "has no rust example")
    sys.exit(1)
sys.exit(0 if all(b in doc for b in blocks) else 1)
PY
  echo "ok $c"
done

echo "== cargo package (each crate built from its .crate alone)"
crates=(footwork-core footwork-scenes footwork-anim footwork-embed footwork-capi footwork-bevy)
args=()
for c in "${crates[@]}"; do args+=(-p "$c"); done
target="${CARGO_TARGET_DIR:-$root/target}"
version=$(awk -F'"' '/^version = / {print $2; exit}' Cargo.toml)
# cargo verifies each package against the others through a local registry overlay of
# target/package, which it unpacks under $CARGO_HOME/registry/src/<hash of that folder>/, and
# an unpacked NAME-VERSION there is reused as it is: a checkout packaged before (the same
# folder, the same version) would verify against its old sources. Those copies are cargo's
# cache of our own packages, so they are dropped and unpacked afresh. Likewise the builds of
# them as registry crates in the verification's target (cargo takes a registry crate of the
# same version as unchanged, whatever it holds): the dev profile's fingerprints of our crates
# go, so they are compiled again (they are small; their dependencies' builds stay).
for c in "${crates[@]}"; do
  rm -rf "${CARGO_HOME:-$HOME/.cargo}"/registry/src/-*/"$c-$version"
  rm -rf "$target"/debug/.fingerprint/"$c"-*
done
# --allow-dirty: package the working tree being tested, committed or not. The verification
# is a dev build of each package and its dependencies (Bevy's among them) that nothing runs:
# without debug info it proves the same, that each .crate compiles alone, at less cost.
CARGO_PROFILE_DEV_DEBUG=false cargo package --locked --allow-dirty "${args[@]}"
for c in "${crates[@]}"; do
  [ -f "$target/package/$c-$version.crate" ] || fail "no $c-$version.crate"
done
# Whether the .crate of $1 holds the file $2 (the listing read whole: no early pipe close).
holds() {
  local listing
  listing=$(tar -tzf "$target/package/$1-$version.crate")
  grep -qx "$1-$version/$2" <<<"$listing"
}
holds footwork-scenes scenarios/walk_path.toml || fail "footwork-scenes lacks its scenarios"
holds footwork-capi include/footwork.h || fail "footwork-capi lacks include/footwork.h"
for c in "${crates[@]}"; do
  holds "$c" README.md || fail "$c lacks its README.md"
done
echo "ok: ${crates[*]} packaged and built"
