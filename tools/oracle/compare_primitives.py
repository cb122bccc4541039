#!/usr/bin/env python3
"""Independent OpenSim oracle for `gaitdecomp evaluate` (model primitives).

Usage (from the repository root, after `cargo build --release`):

    python3 tools/oracle/compare_primitives.py \\
        --model ../shared/opensim/models/gait2392_subject01.osim \\
        --q    ../shared/opensim/trials/gait2392_walk1/subject01_walk1_Kinematics_q.sto \\
        --u    ../shared/opensim/trials/gait2392_walk1/subject01_walk1_Kinematics_u.sto \\
        --udot ../shared/opensim/trials/gait2392_walk1/subject01_walk1_Kinematics_dudt.sto \\
        --angles deg --n-frames 12

Options:
    --times t1,t2,...     evaluate the kinematics rows nearest these times, or
    --n-frames N          N rows spread evenly over the trial (first and last included; default 10)
    --reference PATH      also compare the oracle with a primitives.json reference (frames default to
                          the reference's rows)
    --angles deg|rad      unit of the rotational columns of ALL three files (default deg: every CMC
                          Kinematics file of ../shared holds degrees, whatever its inDegrees header says)
    --pass-angles         pass --angles to gaitdecomp (by default it decides the unit itself; the
                          decision is checked, and on disagreement the run is repeated with --angles)
    --gaitdecomp PATH     binary (default target/release/gaitdecomp)
    --dump-oracle PATH    write the oracle's frames as JSON in the primitives.json layout
    --dump-listed-above X in that file, list moment arms and generalized forces per unit tension
                          only where |value| > X (the references' rule, X = 1e-9; default: all)
    --dump-compact        write that file without indentation
    --verbose             print the worst entity of every quantity

Exit status 0 when every quantity is within the tolerance of ../shared/reference/README.md, 1 when
one is not (or gaitdecomp fails), 2 on bad input.

What the oracle computes (OpenSim 4.6 Python API only; nothing is taken from gaitdecomp):

* The model is loaded as is; every Force gets appliesForce=false (so the dynamics contain gravity
  only; muscle geometry is unaffected).
* Rows of the .sto files are mapped onto coordinates BY COLUMN NAME. A coordinate is rotational
  if it drives a rotation TransformAxis (rotation1..3) of a CustomJoint, or, for other joint
  types, if its MotionType is Rotational (the gait2392 pelvis translations report "Coupled" and
  the knee angle also drives the tibia translations: classification by axis handles both).
  Rotational columns are converted deg -> rad when --angles deg, except a coordinate whose
  MotionType is Coupled (the Rajagopal/LaiUhlrich patella's knee_angle_*_beta, the dependent
  coordinate of a CoordinateCouplerConstraint): OpenSim converts only MotionType Rotational
  columns (SimbodyEngine::scaleRotationalDofColumns), so those columns are radians in any file.
  (On models without couplers both rules pick the same columns.)
* Locked coordinates: get their file value (and file speed/acceleration); when absent from a file
  the default value (speed/acceleration 0). Coordinate.setValue() REFUSES to change a locked
  coordinate ("coordinate ... is locked. Unable to change its value.", value unchanged) unless
  Coordinate.setLocked(state, False) is called first. This script avoids both: it writes the
  Simbody state vectors directly (State.setQ / State.setU, in Simbody order, using the
  coordinate -> Q/U index map found from Coordinate.getValue / getSpeedValue), then checks that
  every Coordinate.getValue/getSpeedValue reads back the file value. The lock constraint stays
  enabled in the state, which changes none of the quantities: calcM,
  calcResidualForceIgnoringConstraints, InverseDynamicsSolver and multiplyBySystemJacobianTranspose
  ignore constraints; MomentArmSolver unlocks the coordinate it differentiates and a lock couples
  no other mobility, so computeMomentArm is unaffected as well.
* Simbody works in mobility order (mobilized bodies in tree order); M and every generalized
  vector are re-ordered to CoordinateSet order with that index map.
* Per frame:
    bodies      Body.getTransformInGround (origin, R_ground_body), findStationLocationInGround(COM)
    com         Model.calcMassCenterPosition / calcMassCenterVelocity
    mass_matrix SimbodyMatterSubsystem.calcM
    gravity     G = J^T F_g, F_g = (r_com x m g, m g) at each body origin, in ground
                (multiplyBySystemJacobianTranspose); cross-checked against InverseDynamicsSolver on
                a copy of the state with u = 0, udot = 0 (= -G)
    velocity    V = -calcResidualForceIgnoringConstraints(udot = 0, no applied forces)
    inverse dyn tau = calcResidualForceIgnoringConstraints(udot = file, applied = F_g)
                (= M udot - G - V); cross-checked against InverseDynamicsSolver.solve(s, udot)
    joints      child_base_frame.findTransformBetween(s, parent_base_frame) (= X_parent_child)
    knee        the same for knee_* joints; d(tibia origin in femur)/d(knee angle) by central
                differences, step 1e-6 rad (as the references). A model whose knee_angle_<side>
                drives a joint not named knee_* (the walker knee) gets "knee_<side>" built from the
                coordinate instead: every joint whose parent is that joint's parent (the femur)
                and that is driven by the knee angle or by a coordinate coupled to it (the
                patella), each as <child>_origin_in_<parent>_m, R_<parent>_<child> and
                d_<child>_origin_in_<parent>_d_knee_angle_m_per_rad_fd, the central difference
                moving the knee angle and its coupler-dependent coordinates along the coupler
                (q_d = s f(q_knee +- h)), as the rajagopal2016_walk reference does
    muscles     every PathActuator of the ForceSet: getLength, getLengtheningSpeed,
                computeMomentArm for every coordinate; generalized force per unit tension =
                J^T (GeometryPath.addInEquivalentForces(tension 1) body forces) + its mobility forces.
                With a CoordinateCouplerConstraint computeMomentArm is c(k) . g (MomentArmSolver::
                computeCouplingVector: c(knee) = e_knee + s f' e_beta, c(beta) = e_beta + e_knee/(s f')),
                so moment arm != gen. force per unit tension for the coupled coordinates: expected
    wraps       per muscle with PathWraps (frame "wraps", the rajagopal2016_walk layout):
                GeometryPath.getCurrentPath (names; a wrap's points as <wrap object>#1, #2) and per
                PathWrap whether its two PathWrapPoints are in it; for an active one the tangent
                points PathWrapPoint.getLocation (frame of the wrap object's body), the largest
                distance between getLocationInGround and the body pose times getLocation
                (ground_vs_body_location_mismatch_m: > 0 only with >= 2 active wraps, see below),
                the arc length (getWrapLength of the second point) and the path points around it
* Self-checks of the oracle itself are printed too (ID solver vs residual, gen. force per unit
  tension vs moment arm on coordinates without a coupler, moment arm vs coupling vector . gen.
  force when there are couplers, lengthening speed vs -sum r u over the coordinates that are not
  coupler-dependent, symmetry of M). Muscles with two or more active wraps are left out of the
  lengthening-speed check (see below).

Muscles with two or more active PathWraps at a frame (the LaiUhlrich/Rajagopal gastrocnemii): there
OpenSim's length, lengthening speed and moment arms are not those of its own final path (with >= 2
wraps GeometryPath::applyWrapObjects iterates, and PathWrapPoint::setLocation does not invalidate
the ground-position cache that the first pass filled: ../shared/reference/README.md, "Path
wrapping"), so those muscle-frames are compared by wrap activity, tangent points and arc lengths
only, and counted.

Comparison: per quantity the maximum deviation over frames and entries, the tolerance (README
"Tolerances"; mass matrix: deviation / max|M| per frame; generalized forces: deviation /
max(1, max|oracle vector|) per frame), and where the maximum occurred. Wrap activity counts the
PathWraps whose state differs (tolerance 0).
"""

