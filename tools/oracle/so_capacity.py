#!/usr/bin/env python3
"""OpenSim 4.6 oracle of the muscles' force capacity in Static Optimization.

StaticOptimization gives each muscle the capacity `calcInextensibleTendonActiveFiberForce(s, 1.0)`
(StaticOptimizationTarget::prepareToOptimize, use_muscle_physiology true). This script evaluates
it with OpenSim's Python bindings (`import opensim`) and writes tests/data/so_capacity_oracle.json,
which tests/static_optimization_capacity.rs compares with gaitdecomp's capacities:

1. LaiUhlrich2022 (tests/data/laiuhlrich2022/LaiUhlrich2022.osim, 80 Millard2012EquilibriumMuscles,
   damped, elastic and rigid tendons) at every row of its synthetic gait kinematics
   (synthetic_Kinematics_{q,u}.sto, made by laiuhlrich_frames.py), and at every other row again
   with the speeds scaled by +8 and -8 (fibers shortening and lengthening beyond vmax): per muscle
   the path length and lengthening speed OpenSim computes, and the capacity.
2. A synthetic model this script writes itself (tests/data/so_capacity_models/sliders.osim): one
   slider body per muscle, the muscle from the ground origin to the body's origin along the
   slider, so that the path length is the coordinate and the lengthening speed its speed. Its
   muscles are Millard2012EquilibriumMuscles that exercise each of OpenSim's finalize rules
   (damped; undamped with an elastic tendon, where the curves are raised; undamped with a rigid
   tendon; property defaults where elements are absent; custom curves, curviness, vmax,
   pennation) and DeGrooteFregly2016Muscles (defaults; pennated with a wider active curve). They
   are evaluated on a grid of fiber lengths (including just below and above each muscle's
   minimum fiber length) and fiber velocities (up to 1.5 vmax either way), and each Millard
   muscle's finalized curves (ActiveForceLengthCurve, ForceVelocityCurve) and DeGroote muscle's
   curves are sampled over and beyond their domains.

Numbers are written with Python's shortest round-trip repr. Nothing here is read from ../shared.

    python3 tools/oracle/so_capacity.py
"""

import json
import math
import os
import sys

sys.dont_write_bytecode = True  # importing the sibling script writes no __pycache__
import opensim as osim  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
from compare_primitives import Oracle, read_sto  # noqa: E402

DATA = os.path.join(REPO, "tests", "data")
LAI = os.path.join(DATA, "laiuhlrich2022")
MODELS = os.path.join(DATA, "so_capacity_models")
OUT = os.path.join(DATA, "so_capacity_oracle.json")


# --------------------------------------------------------------------------- LaiUhlrich2022


def laiuhlrich():
    o = Oracle(os.path.join(LAI, "LaiUhlrich2022.osim"))
    q_sto = read_sto(os.path.join(LAI, "synthetic_Kinematics_q.sto"))
    u_sto = read_sto(os.path.join(LAI, "synthetic_Kinematics_u.sto"))
    muscles = [osim.Muscle.safeDownCast(p) for p in o.muscles]
    muscles = [m for m in muscles if m is not None]
    if any(m.getConcreteClassName() != "Millard2012EquilibriumMuscle" for m in muscles):
        sys.exit("LaiUhlrich2022: expected Millard2012EquilibriumMuscles only")
    deg = math.pi / 180.0

    def si(sto, name, row):
        v = sto["cols"][name][row]
        return v * deg if o.converted[name] else v

    frames = []
    for scale, rows in ((1.0, range(q_sto["n"])), (8.0, range(0, q_sto["n"], 2)), (-8.0, range(1, q_sto["n"], 2))):
        for r in rows:
            q = [si(q_sto, n, r) for n in o.names]
            u = [scale * si(u_sto, n, r) for n in o.names]
            o.set_state(q, u)
            s = o.state
            frames.append({
                "time": q_sto["time"][r],
                "row": r,
                "speed_scale": scale,
                "q": q,
                "u": u,
                "mtu_length": [m.getLength(s) for m in muscles],
                "mtu_speed": [m.getLengtheningSpeed(s) for m in muscles],
                "capacity": [m.calcInextensibleTendonActiveFiberForce(s, 1.0) for m in muscles],
            })
    return {
        "model": "tests/data/laiuhlrich2022/LaiUhlrich2022.osim",
        "kinematics": ["tests/data/laiuhlrich2022/synthetic_Kinematics_q.sto",
                       "tests/data/laiuhlrich2022/synthetic_Kinematics_u.sto"],
        "coordinates": o.names,
        "coordinates_note": "q, u in SI (rad, m), CoordinateSet order; u = speed_scale x the file's speeds",
        "muscles": [m.getName() for m in muscles],
        "frames": frames,
    }


