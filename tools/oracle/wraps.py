#!/usr/bin/env python3
"""OpenSim oracle for gaitdecomp's `src/geometry/wrap/` (wrap_segment).

Regenerate (from the repository root):

    pip install opensim==4.6          # OpenSim's Python bindings (Python 3.11 wheel)
    python3 tools/oracle/wraps.py

This writes the models tests/data/wrap_models/<name>.osim and tests/data/wrap_oracle.json,
read by tests/wrap_oracle.rs.

Every model is ground + one body on a GimbalJoint (three coordinates, so the path moves in
3-D) or a PinJoint, one PathActuator whose GeometryPath has two or three points and one or two
PathWraps, and wrap objects (WrapCylinder, WrapSphere, WrapEllipsoid, WrapTorus) on ground or
on the body, with translations, rotations and quadrants. The .osim text is written by this
script (numbers with Python's shortest round-trip repr) and loaded by OpenSim itself, so an
end-to-end test can load the very same files.

Each model is evaluated at configurations chosen to cross wrap on/off: a sweep of each
coordinate with the others at zero, and random configurations. For every configuration the
JSON holds, besides the coordinate values, OpenSim's path length (GeometryPath::getLength) and
moment arms (computeMomentArm about each coordinate), the active path points in ground, and per
PathWrap:

* `segments`: the end points (p1, p2) of each segment of the PathWrap's range, in the wrap
  object's frame, computed as WrapObject::wrapPathSegment does (findStationLocationInAnotherFrame
  into the wrap object's body, then the wrap object's transform), so that wrap_segment can be
  called with exactly OpenSim's inputs;
* `chosen`: the index of the segment OpenSim wrapped (its PathWrapPoints are in
  getCurrentPath), or null;
* for a wrap: `r1`, `r2` (PathWrapPoint::getLocation, converted into the wrap object's frame),
  `arc` (PathWrapPoint::getWrapLength of the second point: the length the path adds) and
  `n_surface` (the size of getWrapPath).

NaN (OpenSim's ellipsoid produces NaN wraps in some far-side configurations) is written as null.

The visualizer is not used; OpenSim's display hints keep visualization enabled (their default),
which is what a script or the GUI sees.
"""

import argparse
import json
import math
import os
import random

import opensim as osim

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
OUT = os.path.join(REPO, "tests", "data", "wrap_oracle.json")
MODELS = os.path.join(REPO, "tests", "data", "wrap_models")

rng = random.Random(20250617)


def num(v):
    return repr(float(v))


def vec(v):
    return " ".join(num(x) for x in v)


# --- .osim text --------------------------------------------------------------------------------

def wrap_xml(kind, name, translation=(0, 0, 0), rotation=(0, 0, 0), quadrant="all", active=True,
             **dims):
    body = {
        "WrapCylinder": lambda: f"<radius>{num(dims['radius'])}</radius><length>{num(dims['length'])}</length>",
        "WrapSphere": lambda: f"<radius>{num(dims['radius'])}</radius>",
        "WrapEllipsoid": lambda: f"<dimensions>{vec(dims['dimensions'])}</dimensions>",
        "WrapTorus": lambda: (f"<inner_radius>{num(dims['inner_radius'])}</inner_radius>"
                              f"<outer_radius>{num(dims['outer_radius'])}</outer_radius>"),
    }[kind]()
    return (
        f'<{kind} name="{name}">\n'
        f"\t\t\t\t\t\t<active>{'true' if active else 'false'}</active>\n"
        f"\t\t\t\t\t\t<xyz_body_rotation>{vec(rotation)}</xyz_body_rotation>\n"
        f"\t\t\t\t\t\t<translation>{vec(translation)}</translation>\n"
        f"\t\t\t\t\t\t<quadrant>{quadrant}</quadrant>\n"
        f"\t\t\t\t\t\t{body}\n"
        f"\t\t\t\t\t</{kind}>"
    )


