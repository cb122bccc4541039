#!/usr/bin/env python3
"""Synthetic gait-like kinematics for LaiUhlrich2022, and the frames the OpenSim oracle evaluates.

Regenerate (from the repository root; OpenSim 4.6's Python bindings, `import opensim`):

    python3 tools/oracle/laiuhlrich_frames.py
    cargo build --release
    python3 tools/oracle/compare_primitives.py \\
        --model tests/data/laiuhlrich2022/LaiUhlrich2022.osim \\
        --q    tests/data/laiuhlrich2022/synthetic_Kinematics_q.sto \\
        --u    tests/data/laiuhlrich2022/synthetic_Kinematics_u.sto \\
        --udot tests/data/laiuhlrich2022/synthetic_Kinematics_dudt.sto \\
        --times <the times this script prints> \\
        --dump-oracle tests/data/laiuhlrich2022/oracle.json --dump-listed-above 1e-9 --dump-compact

(tests/data/laiuhlrich2022/README.md; the test is tests/laiuhlrich_oracle.rs.)

The motion is one gait cycle (T = 1.1 s, right heel strike at t = 0), every coordinate a sum of
one or two sinusoids of the cycle frequency (the left side half a cycle later; pelvis_tx also
moves forward at 1.2 m/s), well inside each coordinate's range: knee flexion (POSITIVE in this
model) 5-65 deg, hip flexion -10..30 deg, hip rotation -16..4 deg (external rotation at the end
of swing, which switches the adductor wraps), ankle within -17..13 deg, pelvis, lumbar and arm
swing of a few degrees. Speeds and accelerations are the exact derivatives of the same sinusoids.
Locked coordinates (none in this model) stay at their default value, speed 0. Coordinates that
are the dependent coordinate of a CoordinateCouplerConstraint (`knee_angle_*_beta`) are their
coupler's function of the independent coordinate (in radians; speed and acceleration by the
chain rule, with OpenSim's own Function::calcDerivative), checked against OpenSim's constraint
errors (State qerr and uerr after realizing).

Files (tests/data/laiuhlrich2022/): synthetic_Kinematics_{q,u,dudt}.sto, rows every 0.05 s over
the cycle (22 rows, t = 0 .. 1.05 s), OpenSim Storage format with inDegrees=yes: MotionType
Rotational columns in degrees (deg/s, deg/s^2), the MotionType Coupled beta columns in RADIANS
(as OpenSim's SimbodyEngine::convertRadiansToDegrees leaves them), translations in m. Numbers are
written with Python's shortest round-trip repr, so every reader gets the same doubles.

Frames: OpenSim's GeometryPath::getCurrentPath is evaluated at every row; a PathWrap is active when
its two PathWrapPoints are in the current path. The rows the oracle evaluates are chosen greedily
so that every PathWrap that is active at some rows and inactive at others (gastrocnemius,
hamstring, adductor, gluteus maximus, ...) appears in both states among them; the script prints
the table of wrap states and the times to pass to compare_primitives.py.
"""

import argparse
import math
import os
import sys

import opensim as osim

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
DATA = os.path.join(REPO, "tests", "data", "laiuhlrich2022")

PERIOD = 1.1  # s, one gait cycle
DT = 0.05  # s, row spacing
N_ROWS = 22  # t = 0 .. 1.05 s
MAX_FRAMES = 6

