# Sourced by scripts/test-all.sh and the stage scripts: the one release build that `make test`'s
# Rust tests and every script run from. Cargo turns a dependency's features on by which
# packages a command selects (and whether their tests and examples are in it), and a
# dependency built with other features is compiled again, with everything above it: a
# `cargo build --release -p footwork-cli` after `cargo test --workspace --release` recompiled
# serde, syn and toml and every footwork crate but the core. So the release tests and the
# scripts select the same packages and targets, and the scripts run the binaries and examples
# it built from $release_dir instead of `cargo run -p`.
#
# footwork-bevy's tests run in scripts/test-bevy.sh's own build (Bevy's renderer,
# unoptimised); footwork-python's module is built by maturin in scripts/test-python.sh.

# The packages of the release tests and of every script's release build.
release_selection=(--workspace --exclude footwork-bevy --exclude footwork-python)

# Where that build puts its binaries and examples (respects CARGO_TARGET_DIR; a relative one
# is taken from the repository root, where the scripts run cargo), as an absolute path.
release_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
case "${CARGO_TARGET_DIR:-target}" in
  /*) release_dir="$CARGO_TARGET_DIR/release" ;;
  *) release_dir="$release_dir/${CARGO_TARGET_DIR:-target}/release" ;;
esac

# Builds every library, binary and example of the selection (after `make test`'s release tests,
# nothing is left to compile).
release_build() {
  cargo build --release "${release_selection[@]}" --lib --bins --examples "$@"
}