def wrap_set(items):
    if not items:
        return ""
    inner = "\n\t\t\t\t\t".join(items)
    return (f'\n\t\t\t<WrapObjectSet name="wrapobjectset">\n\t\t\t\t<objects>\n\t\t\t\t\t{inner}\n'
            "\t\t\t\t</objects>\n\t\t\t</WrapObjectSet>")


def joint_xml(joint, parent_rotation):
    frames = (
        "<frames>\n"
        '\t\t\t\t\t<PhysicalOffsetFrame name="ground_offset">\n'
        "\t\t\t\t\t\t<socket_parent>/ground</socket_parent>\n"
        "\t\t\t\t\t\t<translation>0 0 0</translation>\n"
        f"\t\t\t\t\t\t<orientation>{vec(parent_rotation)}</orientation>\n"
        "\t\t\t\t\t</PhysicalOffsetFrame>\n"
        '\t\t\t\t\t<PhysicalOffsetFrame name="arm_offset">\n'
        "\t\t\t\t\t\t<socket_parent>/bodyset/arm</socket_parent>\n"
        "\t\t\t\t\t\t<translation>0 0 0</translation>\n"
        "\t\t\t\t\t\t<orientation>0 0 0</orientation>\n"
        "\t\t\t\t\t</PhysicalOffsetFrame>\n"
        "\t\t\t\t</frames>"
    )
    names = ["q1", "q2", "q3"] if joint == "GimbalJoint" else ["q1"]
    coords = "".join(
        f'\n\t\t\t\t\t<Coordinate name="{n}">\n\t\t\t\t\t\t<default_value>0</default_value>\n'
        "\t\t\t\t\t\t<range>-10 10</range>\n\t\t\t\t\t</Coordinate>"
        for n in names
    )
    return (
        f'<{joint} name="joint">\n'
        "\t\t\t\t<socket_parent_frame>ground_offset</socket_parent_frame>\n"
        "\t\t\t\t<socket_child_frame>arm_offset</socket_child_frame>\n"
        f"\t\t\t\t<coordinates>{coords}\n\t\t\t\t</coordinates>\n"
        f"\t\t\t\t{frames}\n"
        f"\t\t\t</{joint}>"
    ), names


def model_xml(name, joint, points, ground_wraps, body_wraps, path_wraps,
              parent_rotation=(0, 0, 0)):
    jxml, coords = joint_xml(joint, parent_rotation)
    pts = "\n".join(
        f'\t\t\t\t\t\t\t<PathPoint name="p{i + 1}">\n'
        f"\t\t\t\t\t\t\t\t<socket_parent_frame>{'/ground' if body == 'ground' else '/bodyset/arm'}"
        "</socket_parent_frame>\n"
        f"\t\t\t\t\t\t\t\t<location>{vec(loc)}</location>\n"
        "\t\t\t\t\t\t\t</PathPoint>"
        for i, (body, loc) in enumerate(points)
    )
    pws = "\n".join(
        f'\t\t\t\t\t\t\t<PathWrap name="pathwrap{i + 1}">\n'
        f"\t\t\t\t\t\t\t\t<wrap_object>{obj}</wrap_object>\n"
        f"\t\t\t\t\t\t\t\t<method>{method}</method>\n"
        f"\t\t\t\t\t\t\t\t<range>{rng_[0]} {rng_[1]}</range>\n"
        "\t\t\t\t\t\t\t</PathWrap>"
        for i, (obj, method, rng_) in enumerate(path_wraps)
    )
    text = f"""<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40600">
\t<Model name="{name}">
\t\t<gravity>0 -9.8066500000000001 0</gravity>
\t\t<Ground name="ground">{wrap_set(ground_wraps)}
\t\t</Ground>
\t\t<BodySet name="bodyset">
\t\t\t<objects>
\t\t\t\t<Body name="arm">
\t\t\t\t\t<mass>1</mass>
\t\t\t\t\t<mass_center>0 -0.10000000000000001 0</mass_center>
\t\t\t\t\t<inertia>0.01 0.01 0.01 0 0 0</inertia>{wrap_set(body_wraps)}
\t\t\t\t</Body>
\t\t\t</objects>
\t\t</BodySet>
\t\t<JointSet name="jointset">
\t\t\t<objects>
\t\t\t{jxml}
\t\t\t</objects>
\t\t</JointSet>
\t\t<ForceSet name="forceset">
\t\t\t<objects>
\t\t\t\t<PathActuator name="actuator">
\t\t\t\t\t<GeometryPath name="path">
\t\t\t\t\t\t<PathPointSet>
\t\t\t\t\t\t\t<objects>
{pts}
\t\t\t\t\t\t\t</objects>
\t\t\t\t\t\t</PathPointSet>
\t\t\t\t\t\t<PathWrapSet>
\t\t\t\t\t\t\t<objects>
{pws}
\t\t\t\t\t\t\t</objects>
\t\t\t\t\t\t</PathWrapSet>
\t\t\t\t\t</GeometryPath>
\t\t\t\t\t<optimal_force>1</optimal_force>
\t\t\t\t</PathActuator>
\t\t\t</objects>
\t\t</ForceSet>
\t</Model>
</OpenSimDocument>
"""
    return text, coords


