#!/usr/bin/env python3
"""Per-frame cost of static optimization: gaitdecomp vs OpenSim 4.6 (one run, same inputs).

Usage (from the repository root, after `cargo build --release`):

    python3 tools/bench/so_vs_opensim.py [--gaitdecomp target/release/gaitdecomp] [--from 0.83 --to 1.19]
                                         [--repeats 3] [--gd-repetitions 20] [--json-out PATH]

The JSON report goes to stdout, the human summary to stderr (so `... > report.json` keeps both apart).
Exit status 1 if the activations of the two sides differ by more than 1e-3 (see "Check").

Inputs (read in place, never written or copied into the repository), ../shared/opensim:
model models/gait2354_subject01.osim (54 Thelen2003Muscles), trials/gait2354_walk1/gait2354_CMC_Actuators.xml
(23 reserve/residual actuators, appended to the model's ForceSet: replace_force_set false),
subject01_walk1_Kinematics_q.sto / _u.sto (q, u; rotational columns in degrees), ExternalLoads
subject01_walk1_grf.xml. Frames: the kinematics rows in [--from, --to] (default 0.83 .. 1.19 s, the left
swing: all 54 CMC rows, the frames of ../shared/reference/gait2354_walk1/static_optimization.json).
Both sides solve every row of the window, each frame on its own: minimise sum of squared activations/controls
of the 77 actuators subject to the equations of motion, u-dot = derivative of the quintic spline through ALL
rows of the speeds (OpenSim's StaticOptimization::begin; gaitdecomp with --speeds and no --accelerations).

OpenSim settings (those of the reference run, ../shared/reference/README.md "static_optimization.json")
    AnalyzeTool + StaticOptimization: use_model_force_set true, activation_exponent 2,
    use_muscle_physiology true, optimizer_convergence_criterion 1e-8, optimizer_max_iterations 10000,
    step_interval 1, in_degrees true; states_file (q, u of the Kinematics files, rotational columns
    deg -> rad, full state-variable names /jointset/<joint>/<coord>/value and /speed; the muscles'
    activation and fiber-length states are not in the file, AnalyzeTool sets them to their defaults and
    SO does not use them), no coordinates_file / speeds_file, lowpass_cutoff_frequency_for_coordinates -1,
    solve_for_equilibrium_for_auxiliary_states false, no controllers, output_precision 16.

OpenSim side (set-up, not timed)
    The states file and two AnalyzeTool setups (N frames: initial_time = first row of the window,
    final_time = last row; 1 frame: initial_time = final_time = first row) are written to a tempfile
    directory, deleted at the end; OpenSim's results go there too. Per timed run: the model is loaded
    with the Python API (`Model(osim)`) and the CMC actuators are appended (`ForceSet(xml)`, each cloned
    into `addForce`: what AbstractTool does for force_set_files with replace_force_set false), then
    `AnalyzeTool(setup, False)` reads the setup, `setModel(model)` adds the StaticOptimization to it,
    `setLoadModelAndInput(True)` makes run() read the states file (as a setup with a model_file does).
    The states-file builder and the .sto reader are those of tools/bench/iaa_vs_opensim.py (imported).

OpenSim side (what is timed)
    `AnalyzeTool.run()` only, wall clock (time.perf_counter). Each repetition times two runs, adjacent,
    their order alternating: N = all rows of the window, and 1 frame. run() = create the ExternalLoads
    (read .mot, splines), initSystem, read the states file and form the state storage, then
    StaticOptimization begin() (GCVSplineSet of all states columns and its derivative, the muscle-force
    set-up) and per frame: set the state, realize, record() = the constraint matrix by unit
    perturbations (prepareToOptimize) and a new SimTK::Optimizer (IPOPT, from 0) to convergence
    1e-8; finally the activation/force .sto files are written. Reported:
      * per_frame_us (headline) = (T_N - T_1) / (N - 1): the marginal cost of one more frame, i.e.
        OpenSim's per-frame SO cost with the fixed set-up (initSystem, loads, splines, file output of
        the first row) removed;
      * whole_run_per_frame_us = T_N / N.
    Median over --repeats repetitions (about 0.9 s per frame at 1e-8: a 54-frame run is ~50 s).

gaitdecomp side (what is timed)
    Whole processes `gaitdecomp static-optimization --model M --actuators A --kinematics Q --speeds U
    --external-loads X --from t0 --to t1` (JSON on stdout, redirected to a file in the tempfile
    directory), wall clock around subprocess.run: process start, reading and parsing the model, the
    actuators, q, u and the loads, the quintic spline of u, the loads splines, the solve of every frame
    (clarabel interior point + exact active-set finish), the JSON report. Each repetition times a run
    over the N frames and one over 1 frame (--from t0 --to t0), adjacent, order alternating,
    --gd-repetitions repetitions (default 20; one untimed warm-up run first). Reported:
      * per_frame_us (headline) = median of (T_N - T_1) / (N - 1), the same marginal as OpenSim's;
      * process_s = median T_N (the whole command over the window) and process_per_frame_us = T_N / N;
      * one_frame_process_s = median T_1 (the fixed cost of one process).

Ratio
    opensim per_frame_us / gaitdecomp per_frame_us (the headline; goal >= 100x), and for context the
    OpenSim marginal over gaitdecomp's whole process per frame, and whole run over whole process.

Check
    gaitdecomp's frames[].activation (N-frame run, actuators by name) against OpenSim's
    `<tool>_StaticOptimization_activation.sto` of its last timed N-frame run, matched by column name
    and row time (both must have the same N rows at the same times and the same 77 actuators):
    max |difference| over all frames and actuators, expected <= 1e-3 (OpenSim's IPOPT stops short of
    the exact optimum gaitdecomp reaches: ~5e-4 at 1e-8, tests/static_optimization_reference.rs).
    The 1-frame runs must give 1 row at t0.

Caveats
    * Both sides run on the same (2-core) machine; other load inflates the numbers. The 1-minute load
      average before/after is reported.
    * OpenSim's log level is Warn (file sink removed), so SO's per-frame info lines are not written;
      during run() fd 1 and fd 2 go to a log file in the tempfile directory (not to a terminal; the
      JSON on stdout stays clean), of which the report keeps counts (opensim.log_of_last_runs): 108
      warnings that the muscles' activation/fiber_length columns are not in the states file (defaults
      assumed, unused by SO), and per frame IPOPT's "Restoration failed (status -2)": at every frame
      here, as in the reference run (static_optimization.json frames[].optimizer.status "failed"); SO
      records IPOPT's last iterate anyway, and that is what is compared (the check above).
    * The marginal figure assumes the fixed part does not depend on the number of frames; what it keeps
      besides the solve is writing one more row of the result files (OpenSim) or of the JSON
      (gaitdecomp: every frame's activations, forces, capacities, EoM residuals ...).
"""

