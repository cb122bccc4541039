#!/usr/bin/env python3
"""gaitdecomp's static optimization of gait10dof18musc (18 Millard2012EquilibriumMuscles) against
OpenSim 4.6's own StaticOptimization, at a few frames; prints PASS or FAIL per check, exit status 1
on any FAIL. Nothing is written into the repository (a tempfile directory holds OpenSim's files).

    cargo build --release
    python3 tools/oracle/so_gait10dof.py [--gaitdecomp target/release/gaitdecomp] [--times 0.7,0.9,...]

Inputs, read in place from ../shared/opensim (never copied): models/gait10dof18musc_subject01.osim,
trials/gait10dof_walk/gait10dof_Reserve_Actuators.xml (residuals FX, FY, MZ and 7 reserves, appended:
replace_force_set false), walk_subject_Kinematics_q.sto / _u.sto (rotational columns in degrees),
subject01_walk_grf.xml.

OpenSim side: per frame, AnalyzeTool + StaticOptimization with initial_time = final_time = the row's
time, and the settings of tools/bench/so_vs_opensim.py (whose set-up functions are reused: the states
file of every row, so that SO's spline of the speeds is over the same rows as gaitdecomp's; use_model
_force_set, activation exponent 2, use_muscle_physiology, convergence 1e-8, output precision 16).
Besides, the Python API gives each muscle's capacity at the frame's state directly
(`calcInextensibleTendonActiveFiberForce(s, 1.0)`, what SO calls).

gaitdecomp side: `gaitdecomp static-optimization ... --times <the frames>`.

Checks (per frame, all actuators by name):
  * max_force of the muscles vs the API's capacity: 1e-10 relative (the capacity port is exact;
    the path length and speed agree to ~1e-12);
  * max_force vs OpenSim's force / activation from its result files: 1e-8 relative;
  * activations vs OpenSim's: 1e-3 absolute (IPOPT stops short of the exact optimum; see
    ../shared/reference/README.md, "static_optimization.json");
  * objective (sum of squared activations and controls) vs OpenSim's: 1e-5 relative (the reference
    README's tolerance; OpenSim's iterate may even be slightly below the optimum, as IPOPT leaves
    the equations of motion violated by up to its constr_viol_tol);
  * gaitdecomp's frames are verified optimal with an EoM residual <= 1e-9 of their scale.
"""

import argparse
import json
import math
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

sys.dont_write_bytecode = True
HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
sys.path.insert(0, str(REPO / "tools/bench"))
import opensim as osim  # noqa: E402
import so_vs_opensim as sv  # noqa: E402

SHARED = REPO.parent / "shared"
TRIAL = SHARED / "opensim/trials/gait10dof_walk"
sv.MODEL = SHARED / "opensim/models/gait10dof18musc_subject01.osim"
sv.ACTUATORS = TRIAL / "gait10dof_Reserve_Actuators.xml"
sv.Q = TRIAL / "walk_subject_Kinematics_q.sto"
sv.U = TRIAL / "walk_subject_Kinematics_u.sto"
sv.LOADS = TRIAL / "subject01_walk_grf.xml"


def nearest_rows(times, wanted):
    return [min(range(len(times)), key=lambda i: abs(times[i] - t)) for t in wanted]


def capacities(model, states_path, rows):
    """{row: {muscle: calcInextensibleTendonActiveFiberForce(s, 1)}} at the states file's rows."""
    s = model.initSystem()
    _, labels, data = sv.read_sto(states_path)
    coords = {c.getAbsolutePathString(): c for c in model.getCoordinateSet()}
    muscles = [osim.Muscle.safeDownCast(f) for f in model.getForceSet()]
    muscles = [m for m in muscles if m is not None]
    out = {}
    for r in rows:
        for k, lab in enumerate(labels[1:], start=1):
            path, what = lab.rsplit("/", 1)
            if what == "value":
                coords[path].setValue(s, data[r][k], False)
            else:
                coords[path].setSpeedValue(s, data[r][k])
        model.realizeVelocity(s)
        out[r] = {m.getName(): m.calcInextensibleTendonActiveFiberForce(s, 1.0) for m in muscles}
    return out


