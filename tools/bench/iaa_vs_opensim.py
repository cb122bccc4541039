#!/usr/bin/env python3
"""Per-frame cost of the induced acceleration analysis: gaitdecomp vs OpenSim 4.6 (one run, same inputs).

Usage (from the repository root, after `cargo build --release`):

    python3 tools/bench/iaa_vs_opensim.py [--trial gait2354_walk1|rajagopal2016_walk]
                                          [--gaitdecomp target/release/gaitdecomp] [--repeats 5]
                                          [--gd-seconds 1] [--gd-repetitions 5] [--json-out PATH]

The JSON report goes to stdout, the human summary to stderr (so `... > report.json` keeps both apart).
--trial picks the inputs (default gait2354_walk1, described first; rajagopal2016_walk: see "Trial
rajagopal2016_walk" below, the analysis of the last section of ../shared/reference/IAA.md).

Inputs (read only, never written or copied into the repository): the gait2354 swing interval of
../shared/opensim/trials/gait2354_walk1 -- model ../shared/opensim/models/gait2354_subject01.osim, CMC
actuators gait2354_CMC_Actuators.xml, subject01_walk1_Kinematics_{q,u,dudt}.sto,
subject01_walk1_Actuation_force.sto, ExternalLoads subject01_walk1_grf.xml -- over 0.83 .. 0.907 s:
the 14 CMC rows 0.83 .. 0.906975 s, 80 contributors (total, 54 muscles, 23 reserve/residual actuators,
gravity, velocity).

gaitdecomp side (what is timed)
    `gaitdecomp bench-iaa` with the same flags as `gaitdecomp iaa ... --from 0.83 --to 0.907`, once with
    --threads 1 and once with --threads 2 (--seconds/--repetitions from --gd-seconds/--gd-repetitions).
    Its `per_frame_us.median` is reported: the whole IAA of a frame (external loads at the frame time,
    inverse dynamics with loads, active contact set, every contributor's accelerations, COM
    accelerations and constraint reactions) with the model and files read once, i.e. WITHOUT parsing
    and JSON output. The wall time of one complete `gaitdecomp iaa` process (parse + 14 frames + JSON)
    is reported too, for context only.

OpenSim side (set-up, not timed)
    The model of ../shared/reference/IAA.md is built in memory with the OpenSim 4.6 Python API (no XML
    round trip: OpenSim writes list-valued doubles such as the function knots with 6 significant digits,
    which shifts actuator contributions by up to a few 1e-4 relative, e.g. 0.05 rad/s^2 of tib_ant_l on
    mtp_angle_l, 1000x the tolerance below): the trial model with every
    Thelen2003Muscle replaced by a PathActuator of the same name, same GeometryPath, optimal_force 1
    (same ForceSet position); the 23 CMC actuators appended; a PrescribedController driving every
    actuator with control = Actuation_force / optimal_force (PiecewiseLinearFunction through the CMC
    rows, so exact at every analysed row). A states file (Kinematics_q/u, rotational columns deg -> rad,
    full state-variable names) and an AnalyzeTool setup (InducedAccelerations: all coordinates, body
    center_of_mass, one RollingOnSurfaceConstraint per foot -- calcn_r then calcn_l on ground, normal
    +Y, friction 0.75, contact radius 0.01 m --, force_threshold 10 N, report_constraint_reactions
    true, in_degrees true; external_loads_file = the trial's ExternalLoads, referenced in place) are
    written to a tempfile directory that is deleted at the end; OpenSim's results go there too.
    Per timed run: a fresh model is built, `AnalyzeTool(setup, False)` reads the setup,
    `setModel(model)` adds the analysis to it, `setLoadModelAndInput(True)` makes run() read the states
    file (exactly what a setup with a model_file does).

OpenSim side (what is timed)
    `AnalyzeTool.run()` only, wall clock (time.perf_counter). Each repetition times two runs:
      * N = the 14 frames (initial_time 0.83, final_time 0.907), and
      * 1 frame (initial_time = final_time = 0.83).
    run() = create the ExternalLoads (read .mot, splines), initSystem, read the states file, then per
    frame: set the state, assemble, realize Velocity, InducedAccelerations begin()/step()/end() (begin()
    also clones the model, adds the contact constraints and calls initSystem once); finally write the
    result .sto files (23 coordinates, center_of_mass, constraint reactions). Reported:
      * per_frame_us (headline) = (T_N - T_1) / (N - 1): the marginal cost of one more frame, i.e.
        OpenSim's real per-frame IAA cost with the fixed set-up (initSystem twice, loads, file output
        of the first row) removed;
      * whole_run_per_frame_us = T_N / N: everything in run(), divided by the frames processed.
    Median over --repeats repetitions (the two runs of a repetition are adjacent, their order
    alternates).
    Checks: every result storage of the N-frame run has exactly N rows, the coordinate ones at the
    CMC row times (= gaitdecomp's frame times) with the same 80 contributor columns (1 row for the
    1-frame run); OpenSim's `total` knee_angle_l acceleration at t1 = 0.906975 s (last frame, peak knee
    flexion) agrees with `gaitdecomp iaa` (the number is reported); additionally the max |difference|
    over all frames, contributors and coordinates, against the tolerance of IAA.md
    (1e-6 * max|total| + 1e-6). Exit status 1 if that check fails.

Trial rajagopal2016_walk (--trial rajagopal2016_walk)
    Inputs: model ../shared/opensim/models/Rajagopal2016.osim (39 coordinates, 2 patella
    CoordinateCouplerConstraints knee_angle_*_beta = knee_angle_*, 8 locked coordinates, 80
    Millard2012EquilibriumMuscles with 46 PathWraps over 40 WrapCylinders on 42 muscles, 17
    CoordinateActuators), ../shared/opensim/trials/rajagopal2016_walk/rajagopal2016_walk_Kinematics_{q,u,
    dudt}.sto, rajagopal2016_walk_Actuation_force.sto (synthetic forces), ExternalLoads grf_walk.xml; frames
    0.99 .. 1.16 s (the 18 IK rows), 100 contributors (total, 80 muscles, 17 CoordinateActuators, gravity,
    velocity). What differs from gait2354:
      * OpenSim model: every muscle becomes a PathActuator with the same GeometryPath INCLUDING its
        PathWrapSet (the PathWrap count is checked: 46 before and after); the model's own 17
        CoordinateActuators stay (optimal_force 10, so control = torque / 10 through the same
        PrescribedController); no CMC actuator file (gaitdecomp: no --actuators). The couplers and the
        locks stay in the model: AnalyzeTool sets each row with Coordinate::setValue (a no-op on a locked
        coordinate) and Model::assemble (AssemblySolver on q), and InducedAccelerations solves every
        contributor with them.
      * States: only MotionType-Rotational columns are degrees (converted to rad, rad/s); the Coupled
        knee_angle_*_beta columns are radians already (OpenSim's own convertDegreesToRadians rule),
        checked: beta = knee_angle (rad) to 1e-9 at every row, locked coordinates at default_value with
        speed 0.
      * Checks: 18 rows, 100 contributor columns, 39 coordinate storages; the single-value check is
        `total` knee_angle_r at t1 = 1.11 s (peak right knee flexion); additionally every coordinate's
        `total` at t1 against `gaitdecomp iaa` (t1_total_all_coordinates) and, as for gait2354, the worst
        difference over all frames/contributors/coordinates against IAA.md's tolerance.

Caveats
    * Both sides run on the same (2-core) machine; other load (e.g. a concurrent cargo build) inflates
      the numbers, the 2-thread gaitdecomp figure most. The 1-minute load average before/after is
      reported.
    * OpenSim's log level is set to Warn (and its file sink removed) so the per-frame "time = ..." info
      line is not printed; that line costs microseconds against tens of milliseconds.
    * OpenSim writes its coordinate results with in_degrees = true, which in 4.6 multiplies EVERY
      coordinate acceleration by 180/pi (translational ones too); all coordinate columns are multiplied
      by pi/180 before comparison. output_precision is 16.
    * The marginal per-frame figure assumes the fixed part of run() does not depend on the number of
      frames; the only per-frame piece it keeps besides the analysis is the cost of writing one more
      row of the result files (small: 25 files x 1 row).
    * The gaitdecomp figures come from its own timer (bench-iaa), the OpenSim ones from Python around
      run(): different harnesses, same inputs and frames.
"""