import argparse
import contextlib
import json
import math
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.dont_write_bytecode = True          # importing the sibling script writes no __pycache__ into the checkout
sys.path.insert(0, str(Path(__file__).resolve().parent))
import opensim as osim  # noqa: E402
from iaa_vs_opensim import classify_rotational, in_degrees, log, quiet, read_sto  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
SHARED = REPO.parent / "shared"
TRIAL = SHARED / "opensim/trials/gait2354_walk1"
MODEL = SHARED / "opensim/models/gait2354_subject01.osim"
ACTUATORS = TRIAL / "gait2354_CMC_Actuators.xml"
Q = TRIAL / "subject01_walk1_Kinematics_q.sto"
U = TRIAL / "subject01_walk1_Kinematics_u.sto"
LOADS = TRIAL / "subject01_walk1_grf.xml"
TOOL_NAME = "so_bench"
SO_NAME = "StaticOptimization"
TOLERANCE = 1e-3
N_ACTUATORS = 77


# --------------------------------------------------------------------------- OpenSim set-up (not timed)


def build_model():
    """The trial model as loaded, the CMC actuators appended (replace_force_set false)."""
    with quiet():
        model = osim.Model(str(MODEL))
        cmc = osim.ForceSet(str(ACTUATORS))
        for i in range(cmc.getSize()):
            f = cmc.get(i).clone()
            model.addForce(f)
            f.thisown = False
        model.finalizeFromProperties()
    return model


