"""An SDF model as a spanning tree in URDF's terms plus the joints that close its loops
(``symgen import-sdf``).

SDF's joints are edges between links, and a link may be the child of several of them: a
closed loop. The spanning tree keeps, for each link, one joint that has it as child: the
first in the file's order (Pinocchio's SDF parser does the same without its
``parent_guidance``), unless ``cuts`` names the others; every other joint closes a loop and
becomes a cut joint (``formats/cuts.py``). In URDF's terms each tree link's frame is its
joint's frame (URDF places a child link's frame at its joint), the link's inertia moved into
it; the links no joint moves hang from a ``world`` link, the model frame, at their poses.
A ball joint of the tree is three revolute joints about the x, y, z axes of its frame, a
universal or revolute2 joint two, on massless links of zero length (``JOINT/x``, ...).

What the tables cannot hold is refused at the joint's line: gearbox and screw joints (they
couple two motions), a fixed joint that closes a loop (a weld: not a cut joint), a cycle of
joints no link of which hangs from the world.
"""

from __future__ import annotations

import numpy as np

from ...description.errors import Problem
from ..cuts import CutJoint
from ..urdf import read as R
from ..urdf.frames import rigid_inverse
from . import read as S

WORLD = "world"


def spanning_tree(path, model: S.SdfModel, cuts: list[str] | None = None
                  ) -> tuple[dict, dict, list[CutJoint], list[str], dict[str, str]]:
    """(links, joints, cut joints, roots, hints) of the model: ``roots`` the links no tree
    joint moves (free bodies in SDF, fixed to the world here), ``hints`` the joints the
    file marks as driven (an effort limit above 0)."""
    problems: list[Problem] = []

    def err(j: S.SdfJoint, message: str, key: str = "joint"):
        at = j.where.get(key, j.where["joint"])
        problems.append(Problem(str(path), at[0], at[1], f"joint {j.name}", message))

    parents: dict[str, list[S.SdfJoint]] = {}
    for j in model.joints.values():
        parents.setdefault(j.child, []).append(j)
    wanted_cuts = set(cuts or [])
    for n in wanted_cuts - set(model.joints):
        problems.append(Problem(str(path), 1, 1, "--cut", f"no joint named {n!r}"))
    tree: dict[str, S.SdfJoint] = {}
    loop: list[S.SdfJoint] = []
    for child, js in parents.items():
        keep = [j for j in js if j.name not in wanted_cuts]
        if not keep:
            err(js[0], f"link {child}: every joint that moves it is given as a cut (--cut): "
                "one must stay in the tree")
            continue
        tree[child] = keep[0]
        loop += [j for j in js if j is not keep[0]]
    for n in wanted_cuts & set(model.joints):
        j = model.joints[n]
        if j.child in tree and tree[j.child] is j:
            err(j, f"--cut: it is the only joint moving link {j.child}: it closes no loop")
    if problems:
        raise S.SDFError(problems)
    # every link must hang from a root through tree joints
    for child in tree:
        seen, n = [], child
        while n in tree and n not in seen:
            seen.append(n)
            n = tree[n].parent
        if n in seen:
            j = tree[child]
            err(j, "the joints " + ", ".join(tree[m].name for m in seen) + " form a loop "
                "that no link outside it holds: give a joint to the world or a root link")
            break
    for j in list(tree.values()) + loop:
        if j.type in ("gearbox", "screw"):
            err(j, f"type {j.type!r}: it couples two motions (a gearbox ratio, a screw's "
                "pitch), which a table cannot say; model it as a revolute or prismatic joint")
    for j in loop:
        if j.type == "fixed":
            err(j, f"a fixed joint that closes a loop (link {j.child} is already the child "
                f"of {tree[j.child].name}): a weld is no cut joint; merge the links or make "
                "it a joint")
    if problems:
        raise S.SDFError(problems)
    roots = [n for n in model.links if n not in tree]
    # URDF-like frames: a tree link's frame is its joint's frame; a root's is its own
    frame = {WORLD: np.eye(4)}
    for n, link in model.links.items():
        frame[n] = tree[n].X if n in tree else link.X
    links: dict[str, R.Link] = {WORLD: R.Link(WORLD, mass=0.0, where={"link": model.where})}
    for n, sl in model.links.items():
        link = R.Link(n, where=dict(sl.where))
        if sl.mass is not None:
            link.mass = sl.mass
            link.com = rigid_inverse(frame[n]) @ sl.X @ sl.com
            link.inertia = sl.inertia
        links[n] = link
    joints: dict[str, R.Joint] = {}
    for n in roots:
        name = f"{WORLD}->{n}"
        joints[name] = R.Joint(name=name, type="fixed", parent=WORLD, child=n,
                               origin=frame[n], axis=np.array([0.0, 0.0, 1.0]),
                               where={"joint": model.links[n].where["link"]})
    for child, j in tree.items():
        origin = rigid_inverse(frame[j.parent]) @ j.X
        for piece in _pieces(j, origin):
            joints[piece.name] = piece
            if piece.child != child:
                links[piece.child] = R.Link(piece.child, mass=0.0,
                                            where={"link": j.where["joint"]})
    cut_joints = []
    for j in loop:
        kind = {"revolute": "revolute", "continuous": "revolute", "prismatic": "prismatic",
                "ball": "spherical", "universal": "universal", "revolute2": "universal"}[j.type]
        axes = [] if kind == "spherical" else list(j.axes[:2 if kind == "universal" else 1])
        cut_joints.append(CutJoint(j.name, kind, j.parent, j.child,
                                   rigid_inverse(frame[j.parent]) @ j.X, axes,
                                   (str(path), *j.where["joint"])))
    hints = {j.name: "an effort limit" for j in tree.values() if j.effort}
    return links, joints, cut_joints, roots, hints