def read_result(results_dir, what):
    _, labels, rows = sv.read_sto(results_dir / f"{sv.TOOL_NAME}_{sv.SO_NAME}_{what}.sto")
    return labels[1:], rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--gaitdecomp", default=str(REPO / "target/release/gaitdecomp"))
    ap.add_argument("--times", default="0.7,0.9,1.1,1.3,1.5,1.7", help="frames (s), nearest rows")
    args = ap.parse_args()
    gd = str(Path(args.gaitdecomp).resolve())
    if not Path(gd).is_file():
        raise SystemExit(f"{gd}: no such binary (cargo build --release, or --gaitdecomp PATH)")
    osim.Logger.removeFileSink()
    osim.Logger.setLevelString("Warn")
    _, _, rq = sv.read_sto(sv.Q)
    kin_times = [r[0] for r in rq]
    rows = nearest_rows(kin_times, [float(t) for t in args.times.split(",")])
    times = [kin_times[r] for r in rows]

    cmd = [gd, "static-optimization", "--model", str(sv.MODEL), "--actuators", str(sv.ACTUATORS),
           "--kinematics", str(sv.Q), "--speeds", str(sv.U), "--external-loads", str(sv.LOADS),
           "--times", ",".join(repr(t) for t in times)]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit(f"failed: {' '.join(cmd)}\n{p.stderr}")
    ours = json.loads(p.stdout)
    names = [a["name"] for a in ours["actuators"]]
    muscles = [a["name"] for a in ours["actuators"] if a["kind"] == "muscle"]

    results = []
    with tempfile.TemporaryDirectory(prefix="so_gait10dof_") as td:
        tmp = Path(td)
        model = sv.build_model()
        states_path, _ = sv.write_states(tmp, model)
        api = capacities(model, states_path, rows)
        del model
        for r, t in zip(rows, times):
            setup = sv.write_setup(tmp, states_path, t, t, f"results_{r}")
            sv.timed_run(setup, tmp / f"results_{r}")
            la, act = read_result(tmp / f"results_{r}", "activation")
            lf, force = read_result(tmp / f"results_{r}", "force")
            if len(act) != 1 or abs(act[0][0] - t) > 1e-9:
                raise SystemExit(f"OpenSim: expected one row at {t}, found {[a[0] for a in act]}")
            results.append((r, t, dict(zip(la, act[0][1:])), dict(zip(lf, force[0][1:]))))
        shutil.rmtree(tmp, ignore_errors=True)

    worst = {"capacity_vs_api": 0.0, "capacity_vs_result_files": 0.0, "activation": 0.0,
             "objective_excess": -math.inf, "eom_relative": 0.0}
    where = {}
    optimal = True
    for (r, t, os_act, os_force), f in zip(results, ours["frames"]):
        if abs(f["time_s"] - t) > 1e-9:
            raise SystemExit(f"gaitdecomp frame at {f['time_s']}, expected {t}")
        optimal &= bool(f["convergence"]["optimal"])
        worst["eom_relative"] = max(worst["eom_relative"], f["convergence"]["eom_residual_relative"])
        os_obj = sum(os_act[n] ** 2 for n in names)
        excess = abs(f["objective"] - os_obj) / os_obj
        worst["objective_excess"] = max(worst["objective_excess"], excess)
        for j, n in enumerate(names):
            d = abs(f["activation"][j] - os_act[n])
            if d > worst["activation"]:
                worst["activation"], where["activation"] = d, f"{n} at {t} s: {f['activation'][j]} vs {os_act[n]}"
            if n in muscles:
                fmax = f["max_force"][j]
                d = abs(fmax - api[r][n]) / max(1.0, abs(api[r][n]))
                if d > worst["capacity_vs_api"]:
                    worst["capacity_vs_api"], where["capacity_vs_api"] = d, f"{n} at {t} s: {fmax} vs {api[r][n]}"
                if abs(os_act[n]) > 1e-6:
                    implied = os_force[n] / os_act[n]
                    d = abs(fmax - implied) / max(1.0, abs(implied))
                    if d > worst["capacity_vs_result_files"]:
                        worst["capacity_vs_result_files"] = d
                        where["capacity_vs_result_files"] = f"{n} at {t} s: {fmax} vs {implied}"
    checks = [
        ("gaitdecomp frames verified optimal", optimal, ""),
        ("gaitdecomp EoM residual <= 1e-9 of scale", worst["eom_relative"] <= 1e-9, f"{worst['eom_relative']:.1e}"),
        ("muscle max_force vs OpenSim API capacity <= 1e-10 rel", worst["capacity_vs_api"] <= 1e-10,
         f"{worst['capacity_vs_api']:.1e} {where.get('capacity_vs_api', '')}"),
        ("muscle max_force vs OpenSim force/activation <= 1e-8 rel", worst["capacity_vs_result_files"] <= 1e-8,
         f"{worst['capacity_vs_result_files']:.1e} {where.get('capacity_vs_result_files', '')}"),
        ("activations vs OpenSim <= 1e-3", worst["activation"] <= 1e-3,
         f"{worst['activation']:.1e} {where.get('activation', '')}"),
        ("objective vs OpenSim's <= 1e-5 rel", worst["objective_excess"] <= 1e-5,
         f"{worst['objective_excess']:.1e}"),
    ]
    print(f"gait10dof18musc static optimization at {len(times)} frames ({', '.join(f'{t:.4f}' for t in times)} s), "
          f"{len(names)} actuators ({len(muscles)} muscles)")
    failed = 0
    for label, ok, detail in checks:
        print(f"{'PASS' if ok else 'FAIL'}  {label}: {detail}")
        failed += not ok
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