import argparse
import json
import math
import os
import subprocess
import sys

import opensim as osim

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
DEFAULT_BIN = os.path.join(REPO, "target", "release", "gaitdecomp")

KNEE_FD_STEP = 1e-6  # rad, as in the references

# (quantity, tolerance, kind) -- README "Tolerances". kind: "abs" absolute; "relM" divided by
# max|M| of the frame; "relvec" divided by max(1, max|oracle vector|) of the frame.
TOLERANCES = {
    # state read from the files (not in the README): references round to 12 significant digits
    "q (SI)": (1e-11, "relvec"),
    "u (SI)": (1e-11, "relvec"),
    "udot (SI)": (1e-11, "relvec"),
    "body origin": (1e-9, "abs"),
    "R_ground_body": (1e-9, "abs"),
    "body COM": (1e-9, "abs"),
    "COM position": (1e-9, "abs"),
    "COM velocity": (1e-9, "abs"),
    "total mass (frame)": (1e-9, "abs"),
    "mass matrix": (1e-9, "relM"),
    "gravity_force": (1e-8, "relvec"),
    "velocity_force": (1e-8, "relvec"),
    "inverse_dynamics": (1e-8, "relvec"),
    "joint child origin in parent": (1e-9, "abs"),
    "joint R_parent_child": (1e-9, "abs"),
    "knee tibia origin in femur": (1e-9, "abs"),
    "knee R_femur_tibia": (1e-9, "abs"),
    "knee patella origin in femur": (1e-9, "abs"),
    "knee R_femur_patella": (1e-9, "abs"),
    "knee d(origin)/d(angle) (fd)": (1e-7, "abs"),
    "muscle length": (1e-9, "abs"),
    "lengthening speed": (1e-9, "abs"),
    "moment arm": (1e-8, "abs"),
    "gen. force per unit tension": (1e-8, "abs"),
    "wrap activity (PathWraps differing)": (0, "abs"),
    "wrap tangent point (wrap body)": (1e-9, "abs"),
    "wrap arc length": (1e-9, "abs"),
}


# --------------------------------------------------------------------------- input files


def read_sto(path):
    """OpenSim .sto/.mot: header lines up to 'endheader', a label line, numeric rows."""
    with open(path) as f:
        lines = f.read().splitlines()
    try:
        end = next(i for i, l in enumerate(lines) if l.strip().lower() == "endheader")
    except StopIteration:
        sys.exit(f"{path}: no 'endheader' line")
    header = lines[:end]
    labels = lines[end + 1].split("\t") if "\t" in lines[end + 1] else lines[end + 1].split()
    labels = [l.strip() for l in labels]
    rows = [[float(x) for x in l.split()] for l in lines[end + 2 :] if l.strip()]
    if labels[0].lower() != "time":
        sys.exit(f"{path}: first column is '{labels[0]}', not time")
    cols = {lab: [r[k] for r in rows] for k, lab in enumerate(labels)}
    return {"path": path, "header": header, "time": cols["time"], "cols": cols, "n": len(rows)}


def select_rows(times_file, times=None, n_frames=None, rows=None):
    """Row indices: given rows, the rows nearest `times`, or n_frames spread evenly."""
    n = len(times_file)
    if rows is not None:
        return rows
    if times:
        out = []
        for t in times:
            if t < times_file[0] - 1e-9 or t > times_file[-1] + 1e-9:
                sys.exit(f"time {t} outside the trial [{times_file[0]}, {times_file[-1]}]")
            out.append(min(range(n), key=lambda i: (abs(times_file[i] - t), i)))
        return out
    n_frames = max(1, min(n_frames, n))
    if n_frames == 1:
        return [0]
    return sorted({round(i * (n - 1) / (n_frames - 1)) for i in range(n_frames)})


# --------------------------------------------------------------------------- model set-up


def vec3(v):
    return [v.get(0), v.get(1), v.get(2)]


def rot9(R):
    return [R.get(i, j) for i in range(3) for j in range(3)]


def classify_rotational(model):
    """{coordinate: True if rotational}: by the TransformAxis it drives (CustomJoint), else MotionType."""
    rot = {}
    for j in model.getJointSet():
        cj = osim.CustomJoint.safeDownCast(j)
        if cj is not None:
            st = cj.getSpatialTransform()
            for k in range(6):
                names = st.getTransformAxis(k).getCoordinateNamesInArray()
                for i in range(names.getSize()):
                    n = names.get(i)
                    rot[n] = rot.get(n, False) or k < 3
        for i in range(j.numCoordinates()):
            c = j.get_coordinates(i)
            if c.getName() not in rot:
                mt = c.getMotionType()
                if mt == 3:  # Coupled outside a CustomJoint: cannot tell from an axis
                    sys.exit(f"cannot classify coupled coordinate {c.getName()} of {j.getConcreteClassName()}")
                rot[c.getName()] = mt == 1
    return rot


