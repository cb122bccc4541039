#!/usr/bin/env python3
"""Whole-process cost per frame of `gaitdecomp iaa` (output written to a file) vs OpenSim 4.6, one run.

Usage (from the repository root, after `cargo build --release`):

    python3 tools/bench/iaa_cli_vs_opensim.py [--gaitdecomp target/release/gaitdecomp] [--repeats 5]
                                              [--gd-repeats 30] [--json-out PATH]

The JSON report goes to stdout, the human summary to stderr.

What it answers: a lab runs `gaitdecomp iaa ... > result.json` on a whole trial. What does one more frame
cost, everything included (the analysis, building the document, writing it), against one more frame of
OpenSim's AnalyzeTool + InducedAccelerations? tools/bench/iaa_vs_opensim.py times the analysis alone
(bench-iaa: no parsing, no output); this script times whole processes.

Inputs: the gait2354 trial of tools/bench/iaa_vs_opensim.py (../shared/opensim/trials/gait2354_walk1, the
CMC states, forces and actuators, ExternalLoads subject01_walk1_grf.xml, rolling contact on both calcanei,
80 contributors), on EVERY kinematics row: 54 frames, 0.83 .. 1.19 s. The OpenSim model, states file and
setup are those of iaa_vs_opensim.py (its functions are imported), with the time range widened.

gaitdecomp side (what is timed)
    `gaitdecomp iaa <inputs>` as a subprocess, stdout redirected to a file in a temporary directory,
    wall clock around the whole process (time.perf_counter around subprocess.run): reading the model and
    the files, the analysis on one thread, building and writing the document. Two frame counts: 1 frame
    (--from 0.83 --to 0.83) and all 54 frames; per_frame_us = (T54 - T1) / 53, the marginal cost of one
    more frame of the whole process. Each repetition runs both, adjacent, in alternating order, and the
    marginal is taken per repetition (paired), median over --gd-repeats. The default layout for a file
    (compact) is the headline; --pretty (the layout a terminal gets) is measured the same way.

OpenSim side (what is timed)
    As iaa_vs_opensim.py: AnalyzeTool.run() only (model and tool built beforehand). Two frame counts:
    N = 27 frames (the first 27 rows, 0.83 .. 1.0068 s) and 2N = 54 (every row); per_frame_us =
    (T54 - T27) / 27. Adjacent pairs, alternating order, median over --repeats.

Checks: gaitdecomp's 54-frame file parses, has 54 frames at the CMC row times and 80 contributors;
OpenSim's 54-frame run has 54 rows in every result storage (27 in the N run); every contributor's
acceleration of every coordinate at every frame agrees with OpenSim's at IAA.md's tolerance
(1e-6 * max|total| + 1e-6 per coordinate); the pretty file parses to the same document as the compact one.
Exit status 1 if a check fails.

Caveats: both sides share the (2-core) machine; other load inflates both, and the whole-process gaitdecomp
figure (tens of ms) more in relative terms than OpenSim's (seconds): the 1-minute load average before and
after is reported, and so are the same marginals in CPU time (user + system: getrusage of the gaitdecomp
processes, time.process_time() around OpenSim's run), which leave out the time spent waiting for a core. Python's subprocess start-up is in both gaitdecomp runs and cancels in the marginal.
"""

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import iaa_vs_opensim as base  # noqa: E402  (the OpenSim set-up, shared)

osim = base.osim
REPO = base.REPO


def gd_inputs(tr):
    act = ["--actuators", str(tr.actuators)] if tr.actuators is not None else []
    return ["--model", str(tr.model)] + act + ["--kinematics", str(tr.q), "--speeds", str(tr.u),
                                                "--accelerations", str(tr.udot), "--forces", str(tr.forces),
                                                "--external-loads", str(tr.loads)]