import argparse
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

import opensim as osim

REPO = Path(__file__).resolve().parents[2]
SHARED = REPO.parent / "shared"


class Trial:
    """One benchmark trial: its files, frames and the counts the checks expect."""

    def __init__(self, name, model, trial_dir, prefix, loads, actuators, t_from, t_to, frames, contributors,
                 coordinates, check_coord, check_time, angle_rule, path_wraps=None, constraints=None):
        d = SHARED / "opensim/trials" / trial_dir
        self.name = name
        self.model = SHARED / "opensim/models" / model
        self.actuators = d / actuators if actuators else None      # CMC actuator file appended (or none)
        self.q, self.u, self.udot = (d / f"{prefix}_Kinematics_{k}.sto" for k in ("q", "u", "dudt"))
        self.forces = d / f"{prefix}_Actuation_force.sto"
        self.loads = d / loads
        self.t_from, self.t_to = t_from, t_to
        self.frames, self.contributors, self.coordinates = frames, contributors, coordinates
        self.check_coord = check_coord
        self.check_time = check_time                 # None: the last frame
        self.angle_rule = angle_rule                 # which q/u columns are degrees (see write_states)
        self.path_wraps = path_wraps                 # PathWraps expected in the model (before = after)
        self.constraints = constraints               # model ConstraintSet size expected (None: unchecked)