class Oracle:
    def __init__(self, model_path):
        osim.Logger.setLevelString("error")
        self.model = osim.Model(model_path)
        for f in self.model.getForceSet():
            f.set_appliesForce(False)
        self.state = self.model.initSystem()
        self.matter = self.model.getMatterSubsystem()
        m, s = self.model, self.state
        self.coords = [m.getCoordinateSet().get(i) for i in range(m.getCoordinateSet().getSize())]
        self.names = [c.getName() for c in self.coords]
        self.rotational = classify_rotational(m)
        # columns converted deg -> rad: rotational ones, except MotionType Coupled (see header)
        self.converted = {c.getName(): self.rotational[c.getName()] and c.getMotionType() != 3
                          for c in self.coords}
        self.couplers = self._couplers()
        self.bodies = [m.getBodySet().get(i) for i in range(m.getBodySet().getSize())]
        self.nb = 1 + max(b.getMobilizedBodyIndex() for b in self.bodies)
        self.nu = s.getNU()
        if s.getNQ() != self.nu or self.nu != len(self.coords):
            sys.exit("oracle assumes nq == nu == number of coordinates (no quaternions, no constraints-only mobilities)")
        self.qidx, self.uidx = self._index_maps()
        self.muscles = []
        for f in m.getForceSet():
            pa = osim.PathActuator.safeDownCast(f)
            if pa is not None:
                self.muscles.append(pa)
        self.has_wraps = any(pa.getGeometryPath().getWrapSet().getSize() > 0 for pa in self.muscles)
        self.joints = [m.getJointSet().get(i) for i in range(m.getJointSet().getSize())]
        self.gravity = vec3(m.getGravity())

    def _couplers(self):
        """Enforced CoordinateCouplerConstraints: [(name, dependent, independent, scale, function)]."""
        out = []
        for c in self.model.getConstraintSet():
            cc = osim.CoordinateCouplerConstraint.safeDownCast(c)
            if cc is None or not cc.get_isEnforced():
                continue
            ind = cc.getIndependentCoordinateNames()
            if ind.getSize() != 1:
                sys.exit(f"coupler {cc.getName()}: {ind.getSize()} independent coordinates (oracle handles one)")
            scale = float(cc.getPropertyByName("scale_factor").toString())
            out.append((cc.getName(), cc.getDependentCoordinateName(), ind.get(0), scale, cc.getFunction()))
        return out

    @staticmethod
    def coupler_value(fn, x, order):
        """f, f' or f'' of a coupler function at x."""
        v = osim.Vector(1, x)
        if order == 0:
            return fn.calcValue(v)
        d = osim.StdVectorInt()
        for _ in range(order):
            d.append(0)
        return fn.calcDerivative(d, v)

    def coupling_vectors(self, q):
        """{coordinate: {coordinate: c}} for the coupled coordinates (MomentArmSolver's rule)."""
        out, slope = {}, {}
        for _, dep, ind, s, fn in self.couplers:
            slope[dep] = (ind, s * self.coupler_value(fn, q[self.names.index(ind)], 1))
            out.setdefault(ind, {ind: 1.0})[dep] = slope[dep][1]
        for dep, (ind, df) in slope.items():  # c(dep) = c(ind) / (s f')
            out[dep] = {k: w / df for k, w in out[ind].items()}
        return out

    def _index_maps(self):
        """Coordinate -> Simbody Q and U index, found by writing distinct values into Q and U."""
        s = osim.State(self.state)
        n = self.nu
        v = osim.Vector(n, 0.0)
        for i in range(n):
            v.set(i, float(i + 1))
        s.setQ(v)
        s.setU(v)
        qidx = [int(round(c.getValue(s))) - 1 for c in self.coords]
        uidx = [int(round(c.getSpeedValue(s))) - 1 for c in self.coords]
        if sorted(qidx) != list(range(n)) or sorted(uidx) != list(range(n)):
            sys.exit("could not map coordinates to Simbody Q/U indices")
        return qidx, uidx

    # ----------------------------------------------------------------------- header

    def header(self):
        m, s = self.model, self.state
        mt = {1: "Rotational", 2: "Translational", 3: "Coupled"}
        coords = []
        for k, c in enumerate(self.coords):
            coords.append({
                "name": c.getName(), "joint": c.getJoint().getName(),
                "type": "rotational" if self.rotational[c.getName()] else "translational",
                "opensim_motion_type": mt.get(c.getMotionType(), str(c.getMotionType())),
                "locked": bool(c.get_locked()), "clamped": bool(c.get_clamped()),
                "range": [c.getRangeMin(), c.getRangeMax()], "default_value": c.getDefaultValue(),
                "simbody_q_index": self.qidx[k], "simbody_u_index": self.uidx[k]})
        order = [None] * self.nu
        for k, i in enumerate(self.uidx):
            order[i] = self.names[k]
        bodies = []
        for b in self.bodies:
            I = b.getInertia()
            mo, pr = vec3(I.getMoments()), vec3(I.getProducts())
            bodies.append({"name": b.getName(), "mass_kg": b.getMass(),
                           "mass_center_in_body_m": vec3(b.getMassCenter()),
                           "inertia_about_com_in_body_kg_m2": dict(zip(["xx", "yy", "zz", "xy", "xz", "yz"], mo + pr))})
        joints = [{"name": j.getName(), "type": j.getConcreteClassName(),
                   "parent_body": j.getParentFrame().findBaseFrame().getName(),
                   "child_body": j.getChildFrame().findBaseFrame().getName(),
                   "coordinates": [j.get_coordinates(i).getName() for i in range(j.numCoordinates())]}
                  for j in self.joints]
        muscles = [{"name": p.getName(), "type": p.getConcreteClassName(),
                    "is_muscle": osim.Muscle.safeDownCast(p) is not None} for p in self.muscles]
        return {"coordinates": coords, "simbody_mobility_order": order, "bodies": bodies,
                "joints": joints, "muscles": muscles, "total_mass_kg": m.getTotalMass(s),
                "gravity_m_per_s2": self.gravity}

    # ----------------------------------------------------------------------- state

    def set_state(self, q, u):
        """Writes q, u (CoordinateSet order, SI) into the Simbody state directly (see header)."""
        s = self.state
        Q, U = osim.Vector(self.nu, 0.0), osim.Vector(self.nu, 0.0)
        for k in range(self.nu):
            Q.set(self.qidx[k], q[k])
            U.set(self.uidx[k], u[k])
        s.setQ(Q)
        s.setU(U)
        for k, c in enumerate(self.coords):
            if c.getValue(s) != q[k] or c.getSpeedValue(s) != u[k]:
                sys.exit(f"state write failed for {c.getName()}")
        self.model.realizeVelocity(s)

    def to_coord(self, vec):
        """Simbody mobility-order Vector -> {coordinate: value}."""
        return {self.names[k]: vec.get(self.uidx[k]) for k in range(self.nu)}

    def to_mob(self, values):
        v = osim.Vector(self.nu, 0.0)
        for k in range(self.nu):
            v.set(self.uidx[k], values[k])
        return v

    def zero_body_forces(self):
        z = osim.Vec3(0.0)
        return osim.VectorOfSpatialVec(self.nb, osim.SpatialVec(z, z))

    # ----------------------------------------------------------------------- quantities

    def body_poses(self):
        s, out = self.state, {}
        for b in self.bodies:
            X = b.getTransformInGround(s)
            out[b.getName()] = {"origin_in_ground_m": vec3(X.p()), "R_ground_body": rot9(X.R()),
                                "com_in_ground_m": vec3(b.findStationLocationInGround(s, b.getMassCenter()))}
        return out

    def whole_body_com(self):
        s = self.state
        return {"position_m": vec3(self.model.calcMassCenterPosition(s)),
                "velocity_m_per_s": vec3(self.model.calcMassCenterVelocity(s))}

    def mass_matrix(self):
        M = osim.Matrix()
        self.matter.calcM(self.state, M)
        return [[M.get(self.uidx[i], self.uidx[j]) for j in range(self.nu)] for i in range(self.nu)]

    def gravity_body_forces(self):
        """F_g per mobilized body: (torque about the body origin, force), both in ground."""
        s, g = self.state, self.gravity
        F = self.zero_body_forces()
        for b in self.bodies:
            m = b.getMass()
            o = vec3(b.getTransformInGround(s).p())
            c = vec3(b.findStationLocationInGround(s, b.getMassCenter()))
            r = [c[i] - o[i] for i in range(3)]
            f = [m * g[i] for i in range(3)]
            t = [r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2], r[0] * f[1] - r[1] * f[0]]
            F.set(b.getMobilizedBodyIndex(), osim.SpatialVec(osim.Vec3(*t), osim.Vec3(*f)))
        return F

    def gravity_force(self):
        f = osim.Vector()
        self.matter.multiplyBySystemJacobianTranspose(self.state, self.gravity_body_forces(), f)
        return self.to_coord(f)

    def residual(self, udot_mob, body_forces):
        r = osim.Vector()
        self.matter.calcResidualForceIgnoringConstraints(
            self.state, osim.Vector(self.nu, 0.0), body_forces, udot_mob, r)
        return r

    def velocity_force(self):
        r = self.residual(osim.Vector(self.nu, 0.0), self.zero_body_forces())
        return {k: -v for k, v in self.to_coord(r).items()}

    def inverse_dynamics(self, udot):
        return self.to_coord(self.residual(self.to_mob(udot), self.gravity_body_forces()))

    def id_solver(self, udot, zero_speeds=False):
        """OpenSim InverseDynamicsSolver (model forces = gravity only); optionally at u = 0."""
        s = osim.State(self.state) if zero_speeds else self.state
        if zero_speeds:
            s.setU(osim.Vector(self.nu, 0.0))
        self.model.realizeDynamics(s)
        tau = osim.InverseDynamicsSolver(self.model).solve(s, self.to_mob(udot))
        self.model.realizeVelocity(self.state)
        return self.to_coord(tau)

    def joint_transforms(self):
        s, out = self.state, {}
        for j in self.joints:
            P, C = j.getParentFrame().findBaseFrame(), j.getChildFrame().findBaseFrame()
            X = C.findTransformBetween(s, P)  # X_PC: child frame relative to parent frame
            out[j.getName()] = {"parent_body": P.getName(), "child_body": C.getName(),
                                "child_origin_in_parent_m": vec3(X.p()), "R_parent_child": rot9(X.R())}
        return out

    def knees(self, q, joints):
        """knee_* joints: tibia origin / rotation in femur and the central difference in knee angle."""
        out = {}
        for j in self.joints:
            if not j.getName().startswith("knee") or j.numCoordinates() != 1:
                continue
            c = j.get_coordinates(0)
            k = self.names.index(c.getName())
            P, C = j.getParentFrame().findBaseFrame(), j.getChildFrame().findBaseFrame()
            s = osim.State(self.state)
            p = []
            for h in (KNEE_FD_STEP, -KNEE_FD_STEP):
                Q = osim.Vector(s.getQ())
                Q.set(self.qidx[k], q[k] + h)
                s.setQ(Q)
                self.model.realizePosition(s)
                p.append(vec3(C.findTransformBetween(s, P).p()))
            jt = joints[j.getName()]
            out[j.getName()] = {"tibia_origin_in_femur_m": jt["child_origin_in_parent_m"],
                                "R_femur_tibia": jt["R_parent_child"],
                                "d_tibia_origin_in_femur_d_knee_angle_m_per_rad_fd":
                                    [(p[0][i] - p[1][i]) / (2 * KNEE_FD_STEP) for i in range(3)]}
        # knee_angle_<side> driving a joint not named knee_* (the walker knee; see header)
        for c in self.coords:
            side = c.getName()[len("knee_angle_"):] if c.getName().startswith("knee_angle_") else None
            if not side or "_" in side or f"knee_{side}" in out:
                continue
            out[f"knee_{side}"] = self.knee_by_coordinate(q, joints, c)
        return out

    def knee_by_coordinate(self, q, joints, knee):
        """The bodies on the femur moved by the knee angle or its coupled coordinates."""
        k = self.names.index(knee.getName())
        femur = knee.getJoint().getParentFrame().findBaseFrame()
        moved = {knee.getName()} | {dep for _, dep, ind, _, _ in self.couplers if ind == knee.getName()}
        strip = lambda n: n[:-2] if n.endswith(("_r", "_l")) else n  # noqa: E731
        sel = [j for j in self.joints
               if j.getParentFrame().findBaseFrame().getName() == femur.getName()
               and any(j.get_coordinates(i).getName() in moved for i in range(j.numCoordinates()))]
        s = osim.State(self.state)
        p = []
        for h in (KNEE_FD_STEP, -KNEE_FD_STEP):
            Q = osim.Vector(s.getQ())
            Q.set(self.qidx[k], q[k] + h)
            for _, dep, ind, sc, fn in self.couplers:
                if ind == knee.getName():
                    Q.set(self.qidx[self.names.index(dep)], sc * self.coupler_value(fn, q[k] + h, 0))
            s.setQ(Q)
            self.model.realizePosition(s)
            p.append([vec3(j.getChildFrame().findBaseFrame().findTransformBetween(s, femur).p()) for j in sel])
        out = {}
        for n, j in enumerate(sel):
            child, parent = strip(j.getChildFrame().findBaseFrame().getName()), strip(femur.getName())
            jt = joints[j.getName()]
            out[f"{child}_origin_in_{parent}_m"] = jt["child_origin_in_parent_m"]
            out[f"R_{parent}_{child}"] = jt["R_parent_child"]
            out[f"d_{child}_origin_in_{parent}_d_knee_angle_m_per_rad_fd"] = \
                [(p[0][n][i] - p[1][n][i]) / (2 * KNEE_FD_STEP) for i in range(3)]
        return out

    def muscles_geometry(self):
        s, out = self.state, {}
        for pa in self.muscles:
            gp = pa.getPath() if not hasattr(pa, "getGeometryPath") else pa.getGeometryPath()
            bf, mf = self.zero_body_forces(), osim.Vector(self.nu, 0.0)
            gp.addInEquivalentForces(s, 1.0, bf, mf)
            f = osim.Vector()
            self.matter.multiplyBySystemJacobianTranspose(s, bf, f)
            gf = {self.names[k]: f.get(self.uidx[k]) + mf.get(self.uidx[k]) for k in range(self.nu)}
            ma = {c.getName(): pa.computeMomentArm(s, c) for c in self.coords}
            out[pa.getName()] = {"length_m": pa.getLength(s),
                                 "lengthening_speed_m_per_s": pa.getLengtheningSpeed(s),
                                 "moment_arm_m": ma, "generalized_force_per_unit_tension": gf}
        return out

    def wraps(self):
        """Frame "wraps": {muscle: {current_path, path_wraps}} for the muscles with PathWraps."""
        out = {}
        for pa in self.muscles:
            gp = pa.getPath() if not hasattr(pa, "getGeometryPath") else pa.getGeometryPath()
            if gp.getWrapSet().getSize() > 0:
                out[pa.getName()] = self.path_wraps(gp)
        return out

    def path_wraps(self, gp):
        """{current_path, path_wraps} of a path with PathWraps (rajagopal2016_walk layout)."""
        s = self.state
        cur = gp.getCurrentPath(s)
        pts = [cur.get(i) for i in range(cur.getSize())]
        wps = [osim.PathWrapPoint.safeDownCast(p) for p in pts]
        names = [p.getName() if w is None else
                 f"{w.getWrapObject().getName()}#{p.getAbsolutePathString().rsplit('pwpt', 1)[1]}"
                 for p, w in zip(pts, wps)]
        where = {p.getAbsolutePathString(): i for i, p in enumerate(pts)}
        ws = gp.getWrapSet()
        wraps = []
        for k in range(ws.getSize()):
            pw = ws.get(k)
            base = pw.getAbsolutePathString()
            w = {"path_wrap": pw.getName(), "wrap_object": pw.get_wrap_object(),
                 "wrap_body": pw.getWrapObject().getFrame().getName(),
                 "active": base + "/pwpt1" in where}
            if w["active"]:
                i1, i2 = where[base + "/pwpt1"], where[base + "/pwpt2"]
                if i2 != i1 + 1:
                    sys.exit(f"{gp.getOwner().getName()}: {pw.getName()}'s points are not adjacent in the current path")
                mism = 0.0
                for n, i in ((1, i1), (2, i2)):
                    loc = wps[i].getLocation(s)
                    X = wps[i].getParentFrame().getTransformInGround(s)
                    w[f"tangent_point_{n}_in_wrap_body_m"] = vec3(loc)
                    mism = max(mism, maxdiff(vec3(wps[i].getLocationInGround(s)), vec3(X.shiftFrameStationToBase(loc))))
                w["ground_vs_body_location_mismatch_m"] = mism
                w["arc_length_m"] = wps[i2].getWrapLength(s)
                w["between"] = [names[i1 - 1], names[i2 + 1]]
            wraps.append(w)
        return {"current_path": names, "path_wraps": wraps}

    # ----------------------------------------------------------------------- one frame

    def frame(self, row, time, q, u, udot):
        self.set_state(q, u)
        fr = {"kinematics_row": row, "time_s": time,
              "q": dict(zip(self.names, q)), "u": dict(zip(self.names, u)),
              "bodies": self.body_poses(), "total_mass_kg": self.model.getTotalMass(self.state),
              "com": self.whole_body_com(), "mass_matrix": self.mass_matrix(),
              "gravity_force": self.gravity_force(), "velocity_force": self.velocity_force()}
        if udot is not None:
            fr["udot"] = dict(zip(self.names, udot))
            fr["inverse_dynamics"] = self.inverse_dynamics(udot)
        fr["joints"] = self.joint_transforms()
        fr["knee"] = self.knees(q, fr["joints"])
        fr["muscles"] = self.muscles_geometry()
        wraps = self.wraps()
        if wraps:
            fr["wraps"] = wraps
        fr["_self_check"] = self.self_check(fr, udot)
        return fr

    def self_check(self, fr, udot):
        """Internal consistency of the oracle (max deviations, same scaling as the tolerances)."""
        n, names = self.nu, self.names
        M = fr["mass_matrix"]
        mmax = max(abs(x) for r in M for x in r)
        chk = {"M asymmetry / max|M|": (max(abs(M[i][j] - M[j][i]) for i in range(n) for j in range(n)) / mmax, 1e-12)}
        G = fr["gravity_force"]
        g_id = self.id_solver([0.0] * n, zero_speeds=True)
        chk["G vs -InverseDynamicsSolver(u=0,udot=0) (rel)"] = (
            max(abs(G[c] + g_id[c]) for c in names) / max(1.0, max(abs(v) for v in G.values())), 1e-10)
        if udot is not None:
            tau = fr["inverse_dynamics"]
            tau_s = self.id_solver(udot)
            chk["tau vs InverseDynamicsSolver (rel)"] = (
                max(abs(tau[c] - tau_s[c]) for c in names) / max(1.0, max(abs(v) for v in tau.values())), 1e-10)
            V = fr["velocity_force"]
            lhs = {c: sum(M[i][j] * udot[j] for j in range(n)) - G[c] - V[c] for i, c in enumerate(names)}
            chk["tau vs M udot - G - V (rel)"] = (
                max(abs(tau[c] - lhs[c]) for c in names) / max(1.0, max(abs(v) for v in tau.values())), 1e-10)
        # coupled coordinates: computeMomentArm = coupling vector . gen. force (see header);
        # coupler-dependent coordinates: no term of their own in -sum r u
        cvec = self.coupling_vectors([fr["q"][c] for c in names])
        dependent = {dep for _, dep, _, _, _ in self.couplers}
        multi = set(multi_wrap_muscles(fr))
        d_gf, d_sp, d_cv = 0.0, 0.0, 0.0
        for m, mu in fr["muscles"].items():
            ma, gf = mu["moment_arm_m"], mu["generalized_force_per_unit_tension"]
            d_gf = max(d_gf, max((abs(ma[c] - gf[c]) for c in names if c not in cvec), default=0.0))
            for c, vec in cvec.items():
                d_cv = max(d_cv, abs(ma[c] - sum(w * gf[k] for k, w in vec.items())))
            if m not in multi:
                ru = -sum(ma[c] * fr["u"][c] for c in names if c not in dependent)
                d_sp = max(d_sp, abs(ru - mu["lengthening_speed_m_per_s"]))
        chk["gen. force per unit tension vs computeMomentArm (abs)"] = (d_gf, 1e-12)
        if cvec:
            chk["computeMomentArm vs coupling vector . gen. force (abs)"] = (d_cv, 1e-12)
        chk["lengthening speed vs -sum r u (abs)" + (" (>= 2 active wraps left out)" if self.has_wraps else "")] = (d_sp, 1e-12)
        return chk