def write_states(tmp, model):
    """States file: every coordinate's value and speed (full state-variable names), SI (rad, rad/s), all
    kinematics rows (SO's spline uses them all). The muscle states are left out (defaults)."""
    with quiet():
        model.initSystem()
    rot = classify_rotational(model)
    hq, lq, rq = read_sto(Q)
    hu, lu, ru = read_sto(U)
    if [r[0] for r in rq] != [r[0] for r in ru]:
        raise SystemExit("q and u files have different time grids")
    dq, du = in_degrees(hq), in_degrees(hu)
    names = model.getStateVariableNames()
    svn = {names.get(i) for i in range(names.getSize())}
    cols = []
    for c in model.getCoordinateSet():
        n, p = c.getName(), c.getAbsolutePathString()
        s = (math.pi / 180.0) if rot[n] else 1.0
        cols.append((p + "/value", lq.index(n), rq, s if dq else 1.0))
        cols.append((p + "/speed", lu.index(n), ru, s if du else 1.0))
    missing = [c[0] for c in cols if c[0] not in svn]
    if missing:
        raise SystemExit(f"state names not in the model: {missing}")
    path = tmp / "states.sto"
    with open(path, "w") as f:
        f.write(f"states\nversion=1\nnRows={len(rq)}\nnColumns={len(cols) + 1}\ninDegrees=no\nendheader\n")
        f.write("\t".join(["time"] + [c[0] for c in cols]) + "\n")
        for i, r in enumerate(rq):
            f.write("\t".join([repr(r[0])] + [repr(src[i][k] * s) for _, k, src, s in cols]) + "\n")
    return path, [r[0] for r in rq]


def write_setup(tmp, states_path, t0, t1, results):
    path = tmp / f"setup_{results}.xml"
    path.write_text(f"""<?xml version="1.0" encoding="UTF-8"?>
<OpenSimDocument Version="40000">
  <AnalyzeTool name="{TOOL_NAME}">
    <model_file>Unassigned</model_file>
    <replace_force_set>false</replace_force_set>
    <force_set_files></force_set_files>
    <results_directory>{tmp / results}</results_directory>
    <output_precision>16</output_precision>
    <initial_time>{t0!r}</initial_time>
    <final_time>{t1!r}</final_time>
    <solve_for_equilibrium_for_auxiliary_states>false</solve_for_equilibrium_for_auxiliary_states>
    <AnalysisSet name="Analyses">
      <objects>
        <StaticOptimization name="{SO_NAME}">
          <on>true</on>
          <step_interval>1</step_interval>
          <in_degrees>true</in_degrees>
          <use_model_force_set>true</use_model_force_set>
          <activation_exponent>2</activation_exponent>
          <use_muscle_physiology>true</use_muscle_physiology>
          <optimizer_convergence_criterion>1e-08</optimizer_convergence_criterion>
          <optimizer_max_iterations>10000</optimizer_max_iterations>
        </StaticOptimization>
      </objects>
      <groups />
    </AnalysisSet>
    <ControllerSet name="Controllers">
      <objects />
      <groups />
    </ControllerSet>
    <external_loads_file>{LOADS}</external_loads_file>
    <states_file>{states_path}</states_file>
    <lowpass_cutoff_frequency_for_coordinates>-1</lowpass_cutoff_frequency_for_coordinates>
  </AnalyzeTool>
</OpenSimDocument>
""")
    return path


