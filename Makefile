# footwork: the two commands of the quick start.
#   make demo   builds everything, runs the built-in scenarios into out/, serves the viewer
#               (CHARACTER=hero.glb [BONE_MAP=map.toml]: on your own character)
#   make test   installs what the tests need and runs every test (Rust, browser, validators)
SHELL := /bin/bash
PORT ?= 8080

.PHONY: demo test build setup-rust
setup-rust:
	@scripts/setup-rust.sh

build: setup-rust
	cargo build --release -p footwork-cli

demo: build
	@CHARACTER="$(CHARACTER)" BONE_MAP="$(BONE_MAP)" scripts/demo.sh $(PORT)

test: setup-rust
	@scripts/test-all.sh