TRIALS = {
    "gait2354_walk1": Trial(
        "gait2354_walk1", "gait2354_subject01.osim", "gait2354_walk1", "subject01_walk1",
        "subject01_walk1_grf.xml", "gait2354_CMC_Actuators.xml", 0.83, 0.907, frames=14, contributors=80,
        coordinates=23, check_coord="knee_angle_l", check_time=None, angle_rule="transform_axis"),
    "rajagopal2016_walk": Trial(
        "rajagopal2016_walk", "Rajagopal2016.osim", "rajagopal2016_walk", "rajagopal2016_walk",
        "grf_walk.xml", None, 0.99, 1.16, frames=18, contributors=100, coordinates=39,
        check_coord="knee_angle_r", check_time=1.11, angle_rule="motion_type", path_wraps=46, constraints=2),
}
TOOL_NAME = "iaa_bench"
IAA_NAME = "InducedAccelerations"
DEG = 180.0 / math.pi


def log(*a):
    print(*a, file=sys.stderr, flush=True)


class quiet:
    """OpenSim log level Error inside (model loading warns about every missing .vtp mesh), Warn after."""

    def __enter__(self):
        osim.Logger.setLevelString("Error")

    def __exit__(self, *exc):
        osim.Logger.setLevelString("Warn")


# --------------------------------------------------------------------------- files


def read_sto(path):
    """OpenSim .sto/.mot: header up to 'endheader', a label line, numeric rows -> (header, labels, rows)."""
    with open(path) as f:
        lines = f.read().splitlines()
    end = next(i for i, l in enumerate(lines) if l.strip().lower() == "endheader")
    labels = [s.strip() for s in (lines[end + 1].split("\t") if "\t" in lines[end + 1] else lines[end + 1].split())]
    rows = [[float(x) for x in l.split()] for l in lines[end + 2:] if l.strip()]
    if labels[0].lower() != "time":
        raise SystemExit(f"{path}: first column is {labels[0]!r}, not time")
    return lines[:end], labels, rows


def in_degrees(header):
    for l in header:
        if l.strip().lower().startswith("indegrees="):
            return l.split("=", 1)[1].strip().lower() == "yes"
    return False


def classify_rotational(model):
    """{coordinate: True if rotational}: by the TransformAxis it drives (CustomJoint), else its MotionType."""
    rot = {}
    for j in model.getJointSet():
        cj = osim.CustomJoint.safeDownCast(j)
        if cj is not None:
            st = cj.getSpatialTransform()
            for k in range(6):
                names = st.getTransformAxis(k).getCoordinateNamesInArray()
                for i in range(names.getSize()):
                    rot[names.get(i)] = rot.get(names.get(i), False) or k < 3
        for i in range(j.numCoordinates()):
            c = j.get_coordinates(i)
            if c.getName() not in rot:
                if c.getMotionType() == 3:
                    raise SystemExit(f"cannot classify coupled coordinate {c.getName()}")
                rot[c.getName()] = c.getMotionType() == 1
    return rot


def classify_rotational_by_motion_type(model):
    """{coordinate: True if its file columns are degrees}: MotionType Rotational only, which is the rule of
    OpenSim's own convertDegreesToRadians (a Coupled coordinate such as Rajagopal's knee_angle_*_beta is an
    angle but stays in radians in every inDegrees=yes file)."""
    return {c.getName(): c.getMotionType() == 1 for c in model.getCoordinateSet()}


def count_path_wraps(model):
    """PathWraps of all GeometryPaths in the ForceSet (muscles and PathActuators)."""
    n = 0
    fs = model.getForceSet()
    for i in range(fs.getSize()):
        pa = osim.PathActuator.safeDownCast(fs.get(i))
        if pa is not None:
            gp = osim.GeometryPath.safeDownCast(pa.updPath())
            if gp is not None:
                n += gp.getWrapSet().getSize()
    return n


# --------------------------------------------------------------------------- OpenSim set-up (not timed)


