"""Khalil-Kleinfinger table -> URDF (``symgen export-urdf``): one URDF link per frame,
frames as link frames; Z and E as fixed joints from a ``world`` link and to a ``tool`` link."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import numpy as np

from ...version import __version__
from .read import _err


def export(robot, values: dict[str, float] | None = None) -> tuple[str, list[str]]:
    """A URDF with one link per frame, as text, and notes for the user.

    Every symbol needs a number: the table's constants, then ``values`` (symbol name ->
    number) for symbolic lengths, inertial parameters and gravity. Z becomes a fixed joint
    from a ``world`` link, E a fixed joint to a ``tool`` link, the rotor inertia IA an element
    ``<symgen rotor_inertia=".."/>`` of the joint (ignored by other URDF readers), so that
    ``import-urdf --tip tool`` gives back every model of the table."""
    import sympy as sp

    from ...multibody.transforms import kk_matrix

    if robot.closed:  # URDF describes trees only: the loops would be silently lost
        cuts = ", ".join(str(c.frame.j) for c in robot.cuts)
        raise _err(robot.path, "frames", f"a URDF cannot describe closed loops (cut frames "
                   f"{cuts}): export-urdf writes open structures only")
    values = {**{sp.Symbol(k, real=True): v for k, v in robot.constants.items()},
              **{sp.Symbol(k, real=True): v for k, v in (values or {}).items()}}
    missing = sorted({str(s) for s in robot.parameters if s not in values})
    missing += [str(e) for f in robot.frames for e in f.inertia.values()
                if not sp.sympify(e).subs(values).is_number]
    missing += [str(g) for g in robot.gravity if not sp.sympify(g).subs(values).is_number]
    if missing:
        shown = ", ".join(missing[:6]) + (", ..." if len(missing) > 6 else "")
        raise _err(robot.path, "values", f"export-urdf needs a number for every symbol; "
                   f"{len(missing)} have none ({shown}): give them with --values FILE")
    notes: list[str] = []
    g0 = np.array([float(sp.sympify(v).subs(values)) for v in robot.gravity])
    root = ET.Element("robot", name=robot.name)
    base_link = ET.SubElement(root, "link", name="frame0")
    if robot.floating:  # a URDF's root link floats when loaded with a free-flyer joint
        missing = [str(e) for e in robot.base_inertia.values()
                   if not sp.sympify(e).subs(values).is_number]
        if missing:
            raise _err(robot.path, "values", "export-urdf needs a number for the base's "
                       f"{', '.join(missing)}: give them with --values FILE")
        _inertial(base_link, {k: float(sp.sympify(v).subs(values))
                              for k, v in robot.base_inertia.items()})
        notes.append("the base floats: load the URDF with a free-flyer root joint and import "
                     "it back with --floating")
    RZ = np.eye(3)
    if robot.Z is not None:
        Z = np.array(sp.Matrix(robot.Z).subs(values), dtype=float)
        RZ = Z[:3, :3]
        ET.SubElement(root, "link", name="world")
        _fixed(root, "world_to_frame0", "world", "frame0", Z)
    g_world = RZ @ g0
    if np.abs(g_world - [0, 0, -9.81]).max() > 1e-12:
        notes.append("gravity in the world link is [" + ", ".join(f"{v:.12g}" for v in g_world)
                     + "], which URDF cannot say: import with --gravity "
                     + ",".join(f"{v:.12g}" for v in g_world))
    if any(sp.sympify(f.inertia["IA"]).subs(values) != 0 for f in robot.frames):
        notes.append("rotor inertias IA are written as <symgen rotor_inertia=\"..\"/> in "
                     "their joints: symgen reads them back, other URDF tools ignore them")
    limited = [f for f in robot.frames if f.sigma != 2 and (f.sigma == 1 or f.limits or f.kv)]
    no_kv = [f.label or f"joint{f.j}" for f in limited if not f.kv]
    if limited:
        notes.append("URDF requires effort and velocity in the <limit> of revolute and "
                     "prismatic joints: the table has no effort" + (
                         f", and no kv for {', '.join(no_kv)}" if no_kv else "")
                     + "; written as 0, which import-urdf reads as no limit")

    for f in robot.frames:
        geo = {k: float(sp.sympify(v).subs(values).subs({f.q: 0} if f.q is not None else {}))
               for k, v in f.geometry().items()}
        M = np.array(kk_matrix(**geo), dtype=float)
        link = ET.SubElement(root, "link", name=f"frame{f.j}")
        p = {k: float(sp.sympify(v).subs(values)) for k, v in f.inertia.items()}
        _inertial(link, p)
        kind = {0: "continuous", 1: "prismatic", 2: "fixed"}[f.sigma]
        if f.limits and f.sigma != 2:
            kind = "revolute" if f.sigma == 0 else "prismatic"
        joint = ET.SubElement(root, "joint", name=f.label or f"joint{f.j}", type=kind)
        ET.SubElement(joint, "parent", link=f"frame{f.ant}")
        ET.SubElement(joint, "child", link=f"frame{f.j}")
        ET.SubElement(joint, "origin", xyz=" ".join(repr(float(v)) for v in M[:3, 3]),
                      rpy=_rpy_text(M[:3, :3]))
        extra = {}  # symgen's own element: what URDF cannot say, read back by import-urdf
        if f.sigma != 2:
            ET.SubElement(joint, "axis", xyz="0 0 1")
            if f.sigma == 1 or f.limits or f.kv:
                # URDF requires <limit> of revolute and prismatic joints, with effort and
                # velocity: a table has no effort, and kv only when given; 0 is written for
                # what the table lacks (read back as no limit), and the range of a
                # prismatic joint without limits is empty (lower = upper = 0)
                lim = {"effort": "0", "velocity": repr(float(f.kv)) if f.kv else "0"}
                if f.limits:
                    lim.update(lower=repr(float(f.limits[0])), upper=repr(float(f.limits[1])))
                ET.SubElement(joint, "limit", **lim)
            if p["FV"] or p["FS"]:
                ET.SubElement(joint, "dynamics", damping=repr(float(p["FV"])),
                              friction=repr(float(p["FS"])))
            if p["IA"]:
                extra["rotor_inertia"] = repr(float(p["IA"]))
            if f.ka:
                extra["ka"] = repr(float(f.ka))
            if f.mimic is not None:  # q = k q_master + c, the joint variables the table's
                m = robot.frame(f.mimic.joint)
                ET.SubElement(joint, "mimic", joint=m.label or f"joint{m.j}",
                              multiplier=repr(float(sp.sympify(f.mimic.multiplier)
                                                    .subs(values))),
                              offset=repr(float(sp.sympify(f.mimic.offset).subs(values))))
        if geo["gamma"] or geo["b"]:  # branch parameters: free where the axes are parallel
            extra.update(gamma=repr(geo["gamma"]), b=repr(geo["b"]))
        if extra:
            ET.SubElement(joint, "symgen", **extra)
    if robot.E is not None:
        E = np.array(sp.Matrix(robot.E).subs(values), dtype=float)
        ET.SubElement(root, "link", name="tool")
        _fixed(root, f"frame{robot.frames[-1].j}_to_tool", f"frame{robot.frames[-1].j}",
               "tool", E)
    ET.indent(root)
    head = (f'<?xml version="1.0"?>\n<!-- {robot.name}: generated by symgen {__version__} '
            "(symgen export-urdf) from its table -->\n")
    return head + ET.tostring(root, encoding="unicode") + "\n", notes


def _inertial(link, p: dict) -> None:
    """<inertial> of a link from Khalil's parameters about its frame's origin."""
    if p["M"] <= 0:  # massless: the inertia as given, about O_j (URDF needs <inertial>)
        inertial = ET.SubElement(link, "inertial")
        ET.SubElement(inertial, "origin", xyz="0 0 0", rpy="0 0 0")
        ET.SubElement(inertial, "mass", value="0.0")
        ET.SubElement(inertial, "inertia", **{
            f"i{a}": repr(p[k]) for a, k in (("xx", "XX"), ("xy", "XY"), ("xz", "XZ"),
                                              ("yy", "YY"), ("yz", "YZ"), ("zz", "ZZ"))})
        return
    c = np.array([p["MX"], p["MY"], p["MZ"]]) / p["M"]
    Jo = np.array([[p["XX"], p["XY"], p["XZ"]], [p["XY"], p["YY"], p["YZ"]],
                   [p["XZ"], p["YZ"], p["ZZ"]]])
    Ic = Jo - p["M"] * (c @ c * np.eye(3) - np.outer(c, c))
    inertial = ET.SubElement(link, "inertial")
    ET.SubElement(inertial, "origin", xyz=" ".join(repr(float(v)) for v in c), rpy="0 0 0")
    ET.SubElement(inertial, "mass", value=repr(float(p["M"])))
    ET.SubElement(inertial, "inertia", **{
        f"i{a}": repr(float(Ic[r, k])) for a, (r, k) in
        {"xx": (0, 0), "xy": (0, 1), "xz": (0, 2), "yy": (1, 1), "yz": (1, 2),
         "zz": (2, 2)}.items()})


def _rpy_text(R) -> str:
    """URDF roll-pitch-yaw of a rotation matrix (R = Rz(y) Ry(p) Rx(r)), stable at every
    pitch: the yaw from the first column, then roll and pitch from Rz(y)^T R = Ry(p) Rx(r),
    whose second row is (0, cos r, -sin r) (entries of size 1 even at pitch +-pi/2)."""
    y = math.atan2(R[1, 0], R[0, 0]) if math.hypot(R[0, 0], R[1, 0]) > 1e-12 else 0.0
    c, s = math.cos(y), math.sin(y)
    A = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]]) @ R
    r = math.atan2(-A[1, 2], A[1, 1])
    p = math.atan2(-A[2, 0], A[0, 0])
    return f"{float(r)!r} {float(p)!r} {float(y)!r}"


def _fixed(root, name: str, parent: str, child: str, T: np.ndarray) -> None:
    joint = ET.SubElement(root, "joint", name=name, type="fixed")
    ET.SubElement(joint, "parent", link=parent)
    ET.SubElement(joint, "child", link=child)
    ET.SubElement(joint, "origin", xyz=" ".join(repr(float(v)) for v in T[:3, 3]),
                  rpy=_rpy_text(T[:3, :3]))