def multi_wrap_muscles(frame):
    """Muscles with two or more active PathWraps at an oracle/reference frame ("wraps" field)."""
    return [m for m, w in frame.get("wraps", {}).items() if sum(p["active"] for p in w["path_wraps"]) > 1]


# --------------------------------------------------------------------------- kinematics


def frame_inputs(oracle, files, rows, angles):
    """(row, time, q, u, udot) per row: by column name, rotational columns deg -> rad if asked
    (not the MotionType Coupled ones: see the header)."""
    conv = math.pi / 180.0 if angles == "deg" else 1.0
    out, notes = [], []
    for k, name in enumerate(oracle.names):
        c = oracle.coords[k]
        for key in ("q", "u", "udot"):
            f = files.get(key)
            if f is not None and name not in f["cols"]:
                if not c.get_locked():
                    sys.exit(f"{f['path']}: no column for unlocked coordinate {name}")
                notes.append(f"{name} not in the {key} file: " + ("default value" if key == "q" else "0"))
    for r in rows:
        vals = {}
        for key in ("q", "u", "udot"):
            f = files.get(key)
            if f is None:
                vals[key] = None if key == "udot" else [0.0] * oracle.nu
                continue
            if abs(f["time"][r] - files["q"]["time"][r]) > 1e-9:
                sys.exit(f"{f['path']}: row {r} time differs from the q file")
            v = []
            for k, name in enumerate(oracle.names):
                if name in f["cols"]:
                    x = f["cols"][name][r]
                    v.append(x * conv if oracle.converted[name] else x)
                else:
                    v.append(oracle.coords[k].getDefaultValue() if key == "q" else 0.0)
            vals[key] = v
        out.append((r, files["q"]["time"][r], vals["q"], vals["u"], vals["udot"]))
    return out, notes