def build_model(tr, wraps=None):
    """In memory (no XML round trip, which would write doubles with 6 digits): the trial model with every
    muscle replaced by a PathActuator (same name, GeometryPath with its PathWrapSet, ForceSet position;
    optimal_force 1), the CMC actuators appended (if the trial has them), a PrescribedController with
    control = Actuation_force / optimal_force. `wraps` (a dict), if given, receives the PathWrap counts
    before and after the conversion."""
    with quiet():
        model = osim.Model(str(tr.model))
    if wraps is not None:
        wraps["before"] = count_path_wraps(model)
    fs = model.updForceSet()
    n_muscles = 0
    for i in range(fs.getSize()):
        mus = osim.Muscle.safeDownCast(fs.get(i))
        if mus is None:
            continue
        pa = osim.PathActuator()
        pa.setName(mus.getName())
        pa.set_path(mus.get_path())          # same GeometryPath (points, conditional/moving points, wrapping)
        pa.setOptimalForce(1.0)
        pa.setMinControl(-math.inf)
        pa.setMaxControl(math.inf)
        fs.remove(i)
        fs.insert(i, pa)                     # same ForceSet position (and group membership by name)
        pa.thisown = False                   # the ForceSet owns it now
        n_muscles += 1
    if tr.actuators is not None:
        cmc = osim.ForceSet(str(tr.actuators))
        for i in range(cmc.getSize()):
            f = cmc.get(i).clone()
            model.addForce(f)
            f.thisown = False
    model.finalizeFromProperties()
    if wraps is not None:
        wraps["after"] = count_path_wraps(model)

    _, labels, rows = read_sto(tr.forces)
    times = [r[0] for r in rows]
    ctrl = osim.PrescribedController()
    ctrl.setName("cmc_forces")
    acts = model.getActuators()
    for a in range(acts.getSize()):
        act = osim.ScalarActuator.safeDownCast(acts.get(a))
        name = act.getName()
        if name not in labels:
            raise SystemExit(f"actuator {name} has no column in {tr.forces.name}")
        k = labels.index(name)
        opt = act.getOptimalForce()
        fn = osim.PiecewiseLinearFunction()
        for t, r in zip(times, rows):
            fn.addPoint(t, r[k] / opt)
        ctrl.addActuator(act)
        ctrl.prescribeControlForActuator(name, fn)
        fn.thisown = False                   # owned by the controller
    model.addController(ctrl)
    ctrl.thisown = False
    model.finalizeFromProperties()
    return model, n_muscles, acts.getSize()


def write_states(tmp, tr):
    """States file with full state-variable names, SI (rad, rad/s), all kinematics rows."""
    model, _, _ = build_model(tr)
    model.initSystem()
    rot = classify_rotational(model) if tr.angle_rule == "transform_axis" else classify_rotational_by_motion_type(model)
    hq, lq, rq = read_sto(tr.q)
    hu, lu, ru = read_sto(tr.u)
    if [r[0] for r in rq] != [r[0] for r in ru]:
        raise SystemExit("q and u files have different time grids")
    dq, du = in_degrees(hq), in_degrees(hu)
    names = model.getStateVariableNames()
    svn = [names.get(i) for i in range(names.getSize())]
    cols = []
    for c in model.getCoordinateSet():
        n, p = c.getName(), c.getAbsolutePathString()
        s = (math.pi / 180.0) if rot[n] else 1.0
        cols.append((p + "/value", lq.index(n), rq, s if dq else 1.0))
        cols.append((p + "/speed", lu.index(n), ru, s if du else 1.0))
    if sorted(c[0] for c in cols) != sorted(svn):
        raise SystemExit(f"model has state variables beyond coordinates: {sorted(set(svn) - {c[0] for c in cols})}")
    if tr.angle_rule == "motion_type":
        check_constrained_states(model, cols, len(rq))
    path = tmp / "states.sto"
    with open(path, "w") as f:
        f.write(f"states\nversion=1\nnRows={len(rq)}\nnColumns={len(cols) + 1}\ninDegrees=no\nendheader\n")
        f.write("\t".join(["time"] + [c[0] for c in cols]) + "\n")
        for i, r in enumerate(rq):
            f.write("\t".join([repr(r[0])] + [repr(src[i][k] * s) for _, k, src, s in cols]) + "\n")
    return path, [r[0] for r in rq]