# Right side and trunk: coordinate -> (mean, [(amplitude, harmonic, phase rad)], rate per s).
# Rotational coordinates in degrees, translations in m. The left side is the right side half a
# cycle later; names ending in _r are mirrored onto _l.
MOTION = {
    "pelvis_tilt": (5.0, [(2.0, 2, 0.3)], 0.0),
    "pelvis_list": (0.0, [(4.0, 1, 0.0)], 0.0),
    "pelvis_rotation": (0.0, [(6.0, 1, math.pi / 2)], 0.0),
    "pelvis_tx": (0.0, [(0.02, 2, 0.0)], 1.2),
    "pelvis_ty": (0.93, [(0.015, 2, math.pi / 2)], 0.0),
    "pelvis_tz": (0.0, [(0.02, 1, 0.0)], 0.0),
    "hip_flexion_r": (10.0, [(20.0, 1, math.pi / 2 - 0.3)], 0.0),
    "hip_adduction_r": (2.0, [(6.0, 1, -0.2)], 0.0),
    "hip_rotation_r": (-6.0, [(10.0, 1, -math.pi / 2 - 0.3)], 0.0),
    # 35 - 30 cos(phi - 2 pi 0.7): 5 deg at 20 % of the cycle, 65 deg at 70 % (swing)
    "knee_angle_r": (35.0, [(30.0, 1, -math.pi / 2 - 2 * math.pi * 0.7)], 0.0),
    "ankle_angle_r": (-2.0, [(10.0, 1, -0.5), (5.0, 2, 1.0)], 0.0),
    "subtalar_angle_r": (0.0, [(3.0, 1, 0.0)], 0.0),
    "mtp_angle_r": (10.0, [(12.0, 1, 2.5)], 0.0),
    "lumbar_extension": (-5.0, [(2.0, 2, 0.0)], 0.0),
    "lumbar_bending": (0.0, [(2.0, 1, 0.0)], 0.0),
    "lumbar_rotation": (0.0, [(3.0, 1, math.pi)], 0.0),
    "arm_flex_r": (0.0, [(15.0, 1, math.pi + math.pi / 2)], 0.0),
    "arm_add_r": (-10.0, [(2.0, 2, 0.0)], 0.0),
    "arm_rot_r": (5.0, [(3.0, 1, 0.0)], 0.0),
    "elbow_flex_r": (30.0, [(10.0, 1, math.pi)], 0.0),
    "pro_sup_r": (60.0, [(5.0, 1, 0.0)], 0.0),
}


def motion_of(name):
    if name in MOTION:
        return MOTION[name]
    if name.endswith("_l") and name[:-2] + "_r" in MOTION:
        mean, terms, rate = MOTION[name[:-2] + "_r"]
        # half a cycle later: phase + k pi
        return mean, [(a, k, p + k * math.pi) for a, k, p in terms], rate
    return None


def sinusoids(spec, t):
    """(x, dx/dt, d2x/dt2) of mean + rate t + sum a sin(k w t + p)."""
    mean, terms, rate = spec
    w = 2 * math.pi / PERIOD
    x, dx, ddx = mean + rate * t, rate, 0.0
    for a, k, p in terms:
        arg = k * w * t + p
        x += a * math.sin(arg)
        dx += a * k * w * math.cos(arg)
        ddx -= a * (k * w) ** 2 * math.sin(arg)
    return x, dx, ddx