# --------------------------------------------------------------------------- synthetic sliders

# name -> (class, {property: value}, {curve element: {property: value}})
MILLARD = "Millard2012EquilibriumMuscle"
DEGROOTE = "DeGrooteFregly2016Muscle"
VARIANTS = [
    ("millard_defaults", MILLARD, {"max_isometric_force": 1000.0, "optimal_fiber_length": 0.1,
                                   "tendon_slack_length": 0.2, "pennation_angle_at_optimal": 0.0}, {}),
    ("millard_damped_pennated", MILLARD, {"max_isometric_force": 1500.0, "optimal_fiber_length": 0.08,
                                          "tendon_slack_length": 0.25, "pennation_angle_at_optimal": 0.35,
                                          "fiber_damping": 0.01},
     {"ActiveForceLengthCurve": {"min_norm_active_fiber_length": 0.25, "transition_norm_fiber_length": 0.77,
                                 "max_norm_active_fiber_length": 1.9, "shallow_ascending_slope": 0.75,
                                 "minimum_value": 0.0}}),
    ("millard_undamped_elastic", MILLARD, {"max_isometric_force": 800.0, "optimal_fiber_length": 0.12,
                                           "tendon_slack_length": 0.3, "pennation_angle_at_optimal": 0.3,
                                           "fiber_damping": 0.0, "minimum_activation": 0.02,
                                           "min_control": 0.02},
     {"ActiveForceLengthCurve": {"minimum_value": 0.0},
      "ForceVelocityCurve": {"concentric_slope_at_vmax": 0.0, "concentric_slope_near_vmax": 0.3,
                             "eccentric_slope_at_vmax": 0.01, "eccentric_slope_near_vmax": 0.2,
                             "concentric_curviness": 0.4, "eccentric_curviness": 0.75}}),
    ("millard_undamped_rigid_custom", MILLARD, {"max_isometric_force": 2000.0, "optimal_fiber_length": 0.05,
                                                "tendon_slack_length": 0.15, "pennation_angle_at_optimal": 0.5,
                                                "fiber_damping": 0.0, "ignore_tendon_compliance": True,
                                                "max_contraction_velocity": 8.0,
                                                "maximum_pennation_angle": 1.2},
     {"ActiveForceLengthCurve": {"min_norm_active_fiber_length": 0.5, "transition_norm_fiber_length": 0.8,
                                 "max_norm_active_fiber_length": 1.7, "shallow_ascending_slope": 0.5,
                                 "minimum_value": 0.05},
      "ForceVelocityCurve": {"concentric_slope_at_vmax": 0.05, "concentric_slope_near_vmax": 0.3,
                             "isometric_slope": 4.0, "eccentric_slope_at_vmax": 0.05,
                             "eccentric_slope_near_vmax": 0.2, "max_eccentric_velocity_force_multiplier": 1.6,
                             "concentric_curviness": 0.3, "eccentric_curviness": 0.7}}),
    ("millard_min_activation_zero", MILLARD, {"max_isometric_force": 600.0, "optimal_fiber_length": 0.2,
                                              "tendon_slack_length": 0.1, "pennation_angle_at_optimal": 0.1,
                                              "minimum_activation": 0.0, "max_contraction_velocity": 12.0}, {}),
    ("degroote_defaults", DEGROOTE, {"max_isometric_force": 1000.0, "optimal_fiber_length": 0.1,
                                     "tendon_slack_length": 0.2, "pennation_angle_at_optimal": 0.0}, {}),
    ("degroote_pennated_wide", DEGROOTE, {"max_isometric_force": 1200.0, "optimal_fiber_length": 0.07,
                                          "tendon_slack_length": 0.3, "pennation_angle_at_optimal": 0.25,
                                          "active_force_width_scale": 1.5, "max_contraction_velocity": 12.0,
                                          "ignore_tendon_compliance": True}, {}),
]