@contextlib.contextmanager
def output_to(path):
    """fd 1 and fd 2 -> `path` (OpenSim's console log and anything the C++ side prints: not timed to a
    terminal, and the JSON on stdout stays clean)."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved = os.dup(1), os.dup(2)
    with open(path, "w") as f:
        os.dup2(f.fileno(), 1)
        os.dup2(f.fileno(), 2)
        try:
            yield
        finally:
            os.dup2(saved[0], 1)
            os.dup2(saved[1], 2)
            os.close(saved[0])
            os.close(saved[1])


def summarize_log(path):
    """Counts of what OpenSim logged during one run()."""
    text = path.read_text(errors="replace")
    return {"optimizer_failed_frames": text.count("could not find a solution at time"),
            "ipopt_messages": sorted({l.split("Optimizer failed:", 1)[1].strip()
                                      for l in text.splitlines() if "Optimizer failed:" in l}),
            "missing_state_columns": text.count("not found by Model::formStateStorage()"),
            "lines": len(text.splitlines())}


def timed_run(setup, results_dir):
    """Fresh model and AnalyzeTool (not timed), then time AnalyzeTool.run() only."""
    shutil.rmtree(results_dir, ignore_errors=True)   # no stale result files from an earlier run
    model = build_model()
    tool = osim.AnalyzeTool(str(setup), False)   # settings + analysis from the setup, no model file
    tool.setModel(model)                         # adds a copy of the StaticOptimization to the model
    tool.setToolOwnsModel(False)
    tool.setLoadModelAndInput(True)              # run() reads states_file (as with a model_file)
    log_path = results_dir.parent / f"{results_dir.name}.log"
    ok = False
    try:
        with output_to(log_path):
            t = time.perf_counter()
            ok = tool.run()
            dt = time.perf_counter() - t
    finally:
        if not ok:
            log(f"AnalyzeTool.run() failed ({setup.name}); its log ends:\n"
                + "\n".join(log_path.read_text(errors="replace").splitlines()[-30:]))
    del tool                                     # the tool before the model it refers to
    del model
    if not ok:
        raise SystemExit(f"AnalyzeTool.run() failed ({setup.name})")
    return dt, summarize_log(log_path)


def read_activations(results_dir):
    path = results_dir / f"{TOOL_NAME}_{SO_NAME}_activation.sto"
    _, labels, rows = read_sto(path)
    return labels[1:], [r[0] for r in rows], [r[1:] for r in rows]


# --------------------------------------------------------------------------- gaitdecomp


def gd_cmd(gd, t0, t1):
    return [gd, "static-optimization", "--model", str(MODEL), "--actuators", str(ACTUATORS),
            "--kinematics", str(Q), "--speeds", str(U), "--external-loads", str(LOADS),
            "--from", repr(t0), "--to", repr(t1)]


def gd_run(cmd, out_path):
    """One whole process, stdout to a file; returns the wall time."""
    with open(out_path, "w") as out:
        t = time.perf_counter()
        p = subprocess.run(cmd, stdout=out, stderr=subprocess.PIPE, text=True)
        dt = time.perf_counter() - t
    if p.returncode != 0:
        raise SystemExit(f"failed: {' '.join(cmd)}\n{p.stderr}")
    return dt


def main():
    global MODEL
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--gaitdecomp", default=str(REPO / "target/release/gaitdecomp"))
    ap.add_argument("--model", default=str(MODEL),
                    help="the model (default gait2354_subject01.osim; e.g. gait2354_subject01_locked.osim "
                         "for locked coordinates)")
    ap.add_argument("--from", dest="t_from", type=float, default=0.83, help="first time (s), default 0.83")
    ap.add_argument("--to", dest="t_to", type=float, default=1.19, help="last time (s), default 1.19")
    ap.add_argument("--repeats", type=int, default=3, help="OpenSim repetitions (pairs of runs); median")
    ap.add_argument("--gd-repetitions", type=int, default=20, help="gaitdecomp repetitions (pairs); median")
    ap.add_argument("--json-out", help="also write the JSON report here")
    args = ap.parse_args()
    MODEL = Path(args.model).resolve()
    gd = str(Path(args.gaitdecomp).resolve())
    if not Path(gd).is_file():
        raise SystemExit(f"{gd}: no such binary (cargo build --release, or --gaitdecomp PATH)")
    load_before = os.getloadavg()[0]

    osim.Logger.removeFileSink()
    osim.Logger.setLevelString("Warn")

    _, _, rq = read_sto(Q)
    times = [r[0] for r in rq if args.t_from - 1e-9 <= r[0] <= args.t_to + 1e-9]
    n = len(times)
    if n < 2:
        raise SystemExit(f"the window [{args.t_from}, {args.t_to}] s holds {n} kinematics rows (2 or more needed)")
    t0, t1 = times[0], times[-1]

    with tempfile.TemporaryDirectory(prefix="so_vs_opensim_") as td:
        tmp = Path(td)

        # ---- gaitdecomp: output (check), warm-up, timing
        cmd_n, cmd_1 = gd_cmd(gd, t0, t1), gd_cmd(gd, t0, t0)
        log(f"gaitdecomp static-optimization: {n} frames x {args.gd_repetitions} + 1 frame x {args.gd_repetitions} ...")
        gd_run(cmd_n, tmp / "gd_N.json")                      # warm-up (page cache), output kept for the check
        gd_so = json.loads((tmp / "gd_N.json").read_text())
        gd_runs = {"N": [], "1": []}
        for rep in range(args.gd_repetitions):
            for key in (("N", "1") if rep % 2 == 0 else ("1", "N")):
                gd_runs[key].append(gd_run(cmd_n if key == "N" else cmd_1, tmp / f"gd_{key}.json"))
        gd_one = json.loads((tmp / "gd_1.json").read_text())
        gd_names = [a["name"] for a in gd_so["actuators"]]
        gd_times = [f["time_s"] for f in gd_so["frames"]]
        if len(gd_times) != n or any(abs(a - b) > 1e-9 for a, b in zip(gd_times, times)):
            raise SystemExit(f"gaitdecomp frames at {gd_times}, expected the rows {times}")
        if len(gd_one["frames"]) != 1 or abs(gd_one["frames"][0]["time_s"] - t0) > 1e-9:
            raise SystemExit("gaitdecomp 1-frame run: not 1 frame at t0")
        if len(gd_names) != N_ACTUATORS:
            raise SystemExit(f"gaitdecomp: {len(gd_names)} actuators, expected {N_ACTUATORS}")

        # ---- OpenSim
        log("OpenSim: model and states file ...")
        m0 = build_model()
        states_path, kin_times = write_states(tmp, m0)
        n_muscles = sum(1 for i in range(m0.getForceSet().getSize())
                        if osim.Muscle.safeDownCast(m0.getForceSet().get(i)) is not None)
        n_actuators = m0.getActuators().getSize()
        del m0
        setups = {"N": write_setup(tmp, states_path, t0, t1, "results_N"),
                  "1": write_setup(tmp, states_path, t0, t0, "results_1")}
        os_runs = {"N": [], "1": []}
        os_log = {}
        for rep in range(args.repeats):
            for key in (("N", "1") if rep % 2 == 0 else ("1", "N")):
                log(f"OpenSim: repetition {rep + 1}/{args.repeats}, {n if key == 'N' else 1}-frame run ...")
                dt, os_log[key] = timed_run(setups[key], tmp / f"results_{key}")
                labels, os_t, _ = read_activations(tmp / f"results_{key}")
                want = times if key == "N" else times[:1]
                if len(os_t) != len(want) or any(abs(a - b) > 1e-9 for a, b in zip(os_t, want)):
                    raise SystemExit(f"OpenSim {key}-run: activation rows at {os_t}, expected {want}")
                os_runs[key].append(dt)
                log(f"  {dt:.2f} s; IPOPT did not report success at {os_log[key]['optimizer_failed_frames']} of "
                    f"{len(want)} frames ({', '.join(os_log[key]['ipopt_messages']) or '-'})")
        os_names, os_times, os_act = read_activations(tmp / "results_N")

    # ---- check: activations by name and row
    if sorted(os_names) != sorted(gd_names):
        raise SystemExit(f"actuators differ: only OpenSim {sorted(set(os_names) - set(gd_names))}, "
                         f"only gaitdecomp {sorted(set(gd_names) - set(os_names))}")
    col = {name: os_names.index(name) for name in gd_names}
    worst = {"abs": 0.0}
    for fi, f in enumerate(gd_so["frames"]):
        for j, name in enumerate(gd_names):
            d = abs(f["activation"][j] - os_act[fi][col[name]])
            if d >= worst["abs"]:
                worst = {"abs": d, "actuator": name, "time_s": f["time_s"],
                         "gaitdecomp": f["activation"][j], "opensim": os_act[fi][col[name]]}
    ok = worst["abs"] <= TOLERANCE

    # ---- timing
    os_marg = [(a - b) / (n - 1) * 1e6 for a, b in zip(os_runs["N"], os_runs["1"])]
    os_pf = statistics.median(os_marg)
    os_whole = statistics.median(a / n * 1e6 for a in os_runs["N"])
    gd_marg = [(a - b) / (n - 1) * 1e6 for a, b in zip(gd_runs["N"], gd_runs["1"])]
    gd_pf = statistics.median(gd_marg)
    gd_proc = statistics.median(gd_runs["N"])
    gd_proc1 = statistics.median(gd_runs["1"])
    gd_proc_pf = gd_proc / n * 1e6

    report = {
        "benchmark": "static optimization per frame, gaitdecomp static-optimization vs OpenSim 4.6 "
                     "AnalyzeTool + StaticOptimization",
        "inputs": {"model": str(MODEL), "actuators": str(ACTUATORS), "kinematics": str(Q), "speeds": str(U),
                   "external_loads": str(LOADS), "time_range_s": [args.t_from, args.t_to]},
        "machine": {"cpus": os.cpu_count()},
        "frames": n, "frame_times_s": times, "actuators": len(gd_names),
        "gaitdecomp": {
            "binary": gd,
            "per_frame_us": gd_pf,
            "per_frame_us_all": gd_marg,
            "process_s": gd_proc,
            "process_per_frame_us": gd_proc_pf,
            "one_frame_process_s": gd_proc1,
            "run_s": {"N_frames": gd_runs["N"], "1_frame": gd_runs["1"]},
            "repetitions": args.gd_repetitions,
            "optimal_frames": gd_so["checks"]["optimal_frames"],
            "command": " ".join(cmd_n),
            "timed": "whole process (parse, spline, solve, JSON to a file); per_frame_us = "
                     "(T(N frames) - T(1 frame)) / (N - 1), process_per_frame_us = T(N) / N",
        },
        "opensim": {
            "version": osim.__version__,
            "per_frame_us": os_pf,
            "per_frame_us_all": os_marg,
            "whole_run_per_frame_us": os_whole,
            "run_s": {"N_frames": os_runs["N"], "1_frame": os_runs["1"]},
            "repeats": args.repeats,
            "model": {"muscles": n_muscles, "actuators": n_actuators},
            "log_of_last_runs": os_log,
            "settings": {"use_model_force_set": True, "activation_exponent": 2, "use_muscle_physiology": True,
                         "optimizer_convergence_criterion": 1e-8, "optimizer_max_iterations": 10000,
                         "step_interval": 1, "states_file": "q, u (rad)", "coordinates_file": None,
                         "lowpass_cutoff_frequency_for_coordinates": -1},
            "timed": "AnalyzeTool.run() (tool constructed, model loaded beforehand); per_frame_us = "
                     "(T(N frames) - T(1 frame)) / (N - 1), whole_run_per_frame_us = T(N) / N",
        },
        "ratio": {"opensim_per_frame_over_gaitdecomp_per_frame": os_pf / gd_pf,
                  "opensim_per_frame_over_gaitdecomp_process_per_frame": os_pf / gd_proc_pf,
                  "opensim_whole_run_over_gaitdecomp_process": os_whole / gd_proc_pf,
                  "goal": 100, "goal_met": os_pf / gd_pf >= 100},
        "sanity_check": {
            "quantity": "activation (muscles) / control (reserves, residuals), all frames and actuators",
            "max_abs_diff": worst["abs"], "worst": worst, "tolerance": TOLERANCE, "pass": ok,
        },
    }
    report["machine"]["loadavg_1min"] = {"before": load_before, "after": os.getloadavg()[0]}

    text = json.dumps(report, indent=2)
    print(text)
    if args.json_out:
        Path(args.json_out).write_text(text + "\n")
    log(f"""