class Frames:
    def __init__(self, model_path):
        osim.Logger.setLevelString("error")
        self.model = osim.Model(model_path)
        self.state = self.model.initSystem()
        m = self.model
        self.coords = [m.getCoordinateSet().get(i) for i in range(m.getCoordinateSet().getSize())]
        self.names = [c.getName() for c in self.coords]
        # OpenSim converts exactly the MotionType Rotational columns (SimbodyEngine::
        # scaleRotationalDofColumns); a Coupled coordinate's column stays in radians.
        self.in_degrees = {c.getName(): c.getMotionType() == 1 for c in self.coords}
        self.couplers = {}  # dependent -> (independent, scale, function)
        for c in m.getConstraintSet():
            cc = osim.CoordinateCouplerConstraint.safeDownCast(c)
            if cc is None or not cc.get_isEnforced():
                continue
            ind = cc.getIndependentCoordinateNames()
            if ind.getSize() != 1:
                sys.exit(f"coupler {cc.getName()}: {ind.getSize()} independent coordinates")
            scale = float(cc.getPropertyByName("scale_factor").toString())
            self.couplers[cc.getDependentCoordinateName()] = (ind.get(0), scale, cc.getFunction())
        self.muscles = [osim.PathActuator.safeDownCast(f) for f in m.getForceSet()]
        self.muscles = [p for p in self.muscles if p is not None]

    def row(self, t):
        """(q, u, udot) in SI (rad, m) by coordinate name, and the file values."""
        q, u, a = {}, {}, {}
        for c in self.coords:
            n = c.getName()
            if n in self.couplers:
                continue
            if c.get_locked():
                q[n], u[n], a[n] = c.getDefaultValue(), 0.0, 0.0
                continue
            spec = motion_of(n)
            if spec is None:
                sys.exit(f"no motion for coordinate {n}")
            x, dx, ddx = sinusoids(spec, t)
            f = math.pi / 180 if self.in_degrees[n] else 1.0
            q[n], u[n], a[n] = x * f, dx * f, ddx * f
        for dep, (ind, s, fn) in self.couplers.items():
            x = osim.Vector(1, q[ind])
            d1, d2 = osim.StdVectorInt(), osim.StdVectorInt()
            d1.append(0)
            d2.append(0)
            d2.append(0)
            f0, f1, f2 = fn.calcValue(x), fn.calcDerivative(d1, x), fn.calcDerivative(d2, x)
            q[dep] = s * f0
            u[dep] = s * f1 * u[ind]
            a[dep] = s * (f2 * u[ind] ** 2 + f1 * a[ind])
        for c in self.coords:
            n = c.getName()
            if not c.getRangeMin() <= q[n] <= c.getRangeMax():
                sys.exit(f"{n} = {q[n]} at t = {t} is outside its range [{c.getRangeMin()}, {c.getRangeMax()}]")
        return q, u, a

    def file_value(self, name, v):
        return v * 180 / math.pi if self.in_degrees[name] else v

    def set_state(self, q, u):
        s = self.state
        for c in self.coords:
            c.setValue(s, q[c.getName()], False)
            c.setSpeedValue(s, u[c.getName()])
        self.model.realizeVelocity(s)
        for c in self.coords:
            if c.getValue(s) != q[c.getName()] or c.getSpeedValue(s) != u[c.getName()]:
                sys.exit(f"state write failed for {c.getName()}")
        qerr = max((abs(s.getQErr().get(i)) for i in range(s.getNQErr())), default=0.0)
        uerr = max((abs(s.getUErr().get(i)) for i in range(s.getNUErr())), default=0.0)
        return qerr, uerr

    def wrap_states(self):
        """{(muscle, path_wrap): active} at the current state (getCurrentPath)."""
        s, out = self.state, {}
        for pa in self.muscles:
            gp = pa.getGeometryPath()
            ws = gp.getWrapSet()
            if ws.getSize() == 0:
                continue
            cur = gp.getCurrentPath(s)
            on = set()
            for i in range(cur.getSize()):
                p = osim.PathWrapPoint.safeDownCast(cur.get(i))
                if p is not None:
                    on.add(p.getAbsolutePathString().rsplit("/", 1)[0])
            for k in range(ws.getSize()):
                pw = ws.get(k)
                out[(pa.getName(), pw.getName(), pw.get_wrap_object())] = pw.getAbsolutePathString() in on
        return out


def write_sto(path, kind, names, times, rows):
    with open(path, "w") as f:
        f.write(f"{kind}\nversion=1\nnRows={len(rows)}\nnColumns={len(names) + 1}\ninDegrees=yes\n\n")
        f.write("Units are S.I. units (second, meters, Newtons, ...)\n")
        f.write("If the header above contains a line with 'inDegrees', this indicates whether "
                "rotational values are in degrees (yes) or radians (no).\n")
        f.write("MotionType Rotational columns in degrees; the Coupled columns knee_angle_r_beta, "
                "knee_angle_l_beta in radians, as OpenSim writes them.\n")
        f.write("Synthetic gait-like motion: tools/oracle/laiuhlrich_frames.py (sinusoids of one "
                "1.1 s cycle, exact derivatives).\n\nendheader\n")
        f.write("\t".join(["time"] + names) + "\n")
        for t, r in zip(times, rows):
            f.write("\t".join([repr(t)] + [repr(r[n]) for n in names]) + "\n")