# --- evaluation --------------------------------------------------------------------------------

def v3(v):
    return [v.get(0), v.get(1), v.get(2)]


def no_nan(x):
    """JSON has no NaN: NaN (OpenSim does produce some, e.g. ellipsoid far-side wraps) -> null."""
    if isinstance(x, float) and math.isnan(x):
        return None
    if isinstance(x, list):
        return [no_nan(v) for v in x]
    if isinstance(x, dict):
        return {k: no_nan(v) for k, v in x.items()}
    return x


def evaluate(name, text, coords, configs, shape):
    os.makedirs(MODELS, exist_ok=True)
    path_file = os.path.join(MODELS, f"{name}.osim")
    with open(path_file, "w") as f:
        f.write(text)
    model = osim.Model(path_file)
    state = model.initSystem()
    act = osim.PathActuator.safeDownCast(model.getForceSet().get("actuator"))
    path = act.getGeometryPath()
    pps = path.getPathPointSet()
    pws = path.getWrapSet()
    coordset = model.getCoordinateSet()
    cobjs = [coordset.get(c) for c in coords]

    wraps_info = []
    for k in range(pws.getSize()):
        pw = pws.get(k)
        wo = pw.getWrapObject()
        wraps_info.append({
            "pathwrap": pw.getName(),
            "object": wo.getName(),
            "type": wo.getConcreteClassName(),
            "body": wo.getFrame().getName(),
            "method": pw.get_method(),
            "range": [pw.get_range(0), pw.get_range(1)],
            "active": bool(wo.get_active()),
            "quadrant": wo.get_quadrant(),
        })

    out_configs = []
    n_wrapped = 0
    for q in configs:
        for c, v in zip(cobjs, q):
            c.setValue(state, v, False)
        model.realizePosition(state)
        assert all(abs(c.getValue(state) - v) < 1e-15 for c, v in zip(cobjs, q))
        length = path.getLength(state)
        current = path.getCurrentPath(state)
        cur = [current.get(i) for i in range(current.getSize())]
        active = [pps.get(i) for i in range(pps.getSize()) if pps.get(i).isActive(state)]
        rec = {
            "q": [c.getValue(state) for c in cobjs],
            "length": length,
            "moment_arms": [path.computeMomentArm(state, c) for c in cobjs],
            "points_ground": [v3(p.getLocationInGround(state)) for p in active],
            "wraps": [],
        }
        for k in range(pws.getSize()):
            pw = pws.get(k)
            wo = pw.getWrapObject()
            X = wo.getTransform()
            n = pps.getSize()
            r0, r1_ = pw.get_range(0), pw.get_range(1)
            start = 0 if r0 < 1 else r0 - 1
            end = n - 1 if r1_ < 1 else r1_ - 1
            idx = [i for i in range(start, end + 1) if pps.get(i).isActive(state)]

            def in_wrap(pp):
                body = pp.getParentFrame().findStationLocationInAnotherFrame(
                    state, pp.getLocation(state), wo.getFrame())
                return v3(X.shiftBaseStationToFrame(body))

            segs = []
            for a, b in zip(idx, idx[1:]):
                segs.append(in_wrap(pps.get(a)) + in_wrap(pps.get(b)))
            w = {"segments": segs, "chosen": None}
            names = [p.getName() for p in cur]
            # The PathWrapPoints of this PathWrap in the current path.
            pos = [i for i, p in enumerate(cur)
                   if osim.PathWrapPoint.safeDownCast(p) is not None
                   and osim.PathWrapPoint.safeDownCast(p).getWrapObject().getName() == wo.getName()]
            if pos:
                assert len(pos) == 2 and pos[1] == pos[0] + 1, names
                before = cur[pos[0] - 1].getName()
                firsts = [pps.get(a).getName() for a in idx[:-1]]
                w["chosen"] = firsts.index(before)
                a = osim.PathWrapPoint.safeDownCast(cur[pos[0]])
                b = osim.PathWrapPoint.safeDownCast(cur[pos[1]])
                w["r1"] = v3(X.shiftBaseStationToFrame(a.getLocation(state)))
                w["r2"] = v3(X.shiftBaseStationToFrame(b.getLocation(state)))
                assert a.getWrapLength(state) == 0.0
                w["arc"] = b.getWrapLength(state)
                w["n_surface"] = b.getWrapPath(state).getSize()
                n_wrapped += 1
            rec["wraps"].append(w)
        out_configs.append(no_nan(rec))
    print(f"{name:28s} {shape:9s} {len(configs):3d} configurations, {n_wrapped:3d} wraps")
    return {
        "name": name,
        "file": f"tests/data/wrap_models/{name}.osim",
        "shape": shape,
        "coordinates": coords,
        "path_wraps": wraps_info,
        "configurations": out_configs,
    }