# --------------------------------------------------------------------------- gaitdecomp


def show_cmd(cmd):
    """The command line, with a long --times list abbreviated."""
    out = list(cmd)
    if "--times" in out:
        i = out.index("--times") + 1
        n = out[i].count(",") + 1
        if n > 20:
            out[i] = f"<{n} times>"
    return " ".join(out)


def run_gaitdecomp(binary, args, times, angles=None):
    cmd = [binary, "evaluate", "--model", args.model, "--kinematics", args.q]
    if args.u:
        cmd += ["--speeds", args.u]
    if args.udot:
        cmd += ["--accelerations", args.udot]
    cmd += ["--times", ",".join(repr(t) for t in times)]
    if angles:
        cmd += ["--angles", angles]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        print("gaitdecomp failed:", show_cmd(cmd), "\n", p.stderr, file=sys.stderr)
        sys.exit(1)
    return json.loads(p.stdout), p.stderr, cmd


# --------------------------------------------------------------------------- comparison


class Table:
    """Max deviation per quantity (scaled as its tolerance), with where it occurred."""

    def __init__(self):
        self.rows = {}
        self.counts = {}

    def count(self, what, n):
        self.counts[what] = self.counts.get(what, 0) + n

    def add(self, quantity, dev, where):
        if dev is None or (isinstance(dev, float) and math.isnan(dev)):
            dev = math.inf
        cur = self.rows.get(quantity)
        if cur is None or dev > cur[0]:
            self.rows[quantity] = (dev, where)

    def print(self, title, verbose):
        print(f"\n{title}")
        print(f"  {'quantity':34s} {'max deviation':>14s} {'tolerance':>10s}  status" + ("  where" if verbose else ""))
        fails = 0
        for q, (tol, kind) in TOLERANCES.items():
            if q not in self.rows:
                continue
            dev, where = self.rows[q]
            ok = dev <= tol
            fails += not ok
            scale = {"abs": "", "relM": " (/max|M|)", "relvec": " (rel)"}[kind]
            print(f"  {q + scale:34s} {dev:14.3e} {tol:10.0e}  {'ok' if ok else 'FAIL'}"
                  + (f"  {where}" if verbose or not ok else ""))
        for what, n in self.counts.items():
            if n:
                print(f"  {what}: {n}")
        return fails