def check_constrained_states(model, cols, n_rows):
    """The states must already satisfy the model's constraints (then OpenSim's assemble leaves them): every
    CoordinateCouplerConstraint's dependent q, u = f(independent) in SI -- this is also the check that the
    degree/radian split of the columns is right -- and every locked coordinate at default_value, speed 0."""
    val = {}
    for path, k, src, s in cols:
        val[path] = [src[i][k] * s for i in range(n_rows)]
    cs = model.getCoordinateSet()
    for i in range(model.getConstraintSet().getSize()):
        cc = osim.CoordinateCouplerConstraint.safeDownCast(model.getConstraintSet().get(i))
        if cc is None:
            continue
        ind = cc.getIndependentCoordinateNames()
        if ind.getSize() != 1:
            raise SystemExit(f"{cc.getName()}: {ind.getSize()} independent coordinates (1 expected)")
        fn = cc.getFunction()
        sf = osim.PropertyHelper.getValueDouble(cc.getPropertyByName("scale_factor"))
        dep = cs.get(cc.getDependentCoordinateName()).getAbsolutePathString()
        idp = cs.get(ind.get(0)).getAbsolutePathString()
        for r in range(n_rows):
            x, xd = val[idp + "/value"][r], val[idp + "/speed"][r]
            arg = osim.Vector(1, x)
            q_want = sf * fn.calcValue(arg)
            u_want = sf * fn.calcDerivative(osim.StdVectorInt([0]), arg) * xd
            if abs(val[dep + "/value"][r] - q_want) > 1e-9 or abs(val[dep + "/speed"][r] - u_want) > 1e-9:
                raise SystemExit(f"{cc.getName()} row {r}: dependent q/u {val[dep + '/value'][r]}/"
                                 f"{val[dep + '/speed'][r]} vs f(independent) {q_want}/{u_want} (units?)")
    for c in cs:
        if c.get_locked():
            p = c.getAbsolutePathString()
            if any(v != c.getDefaultValue() for v in val[p + "/value"]) or any(v != 0.0 for v in val[p + "/speed"]):
                raise SystemExit(f"locked coordinate {c.getName()}: states not at default_value / speed 0")


def rolling(name, body):
    return f"""
          <RollingOnSurfaceConstraint name="{name}">
            <isEnforced>true</isEnforced>
            <rolling_body>{body}</rolling_body>
            <surface_body>ground</surface_body>
            <surface_normal>0 1 0</surface_normal>
            <surface_height>0</surface_height>
            <friction_coefficient>0.75</friction_coefficient>
            <contact_radius>0.01</contact_radius>
          </RollingOnSurfaceConstraint>"""


def write_setup(tmp, states_path, t0, t1, results, loads):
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
        <InducedAccelerations name="{IAA_NAME}">
          <on>true</on>
          <start_time>{t0!r}</start_time>
          <end_time>{t1!r}</end_time>
          <step_interval>1</step_interval>
          <in_degrees>true</in_degrees>
          <coordinate_names>all</coordinate_names>
          <body_names>center_of_mass</body_names>
          <ConstraintSet>
            <objects>{rolling("right_foot_contact", "calcn_r")}{rolling("left_foot_contact", "calcn_l")}
            </objects>
            <groups />
          </ConstraintSet>
          <force_threshold>10</force_threshold>
          <compute_potentials_only>false</compute_potentials_only>
          <report_constraint_reactions>true</report_constraint_reactions>
        </InducedAccelerations>
      </objects>
      <groups />
    </AnalysisSet>
    <ControllerSet name="Controllers">
      <objects />
      <groups />
    </ControllerSet>
    <external_loads_file>{loads}</external_loads_file>
    <states_file>{states_path}</states_file>
    <lowpass_cutoff_frequency_for_coordinates>-1</lowpass_cutoff_frequency_for_coordinates>
  </AnalyzeTool>
