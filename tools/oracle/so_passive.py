#!/usr/bin/env python3
"""OpenSim 4.6 oracle of the muscles' passive fiber force with a rigid tendon (the option
`--passive-fiber-force` of gaitdecomp's static optimization, issue #15).

Writes a synthetic slider model (tests/data/so_capacity_models/sliders_passive.osim, as
so_capacity.py writes its own: one slider per muscle, the path length is the coordinate) with
Thelen2003Muscles, Millard2012EquilibriumMuscles and DeGrooteFregly2016Muscles, defaults and custom
passive curves, every Millard and DeGroote muscle with ignore_tendon_compliance true (the rigid
tendon static optimization assumes; Thelen2003Muscle refuses that flag, so its fiber-length state
is set to the rigid-tendon fiber length instead), and tests/data/so_passive_oracle.json with, per muscle:

* the passive force-length multiplier sampled over normalized fiber lengths 0..2.5 from OpenSim's
  own curves: Millard `getFiberForceLengthCurve().calcValue(x)`, DeGroote
  `calcPassiveForceMultiplier(x)`; Thelen exposes no curve, so its multiplier is read from the
  state (`getPassiveForceMultiplier(s)` with `getNormalizedFiberLength(s)`);
* at a grid of path lengths (speed 0): the fiber length, the cosine of the pennation angle, the
  multiplier and the elastic passive fiber force along the tendon (N) OpenSim computes at
  Dynamics stage: Thelen `getPassiveFiberForceAlongTendon` (Thelen has no fiber damping),
  Millard and DeGroote `getPassiveFiberElasticForceAlongTendon` (the damping part, zero at zero
  fiber velocity, is not the passive force-length force).

    python3 tools/oracle/so_passive.py
"""

import json
import math
import os
import sys

sys.dont_write_bytecode = True
import opensim as osim  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import so_capacity  # noqa: E402

OUT = os.path.join(so_capacity.DATA, "so_passive_oracle.json")
THELEN = "Thelen2003Muscle"
MILLARD = so_capacity.MILLARD
DEGROOTE = so_capacity.DEGROOTE
RIGID = {"ignore_tendon_compliance": True}

VARIANTS = [
    ("thelen_defaults", THELEN, {"max_isometric_force": 1000.0, "optimal_fiber_length": 0.1,
                                 "tendon_slack_length": 0.2, "pennation_angle_at_optimal": 0.0}, {}),
    ("thelen_custom", THELEN, {"max_isometric_force": 1500.0, "optimal_fiber_length": 0.08,
                               "tendon_slack_length": 0.25, "pennation_angle_at_optimal": 0.3,
                               "FmaxMuscleStrain": 0.5, "KshapePassive": 4.0}, {}),
    ("millard_defaults", MILLARD, {"max_isometric_force": 1000.0, "optimal_fiber_length": 0.1,
                                   "tendon_slack_length": 0.2, "pennation_angle_at_optimal": 0.0, **RIGID}, {}),
    ("millard_custom", MILLARD, {"max_isometric_force": 1200.0, "optimal_fiber_length": 0.07,
                                 "tendon_slack_length": 0.3, "pennation_angle_at_optimal": 0.35, **RIGID},
     {"FiberForceLengthCurve": {"strain_at_zero_force": 0.05, "strain_at_one_norm_force": 0.6,
                                "stiffness_at_low_force": 0.3, "stiffness_at_one_norm_force": 5.0,
                                "curviness": 0.6}}),
    ("millard_strains_only", MILLARD, {"max_isometric_force": 800.0, "optimal_fiber_length": 0.12,
                                       "tendon_slack_length": 0.15, "pennation_angle_at_optimal": 0.2, **RIGID},
     {"FiberForceLengthCurve": {"strain_at_zero_force": -0.1, "strain_at_one_norm_force": 0.5}}),
    ("degroote_defaults", DEGROOTE, {"max_isometric_force": 1000.0, "optimal_fiber_length": 0.1,
                                     "tendon_slack_length": 0.2, "pennation_angle_at_optimal": 0.0, **RIGID}, {}),
    ("degroote_custom", DEGROOTE, {"max_isometric_force": 1200.0, "optimal_fiber_length": 0.07,
                                   "tendon_slack_length": 0.3, "pennation_angle_at_optimal": 0.25,
                                   "passive_fiber_strain_at_one_norm_force": 0.45, **RIGID}, {}),
    ("degroote_ignored", DEGROOTE, {"max_isometric_force": 900.0, "optimal_fiber_length": 0.09,
                                    "tendon_slack_length": 0.2, "pennation_angle_at_optimal": 0.1,
                                    "ignore_passive_fiber_force": True, **RIGID}, {}),
]