def maxdiff(a, b):
    """Max |a-b| over equal-length lists (missing -> inf)."""
    if a is None or b is None or len(a) != len(b):
        return math.inf
    return max((abs(x - y) for x, y in zip(a, b)), default=0.0)


def compare_frames(tab, ora, other, frame_label):
    """Adds the deviations of `other` (gaitdecomp or a reference frame) from the oracle frame."""
    t = frame_label
    names = list(ora["q"].keys())
    for key, label in (("q", "q (SI)"), ("u", "u (SI)"), ("udot", "udot (SI)")):
        if key in ora and key in other:
            sc = max(1.0, max(abs(v) for v in ora[key].values()))
            d, w = max(((abs(ora[key][c] - other[key].get(c, math.inf)), c) for c in names))
            tab.add(label, d / sc, f"{t} {w}")
    for b, ob in ora["bodies"].items():
        x = other["bodies"].get(b)
        for key, label in (("origin_in_ground_m", "body origin"), ("R_ground_body", "R_ground_body"),
                           ("com_in_ground_m", "body COM")):
            tab.add(label, maxdiff(ob[key], x and x.get(key)), f"{t} {b}")
    tab.add("total mass (frame)", abs(ora["total_mass_kg"] - other.get("total_mass_kg", math.inf)), t)
    tab.add("COM position", maxdiff(ora["com"]["position_m"], other["com"]["position_m"]), t)
    tab.add("COM velocity", maxdiff(ora["com"]["velocity_m_per_s"], other["com"]["velocity_m_per_s"]), t)
    M, Mo = ora["mass_matrix"], other["mass_matrix"]
    mmax = max(abs(v) for r in M for v in r)
    d, w = max(((abs(M[i][j] - Mo[i][j]), (names[i], names[j])) for i in range(len(M)) for j in range(len(M))))
    tab.add("mass matrix", d / mmax, f"{t} M[{w[0]},{w[1]}] dev {d:.3e}")
    for key in ("gravity_force", "velocity_force", "inverse_dynamics"):
        if key not in ora or key not in other:
            continue
        sc = max(1.0, max(abs(v) for v in ora[key].values()))
        d, w = max(((abs(ora[key][c] - other[key].get(c, math.inf)), c) for c in names))
        tab.add(key, d / sc, f"{t} {w} dev {d:.3e} (oracle {ora[key][w]:.6g}, other {other[key].get(w)})")
    for j, oj in ora["joints"].items():
        x = other["joints"].get(j)
        tab.add("joint child origin in parent", maxdiff(oj["child_origin_in_parent_m"], x and x.get("child_origin_in_parent_m")), f"{t} {j}")
        tab.add("joint R_parent_child", maxdiff(oj["R_parent_child"], x and x.get("R_parent_child")), f"{t} {j}")
    for k, ok in ora["knee"].items():
        x = other.get("knee", {}).get(k)
        tab.add("knee tibia origin in femur", maxdiff(ok["tibia_origin_in_femur_m"], x and x.get("tibia_origin_in_femur_m")), f"{t} {k}")
        tab.add("knee R_femur_tibia", maxdiff(ok["R_femur_tibia"], x and x.get("R_femur_tibia")), f"{t} {k}")
        key = "d_tibia_origin_in_femur_d_knee_angle_m_per_rad_fd"
        tab.add("knee d(origin)/d(angle) (fd)", maxdiff(ok[key], x and x.get(key)), f"{t} {k}")
        if "patella_origin_in_femur_m" in ok:
            tab.add("knee patella origin in femur", maxdiff(ok["patella_origin_in_femur_m"], x and x.get("patella_origin_in_femur_m")), f"{t} {k}")
            tab.add("knee R_femur_patella", maxdiff(ok["R_femur_patella"], x and x.get("R_femur_patella")), f"{t} {k}")
            key = "d_patella_origin_in_femur_d_knee_angle_m_per_rad_fd"
            tab.add("knee d(origin)/d(angle) (fd)", maxdiff(ok[key], x and x.get(key)), f"{t} {k} patella")
    # Wraps: activity of every PathWrap, tangent points and arc lengths of the active ones (also
    # where two are active); `other` lists them per muscle (gaitdecomp) or per frame (reference).
    multi = set(multi_wrap_muscles(ora))
    for mname, ow in ora.get("wraps", {}).items():
        xw = (other.get("wraps", {}).get(mname, {}).get("path_wraps")
              or other["muscles"].get(mname, {}).get("path_wraps"))
        if xw is None or [w["path_wrap"] for w in xw] != [w["path_wrap"] for w in ow["path_wraps"]]:
            tab.add("wrap activity (PathWraps differing)", math.inf, f"{t} {mname}: PathWraps missing or differ")
            continue
        differ = [a["path_wrap"] for a, b in zip(ow["path_wraps"], xw) if a["active"] != b["active"]]
        tab.add("wrap activity (PathWraps differing)", float(len(differ)),
                f"{t} {mname} {differ} (oracle {[a['active'] for a in ow['path_wraps']]})")
        for a, b in zip(ow["path_wraps"], xw):
            if a["active"] and b["active"]:
                for n in (1, 2):
                    key = f"tangent_point_{n}_in_wrap_body_m"
                    tab.add("wrap tangent point (wrap body)", maxdiff(a[key], b.get(key)), f"{t} {mname} {a['wrap_object']} #{n}")
                tab.add("wrap arc length", abs(a["arc_length_m"] - b.get("arc_length_m", math.inf)), f"{t} {mname} {a['wrap_object']}")
    tab.count("muscle-frames with >= 2 active wraps (not compared: length, speed, moment arms)", len(multi))
    for mname, om in ora["muscles"].items():
        if mname in multi:
            continue
        x = other["muscles"].get(mname)
        if x is None:
            for q in ("muscle length", "lengthening speed", "moment arm", "gen. force per unit tension"):
                tab.add(q, math.inf, f"{t} {mname} missing")
            continue
        tab.add("muscle length", abs(om["length_m"] - x["length_m"]), f"{t} {mname}")
        tab.add("lengthening speed", abs(om["lengthening_speed_m_per_s"] - x["lengthening_speed_m_per_s"]), f"{t} {mname}")
        for key, label in (("moment_arm_m", "moment arm"), ("generalized_force_per_unit_tension", "gen. force per unit tension")):
            xo = x.get(key, {})
            d, w = max(((abs(om[key][c] - xo.get(c, 0.0)), c) for c in names))  # absent = |r| <= 1e-9
            extra = [c for c in xo if c not in om[key]]
            if extra:
                d, w = math.inf, f"unknown coordinate(s) {extra}"
            tab.add(label, d, f"{t} {mname} / {w} (oracle {om[key].get(w, float('nan')):.9g}, other {xo.get(w, 0.0):.9g})"
                    if not extra else f"{t} {mname} {w}")


