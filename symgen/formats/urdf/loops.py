"""A URDF plus a loop list: the closed loops a URDF cannot say (urdfdom refuses a link with
two parents), written in a small YAML file beside it (``symgen import-urdf ROBOT.urdf
--loops LOOPS.yaml``).

The URDF holds the equivalent tree (every joint but one per loop); the loop list names,
for each loop, the joint that closes it (the *cut joint*): the two links it joins, its
frame on each, its type and axis::

    loops:
      - joint: rod_lever            # its name: not a joint or link of the URDF
        type: revolute              # revolute (or continuous), prismatic, spherical,
                                    # universal (axis and axis2)
        parent: rod                 # the link whose side carries the cut frame
        child: lever
        origin: {xyz: [0.3, 0, 0], rpy: [0, 0, 0]}    # the joint frame in the parent's
        child_origin: {xyz: [0.2, 0, 0]}              # ... in the child's (optional)
        axis: [0, 0, 1]             # in the joint frame, as URDF's <axis>
    actuated: [crank]               # optional: the independent joints, the loops' other
                                    # joints passive (otherwise chosen, formats/cuts.py)

The joint frame is given in the parent link's frame (``origin``), in the child's
(``child_origin``) or in both, as URDF's ``<origin>`` (xyz in m, rpy in rad, default 0);
given in both, the two must agree when every URDF joint is at 0 (the loop closes at the
reference configuration) on what the joint fixes, to 1e-9 of the robot's size and 1e-9
rad: the centre (every type), the axis (revolute: the frames may turn about it, the cut
joint's value at q = 0; universal: its second axis), the orientation and the axis line
(prismatic: the frames may slide along it).

Everything that cannot be said is refused with its line in the loop list, and the URDF's
line of what it names: an unknown key, a type that is no cut joint (fixed, floating,
planar: a weld or a free body closes no loop a table can hold), a link the URDF does not
have, a name the URDF already uses, the two links the same, a zero axis, numbers that are
not three finite numbers, frames on the two links that do not coincide at q = 0, an
``actuated`` joint the URDF does not have.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ...description.errors import Problem
from ...description.yamlnodes import DuplicateKeyError, Located, YamlSyntaxError, load_located
from ..cuts import CutJoint
from . import read as R
from .chain import link_poses
from .frames import rigid_inverse

TYPES = {"revolute": "revolute", "continuous": "revolute", "prismatic": "prismatic",
         "spherical": "spherical", "ball": "spherical", "universal": "universal"}
KEYS = ("joint", "type", "parent", "child", "origin", "child_origin", "axis", "axis2")
CLOSE = 1e-9  # the two frames of a cut joint coincide at q = 0 to this (relative, rad)


class LoopsError(R.URDFError):
    pass


def read_loops(path, urdf_path, links: dict, joints: dict, snaps=None
               ) -> tuple[list[CutJoint], list[str] | None, tuple | None]:
    """The cut joints of the loop list ``path`` for the URDF's ``links`` and ``joints``
    (``read.parse``'s), its ``actuated`` list (None when absent) and where that list is
    (file, line, column, field; None when absent). Raises
    :class:`LoopsError` with every problem, each at its line."""
    path = str(path)
    problems: list[Problem] = []

    def err(node: Located | None, what: str, message: str) -> None:
        line, col = (node.line, node.col) if node is not None else (1, 1)
        problems.append(Problem(path, line, col, what, message))

    try:
        text = Path(path).read_text()
    except OSError as exc:
        raise LoopsError([Problem(path, 1, 1, "loops", f"cannot read: "
                                  f"{exc.strerror or exc}")]) from None
    try:
        top = load_located(text)
    except YamlSyntaxError as exc:
        raise LoopsError([Problem(path, exc.line, exc.col, "loops", exc.message)]) from None
    except DuplicateKeyError as exc:
        raise LoopsError([Problem(path, exc.line, exc.col, exc.key, f"duplicate key (first "
                                  f"on line {exc.first_line})")]) from None
    if not top.is_map() or "loops" not in top.value:
        raise LoopsError([Problem(path, top.line, top.col, "loops", "expected a mapping with "
                                  "'loops:', a list of the joints that close the loops")])
    for key, node in top.value.items():
        if key not in ("loops", "actuated"):
            err(Located(None, node.key_line, node.key_col), key, "unknown key (the loop "
                "list has 'loops' and 'actuated')")
    urdf = str(urdf_path)

    def at_urdf(kind: str, name: str) -> str:
        where = (links[name].where.get("link") if kind == "link"
                 else joints[name].where.get("joint"))
        return f"{urdf}:{where[0]}:{where[1]}" if where else urdf

    lst = top.value["loops"]
    if not lst.is_list() or not lst.value:
        err(lst, "loops", "expected a list of loops, each a mapping (joint, type, parent, "
            "child, origin, axis)")
        raise LoopsError(problems)
    root = next((n for n in links if n not in {j.child for j in joints.values()}), None)
    children: dict[str, list] = {}
    for j in joints.values():
        children.setdefault(j.parent, []).append(j)
    W = link_poses(root, children)[0] if root is not None else {}
    size = max([1.0] + [float(np.linalg.norm(T[:3, 3])) for T in W.values()])
    cuts: list[CutJoint] = []
    names: dict[str, int] = {}
    for k, item in enumerate(lst.value):
        fld = f"loops[{k}]"
        if not item.is_map():
            err(item, fld, "expected a mapping (joint, type, parent, child, origin, axis)")
            continue
        m = item.value
        for key, node in m.items():
            if key not in KEYS:
                err(Located(None, node.key_line, node.key_col), f"{fld}.{key}",
                    f"unknown key (a loop has {', '.join(KEYS)})")
        missing = [key for key in ("joint", "type", "parent", "child") if key not in m]
        if missing:
            err(item, fld, f"missing {', '.join(missing)}")
            continue
        name = m["joint"].value
        if not isinstance(name, str) or not name:
            err(m["joint"], f"{fld}.joint", "expected the cut joint's name")
            continue
        if name in names:
            err(m["joint"], f"{fld}.joint", f"{name!r} names another loop too (line "
                f"{names[name]})")
        names[name] = m["joint"].line
        if name in joints or name in links:
            kind = "joint" if name in joints else "link"
            err(m["joint"], f"{fld}.joint", f"{name!r} is already a {kind} of the URDF "
                f"({at_urdf(kind, name)}): the cut joint is not in the URDF (a URDF is a "
                "tree); give it another name")
        kind = m["type"].value
        if kind not in TYPES:
            err(m["type"], f"{fld}.type", f"{kind!r} is no cut joint: revolute (or "
                "continuous), prismatic, spherical or universal"
                + (" (a fixed joint welds the links: merge them in the URDF instead)"
                   if kind == "fixed" else ""))
            continue
        kind = TYPES[kind]
        ends = {}
        for key in ("parent", "child"):
            v = m[key].value
            if not isinstance(v, str) or v not in links:
                err(m[key], f"{fld}.{key}", f"{v!r} is not a <link> of {urdf}")
            else:
                ends[key] = v
        if len(ends) < 2:
            continue
        if ends["parent"] == ends["child"]:
            err(m["child"], f"{fld}.child", f"the cut joint joins link {ends['child']} to "
                "itself")
            continue
        axes = []
        wanted = {"revolute": ("axis",), "prismatic": ("axis",), "spherical": (),
                  "universal": ("axis", "axis2")}[kind]
        for key in ("axis", "axis2"):
            if key in m and key not in wanted:
                err(m[key], f"{fld}.{key}", f"a {kind} joint has no {key}")
            elif key in wanted and key not in m:
                err(item, f"{fld}.{key}", f"missing: a {kind} joint needs it (a unit vector "
                    "in the joint frame)")
            elif key in wanted:
                a = _vector(m[key], f"{fld}.{key}", err)
                if a is not None and np.linalg.norm(a) == 0:
                    err(m[key], f"{fld}.{key}", "has no direction: give the unit vector of "
                        "the joint axis in the joint frame")
                elif a is not None:
                    axes.append(a / np.linalg.norm(a))
        origins = {}
        for key in ("origin", "child_origin"):
            if key in m:
                T = _origin(m[key], f"{fld}.{key}", err, snaps)
                if T is not None:
                    origins[key] = T
        if not origins and "origin" not in m and "child_origin" not in m:
            err(item, f"{fld}.origin", "missing: give the joint frame in the parent link's "
                "frame (origin) or in the child's (child_origin)")
        if problems or len(origins) < ("origin" in m) + ("child_origin" in m):
            continue
        P, C = ends["parent"], ends["child"]
        if P not in W or C not in W:
            continue
        if "origin" in origins:
            origin = origins["origin"]
        else:
            origin = rigid_inverse(W[P]) @ W[C] @ origins["child_origin"]
        if "child_origin" in origins and "origin" in origins:
            A = W[P] @ origins["origin"]
            B = W[C] @ origins["child_origin"]
            gap = _mismatch(kind, A, B, axes)
            if gap[0] > CLOSE * size or gap[1] > CLOSE:
                err(m["child_origin"], f"{fld}.child_origin", f"the joint frame on {C} is "
                    f"{gap[0]:.3g} m and {gap[1]:.3g} rad ({gap[2]}) from its frame on {P} "
                    f"when every URDF joint is at 0 ({P}: {at_urdf('link', P)}, {C}: "
                    f"{at_urdf('link', C)}): the loop must close at q = 0 (give one of the "
                    "two, or correct them)")
                continue
        cuts.append(CutJoint(name, kind, P, C, origin, axes, (path, item.line, item.col)))
    actuated, actuated_at = None, None
    if "actuated" in top.value:
        node = top.value["actuated"]
        actuated_at = (path, node.line, node.col, "actuated")
        if not node.is_list() or not all(isinstance(v.value, str) for v in node.value):
            err(node, "actuated", "expected a list of joint names")
        else:
            actuated = []
            for v in node.value:
                if v.value not in joints:
                    err(v, "actuated", f"{v.value!r} is not a <joint> of {urdf}")
                else:
                    actuated.append(v.value)
    if problems:
        raise LoopsError(problems)
    return cuts, actuated, actuated_at


def _mismatch(kind: str, A: np.ndarray, B: np.ndarray, axes) -> tuple[float, float, str]:
    """How far the cut joint's frame on the child (B, at q = 0) is from its frame on the
    parent (A) in what the joint fixes: the centre of a spherical joint; the centre and
    the axis of a revolute or universal one (the cut axis: the second of a universal; the
    frames may turn about it, the cut joint's value at q = 0); the orientation and the
    axis line of a prismatic one (the frames may slide along it)."""
    d = B[:3, 3] - A[:3, 3]
    if kind == "spherical":
        return float(np.linalg.norm(d)), 0.0, "centres"
    if kind == "prismatic":
        u = A[:3, :3] @ axes[0]
        R_ = A[:3, :3].T @ B[:3, :3]
        angle = math.acos(max(-1.0, min(1.0, (np.trace(R_) - 1) / 2)))
        return float(np.linalg.norm(d - (d @ u) * u)), angle, "axis lines, orientations"
    ua, ub = A[:3, :3] @ axes[-1], B[:3, :3] @ axes[-1]
    angle = math.atan2(float(np.linalg.norm(np.cross(ua, ub))), float(ua @ ub))
    return float(np.linalg.norm(d)), angle, "centres, axes"


def _vector(node: Located, what: str, err) -> np.ndarray | None:
    v = node.value
    if not isinstance(v, list) or len(v) != 3 or not all(
            isinstance(x.value, (int, float)) and not isinstance(x.value, bool)
            and math.isfinite(x.value) for x in v):
        err(node, what, "expected three finite numbers [x, y, z]")
        return None
    return np.array([float(x.value) for x in v])


def _origin(node: Located, what: str, err, snaps) -> np.ndarray | None:
    if not node.is_map():
        err(node, what, "expected {xyz: [x, y, z], rpy: [roll, pitch, yaw]}")
        return None
    T = np.eye(4)
    for key, sub in node.value.items():
        if key not in ("xyz", "rpy"):
            err(Located(None, sub.key_line, sub.key_col), f"{what}.{key}", "unknown key "
                "(an origin has xyz and rpy)")
            return None
    if "xyz" in node.value:
        v = _vector(node.value["xyz"], f"{what}.xyz", err)
        if v is None:
            return None
        T[:3, 3] = v
    if "rpy" in node.value:
        v = _vector(node.value["rpy"], f"{what}.rpy", err)
        if v is None:
            return None
        T[:3, :3] = R._rpy(*[R._snap_angle(x, snaps) for x in v])
    return T


def read_all(urdf_path, loops_path):
    """``read_all(snaps)`` for ``formats.cuts.import_closed``: the URDF's tree and the loop
    list's cut joints; the loop list's ``actuated`` and the URDF's effort hints as
    attributes of the last read."""

    def run(snaps):
        name, links, joints = R.parse(urdf_path, snaps)
        cuts, actuated, actuated_at = read_loops(loops_path, urdf_path, links, joints,
                                                 snaps)
        run.actuated, run.actuated_at = actuated, actuated_at
        run.hints = {j.name: "an effort limit" for j in joints.values()
                     if j.effort and j.type in ("revolute", "continuous", "prismatic")}
        return name, links, joints, cuts

    return run