Static optimization per frame, gait2354_walk1 {t0:.4f}-{t1:.4f} s, {n} frames x {len(gd_names)} actuators
  gaitdecomp static-optimization (whole processes, median of {args.gd_repetitions}):
                         {gd_pf:10.1f} us/frame   (marginal: (T{n} - T1)/{n - 1})
                         {gd_proc * 1e3:10.1f} ms whole process over {n} frames ({gd_proc_pf:.1f} us/frame), 1 frame {gd_proc1 * 1e3:.1f} ms
  OpenSim {osim.__version__} AnalyzeTool+StaticOptimization (tol 1e-8, median of {args.repeats}):
                         {os_pf:10.1f} us/frame   (marginal: (T{n} - T1)/{n - 1})
                         {os_whole:10.1f} us/frame   (whole run(): T{n}/{n})
  ratio OpenSim / gaitdecomp per frame: {os_pf / gd_pf:.0f}x (goal 100x: {'met' if os_pf / gd_pf >= 100 else 'NOT met'}); OpenSim marginal / gaitdecomp whole process per frame: {os_pf / gd_proc_pf:.0f}x
  OpenSim: IPOPT did not report success at {os_log['N']['optimizer_failed_frames']} of {n} frames ({', '.join(os_log['N']['ipopt_messages']) or '-'}); its last iterate is recorded
  check: max |activation difference| {worst['abs']:.2e} ({worst.get('actuator')} at t = {worst.get('time_s', 0):.6f} s), tolerance {TOLERANCE:g} -> {'PASS' if ok else 'FAIL'}
  load average before/after {load_before:.2f}/{report['machine']['loadavg_1min']['after']:.2f}""")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