</OpenSimDocument>
""")
    return path


def timed_run(setup, results_dir, tr):
    """Fresh model and AnalyzeTool (not timed), then time AnalyzeTool.run() only."""
    shutil.rmtree(results_dir, ignore_errors=True)   # no stale result files from an earlier run
    model, _, _ = build_model(tr)
    tool = osim.AnalyzeTool(str(setup), False)   # settings + analysis from the setup, no model file
    tool.setModel(model)                         # adds a copy of the InducedAccelerations to the model
    tool.setToolOwnsModel(False)
    tool.setLoadModelAndInput(True)              # run() reads states_file (as with a model_file)
    t = time.perf_counter()
    ok = tool.run()
    dt = time.perf_counter() - t
    del tool                                     # the tool before the model it refers to
    del model
    if not ok:
        raise SystemExit(f"AnalyzeTool.run() failed ({setup.name})")
    files = sorted(results_dir.glob(f"{TOOL_NAME}_{IAA_NAME}_*.sto"))
    return dt, files


def read_iaa_outputs(results_dir, coords):
    """{coord: (times, labels, rows)} of the coordinate storages, SI (pi/180 undone)."""
    out = {}
    for c in coords:
        h, labels, rows = read_sto(results_dir / f"{TOOL_NAME}_{IAA_NAME}_{c}.sto")
        scale = 1.0 / DEG if in_degrees(h) else 1.0
        out[c] = ([r[0] for r in rows], labels[1:], [[x * scale for x in r[1:]] for r in rows])
    return out


# --------------------------------------------------------------------------- gaitdecomp


def gd_args(tr):
    act = ["--actuators", str(tr.actuators)] if tr.actuators is not None else []
    return ["--model", str(tr.model)] + act + ["--kinematics", str(tr.q),
            "--speeds", str(tr.u), "--accelerations", str(tr.udot), "--forces", str(tr.forces),
            "--external-loads", str(tr.loads), "--from", repr(tr.t_from), "--to", repr(tr.t_to)]


def run_cmd(cmd):
    t = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True)
    dt = time.perf_counter() - t
    if p.returncode != 0:
        raise SystemExit(f"failed: {' '.join(cmd)}\n{p.stderr}")
    return json.loads(p.stdout), dt


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--trial", choices=sorted(TRIALS), default="gait2354_walk1",
                    help="inputs (default gait2354_walk1; rajagopal2016_walk: wrapping, couplers, locks)")
    ap.add_argument("--gaitdecomp", default=str(REPO / "target/release/gaitdecomp"))
    ap.add_argument("--repeats", type=int, default=5, help="OpenSim repetitions (pairs of runs); median")
    ap.add_argument("--gd-seconds", type=float, default=1.0, help="bench-iaa --seconds")
    ap.add_argument("--gd-repetitions", type=int, default=5, help="bench-iaa --repetitions")
    ap.add_argument("--json-out", help="also write the JSON report here")
    args = ap.parse_args()
    tr = TRIALS[args.trial]
    default_trial = tr.name == "gait2354_walk1"     # its report keeps the layout it always had
    gd = str(Path(args.gaitdecomp).resolve())
    load_before = os.getloadavg()[0]

    osim.Logger.removeFileSink()
    osim.Logger.setLevelString("Warn")

    report = {"benchmark": "induced acceleration analysis per frame, gaitdecomp vs OpenSim 4.6 AnalyzeTool",
              "inputs": {"model": str(tr.model), "actuators": str(tr.actuators) if tr.actuators else None,
                         "kinematics": str(tr.q), "speeds": str(tr.u), "accelerations": str(tr.udot),
                         "forces": str(tr.forces), "external_loads": str(tr.loads),
                         "time_range_s": [tr.t_from, tr.t_to]},
              "machine": {"cpus": os.cpu_count()}}
    if not default_trial:
        report = {"trial": tr.name, **report}

    # ---- gaitdecomp: reference output (sanity check) and timing
    gd_cmd = [gd, "iaa"] + gd_args(tr)
    gd_iaa, gd_wall = run_cmd(gd_cmd)
    gd_frames = gd_iaa["frames"]
    coords = [c["name"] for c in gd_iaa["coordinates"]]
    contributors = gd_iaa["contributors"]
    if len(gd_frames) != tr.frames or len(contributors) != tr.contributors or len(coords) != tr.coordinates:
        raise SystemExit(f"gaitdecomp: {len(gd_frames)} frames, {len(contributors)} contributors, "
                         f"{len(coords)} coordinates (expected {tr.frames}, {tr.contributors}, {tr.coordinates})")
    st = gd_iaa["settings"]
    if (st["contact_type"], st["friction_coefficient"], st["contact_radius_m"], st["force_threshold_N"]) != \
            ("rolling", 0.75, 0.01, 10.0) or st["constraint_bodies"] != ["calcn_r", "calcn_l"]:
        raise SystemExit(f"gaitdecomp contact settings differ from the OpenSim set-up: {st}")
    gd_bench = {}
    for threads in (1, 2):
        cmd = [gd, "bench-iaa"] + gd_args(tr) + ["--threads", str(threads), "--seconds", repr(args.gd_seconds),
                                               "--repetitions", str(args.gd_repetitions)]
        log(f"gaitdecomp bench-iaa --threads {threads} ...")
        b, _ = run_cmd(cmd)
        if b["frames"] != tr.frames or b["contributors"] != tr.contributors:
            raise SystemExit(f"bench-iaa: {b['frames']} frames, {b['contributors']} contributors")
        gd_bench[threads] = {"per_frame_us": b["per_frame_us"], "threads": b["threads"],
                             "repetitions": b["repetitions"], "command": " ".join(cmd)}

    # ---- OpenSim
    with tempfile.TemporaryDirectory(prefix="iaa_vs_opensim_") as td:
        tmp = Path(td)
        log("OpenSim: building the PathActuator model ...")
        wraps = {}
        m0, n_muscles, n_act = build_model(tr, wraps)
        n_constraints = m0.getConstraintSet().getSize()
        n_locked = sum(1 for c in m0.getCoordinateSet() if c.get_locked())
        del m0
        if tr.path_wraps is not None and (wraps["before"], wraps["after"]) != (tr.path_wraps, tr.path_wraps):
            raise SystemExit(f"PathWraps before/after the PathActuator conversion: {wraps}, expected {tr.path_wraps}")
        if tr.constraints is not None and n_constraints != tr.constraints:
            raise SystemExit(f"model ConstraintSet has {n_constraints} constraints, expected {tr.constraints}")
        states_path, kin_times = write_states(tmp, tr)
        expect_times = [t for t in kin_times if tr.t_from - 1e-9 <= t <= tr.t_to + 1e-9]
        n = len(expect_times)
        if n != tr.frames or any(abs(a - f["time_s"]) > 1e-9 for a, f in zip(expect_times, gd_frames)):
            raise SystemExit(f"frames differ: CMC rows {expect_times}, gaitdecomp {[f['time_s'] for f in gd_frames]}")
        setups = {"N": write_setup(tmp, states_path, tr.t_from, tr.t_to, "results_N", tr.loads),
                  "1": write_setup(tmp, states_path, tr.t_from, tr.t_from, "results_1", tr.loads)}
        runs = {"N": [], "1": []}
        for rep in range(args.repeats):
            for key in (("N", "1") if rep % 2 == 0 else ("1", "N")):
                log(f"OpenSim: repetition {rep + 1}/{args.repeats}, {n if key == 'N' else 1}-frame run ...")
                dt, files = timed_run(setups[key], tmp / f"results_{key}", tr)
                res = read_iaa_outputs(tmp / f"results_{key}", coords)
                want = expect_times if key == "N" else expect_times[:1]
                for c, (times, labels, rows) in res.items():
                    if len(times) != len(want) or any(abs(a - b) > 1e-9 for a, b in zip(times, want)):
                        raise SystemExit(f"OpenSim {key}-run, {c}: rows at {times}, expected {want}")
                    if labels != contributors:
                        raise SystemExit(f"OpenSim contributors differ from gaitdecomp's: {labels[:5]}...")
                for fpath in files:                       # COM and constraint-reaction storages too
                    if len(read_sto(fpath)[2]) != len(want):
                        raise SystemExit(f"OpenSim {key}-run: {fpath.name} does not have {len(want)} rows")
                runs[key].append(dt)
        os_out = read_iaa_outputs(tmp / "results_N", coords)
        n_files = len(files)

    # ---- OpenSim timing
    marg = [(a - b) / (n - 1) * 1e6 for a, b in zip(runs["N"], runs["1"])]
    whole = [a / n * 1e6 for a in runs["N"]]
    os_pf = statistics.median(marg)
    os_whole = statistics.median(whole)

    # ---- sanity check against gaitdecomp iaa
    ci = contributors.index("total")
    k = coords.index(tr.check_coord)
    fi = len(gd_frames) - 1 if tr.check_time is None else \
        min(range(len(gd_frames)), key=lambda i: abs(gd_frames[i]["time_s"] - tr.check_time))
    t_check = gd_frames[fi]["time_s"]
    os_val = os_out[tr.check_coord][2][fi][ci]
    gd_val = gd_frames[fi]["acc"]["total"][k]
    worst = {"abs": 0.0, "ratio_to_tol": 0.0}
    for c_i, c in enumerate(coords):
        scale = max(abs(os_out[c][2][f][ci]) for f in range(n))
        tol = 1e-6 * scale + 1e-6
        for f in range(n):
            for j, name in enumerate(contributors):
                d = abs(os_out[c][2][f][j] - gd_frames[f]["acc"][name][c_i])
                if d / tol > worst["ratio_to_tol"]:
                    worst = {"abs": d, "ratio_to_tol": d / tol, "coordinate": c, "contributor": name,
                             "time_s": gd_frames[f]["time_s"]}
    # every coordinate's total at the check frame (one frame, all coordinates)
    frame_total = {"time_s": t_check, "max_abs_diff": 0.0, "max_abs_diff_coordinate": None,
                   "ratio_to_tol": 0.0, "ratio_to_tol_coordinate": None, "max_abs_total": 0.0}
    for c_i, c in enumerate(coords):
        tol = 1e-6 * max(abs(os_out[c][2][f][ci]) for f in range(n)) + 1e-6
        d = abs(os_out[c][2][fi][ci] - gd_frames[fi]["acc"]["total"][c_i])
        frame_total["max_abs_total"] = max(frame_total["max_abs_total"], abs(os_out[c][2][fi][ci]))
        if d >= frame_total["max_abs_diff"]:
            frame_total.update({"max_abs_diff": d, "max_abs_diff_coordinate": c})
        if d / tol >= frame_total["ratio_to_tol"]:
            frame_total.update({"ratio_to_tol": d / tol, "ratio_to_tol_coordinate": c})

    gd1 = gd_bench[1]["per_frame_us"]["median"]
    gd2 = gd_bench[2]["per_frame_us"]["median"]
    report.update({
        "frames": n, "frame_times_s": expect_times, "contributors": len(contributors),
        "gaitdecomp": {
            "binary": gd,
            "threads_1": gd_bench[1], "threads_2": gd_bench[2],
            "iaa_process_wall_s": gd_wall, "iaa_command": " ".join(gd_cmd),
            "timed": "bench-iaa per_frame_us.median: whole IAA of a frame, model and files read once",
        },
        "opensim": {
            "version": osim.__version__,
            "per_frame_us": os_pf,
            "per_frame_us_all": marg,
            "whole_run_per_frame_us": os_whole,
            "run_s": {"N_frames": runs["N"], "1_frame": runs["1"]},
            "repeats": args.repeats,
            "model": {"path_actuators": n_muscles, "actuators": n_act},
            "result_files_per_run": n_files,
            "rows_per_coordinate_storage": n,
            "timed": "AnalyzeTool.run() (tool constructed, model loaded beforehand); per_frame_us = "
                     "(T(N frames) - T(1 frame)) / (N - 1), whole_run_per_frame_us = T(N) / N",
        },
        "ratio": {"opensim_per_frame_over_gaitdecomp_1_thread": os_pf / gd1,
                  "opensim_per_frame_over_gaitdecomp_2_threads": os_pf / gd2,
                  "opensim_whole_run_per_frame_over_gaitdecomp_1_thread": os_whole / gd1},
        "sanity_check": {
            "coordinate": tr.check_coord, "contributor": "total", "time_s": t_check,
            "opensim_rad_s2": os_val, "gaitdecomp_rad_s2": gd_val, "abs_diff": abs(os_val - gd_val),
            "all_frames_contributors_coordinates_worst": worst,
            "tolerance": "1e-6 * max_frames|total| + 1e-6 per coordinate (IAA.md)",
            "pass": worst["ratio_to_tol"] <= 1.0,
        },
    })
    if not default_trial:
        report["opensim"]["model"].update({"path_wraps": wraps, "constraints": n_constraints,
                                           "locked_coordinates": n_locked, "coordinates": len(coords)})
        report["sanity_check"]["t1_total_all_coordinates"] = frame_total
        report["sanity_check"]["pass"] = worst["ratio_to_tol"] <= 1.0 and frame_total["ratio_to_tol"] <= 1.0
    report["machine"]["loadavg_1min"] = {"before": load_before, "after": os.getloadavg()[0]}

    text = json.dumps(report, indent=2)
    print(text)
    if args.json_out:
        Path(args.json_out).write_text(text + "\n")
    sc = report["sanity_check"]
    log(f"""
