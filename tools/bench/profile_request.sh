#!/usr/bin/env bash
# Where one request's time goes, in instructions (valgrind's callgrind; deterministic, unlike
# wall time on a shared machine): runs `gaitdecomp serve` (one worker) under callgrind, sends it
# one request of the service benchmark, and prints the inclusive instruction counts of the
# stages of that request.
#
#   tools/bench/profile_request.sh [PATTERN]
#
# PATTERN picks the benchmark request by its file name (default: the gait2354 100-frame swing
# with the model inline; needs ../shared; 'gait2354-left-swing-files' is the lab's files as
# multipart, issue #12's request). GAITDECOMP_BIN profiles another build of the server
# (an older commit's, say) on the same request. Needs valgrind and curl.
set -euo pipefail
cd "$(dirname "$0")/../.."
pattern="${1:-gait2354--100-frames*inline-model}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cargo build --release --quiet
bin="${GAITDECOMP_BIN:-target/release/gaitdecomp}"
GAITDECOMP_BENCH_BODIES="$work" cargo test --release --quiet --test service -- --ignored --nocapture bench:: >/dev/null
body="$(ls "$work"/$pattern.json "$work"/$pattern.multipart 2>/dev/null | head -1 || true)"
content_type="application/json"
if [[ "$body" == *.multipart ]]; then
    # tests/service/bench.rs's multipart_body: a fixed boundary.
    content_type="multipart/form-data; boundary=gaitdecomp-bench-boundary-7d1f0c"
fi
if [ -z "$body" ]; then
    echo "no benchmark request matches '$pattern'; there are:" >&2
    ls "$work" >&2
    exit 1
fi
route=induced-positions
port=18187
valgrind --tool=callgrind --callgrind-out-file="$work/cg.out" \
    "$bin" serve --listen "127.0.0.1:$port" --workers 1 >"$work/serve.log" 2>&1 &
pid=$!
for _ in $(seq 1 150); do
    curl -sf "http://127.0.0.1:$port/healthz" >/dev/null && break
    sleep 0.2
done
if [[ "$body" == *registered* ]]; then
    echo "(the registered-model request needs --models-dir: profile an inline one)" >&2
fi
send() {
    curl -s -o "$work/answer.json" -w "HTTP %{http_code}, answer %{size_download} bytes\n" \
        -H "content-type: $content_type" --data-binary @"$body" "http://127.0.0.1:$port/v1/$route"
}
send
# The steady state: the inline model is in the service's cache of parsed models from the
# first request on (a lab sends the same subject's .osim with every trial); PROFILE_COLD=1
# profiles the first request instead.
if [ -z "${PROFILE_COLD:-}" ]; then
    callgrind_control --zero "$pid" >/dev/null
    send
fi
kill -TERM "$pid"
wait "$pid" || true
echo "request: $(basename "$body")"
# PROFILE_KEEP=<file> keeps the whole profile (for callgrind_annotate).
[ -n "${PROFILE_KEEP:-}" ] && cp "$work/cg.out" "$PROFILE_KEEP"
callgrind_annotate --tree=calling --inclusive=yes "$work/cg.out" 2>/dev/null | python3 -c '
import re, sys
# Blocks of the calling tree: a "*" line (a function, inclusive cost) and its "> " callees.
blocks, cur = [], None
for line in sys.stdin:
    m = re.match(r"\s*([\d,]+) \([^)]*\)\s+([*>])\s+(.*)", line)
    if not m:
        continue
    n, kind, what = int(m.group(1).replace(",", "")), m.group(2), m.group(3)
    if kind == "*":
        cur = (n, what, [])
        blocks.append(cur)
    elif cur:
        cur[2].append((n, what))
def name(what):
    what = re.sub(r" \[.*\]$", "", what)
    what = re.sub(r" \(\d[\d,]*x\)$", "", what)
    return what.split(":")[-1]
def block(pattern):
    found = [b for b in blocks if re.search(pattern, b[1])]
    return max(found, key=lambda b: b[0]) if found else None
job = block(r"routes\.rs:core::ops::function::FnOnce::call_once$")
if not job:
    sys.exit("the request was not found in the profile")
total = job[0]
print("the request (pool job)".ljust(64), f"{total:>13,d}  100.0 %")
for n, what in [c for c in sorted(job[2], reverse=True) if c[0] >= total / 200][:4]:
    print(f"  {name(what):62s} {n:>13,d}  {100 * n / total:5.1f} %")
analysis = block(r"pipeline::analyze::analyze \[")
if analysis:
    print("  within the analysis:")
    for n, what in [c for c in sorted(analysis[2], reverse=True) if c[0] >= total / 200][:6]:
        print(f"    {name(what):60s} {n:>13,d}  {100 * n / total:5.1f} %")
'