def children_cpu_s():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def gd_run(cmd, out_path):
    """(wall, CPU) time of one `gaitdecomp iaa` process writing its document to out_path."""
    with open(out_path, "wb") as out:
        c = children_cpu_s()
        t = time.perf_counter()
        p = subprocess.run(cmd, stdout=out, stderr=subprocess.PIPE)
        dt = time.perf_counter() - t
        dc = children_cpu_s() - c
    if p.returncode != 0:
        raise SystemExit(f"failed: {' '.join(cmd)}\n{p.stderr.decode()}")
    return dt, dc


def os_timed_run(setup, results_dir, tr):
    """base.timed_run, with the CPU time of this process around it (run() is single-threaded;
    the model building before it is CPU too, so it is measured as a difference of two runs)."""
    c = time.process_time()
    dt, files = base.timed_run(setup, results_dir, tr)
    return dt, time.process_time() - c, files


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--gaitdecomp", default=str(REPO / "target/release/gaitdecomp"))
    ap.add_argument("--repeats", type=int, default=5, help="OpenSim repetitions (pairs of runs); median")
    ap.add_argument("--gd-repeats", type=int, default=30, help="gaitdecomp repetitions (pairs of runs); median")
    ap.add_argument("--json-out", help="also write the JSON report here")
    args = ap.parse_args()
    tr = base.TRIALS["gait2354_walk1"]
    gd = str(Path(args.gaitdecomp).resolve())
    load_before = os.getloadavg()[0]
    osim.Logger.removeFileSink()
    osim.Logger.setLevelString("Warn")

    with tempfile.TemporaryDirectory(prefix="iaa_cli_vs_opensim_") as td:
        tmp = Path(td)
        states_path, kin_times = base.write_states(tmp, tr)
        n_all = len(kin_times)
        if n_all != 54:
            raise SystemExit(f"the trial has {n_all} kinematics rows, expected 54")
        t0, t_half, t1 = kin_times[0], kin_times[n_all // 2 - 1], kin_times[-1]
        n_half = n_all // 2

        # ---- gaitdecomp: whole processes, 1 and 54 frames, compact (a file's default) and pretty
        inputs = gd_inputs(tr)
        cmds = {
            ("compact", 1): [gd, "iaa"] + inputs + ["--from", repr(t0), "--to", repr(t0)],
            ("compact", n_all): [gd, "iaa"] + inputs,
        }
        cmds[("pretty", 1)] = cmds[("compact", 1)] + ["--pretty"]
        cmds[("pretty", n_all)] = cmds[("compact", n_all)] + ["--pretty"]
        files = {k: tmp / f"gd_{k[0]}_{k[1]}.json" for k in cmds}
        for k, cmd in cmds.items():                    # warm-up (page cache), and the files checked below
            gd_run(cmd, files[k])
        gd_runs = {k: [] for k in cmds}
        gd_cpu = {k: [] for k in cmds}
        base.log(f"gaitdecomp: {args.gd_repeats} pairs of whole-process runs per layout ...")
        for rep in range(args.gd_repeats):
            for layout in ("compact", "pretty"):
                order = (1, n_all) if rep % 2 == 0 else (n_all, 1)
                for n in order:
                    wall, cpu = gd_run(cmds[(layout, n)], files[(layout, n)])
                    gd_runs[(layout, n)].append(wall)
                    gd_cpu[(layout, n)].append(cpu)
        sizes = {f"{k[0]}_{k[1]}": files[k].stat().st_size for k in cmds}
        doc = json.loads(files[("compact", n_all)].read_text())
        if json.loads(files[("pretty", n_all)].read_text()) != doc:
            raise SystemExit("the pretty and compact documents differ")
        coords = [c["name"] for c in doc["coordinates"]]
        contributors = doc["contributors"]
        frames = doc["frames"]
        if len(frames) != n_all or len(contributors) != tr.contributors or \
                any(abs(f["time_s"] - t) > 1e-9 for f, t in zip(frames, kin_times)):
            raise SystemExit(f"gaitdecomp: {len(frames)} frames, {len(contributors)} contributors")

        # ---- OpenSim: N and 2N frames
        setups = {n_half: base.write_setup(tmp, states_path, t0, t_half, f"results_{n_half}", tr.loads),
                  n_all: base.write_setup(tmp, states_path, t0, t1, f"results_{n_all}", tr.loads)}
        os_runs = {n_half: [], n_all: []}
        os_cpu = {n_half: [], n_all: []}
        for rep in range(args.repeats):
            for n in ((n_half, n_all) if rep % 2 == 0 else (n_all, n_half)):
                base.log(f"OpenSim: repetition {rep + 1}/{args.repeats}, {n}-frame run ...")
                dt, cpu, result_files = os_timed_run(setups[n], tmp / f"results_{n}", tr)
                os_cpu[n].append(cpu)
                for fpath in result_files:
                    if len(base.read_sto(fpath)[2]) != n:
                        raise SystemExit(f"OpenSim {n}-frame run: {fpath.name} does not have {n} rows")
                os_runs[n].append(dt)
        os_out = base.read_iaa_outputs(tmp / f"results_{n_all}", coords)

    # ---- agreement, every frame, contributor and coordinate
    worst = {"abs": 0.0, "ratio_to_tol": 0.0}
    for c_i, c in enumerate(coords):
        times, labels, rows = os_out[c]
        if labels != contributors or len(rows) != n_all:
            raise SystemExit(f"OpenSim {c}: {len(rows)} rows, contributors {labels[:3]}...")
        ci = contributors.index("total")
        tol = 1e-6 * max(abs(r[ci]) for r in rows) + 1e-6
        for f in range(n_all):
            for j, name in enumerate(contributors):
                d = abs(rows[f][j] - frames[f]["acc"][name][c_i])
                if d / tol > worst["ratio_to_tol"]:
                    worst = {"abs": d, "ratio_to_tol": d / tol, "coordinate": c, "contributor": name,
                             "time_s": frames[f]["time_s"]}

    # ---- figures
    def gd_marginal(layout):
        return [(a - b) / (n_all - 1) * 1e6 for a, b in zip(gd_runs[(layout, n_all)], gd_runs[(layout, 1)])]

    gd_marg = {layout: gd_marginal(layout) for layout in ("compact", "pretty")}
    gd_pf = {layout: statistics.median(v) for layout, v in gd_marg.items()}
    os_marg = [(a - b) / (n_all - n_half) * 1e6 for a, b in zip(os_runs[n_all], os_runs[n_half])]
    os_pf = statistics.median(os_marg)
    # The same marginals in CPU time (user + system): what a busy machine's waiting leaves out.
    gd_cpu_pf = {layout: statistics.median([(a - b) / (n_all - 1) * 1e6 for a, b in
                                            zip(gd_cpu[(layout, n_all)], gd_cpu[(layout, 1)])])
                 for layout in ("compact", "pretty")}
    os_cpu_pf = statistics.median([(a - b) / (n_all - n_half) * 1e6 for a, b in zip(os_cpu[n_all], os_cpu[n_half])])
    load_after = os.getloadavg()[0]
    report = {
        "benchmark": "gaitdecomp iaa whole process (document written to a file) vs OpenSim 4.6 AnalyzeTool, "
                     "marginal cost per frame",
        "trial": "gait2354_walk1, every kinematics row", "frames": n_all, "contributors": len(contributors),
        "gaitdecomp": {
            "binary": gd,
            "per_frame_us": gd_pf,
            "per_frame_us_all": gd_marg,
            "process_s": {f"{k[0]}_{k[1]}_frames": v for k, v in gd_runs.items()},
            "process_s_median": {f"{k[0]}_{k[1]}_frames": statistics.median(v) for k, v in gd_runs.items()},
            "document_bytes": sizes,
            "commands": {f"{k[0]}_{k[1]}_frames": " ".join(v) + " > FILE" for k, v in cmds.items()},
            "repeats": args.gd_repeats,
            "timed": f"wall time of the whole process; per_frame_us = (T{n_all} - T1) / {n_all - 1}, per "
                     "adjacent pair, median",
        },
        "opensim": {
            "version": osim.__version__,
            "per_frame_us": os_pf,
            "per_frame_us_all": os_marg,
            "run_s": {f"{n}_frames": v for n, v in os_runs.items()},
            "repeats": args.repeats,
            "timed": f"AnalyzeTool.run(); per_frame_us = (T{n_all} - T{n_half}) / {n_all - n_half}, per "
                     "adjacent pair, median",
        },
        "cpu_time": {
            "gaitdecomp_per_frame_us": gd_cpu_pf, "opensim_per_frame_us": os_cpu_pf,
            "ratio_compact": os_cpu_pf / gd_cpu_pf["compact"], "ratio_pretty": os_cpu_pf / gd_cpu_pf["pretty"],
            "measured": "user + system CPU time of the gaitdecomp processes (getrusage of children) and of "
                        "this process around AnalyzeTool.run() (with the model building before it, the same "
                        "in both runs of a pair); marginals as for wall time",
        },
        "ratio": {"opensim_per_frame_over_gaitdecomp_compact": os_pf / gd_pf["compact"],
                  "opensim_per_frame_over_gaitdecomp_pretty": os_pf / gd_pf["pretty"]},
        "agreement": {"worst": worst, "tolerance": "1e-6 * max_frames|total| + 1e-6 per coordinate (IAA.md)",
                      "pass": worst["ratio_to_tol"] <= 1.0},
        "machine": {"cpus": os.cpu_count(), "loadavg_1min": {"before": load_before, "after": load_after}},
    }
    text = json.dumps(report, indent=2)
    print(text)
    if args.json_out:
        Path(args.json_out).write_text(text + "\n")
    med = report["gaitdecomp"]["process_s_median"]
    base.log(f"""
gaitdecomp iaa, whole process, document to a file: gait2354_walk1, {n_all} frames x {len(contributors)} contributors
  gaitdecomp compact (a file's default): {gd_pf['compact']:8.1f} us/frame marginal  (T1 {med['compact_1_frames'] * 1e3:.1f} ms, T{n_all} {med[f'compact_{n_all}_frames'] * 1e3:.1f} ms; {sizes[f'compact_{n_all}'] / 1e6:.1f} MB)
  gaitdecomp --pretty                  : {gd_pf['pretty']:8.1f} us/frame marginal  (T1 {med['pretty_1_frames'] * 1e3:.1f} ms, T{n_all} {med[f'pretty_{n_all}_frames'] * 1e3:.1f} ms; {sizes[f'pretty_{n_all}'] / 1e6:.1f} MB)
  OpenSim {osim.__version__} AnalyzeTool         : {os_pf:8.1f} us/frame marginal  ((T{n_all} - T{n_half}) / {n_all - n_half}, median of {args.repeats})
  ratio OpenSim / gaitdecomp: {os_pf / gd_pf['compact']:.0f}x (compact), {os_pf / gd_pf['pretty']:.0f}x (pretty)
  the same in CPU time: gaitdecomp {gd_cpu_pf['compact']:.1f} / {gd_cpu_pf['pretty']:.1f} us/frame, OpenSim {os_cpu_pf:.1f} us/frame: {os_cpu_pf / gd_cpu_pf['compact']:.0f}x (compact), {os_cpu_pf / gd_cpu_pf['pretty']:.0f}x (pretty)
  agreement: worst {worst['abs']:.2e} ({worst['ratio_to_tol']:.3f} of tolerance, {worst.get('contributor')} / {worst.get('coordinate')}) -> {'PASS' if report['agreement']['pass'] else 'FAIL'}
  load average before/after {load_before:.2f}/{load_after:.2f}""")
    return 0 if report["agreement"]["pass"] else 1


if __name__ == "__main__":
    sys.exit(main())
