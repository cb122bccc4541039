#!/usr/bin/env python3
"""A lab's request over HTTP vs OpenSim 4.6's AnalyzeTool + InducedAccelerations on the same frames, one run.

Usage (from the repository root; builds the release test binary itself):

    python3 tools/bench/http_vs_opensim.py [--requests 200] [--repeats 5] [--json-out PATH]

The JSON report goes to stdout, the human summary to stderr.

What it answers (issue #12): a lab POSTs gait2354_walk1's own files -- the model inline
(../shared/opensim/models/gait2354_subject01.osim), the CMC actuators, Kinematics_q/u/dudt, the
actuator forces, the ExternalLoads .xml and its .mot -- as multipart/form-data to
POST /v1/induced-positions, asking for the left swing from toe-off to peak knee flexion (found by the
service from the data). How long does the answer take, and how many such analyses does the service
answer per second, against what OpenSim takes for the induced acceleration analysis of the same frames?

gaitdecomp side (what is timed): `cargo test --release --test service -- --ignored
bench::multipart_left_swing` (tests/service/bench.rs): a real server on loopback (one worker per core), a real
client (reqwest) sending the same body bytes every time. The first answer names the frames analysed.
Then --requests sequential requests (p50, p99: the whole request -- upload, multipart parsing, the
inline model found in the service's cache of parsed models after the first request, every file parsed
and checked, events, IAA of every frame, double integration, the document, the answer), then 2x
--requests from 2 clients at once (analyses/s), then --requests/2 pairs with and without
`"time_series": true`, alternated (the median of the pairs' ratios).

OpenSim side (what is timed): tools/bench/iaa_vs_opensim.py's set-up (imported) on the frames the
service analysed: its model built in memory (muscles as PathActuators driven by the CMC forces), states
file and AnalyzeTool setup (rolling contact on both calcanei, 10 N threshold: the service's defaults),
then AnalyzeTool.run() only, wall clock -- NOT the model's loading from the .osim (that is outside the
timed part, so the ratio is conservative). Median over --repeats runs. OpenSim computes the induced
accelerations only; the service also integrates them twice and builds the induced-position document.

Checks: every OpenSim result storage has as many rows as the service analysed frames, at the same
times. Exit status 1 if not.

Caveats: both sides share the 2-core machine with the client; the load average before and after is
reported.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import iaa_vs_opensim as base  # noqa: E402  (the OpenSim set-up, shared)

osim = base.osim
REPO = base.REPO


def run_service_bench(requests):
    """The Rust benchmark; its human lines to stderr, its BENCH lines parsed."""
    env = dict(os.environ, GAITDECOMP_BENCH_N=str(requests))
    cmd = ["cargo", "test", "--release", "--quiet", "--test", "service", "--",
           "--ignored", "--nocapture", "--exact", "bench::multipart_left_swing"]
    p = subprocess.run(cmd, cwd=REPO, env=env, capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit(f"failed: {' '.join(cmd)}\n{p.stdout}\n{p.stderr}")
    found = {}
    for line in p.stdout.splitlines():
        if line.startswith("BENCH "):
            found.update(json.loads(line[len("BENCH "):]))
        elif "analyses/s" in line or "time_series" in line:
            base.log("  " + line)
    if "p50_ms" not in found:
        raise SystemExit(f"the service benchmark printed no figures (is ../shared there?)\n{p.stdout}")
    return found


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--requests", type=int, default=200, help="sequential requests (2x for throughput)")
    ap.add_argument("--repeats", type=int, default=5, help="OpenSim runs; median")
    ap.add_argument("--json-out", help="also write the JSON report here")
    args = ap.parse_args()
    tr = base.TRIALS["gait2354_walk1"]
    load_before = os.getloadavg()[0]
    osim.Logger.removeFileSink()
    osim.Logger.setLevelString("Warn")

    base.log("gaitdecomp: the service benchmark (release build) ...")
    gd = run_service_bench(args.requests)
    t0, t1, n = gd["t0_s"], gd["t1_s"], gd["n_frames"]

    with tempfile.TemporaryDirectory(prefix="http_vs_opensim_") as td:
        tmp = Path(td)
        states_path, kin_times = base.write_states(tmp, tr)
        frames = [t for t in kin_times if t0 - 1e-9 <= t <= t1 + 1e-9]
        if len(frames) != n:
            raise SystemExit(f"the service analysed {n} frames, the kinematics have {len(frames)} in {t0}..{t1}")
        setup = base.write_setup(tmp, states_path, t0, t1, "results", tr.loads)
        runs = []
        for rep in range(args.repeats):
            base.log(f"OpenSim: run {rep + 1}/{args.repeats}, {n} frames {t0:.4f}..{t1:.4f} s ...")
            dt, files = base.timed_run(setup, tmp / "results", tr)
            for f in files:
                times = [r[0] for r in base.read_sto(f)[2]]
                if len(times) != n or any(abs(a - b) > 1e-9 for a, b in zip(times, frames)):
                    raise SystemExit(f"OpenSim: {f.name} has {len(times)} rows, not the service's {n} frames")
            runs.append(dt)
    os_s = statistics.median(runs)
    load_after = os.getloadavg()[0]
    ratio = os_s * 1e3 / gd["p50_ms"]
    report = {
        "benchmark": "POST /v1/induced-positions (gait2354_walk1's files as multipart, inline model, left swing "
                     "toe-off to peak knee flexion) vs OpenSim 4.6 AnalyzeTool.run() with InducedAccelerations on "
                     "the same frames",
        "frames": n, "t0_s": t0, "t1_s": t1, "request_bytes": gd["request_bytes"],
        "gaitdecomp": {"p50_ms": gd["p50_ms"], "analyses_per_s": gd["analyses_per_s"], "clients": gd["clients"],
                       "time_series_p50_ms": gd["time_series_p50_ms"],
                       "time_series_ratio_median": gd["time_series_ratio_median"]},
        "opensim": {"run_s_median": os_s, "runs_s": runs},
        "opensim_over_gaitdecomp_p50": ratio,
        "load_average_1min": {"before": load_before, "after": load_after},
    }
    text = json.dumps(report, indent=2)
    print(text)
    if args.json_out:
        Path(args.json_out).write_text(text + "\n")
    base.log(f"{n} frames ({t0:.4f}..{t1:.4f} s): gaitdecomp over HTTP p50 {gd['p50_ms']:.2f} ms, "
             f"{gd['analyses_per_s']:.0f} analyses/s from {gd['clients']} clients; OpenSim AnalyzeTool.run() "
             f"{os_s * 1e3:.0f} ms (median of {len(runs)}) -> {ratio:.0f}x; with time_series "
             f"{gd['time_series_ratio_median']:.2f}x the answer without; load average {load_before:.1f} -> "
             f"{load_after:.1f}")


if __name__ == "__main__":
    main()