IAA per frame, {tr.name} swing {expect_times[0]:.4f}-{expect_times[-1]:.4f} s, {n} frames x {len(contributors)} contributors
  gaitdecomp, 1 thread : {gd1:10.1f} us/frame   (bench-iaa median)
  gaitdecomp, 2 threads: {gd2:10.1f} us/frame
  OpenSim {osim.__version__} AnalyzeTool+InducedAccelerations:
                         {os_pf:10.1f} us/frame   (marginal: (T{n} - T1)/{n - 1}, median of {args.repeats})
                         {os_whole:10.1f} us/frame   (whole run(): T{n}/{n}, incl. set-up and file output)
  ratio OpenSim / gaitdecomp: {os_pf / gd1:.0f}x (1 thread), {os_pf / gd2:.0f}x (2 threads); whole-run {os_whole / gd1:.0f}x
  sanity: total {tr.check_coord} at t = {t_check:.6f} s: OpenSim {os_val:.9f}, gaitdecomp {gd_val:.9f} rad/s^2 (|diff| {abs(os_val - gd_val):.2e})
          worst over all frames/contributors/coordinates: {worst['abs']:.2e} ({worst['ratio_to_tol']:.3f} of tolerance, {worst.get('contributor')} / {worst.get('coordinate')}) -> {'PASS' if sc['pass'] else 'FAIL'}
  OpenSim rows per coordinate storage: {n} (expected {tr.frames}); load average before/after {load_before:.2f}/{report['machine']['loadavg_1min']['after']:.2f}""")
    if not default_trial:
        log(f"""  model: {n_muscles} PathActuators ({wraps['before']} PathWraps before, {wraps['after']} after the conversion), {n_act} actuators, {len(coords)} coordinates, {n_constraints} model constraints, {n_locked} locked
  t1 total, all {len(coords)} coordinates at t = {t_check:.6f} s: worst |diff| {frame_total['max_abs_diff']:.2e} ({frame_total['max_abs_diff_coordinate']}; max |total| {frame_total['max_abs_total']:.1f}), worst {frame_total['ratio_to_tol']:.3f} of tolerance ({frame_total['ratio_to_tol_coordinate']})""")
    return 0 if sc["pass"] else 1


if __name__ == "__main__":
    sys.exit(main())