def compare_header(ora_h, other, label):
    """List of mismatches between the oracle's model header and `other`'s."""
    bad = []

    def close(a, b, tol=1e-10):  # references round to 12 significant digits
        return a is not None and b is not None and abs(a - b) <= tol * max(1.0, abs(a))

    oc = other.get("coordinates", [])
    if [c["name"] for c in oc] != [c["name"] for c in ora_h["coordinates"]]:
        bad.append("coordinate names/order differ")
    else:
        for a, b in zip(ora_h["coordinates"], oc):
            for k in ("joint", "type", "opensim_motion_type", "locked", "clamped", "simbody_q_index", "simbody_u_index"):
                if a[k] != b.get(k):
                    bad.append(f"coordinate {a['name']}.{k}: oracle {a[k]!r}, {label} {b.get(k)!r}")
            for k in ("default_value",):
                if not close(a[k], b.get(k)):
                    bad.append(f"coordinate {a['name']}.{k}: oracle {a[k]!r}, {label} {b.get(k)!r}")
            if not all(close(x, y, 1e-8) for x, y in zip(a["range"], b.get("range", [None, None]))):
                bad.append(f"coordinate {a['name']}.range: oracle {a['range']}, {label} {b.get('range')}")
    if other.get("simbody_mobility_order") != ora_h["simbody_mobility_order"]:
        bad.append("simbody_mobility_order differs")
    ob = {b["name"]: b for b in other.get("bodies", [])}
    if list(ob) != [b["name"] for b in ora_h["bodies"]]:
        bad.append("body names/order differ")
    for a in ora_h["bodies"]:
        b = ob.get(a["name"])
        if b is None:
            continue
        if not close(a["mass_kg"], b["mass_kg"]) or maxdiff(a["mass_center_in_body_m"], b["mass_center_in_body_m"]) > 1e-11 \
                or any(not close(a["inertia_about_com_in_body_kg_m2"][k], b["inertia_about_com_in_body_kg_m2"][k])
                       for k in a["inertia_about_com_in_body_kg_m2"]):
            bad.append(f"body {a['name']} mass properties differ")
    oj = {j["name"]: j for j in other.get("joints", [])}
    for a in ora_h["joints"]:
        b = oj.get(a["name"])
        if b is None or any(a[k] != b.get(k) for k in ("type", "parent_body", "child_body", "coordinates")):
            bad.append(f"joint {a['name']}: oracle {a}, {label} {b}")
    if [m["name"] for m in other.get("muscles", [])] != [m["name"] for m in ora_h["muscles"]]:
        bad.append("muscle names/order differ")
    if not close(other.get("total_mass_kg"), ora_h["total_mass_kg"]):
        bad.append(f"total mass: oracle {ora_h['total_mass_kg']}, {label} {other.get('total_mass_kg')}")
    if maxdiff(other.get("gravity_m_per_s2"), ora_h["gravity_m_per_s2"]) > 1e-12:
        bad.append("gravity differs")
    return bad


def listed_above(frame, threshold):
    """The frame with its muscles' moment arms and gen. forces only where |value| > threshold."""
    if threshold is None:
        return frame
    muscles = {m: dict(mu, **{key: {c: v for c, v in mu[key].items() if abs(v) > threshold}
                              for key in ("moment_arm_m", "generalized_force_per_unit_tension")})
               for m, mu in frame["muscles"].items()}
    return dict(frame, muscles=muscles)