def choose_frames(states, n_max):
    """Rows (greedy) covering both states of every switching PathWrap; earliest row on ties."""
    keys = sorted(states[0])
    switching = [k for k in keys if len({st[k] for st in states}) == 2]
    need = {(k, v) for k in switching for v in (False, True)}
    chosen = []
    while need and len(chosen) < n_max:
        gain = [len({(k, st[k]) for k in switching} & need) for st in states]
        best = max(range(len(states)), key=lambda i: (gain[i], -i))
        if gain[best] == 0:
            break
        chosen.append(best)
        need -= {(k, states[best][k]) for k in switching}
    # fill up to n_max with rows spread over the cycle (farthest from the chosen ones)
    while len(chosen) < n_max:
        n = len(states)
        far = max((i for i in range(n) if i not in chosen),
                  key=lambda i: min(min(abs(i - j), n - abs(i - j)) for j in chosen))
        chosen.append(far)
    return sorted(chosen), switching, need


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--model", default=os.path.join(DATA, "LaiUhlrich2022.osim"))
    ap.add_argument("--out", default=DATA)
    args = ap.parse_args()

    fr = Frames(args.model)
    times = [round(i * DT, 10) for i in range(N_ROWS)]
    rows, states, worst = [], [], (0.0, 0.0)
    for t in times:
        q, u, a = fr.row(t)
        qerr, uerr = fr.set_state(q, u)
        worst = (max(worst[0], qerr), max(worst[1], uerr))
        states.append(fr.wrap_states())
        rows.append((q, u, a))
    print(f"{len(times)} rows, t = {times[0]} .. {times[-1]} s; coupler errors: "
          f"qerr {worst[0]:.1e}, uerr {worst[1]:.1e}")
    if worst[0] > 1e-14 or worst[1] > 1e-13:
        sys.exit("coupler not satisfied")

    names = fr.names
    for kind, label, k in (("Coordinates", "q", 0), ("Speeds", "u", 1), ("Accelerations", "dudt", 2)):
        path = os.path.join(args.out, f"synthetic_Kinematics_{label}.sto")
        write_sto(path, kind, names, times,
                  [{n: fr.file_value(n, r[k][n]) for n in names} for r in rows])
        print(f"wrote {os.path.relpath(path, REPO)}")

    chosen, switching, missing = choose_frames(states, MAX_FRAMES)
    always = [k for k in sorted(states[0]) if k not in switching and states[0][k]]
    never = [k for k in sorted(states[0]) if k not in switching and not states[0][k]]
    print(f"\nPathWraps always active ({len(always)}): " + ", ".join(f"{m}/{o}" for m, _, o in always))
    print(f"PathWraps never active ({len(never)}): " + ", ".join(f"{m}/{o}" for m, _, o in never))
    print(f"PathWraps switching ({len(switching)}), state at the chosen rows {chosen}:")
    for k in switching:
        print(f"  {k[0] + '/' + k[2]:40s} " + " ".join("on " if states[i][k] else "off" for i in chosen)
              + f"   (on at {sum(st[k] for st in states)} of {len(states)} rows)")
    two = {}
    for i in chosen:
        per = {}
        for (m, _, _), v in states[i].items():
            per[m] = per.get(m, 0) + v
        two[i] = sorted(m for m, c in per.items() if c > 1)
    print("muscles with two active wraps at the chosen rows: "
          + "; ".join(f"t={times[i]}: {', '.join(v) if v else '-'}" for i, v in two.items()))
    if missing:
        sys.exit(f"not covered within {MAX_FRAMES} rows: {sorted(missing)}")
    print("\n--times " + ",".join(repr(times[i]) for i in chosen))


if __name__ == "__main__":
    main()