def _pieces(j: S.SdfJoint, origin: np.ndarray) -> list[R.Joint]:
    """The URDF-like joints of a tree joint: one, or a chain of revolute joints through
    massless links for a ball (x, y, z axes of its frame), universal or revolute2 joint."""
    where = {"joint": j.where["joint"]}
    common = dict(lower=j.lower, upper=j.upper, velocity=j.velocity, effort=j.effort,
                  damping=j.damping, friction=j.friction)
    if j.type in ("revolute", "continuous", "prismatic", "fixed"):
        kind = j.type
        if kind == "revolute" and (j.lower is None or j.upper is None):
            kind = "continuous"
        axis = j.axes[0] if j.axes else np.array([0.0, 0.0, 1.0])
        return [R.Joint(name=j.name, type=kind, parent=j.parent, child=j.child, origin=origin,
                        axis=np.asarray(axis, float), where=where, **common)]
    e = np.eye(3)
    if j.type == "ball":
        axes = [("x", e[0]), ("y", e[1]), (None, e[2])]
    else:  # universal, revolute2: the first axis on the parent's side, the second after
        axes = [("1", j.axes[0]), (None, j.axes[1])]
    out, parent = [], j.parent
    for tag, axis in axes:
        name = j.name if tag is None else f"{j.name}/{tag}"
        child = j.child if tag is None else name
        out.append(R.Joint(name=name, type="continuous", parent=parent, child=child,
                           origin=origin, axis=np.asarray(axis, float), where=where,
                           damping=j.damping, friction=j.friction))
        parent, origin = child, np.eye(4)
    return out


def read_all(path, model_name: str | None = None, cuts: list[str] | None = None):
    """``read_all(snaps)`` for ``formats.cuts.import_closed``, with the roots, hints and
    model of the last read (as attributes)."""

    def run(snaps):
        model = S.parse(path, snaps, model_name)
        links, joints, cut_joints, roots, hints = spanning_tree(path, model, cuts)
        run.model, run.roots, run.hints = model, roots, hints
        return model.name, links, joints, cut_joints

    return run