def fmt(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    return repr(float(v))


def write_sliders(variants=None, filename="sliders.osim", model_name="so_capacity_sliders",
                  script="tools/oracle/so_capacity.py"):
    variants = VARIANTS if variants is None else variants
    os.makedirs(MODELS, exist_ok=True)
    bodies, joints, forces = [], [], []
    for name, cls, props, curves in variants:
        b = f"block_{name}"
        bodies.append(f"""\t\t\t\t<Body name="{b}">
\t\t\t\t\t<mass>1</mass>
\t\t\t\t\t<mass_center>0 0 0</mass_center>
\t\t\t\t\t<inertia>0.01 0.01 0.01 0 0 0</inertia>
\t\t\t\t</Body>""")
        joints.append(f"""\t\t\t\t<SliderJoint name="slider_{name}">
\t\t\t\t\t<socket_parent_frame>ground_offset</socket_parent_frame>
\t\t\t\t\t<socket_child_frame>{b}_offset</socket_child_frame>
\t\t\t\t\t<coordinates>
\t\t\t\t\t\t<Coordinate name="length_{name}">
\t\t\t\t\t\t\t<default_value>0.3</default_value>
\t\t\t\t\t\t\t<range>0 10</range>
\t\t\t\t\t\t\t<clamped>false</clamped>
\t\t\t\t\t\t</Coordinate>
\t\t\t\t\t</coordinates>
\t\t\t\t\t<frames>
\t\t\t\t\t\t<PhysicalOffsetFrame name="ground_offset">
\t\t\t\t\t\t\t<socket_parent>/ground</socket_parent>
\t\t\t\t\t\t\t<translation>0 0 0</translation>
\t\t\t\t\t\t\t<orientation>0 0 0</orientation>
\t\t\t\t\t\t</PhysicalOffsetFrame>
\t\t\t\t\t\t<PhysicalOffsetFrame name="{b}_offset">
\t\t\t\t\t\t\t<socket_parent>/bodyset/{b}</socket_parent>
\t\t\t\t\t\t\t<translation>0 0 0</translation>
\t\t\t\t\t\t\t<orientation>0 0 0</orientation>
\t\t\t\t\t\t</PhysicalOffsetFrame>
\t\t\t\t\t</frames>
\t\t\t\t</SliderJoint>""")
        body = "".join(f"\t\t\t\t\t<{k}>{fmt(v)}</{k}>\n" for k, v in props.items())
        for el, cp in curves.items():
            body += f"\t\t\t\t\t<{el}>\n" + "".join(
                f"\t\t\t\t\t\t<{k}>{fmt(v)}</{k}>\n" for k, v in cp.items()) + f"\t\t\t\t\t</{el}>\n"
        forces.append(f"""\t\t\t\t<{cls} name="{name}">
\t\t\t\t\t<GeometryPath name="path">
\t\t\t\t\t\t<PathPointSet>
\t\t\t\t\t\t\t<objects>
\t\t\t\t\t\t\t\t<PathPoint name="origin">
\t\t\t\t\t\t\t\t\t<socket_parent_frame>/ground</socket_parent_frame>
\t\t\t\t\t\t\t\t\t<location>0 0 0</location>
\t\t\t\t\t\t\t\t</PathPoint>
\t\t\t\t\t\t\t\t<PathPoint name="insertion">
\t\t\t\t\t\t\t\t\t<socket_parent_frame>/bodyset/{b}</socket_parent_frame>
\t\t\t\t\t\t\t\t\t<location>0 0 0</location>
\t\t\t\t\t\t\t\t</PathPoint>
\t\t\t\t\t\t\t</objects>
\t\t\t\t\t\t</PathPointSet>
\t\t\t\t\t</GeometryPath>
{body}\t\t\t\t</{cls}>""")
    nl = "\n"
    text = f"""<?xml version="1.0" encoding="UTF-8" ?>
<!-- Written by {script}: one slider per muscle; each muscle runs from the ground
     origin to its block's origin along the slider, so its path length is its coordinate. -->
<OpenSimDocument Version="40000">
\t<Model name="{model_name}">
\t\t<gravity>0 -9.80665 0</gravity>
\t\t<Ground name="ground" />
\t\t<BodySet name="bodyset">
\t\t\t<objects>
{nl.join(bodies)}
\t\t\t</objects>
\t\t</BodySet>
\t\t<JointSet name="jointset">
\t\t\t<objects>
{nl.join(joints)}
\t\t\t</objects>
\t\t</JointSet>
\t\t<ForceSet name="forceset">
\t\t\t<objects>
{nl.join(forces)}
\t\t\t</objects>
\t\t</ForceSet>
\t</Model>
</OpenSimDocument>
"""
    path = os.path.join(MODELS, filename)
    with open(path, "w") as f:
        f.write(text)
    return path


def sliders():
    path = write_sliders()
    model = osim.Model(path)
    s = model.initSystem()
    coords = model.getCoordinateSet()
    out = []
    for k, (name, cls, props, _) in enumerate(VARIANTS):
        f = model.getForceSet().get(name)
        m = osim.Muscle.safeDownCast(f)
        coord = coords.get(f"length_{name}")
        lopt = m.getOptimalFiberLength()
        lts = m.getTendonSlackLength()
        vmax = m.getMaxContractionVelocity()
        alpha = m.getPennationAngleAtOptimalFiberLength()
        h = lopt * math.sin(alpha)
        entry = {"name": name, "class": cls, "min_control": m.getMinControl(), "max_control": m.getMaxControl()}
        # Fiber lengths along the tendon (normalized by l_opt) and fiber velocities (normalized).
        along = [0.02, 0.2, 0.35, 0.5, 0.6, 0.75, 0.9, 0.97, 1.0, 1.05, 1.2, 1.4, 1.6, 1.85, 2.1, 2.6]
        if cls == MILLARD:
            mm = osim.Millard2012EquilibriumMuscle.safeDownCast(f)
            lmin = mm.getMinimumFiberLength()
            lat_min = math.sqrt(max(lmin * lmin - h * h, 0.0)) / lopt
            along += [lat_min * (1 - 1e-9), lat_min * (1 + 1e-9), lat_min * (1 + 1e-4)]
            pm = mm.getPennationModel()
            along += [pm.getMinimumFiberLengthAlongTendon() / lopt * f_ for f_ in (1 - 1e-9, 1 + 1e-9)]
            entry["minimum_fiber_length"] = lmin
            fal, fv = mm.getActiveForceLengthCurve(), mm.getForceVelocityCurve()
            xs = [i / 100.0 for i in range(0, 251)]
            xs += [fal.getMinActiveFiberLength(), fal.getMaxActiveFiberLength(), fal.getTransitionFiberLength()]
            vs = [-1.6 + i / 100.0 for i in range(0, 321)]
            entry["curves"] = {
                "active_force_length": {"x": xs, "y": [fal.calcValue(x) for x in xs],
                                        "minimum_value": fal.getMinValue()},
                "force_velocity": {"x": vs, "y": [fv.calcValue(v) for v in vs],
                                   "concentric_slope_at_vmax": fv.getConcentricSlopeAtVmax(),
                                   "eccentric_slope_at_vmax": fv.getEccentricSlopeAtVmax()},
            }
        else:
            dm = osim.DeGrooteFregly2016Muscle.safeDownCast(f)
            xs = [i / 100.0 for i in range(0, 251)]
            vs = [-1.6 + i / 100.0 for i in range(0, 321)]
            entry["curves"] = {
                "active_force_length": {"x": xs, "y": [dm.calcActiveForceLengthMultiplier(x) for x in xs]},
                "force_velocity": {"x": vs, "y": [dm.calcForceVelocityMultiplier(v) for v in vs]},
            }
        velocities = [-1.5, -1.0, -0.999, -0.95, -0.9, -0.5, -0.1, 0.0, 0.1, 0.5, 0.9, 0.95, 0.999, 1.0, 1.5]
        states = []
        for a in along:
            for w in velocities:
                l_mt = lts + a * lopt
                v_mt = w * lopt * vmax
                coord.setValue(s, l_mt, False)
                coord.setSpeedValue(s, v_mt)
                model.realizeVelocity(s)
                states.append({
                    "mtu_length": m.getLength(s),
                    "mtu_speed": m.getLengtheningSpeed(s),
                    "capacity": m.calcInextensibleTendonActiveFiberForce(s, 1.0),
                })
        coord.setValue(s, 0.3, False)
        coord.setSpeedValue(s, 0.0)
        entry["states"] = states
        out.append(entry)
    return {"model": "tests/data/so_capacity_models/sliders.osim", "muscles": out}


def main():
    osim.Logger.removeFileSink()  # no opensim.log beside the data
    osim.Logger.setLevelString("error")
    doc = {
        "generator": {"software": "OpenSim Python API", "version": osim.GetVersionAndDate(),
                      "script": "tools/oracle/so_capacity.py",
                      "quantity": "Muscle::calcInextensibleTendonActiveFiberForce(state, 1.0), N"},
        "laiuhlrich2022": laiuhlrich(),
        "sliders": sliders(),
    }
    with open(OUT, "w") as f:
        json.dump(doc, f, separators=(",", ":"))
        f.write("\n")
    n_lai = len(doc["laiuhlrich2022"]["frames"]) * len(doc["laiuhlrich2022"]["muscles"])
    n_sl = sum(len(m["states"]) for m in doc["sliders"]["muscles"])
    print(f"wrote {OUT}: LaiUhlrich2022 {n_lai} muscle-states, sliders {n_sl} muscle-states")


if __name__ == "__main__":
    main()