def gimbal_configs(n_sweep=17, n_random=20, lo=-1.3, hi=1.3, sweep_range=math.pi):
    out = []
    for k in range(3):
        for i in range(n_sweep):
            q = [0.0, 0.0, 0.0]
            q[k] = -sweep_range + 2 * sweep_range * i / (n_sweep - 1)
            out.append(q)
    for _ in range(n_random):
        out.append([rng.uniform(lo, hi) for _ in range(3)])
    return out


def pin_configs(n=61):
    return [[-math.pi + 2 * math.pi * i / (n - 1)] for i in range(n)]


# --- the models --------------------------------------------------------------------------------

# A two-point path from above the joint to below it on the body (like a knee extensor).
TWO = [("ground", (-0.02, 0.3, 0.01)), ("arm", (0.03, -0.25, -0.02))]
THREE = [("ground", (-0.02, 0.3, 0.01)), ("arm", (0.045, -0.06, 0.015)),
         ("arm", (0.03, -0.25, -0.02))]


def cases():
    models = []

    def add(name, shape, ground_wraps=(), body_wraps=(), path_wraps=(("w", "hybrid", (-1, -1)),),
            points=TWO, joint="GimbalJoint", configs=None, parent_rotation=(0, 0, 0), keep=True):
        text, coords = model_xml(name, joint, points, list(ground_wraps), list(body_wraps),
                                 list(path_wraps), parent_rotation)
        if configs is None:
            configs = gimbal_configs() if joint == "GimbalJoint" else pin_configs()
        m = evaluate(name, text, coords, configs, shape)
        if keep:
            models.append(m)
        else:
            os.remove(os.path.join(MODELS, f"{name}.osim"))
        return [[w["chosen"] is not None for w in c["wraps"]] for c in m["configurations"]]

    rot = (0.1, -0.2, 0.3)
    cyl = dict(radius=0.05, length=0.3)
    # --- cylinders ---
    add("cyl_ground_all", "cylinder", [wrap_xml("WrapCylinder", "w", (0.01, 0.02, 0.0), rot, **cyl)])
    add("cyl_ground_pin", "cylinder", [wrap_xml("WrapCylinder", "w", (0.0, 0.0, 0.0), (0, 0, 0), **cyl)],
        joint="PinJoint", parent_rotation=(0.2, 0.1, 0.0))
    add("cyl_body_all", "cylinder", body_wraps=[wrap_xml("WrapCylinder", "w", (-0.01, 0.01, 0.0), (0.0, 0.3, -0.2), **cyl)])
    for quad in ("+x", "-x", "+y", "-y"):
        tag = quad.replace("+", "p").replace("-", "m")
        add(f"cyl_ground_{tag}", "cylinder", [wrap_xml("WrapCylinder", "w", (0.01, 0.02, 0.0), rot, quad, **cyl)])
    add("cyl_body_mx_pin", "cylinder", body_wraps=[wrap_xml("WrapCylinder", "w", (0.0, 0.0, 0.0), (0, 0, 0), "-x", **cyl)],
        joint="PinJoint")
    add("cyl_ground_pz", "cylinder", [wrap_xml("WrapCylinder", "w", (0.01, 0.02, 0.0), (0.4, -0.2, 0.3), "+z", **cyl)])
    # A short cylinder whose axis runs roughly along the path: tangent points often lie beyond
    # its ends. The same model with a 10 m cylinder (not kept) counts the wraps the ends stop.
    tilted = dict(translation=(0.0, 0.05, 0.0), rotation=(math.pi / 2 - 0.5, 0.2, 0.0))
    configs = gimbal_configs(n_sweep=31, n_random=40, lo=-0.8, hi=0.8, sweep_range=1.2)
    short = add("cyl_tilted_short", "cylinder",
                [wrap_xml("WrapCylinder", "w", radius=0.04, length=0.08, **tilted)], configs=configs)
    long_ = add("cyl_tilted_long", "cylinder",
                [wrap_xml("WrapCylinder", "w", radius=0.04, length=10.0, **tilted)], configs=configs,
                keep=False)
    stopped = sum(1 for a, b in zip(short, long_) if b[0] and not a[0])
    print(f"{'':28s} cyl_tilted_short: {stopped} wraps of the 10 m cylinder stopped by the ends")
    add("cyl_inside", "cylinder", [wrap_xml("WrapCylinder", "w", (0.0, -0.03, 0.0), (0, 0, 0), radius=0.05, length=0.3)],
        points=[("ground", (-0.02, 0.3, 0.01)), ("arm", (0.03, -0.08, -0.02))])
    add("cyl_three_all", "cylinder", [wrap_xml("WrapCylinder", "w", (0.01, 0.02, 0.0), rot, **cyl)], points=THREE)
    add("cyl_three_range23", "cylinder", [wrap_xml("WrapCylinder", "w", (0.01, -0.1, 0.0), rot, "+x", **cyl)], points=THREE,
        path_wraps=[("w", "hybrid", (2, 3))])
    # Two PathWraps (the second over an inactive object): OpenSim adjusts the tangent points.
    add("cyl_multi_all", "cylinder",
        [wrap_xml("WrapCylinder", "w", (0.01, 0.02, 0.0), rot, **cyl),
         wrap_xml("WrapCylinder", "off", (0.5, 0.5, 0.0), (0, 0, 0), active=False, **cyl)],
        path_wraps=[("w", "hybrid", (-1, -1)), ("off", "hybrid", (-1, -1))])
    add("cyl_multi_py", "cylinder",
        [wrap_xml("WrapCylinder", "w", (0.01, 0.02, 0.0), rot, "+y", **cyl),
         wrap_xml("WrapCylinder", "off", (0.5, 0.5, 0.0), (0, 0, 0), active=False, **cyl)],
        path_wraps=[("w", "hybrid", (-1, -1)), ("off", "hybrid", (-1, -1))])
    add("cyl_multi_mx", "cylinder",
        [wrap_xml("WrapCylinder", "off", (0.5, 0.5, 0.0), (0, 0, 0), active=False, **cyl)],
        body_wraps=[wrap_xml("WrapCylinder", "w", (-0.01, 0.01, 0.0), (0.0, 0.3, -0.2), "-x", **cyl)],
        path_wraps=[("off", "hybrid", (-1, -1)), ("w", "hybrid", (-1, -1))])
    # Two active cylinders over disjoint ranges of a three-point path.
    add("cyl_two_ranges", "cylinder",
        [wrap_xml("WrapCylinder", "w", (0.01, 0.12, 0.0), rot, radius=0.03, length=0.3)],
        body_wraps=[wrap_xml("WrapCylinder", "w2", (0.0, -0.15, 0.0), (0.2, 0.0, 0.1), "+x", radius=0.03, length=0.3)],
        points=THREE, path_wraps=[("w", "hybrid", (1, 2)), ("w2", "hybrid", (2, 3))])

    # --- spheres ---
    sph = dict(radius=0.05)
    add("sph_ground_all", "sphere", [wrap_xml("WrapSphere", "w", (0.01, 0.02, 0.0), rot, **sph)])
    add("sph_body_all", "sphere", body_wraps=[wrap_xml("WrapSphere", "w", (-0.01, 0.01, 0.0), (0.0, 0.3, -0.2), **sph)])
    for quad in ("+x", "-y", "+z"):
        tag = quad.replace("+", "p").replace("-", "m")
        add(f"sph_ground_{tag}", "sphere", [wrap_xml("WrapSphere", "w", (0.01, 0.02, 0.0), rot, quad, **sph)])
    # A point just outside a +x sphere on the body: OpenSim's far-side wraps (negative arcs).
    far_pts = [("ground", (-0.09, -0.0118, -0.0468)), ("arm", (0.0, -0.0505, 0.0))]
    far_configs = gimbal_configs(lo=-1.5, hi=1.5)
    add("sph_far_body_px", "sphere", body_wraps=[wrap_xml("WrapSphere", "w", quadrant="+x", **sph)],
        points=far_pts, configs=far_configs)
    add("sph_inside", "sphere", [wrap_xml("WrapSphere", "w", (0.0, -0.06, 0.0), radius=0.05)],
        points=[("ground", (-0.02, 0.3, 0.01)), ("arm", (0.03, -0.08, -0.02))])
    # At q = 0 the segment runs through the centre (OpenSim's previous-wrap branch).
    add("sph_centre_pin", "sphere", [wrap_xml("WrapSphere", "w", **sph)],
        points=[("ground", (0.0, 0.3, 0.0)), ("arm", (0.0, -0.25, 0.0))], joint="PinJoint")
    add("sph_three_all", "sphere", [wrap_xml("WrapSphere", "w", (0.01, 0.02, 0.0), rot, **sph)], points=THREE)

    # --- ellipsoids ---
    ell = dict(dimensions=(0.06, 0.04, 0.05))
    for method in ("hybrid", "midpoint", "axial"):
        add(f"ell_ground_all_{method}", "ellipsoid", [wrap_xml("WrapEllipsoid", "w", (0.01, 0.02, 0.0), rot, **ell)],
            path_wraps=[("w", method, (-1, -1))])
    for quad in ("+x", "-y", "+z"):
        tag = quad.replace("+", "p").replace("-", "m")
        add(f"ell_ground_{tag}", "ellipsoid", [wrap_xml("WrapEllipsoid", "w", (0.01, 0.02, 0.0), rot, quad, **ell)])
    add("ell_body_mx_midpoint", "ellipsoid",
        body_wraps=[wrap_xml("WrapEllipsoid", "w", (-0.01, 0.01, 0.0), (0.0, 0.3, -0.2), "-x", dimensions=(0.03, 0.07, 0.045))],
        path_wraps=[("w", "midpoint", (-1, -1))])
    # Axes oblique to the path: the fan and the Frans/fan blend of the hybrid method.
    diag = (0.7, 0.8, 0.4)
    add("ell_diag_hybrid", "ellipsoid", [wrap_xml("WrapEllipsoid", "w", (0.01, 0.02, 0.0), diag, **ell)])
    add("ell_diag_py", "ellipsoid", [wrap_xml("WrapEllipsoid", "w", (0.01, 0.02, 0.0), diag, "+y", **ell)])
    add("ell_diag_mz_midpoint", "ellipsoid", [wrap_xml("WrapEllipsoid", "w", (0.01, 0.02, 0.0), diag, "-z", **ell)],
        path_wraps=[("w", "midpoint", (-1, -1))])
    add("ell_far_body_px", "ellipsoid",
        body_wraps=[wrap_xml("WrapEllipsoid", "w", (0, 0, 0), (0.0, 0.0, 0.3), "+x", dimensions=(0.05, 0.048, 0.052))],
        points=[("ground", (-0.09, -0.0118, -0.0468)), ("arm", (0.0, -0.052, 0.0))], configs=far_configs)
    add("ell_inside", "ellipsoid", [wrap_xml("WrapEllipsoid", "w", (0.0, -0.06, 0.0), rot, dimensions=(0.06, 0.04, 0.05))],
        points=[("ground", (-0.02, 0.3, 0.01)), ("arm", (0.03, -0.08, -0.02))])
    add("ell_three_all", "ellipsoid", [wrap_xml("WrapEllipsoid", "w", (0.01, 0.02, 0.0), rot, **ell)], points=THREE)

    # --- tori (ring of radius outer_radius, tube inner_radius; the path threads the hole) ---
    tor = dict(inner_radius=0.03, outer_radius=0.07)
    trot = (math.pi / 2, 0.1, 0.0)
    add("tor_ground_all", "torus", [wrap_xml("WrapTorus", "w", (0.0, 0.05, 0.0), trot, **tor)])
    add("tor_ground_px", "torus", [wrap_xml("WrapTorus", "w", (0.0, 0.05, 0.0), trot, "+x", **tor)])
    add("tor_multi_all", "torus",
        [wrap_xml("WrapTorus", "w", (0.0, 0.05, 0.0), trot, **tor),
         wrap_xml("WrapCylinder", "off", (0.5, 0.5, 0.0), (0, 0, 0), active=False, **cyl)],
        path_wraps=[("w", "hybrid", (-1, -1)), ("off", "hybrid", (-1, -1))])
    return models


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=OUT)
    args = ap.parse_args()
    osim.Logger.setLevelString("error")
    models = cases()
    with open(args.out, "w") as f:
        f.write("{\n")
        f.write(f'  "generator": "tools/oracle/wraps.py",\n')
        f.write(f'  "opensim_version": {json.dumps(osim.GetVersion())},\n')
        f.write('  "models": [\n')
        for i, m in enumerate(models):
            head = {k: v for k, v in m.items() if k != "configurations"}
            f.write("    {" + json.dumps(head, separators=(",", ":"))[1:-1] + ',"configurations":[\n')
            f.write(",\n".join("      " + json.dumps(c, separators=(",", ":")) for c in m["configurations"]))
            f.write("\n    ]}" + ("," if i + 1 < len(models) else "") + "\n")
        f.write("  ]\n}\n")
    n = sum(len(m["configurations"]) for m in models)
    print(f"wrote {len(models)} models, {n} configurations to {args.out} "
          f"({os.path.getsize(args.out) / 1e6:.2f} MB)")


if __name__ == "__main__":
    main()
