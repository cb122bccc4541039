#!/usr/bin/env bash
# No container engine here: run the build stage of docker/Dockerfile as a script, in a copy of
# the build context, and check the binary it makes starts and answers /healthz on loopback.
# Slow (a release build from scratch, ~3-5 min on 2 cores): not part of `cargo test`, but
# `.ci/run` runs it after the tests; set CARGO_TARGET_DIR to reuse an existing release build.
# The image's build stage has binutils and its runtime stage curl; a bare CI machine may have
# neither, so stripping is skipped when `strip` is missing and the health check is made with
# curl or, failing that, Python.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
ctx="$(mktemp -d)"; trap 'rm -rf "$ctx"; [ -n "${pid:-}" ] && kill "$pid" 2>/dev/null || true' EXIT
# COPY steps
cp "$root/Cargo.toml" "$root/Cargo.lock" "$ctx/"
cd "$ctx"
# RUN (dependencies stage)
mkdir -p src && echo 'fn main() {}' > src/main.rs && echo '' > src/lib.rs && cargo fetch --locked
rm -rf src
cp -r "$root/src" "$root/fixtures" "$root/openapi" "$ctx/"
# RUN (build stage)
cargo build --release --locked --bin gaitdecomp
bin="${CARGO_TARGET_DIR:-$ctx/target}/release/gaitdecomp"
cp "$bin" "$ctx/gaitdecomp"
if command -v strip > /dev/null; then strip "$ctx/gaitdecomp"; fi
"$ctx/gaitdecomp" serve --help > /dev/null
# the runtime stage's ENTRYPOINT and HEALTHCHECK
GAITDECOMP_LISTEN=127.0.0.1:18089 "$ctx/gaitdecomp" serve > "$ctx/serve.log" 2>&1 & pid=$!
healthz() {
  if command -v curl > /dev/null; then
    curl -fsS http://127.0.0.1:18089/healthz
  else
    python3 -c 'import sys, urllib.request; sys.stdout.write(urllib.request.urlopen("http://127.0.0.1:18089/healthz", timeout=3).read().decode())'
  fi
}
for _ in $(seq 1 50); do healthz > /dev/null 2>&1 && break; sleep 0.1; done
healthz
echo
echo "docker build check: ok ($(du -h "$ctx/gaitdecomp" | cut -f1) binary)"