def main():
    osim.Logger.removeFileSink()
    osim.Logger.setLevelString("error")
    path = so_capacity.write_sliders(VARIANTS, "sliders_passive.osim", "so_passive_sliders",
                                     "tools/oracle/so_passive.py")
    model = osim.Model(path)
    s = model.initSystem()
    coords = model.getCoordinateSet()
    xs = [i / 50.0 for i in range(0, 126)]
    along = [0.02, 0.2, 0.5, 0.8, 0.95, 1.0, 1.02, 1.05, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.7, 1.85, 2.0, 2.3]
    out = []
    for name, cls, _, _ in VARIANTS:
        f = model.getForceSet().get(name)
        m = osim.Muscle.safeDownCast(f)
        coord = coords.get(f"length_{name}")
        lopt = m.getOptimalFiberLength()
        lts = m.getTendonSlackLength()
        entry = {"name": name, "class": cls}
        if cls == MILLARD:
            c = osim.Millard2012EquilibriumMuscle.safeDownCast(f).getFiberForceLengthCurve()
            entry["curve"] = {"x": xs, "y": [c.calcValue(x) for x in xs],
                              "stiffness_at_low_force": c.getStiffnessAtLowForceInUse(),
                              "stiffness_at_one_norm_force": c.getStiffnessAtOneNormForceInUse(),
                              "curviness": c.getCurvinessInUse()}
        elif cls == DEGROOTE:
            dm = osim.DeGrooteFregly2016Muscle.safeDownCast(f)
            entry["curve"] = {"x": xs, "y": [dm.calcPassiveForceMultiplier(x) for x in xs]}
        states = []
        for a in along:
            coord.setValue(s, lts + a * lopt, False)
            coord.setSpeedValue(s, 0.0)
            if cls == THELEN:
                # No rigid-tendon mode in Thelen2003Muscle: its fiber-length state is set to the
                # fixed-width pennation model's length with the tendon at its slack length.
                h = lopt * math.sin(m.getPennationAngleAtOptimalFiberLength())
                osim.Thelen2003Muscle.safeDownCast(f).setFiberLength(s, math.sqrt(h * h + (a * lopt) ** 2))
            model.realizeDynamics(s)
            if cls == THELEN:
                along_tendon = m.getPassiveFiberForceAlongTendon(s)
            elif cls == MILLARD:
                along_tendon = osim.Millard2012EquilibriumMuscle.safeDownCast(f).getPassiveFiberElasticForceAlongTendon(s)
            else:
                along_tendon = osim.DeGrooteFregly2016Muscle.safeDownCast(f).getPassiveFiberElasticForceAlongTendon(s)
            states.append({
                "mtu_length": m.getLength(s),
                "fiber_length": m.getFiberLength(s),
                "normalized_fiber_length": m.getNormalizedFiberLength(s),
                "cos_pennation_angle": m.getCosPennationAngle(s),
                "passive_force_multiplier": m.getPassiveForceMultiplier(s),
                "passive_force_along_tendon": along_tendon,
            })
        coord.setValue(s, 0.3, False)
        entry["states"] = states
        out.append(entry)
    doc = {
        "generator": {"software": "OpenSim Python API", "version": osim.GetVersionAndDate(),
                      "script": "tools/oracle/so_passive.py",
                      "quantity": "elastic passive fiber force along the tendon (N), rigid tendon, speed 0"},
        "model": "tests/data/so_capacity_models/sliders_passive.osim",
        "muscles": out,
    }
    with open(OUT, "w") as fh:
        json.dump(doc, fh, separators=(",", ":"))
        fh.write("\n")
    print(f"wrote {OUT}: {sum(len(m['states']) for m in out)} muscle-states")


if __name__ == "__main__":
    main()