# --------------------------------------------------------------------------- main


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--model", required=True)
    ap.add_argument("--q", required=True)
    ap.add_argument("--u")
    ap.add_argument("--udot")
    ap.add_argument("--times", type=lambda s: [float(x) for x in s.split(",") if x.strip()])
    ap.add_argument("--n-frames", type=int, default=10)
    ap.add_argument("--angles", choices=["deg", "rad"], default="deg")
    ap.add_argument("--pass-angles", action="store_true")
    ap.add_argument("--reference")
    ap.add_argument("--gaitdecomp", default=DEFAULT_BIN)
    ap.add_argument("--dump-oracle")
    ap.add_argument("--dump-listed-above", type=float)
    ap.add_argument("--dump-compact", action="store_true")
    ap.add_argument("--verbose", action="store_true")
    args = ap.parse_args()

    oracle = Oracle(args.model)
    files = {"q": read_sto(args.q)}
    for key in ("u", "udot"):
        if getattr(args, key):
            files[key] = read_sto(getattr(args, key))
            if files[key]["n"] != files["q"]["n"]:
                sys.exit(f"{getattr(args, key)}: {files[key]['n']} rows, q file {files['q']['n']}")
    ref = json.load(open(args.reference)) if args.reference else None
    rows = None
    if ref is not None and not args.times:
        rows = [f["kinematics_row"] for f in ref["frames"]]
    rows = select_rows(files["q"]["time"], args.times, args.n_frames, rows)
    inputs, notes = frame_inputs(oracle, files, rows, args.angles)
    times = [t for _, t, _, _, _ in inputs]
    if len(set(times)) != len(times):
        print("note: duplicate time stamps among the chosen rows; gaitdecomp picks the first row of a time",
              file=sys.stderr)

    print(f"model   {args.model}")
    print(f"files   q={args.q}" + (f"\n        u={args.u}" if args.u else "") + (f"\n        udot={args.udot}" if args.udot else ""))
    print(f"angles  {args.angles} (oracle); rotational: {sum(oracle.rotational[n] for n in oracle.names)} of {len(oracle.names)} coordinates"
          + (f", of which always radians (MotionType Coupled): {[n for n in oracle.names if oracle.rotational[n] and not oracle.converted[n]]}"
             if any(oracle.rotational[n] and not oracle.converted[n] for n in oracle.names) else ""))
    locked = [c.getName() for c in oracle.coords if c.get_locked()]
    print(f"locked  {locked if locked else 'none'}" + (f"; {'; '.join(notes)}" if notes else ""))
    if len(rows) <= 20:
        print(f"frames  {len(rows)}: rows {rows}")
        print(f"        times {[round(t, 6) for t in times]}")
    else:
        print(f"frames  {len(rows)}: rows {rows[0]}..{rows[-1]}, times {times[0]:.6g}..{times[-1]:.6g} s")

    frames = [oracle.frame(*inp) for inp in inputs]
    header = oracle.header()
    if args.dump_oracle:
        with open(args.dump_oracle, "w") as f:
            gen = {"generator": {"software": "OpenSim Python API", "version": osim.GetVersionAndDate(),
                                 "script": "tools/oracle/compare_primitives.py",
                                 "inputs": {"model": args.model, "q": args.q, "u": args.u, "udot": args.udot,
                                            "rows": rows, "angles": args.angles,
                                            "listed_above": args.dump_listed_above}}}
            json.dump(dict(gen, **header, frames=[listed_above(fr, args.dump_listed_above) for fr in frames]), f,
                      **({"separators": (",", ":")} if args.dump_compact else {"indent": 1}))

    failures = 0
    # -- oracle self-checks
    print("\noracle self-checks (max over frames)")
    worst = {}
    for fr in frames:
        for k, (v, tol) in fr["_self_check"].items():
            worst[k] = (max(worst.get(k, (0.0,))[0], v), tol)
    for k, (v, tol) in worst.items():
        ok = v <= tol
        failures += not ok
        print(f"  {k:54s} {v:10.3e} (limit {tol:.0e}) {'ok' if ok else 'FAIL'}")

    # -- gaitdecomp
    unit_word = {"deg": "degrees", "rad": "radians"}[args.angles]
    gd, stderr, cmd = run_gaitdecomp(args.gaitdecomp, args, times, args.angles if args.pass_angles else None)
    print("\ngaitdecomp: " + show_cmd(cmd))
    for line in stderr.splitlines():
        print("  stderr: " + line)
    gd_unit = gd.get("angle_unit_of_files", {}).get("unit")
    if not args.pass_angles:
        ok = gd_unit == unit_word
        print(f"  angle unit decided by gaitdecomp: {gd_unit} ({gd.get('angle_unit_of_files', {}).get('decided_by')}) "
              f"-- oracle {unit_word}: {'ok' if ok else 'FAIL'}")
        if not ok:
            failures += 1
            gd, stderr, cmd = run_gaitdecomp(args.gaitdecomp, args, times, args.angles)
            print("  rerun with --angles: " + show_cmd(cmd))
    bad = compare_header(header, gd, "gaitdecomp")
    print(f"  model header (coordinates, Simbody order, bodies, joints, muscles, mass): "
          f"{'ok' if not bad else 'FAIL'}")
    for b in bad:
        print("    " + b)
    failures += bool(bad)
    if len(gd["frames"]) != len(frames):
        print(f"  FAIL: gaitdecomp returned {len(gd['frames'])} frames, oracle {len(frames)}")
        sys.exit(1)
    tab = Table()
    for fo, fg in zip(frames, gd["frames"]):
        if fg["kinematics_row"] != fo["kinematics_row"]:
            print(f"  FAIL: gaitdecomp row {fg['kinematics_row']} for oracle row {fo['kinematics_row']}")
            failures += 1
        compare_frames(tab, fo, fg, f"t={fo['time_s']:.6g}")
    failures += tab.print("gaitdecomp vs oracle (max over frames)", args.verbose)

    # -- reference
    if ref is not None:
        bad = compare_header(header, ref, "reference")
        print(f"\nreference {args.reference}: model header {'ok' if not bad else 'FAIL'}")
        for b in bad:
            print("    " + b)
        failures += bool(bad)
        rtab = Table()
        byrow = {f["kinematics_row"]: f for f in ref["frames"]}
        n_cmp = 0
        for fo in frames:
            fr = byrow.get(fo["kinematics_row"])
            if fr is not None:
                compare_frames(rtab, fo, fr, f"t={fo['time_s']:.6g}")
                n_cmp += 1
        failures += rtab.print(f"reference vs oracle ({n_cmp} common frames)", args.verbose)

    print(f"\n{'PASS' if failures == 0 else f'FAIL ({failures} check(s) beyond tolerance)'}")
    sys.exit(0 if failures == 0 else 1)


if __name__ == "__main__":
    main()
