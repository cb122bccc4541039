#!/usr/bin/env bash
# The README's first commands leave the checkout clean: on a fresh copy of HEAD (made a git
# repository of its own, outside this checkout, with no ../shared beside it) run the README's
# first code block as written (the analyze command on the fixture, then `cargo test`) and the
# service command (started, sent the request, stopped), then `git status --porcelain --ignored`
# there must list nothing but target/ (ignored build output).
#
#   tools/readme_clean_check.sh            # builds from scratch in the copy's target/ (slow)
#   CARGO_TARGET_DIR=/some/dir tools/readme_clean_check.sh   # reuses a build cache
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
# A fixed place (not mktemp): the test binaries bake their source folder in (CARGO_MANIFEST_DIR),
# and a build cache shared through CARGO_TARGET_DIR must not hand one copy another's binaries.
work="${TMPDIR:-/tmp}/gaitdecomp-readme-clean-check"
rm -rf "$work"
pid=""
# the service started below is stopped whatever happens
trap '[ -n "$pid" ] && kill "$pid" 2>/dev/null; rm -rf "$work"' EXIT
mkdir -p "$work/repo"
# -m: the files get the time of extraction, so cargo rebuilds this copy's crate
git -C "$root" archive HEAD | tar -x -m -C "$work/repo"
cd "$work/repo"
git init -q
git add .
git -c user.name=check -c user.email=check@localhost commit -q -m "HEAD of $root"

# The README's first ```sh block, as written.
awk '/^```sh$/ {n++; if (n == 1) {on = 1; next}} on && /^```$/ {exit} on {print}' README.md \
  > "$work/first_block.sh"
echo "== the README's first block:"
cat "$work/first_block.sh"
bash -euo pipefail "$work/first_block.sh" > "$work/first_block.log" 2>&1 || {
  tail -40 "$work/first_block.log"
  echo "FAIL: the README's first block failed"
  exit 1
}
grep -E "against OpenSim (did not run|was skipped)" "$work/first_block.log" || true

# The service command: the README starts it in the background on 127.0.0.1:8080; here on a
# free port and stopped by its own pid afterwards.
port=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
cargo build --release -q
bin="${CARGO_TARGET_DIR:-target}/release/gaitdecomp"
"$bin" serve --listen "127.0.0.1:$port" > "$work/serve.log" 2>&1 &
pid=$!
for _ in $(seq 50); do curl -sf "http://127.0.0.1:$port/healthz" > /dev/null && break; sleep 0.2; done
status=$(curl -s -o "$work/answer.json" -w '%{http_code}' "http://127.0.0.1:$port/v1/induced-positions" \
  -H 'content-type: application/json' --data @fixtures/requests/standing_positions.json)
kill "$pid"
wait "$pid" || true
pid=""
python3 -m json.tool "$work/answer.json" > /dev/null
echo "== the service answered $status to the README's request"
[ "$status" = 200 ] || { echo "FAIL: the service's answer: $(head -c 400 "$work/answer.json")"; exit 1; }

left="$(git status --porcelain --ignored | grep -v '^!! target/$' || true)"
if [ -n "$left" ]; then
  echo "FAIL: the README's commands left files in the checkout:"
  echo "$left"
  exit 1
fi
echo "ok: the README's first commands left the checkout clean"
