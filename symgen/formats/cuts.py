"""Closed loops imported from a description that can say them (an SDF model, a URDF plus
a loop list): the equivalent tree and one cut frame per loop, the table form of README
"Closed structures" (Khalil & Dombre, closed chains: the equivalent tree obtained by
cutting one joint per loop; Khalil & Kleinfinger 1986 for the description).

The reader gives the spanning tree in URDF's terms (links, joints whose child link frame is
the joint frame) and the *cut joints*: each joins two links of the tree, with its frame on
the parent link and its type. The tree is imported by ``urdf/tree.py`` (frames on the axis
lines at q = 0, closest to the file's link frames, every movable joint below the base), and
each cut joint becomes

- a fixed frame (sigma 2) on the child link, at the cut joint's frame at q = 0, with z on
  the cut joint's axis: the frame the loop ``closes`` on, numbered after the tree's joints;
- a cut frame (listed last, no mass) carried by the parent link, at the same place at q = 0
  (so that every loop closes at the reference configuration, as the table requires), a
  revolute or prismatic joint about that axis: the cut joint itself;
- a spherical cut is three revolute joints about the x, y and z axes of its frame, a
  universal one two (its two axes): the first two (one) are passive joints of the tree on
  massless links of zero length (``JOINT/x``, ``JOINT/y``; ``JOINT/1``), the last is the
  cut frame. They meet at the joint's centre, so the closure's position equations do not
  involve them and its axis equations determine them.

Which joints the loops determine (mu = 0) the files do not say. ``actuated`` (the others of
every loop passive) or ``passive`` choose; otherwise the passive joints are chosen in the
closure Jacobian at q = 0 (all loops' equations, every tree joint, from the joints'
screws as in ``multibody/loops.py``), greedily, each taken when it raises the rank of the
passive columns, until they have the rank of the whole Jacobian (then the actuated joints
are as many as the structure's degrees of freedom): first the joints added for spherical
and universal cuts, then each loop's joints from the cut joint outwards (the carrier's
side, then the other), joints the file marks as driven (``hints``: an effort limit) last.
Joints in no loop are actuated.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..description.errors import Problem
from ..description.errors import Problem as _Problem
from ..multibody.loops import freedom
from .urdf import chain as U
from .urdf import frames
from .urdf import read as R
from .urdf.tree import _snapped, _tree_pose, import_tree

CUT_TYPES = ("revolute", "prismatic", "spherical", "universal")
RANK_TOL = 1e-8  # relative to the largest entry of the closure Jacobian (and to 1)
ZERO_INERTIA = {k: 0 for k in ("XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ", "M",
                               "IA", "FS", "FV")}


@dataclass
class CutJoint:
    """A joint that closes a loop: it joins ``parent`` and ``child`` (links of the tree),
    its frame is ``origin`` in the parent link's frame (the joint frame at q = 0), its axes
    are unit vectors in that frame (one for a revolute or prismatic joint, two for a
    universal one, none for a spherical one)."""

    name: str
    type: str
    parent: str
    child: str
    origin: np.ndarray
    axes: list
    where: tuple[str, int, int]  # file, line, column

    def problem(self, message: str) -> Problem:
        return Problem(self.where[0], self.where[1], self.where[2], f"joint {self.name}",
                       message)


def _sub_joints(cut: CutJoint) -> list[tuple[str, np.ndarray]]:
    """The tree joints a spherical or universal cut adds before its cut frame, and the
    cut frame's axis (in the joint frame)."""
    e = np.eye(3)
    if cut.type == "spherical":
        return [(f"{cut.name}/x", e[0]), (f"{cut.name}/y", e[1])]
    if cut.type == "universal":
        return [(f"{cut.name}/1", cut.axes[0])]
    return []


def cut_axis(cut: CutJoint) -> np.ndarray:
    return np.eye(3)[2] if cut.type == "spherical" else np.asarray(cut.axes[-1], float)


def add_sub_joints(links: dict, joints: dict, cuts: list[CutJoint]) -> dict[str, tuple]:
    """Massless links and passive revolute joints for the spherical and universal cuts
    (added to ``links`` and ``joints``); for each cut, the link carrying its cut frame and
    the joint frame in that link's frame."""
    out = {}
    for c in cuts:
        carrier, origin = c.parent, c.origin
        for name, axis in _sub_joints(c):
            if name in links or name in joints:
                raise R.URDFError([c.problem(f"the name {name!r} of the joint it adds is "
                                             "taken by a link or joint of the file")])
            links[name] = R.Link(name, mass=0.0, where={"link": c.where[1:]})
            joints[name] = R.Joint(name=name, type="continuous", parent=carrier, child=name,
                                   origin=origin, axis=np.asarray(axis, float),
                                   where={"joint": c.where[1:]})
            carrier, origin = name, np.eye(4)
        out[c.name] = (carrier, origin)
    return out


def _oriented(links: dict, joints: dict, cuts: list[CutJoint]) -> list[CutJoint]:
    """The cuts, each spherical one's frame turned to its child link's frame at q = 0 (a
    ball's axes are free: its cut frame then closes on a frame of the child's by a
    translation, whatever the file's orientation of the joint)."""
    if not any(c.type == "spherical" for c in cuts):
        return cuts
    children: dict[str, list] = {}
    for j in joints.values():
        children.setdefault(j.parent, []).append(j)
    W: dict = {}
    for root in [n for n in links if n not in {j.child for j in joints.values()}]:
        W.update(U.link_poses(root, children)[0])
    out = []
    for c in cuts:
        if c.type == "spherical" and c.parent in W and c.child in W:
            X = W[c.parent] @ c.origin
            X[:3, :3] = W[c.child][:3, :3]
            c = CutJoint(c.name, c.type, c.parent, c.child,
                         frames.rigid_inverse(W[c.parent]) @ X, c.axes, c.where)
        out.append(c)
    return out


def import_closed(path, read_all, base: str, name: str | None = None, gravity=None,
                  literal_angles: bool = False, strict: bool = False,
                  actuated: list[str] | None = None, passive: list[str] | None = None,
                  hints: dict[str, str] | None = None, kind: str = "urdf",
                  choice_at: tuple[str, int, int, str] | None = None
                  ) -> tuple[dict, list[str]]:
    """The closed structure's table and notes. ``read_all(snaps)`` gives (robot name,
    links, joints, cut joints) in URDF's terms (``snaps`` None: the file's literal
    numbers); ``kind`` names the description in the notes; ``choice_at`` (file, line,
    column, field) is where ``actuated`` was written when a file gave it (the refusals of
    the choice are said there; else at the command line's option)."""
    state: dict = {}

    def reader(snaps):
        robot, links, joints, cuts = read_all(snaps)
        links, joints = dict(links), dict(joints)
        cuts = _oriented(links, joints, cuts)
        carriers = add_sub_joints(links, joints, cuts)
        if snaps is not None or not state:
            state.update(cuts=cuts, carriers=carriers)
        return robot, links, joints

    inner: dict = {}
    table, warnings = import_tree(path, base, None, name, gravity, literal_angles, False,
                                  strict, reader=reader, internals=inner,
                                  inertia_parallel=True)
    cuts: list[CutJoint] = state["cuts"]
    carriers = state["carriers"]
    if not cuts:
        return table, warnings
    F, W, number, size, snaps = (inner[k] for k in ("F", "W", "number", "size", "snaps"))
    geometry, joints = inner["geometry"], inner["joints"]
    by_child = {j.child: j for j in joints.values()}

    def moving(link: str) -> int:
        """The frame of the nearest joint of the tree at or above ``link`` (0: the base)."""
        n = link
        while n in by_child and n != base:
            j = by_child[n]
            if j.name in number:
                return number[j.name]
            n = j.parent
        return 0

    problems, outside = [], []
    for c in cuts:
        ends = [e for e in (c.parent, c.child) if e not in W]
        if len(ends) == 2:
            outside.append(c.name)
        elif ends:
            problems.append(c.problem(f"link {ends[0]} is not below the base {base}, link "
                                      f"{({c.parent, c.child} - set(ends)).pop()} is: the loop "
                                      "closes through links outside the imported tree"))
    if problems:
        raise R.URDFError(problems)
    if outside:
        warnings.append(f"joints {', '.join(outside)} close loops outside the tree below "
                        f"{base}: left out")
        cuts = [c for c in cuts if c.name not in outside]
        if not cuts:
            return table, warnings
    sub = {n for c in cuts for n, _ in _sub_joints(c)}
    entries = table["frames"]
    n_joints = len(number)
    joint_entries = entries[:n_joints]
    tips = [e for e in entries[n_joints:] if e.get("label") not in sub]
    # the table's own frames at q = 0 (the numbers written): where axes were read as
    # parallel they differ from F by the change the note gives; each cut joint is placed
    # on its carrier's table frame, and the frame it closes on at that same place, so that
    # every loop closes at q = 0 in the table
    Z = inner["Z"]
    T0 = {0: Z}
    for k in sorted(geometry):
        T0[k] = _tree_pose(geometry, Z, {}, k)
    closes_entries, cut_entries, loops = [], [], []
    for k, c in enumerate(cuts):
        carrier, origin = carriers[c.name]
        a_cut, a_close = moving(carrier), moving(c.child)
        X = T0[a_cut] @ frames.rigid_inverse(F[a_cut]) @ W[carrier] @ origin
        if c.type == "spherical":  # its axes are free: the cut axis along the table frame
            z, x = T0[a_close][:3, 2], T0[a_close][:3, 0]  # it closes on (a translation)
        else:
            z = frames.unit(X[:3, :3] @ cut_axis(c))
            x = X[:3, 0] - float(X[:3, 0] @ z) * z
            x = frames.unit(x) if np.linalg.norm(x) > 1e-6 else frames.any_perpendicular(z)
        Xc = frames.frame(X[:3, 3], z, x)
        if a_cut == a_close:
            raise R.URDFError([c.problem(
                f"links {c.parent} and {c.child} ride on the same frame ({a_cut}) of the "
                "tree: no joint between them moves, the loop encloses nothing")])
        j_close = n_joints + k + 1
        # placed exactly (no axes read as parallel): the loop must close at q = 0
        gamma, b, alpha, d, theta, r = _snapped(frames.decompose(T0[a_close], Xc), snaps)
        e = {"j": j_close, "ant": a_close, "label": f"{c.name}@{c.child}", "sigma": 2}
        if gamma or b:
            e.update(gamma=U._exact(gamma), b=U._exact(b))
        e.update(alpha=U._exact(alpha), d=U._exact(d), theta=U._exact(theta), r=U._exact(r),
                 inertia=dict(ZERO_INERTIA))
        closes_entries.append(e)
        gamma, b, alpha, d, theta, r = _snapped(frames.decompose(T0[a_cut], Xc), snaps)
        sigma = 1 if c.type == "prismatic" else 0
        loops.append((c, a_cut, a_close, Xc, sigma))
        cut_entries.append({"ant": a_cut, "label": c.name, "sigma": sigma, "mu": 0,
                            **({"gamma": U._exact(gamma), "b": U._exact(b)}
                               if gamma or b else {}),
                            "alpha": U._exact(alpha), "d": U._exact(d),
                            "_kk": (theta, r), "closes": j_close})
    # renumber: tree joints, closes frames, the tips' fixed frames, then the cut frames
    out = joint_entries + closes_entries
    for e in tips:
        out.append({**e, "j": len(out) + 1})
    for e in cut_entries:
        j = len(out) + 1
        theta, r = e.pop("_kk")
        q = f"q{j}"
        geo = ({"theta": U._offset(q, theta), "r": U._exact(r)} if e["sigma"] == 0
               else {"theta": U._exact(theta), "r": U._offset(q, r)})
        closes = e.pop("closes")
        out.append({"j": j, **e, **geo, "closes": closes})
    # which joints the loops determine
    names = {v: k for k, v in number.items()}
    mu = choose_passive(T0, geometry, names, loops, sub, actuated, passive, hints or {},
                        cuts, kind, choice_at)
    for e in out[:n_joints]:
        if e.get("label") in mu["passive"]:
            items = list(e.items())
            at = [k for k, _ in items].index("sigma") + 1
            e.clear()
            e.update(items[:at] + [("mu", 0)] + items[at:])
    table["frames"] = out
    warnings.append(mu["note"])
    return table, warnings


def _chain(geometry, k: int) -> list[int]:
    out = []
    while k != 0:
        out.append(k)
        k = geometry[k][0]
    return out[::-1]


def closure_jacobian(F, geometry, loops) -> tuple[np.ndarray, list[int], list[set]]:
    """The closure equations' Jacobian at q = 0 (six rows per loop, every tree joint frame
    as a column, in frame-number order), the columns' frames and each loop's joint frames.
    Revolute cut: the cut point's and axis' velocity differences between the two sides
    (d P = z_k x (P - O_k) and d z = z_k x z for a revolute joint k, d P = z_k for a
    prismatic one; the ``closes`` side with the opposite sign); prismatic cut: the point's
    difference across the axis and the relative angular velocity (course eqs. [24]-[25])."""
    cols = sorted(k for k, g in geometry.items() if g[1] != 2)
    index = {k: i for i, k in enumerate(cols)}
    rows, members = [], []
    for _c, a_cut, a_close, Xc, sigma in loops:
        ca, cb = _chain(geometry, a_cut), _chain(geometry, a_close)
        m = 0
        while m < min(len(ca), len(cb)) and ca[m] == cb[m]:
            m += 1
        J = np.zeros((6, len(cols)))
        P, z = Xc[:3, 3], Xc[:3, 2]
        for side, sgn in ((ca[m:], 1.0), (cb[m:], -1.0)):
            for k in side:
                if k not in index:
                    continue
                zk, ok = F[k][:3, 2], F[k][:3, 3]
                if geometry[k][1] == 0:
                    dP, w = np.cross(zk, P - ok), zk
                else:
                    dP, w = zk, np.zeros(3)
                if sigma == 0:
                    J[:3, index[k]], J[3:, index[k]] = sgn * dP, sgn * np.cross(w, z)
                else:
                    J[:3, index[k]], J[3:, index[k]] = sgn * np.cross(dP, z), sgn * w
        rows.append(J)
        members.append({k for k in ca[m:] + cb[m:] if k in index})
    return np.vstack(rows), cols, members


def _loop_order(geometry, loops, members) -> list[int]:
    """Each loop's joint frames from the cut joint outwards: up the carrier's side, then
    up the other side; loop after loop."""
    out = []
    for (_c, a_cut, a_close, _X, _s), mem in zip(loops, members):
        for start in (a_cut, a_close):
            for k in reversed(_chain(geometry, start)):
                if k in mem and k not in out:
                    out.append(k)
    return out


def choose_passive(F, geometry, names, loops, sub, actuated, passive, hints, cuts,
                   kind, at=None) -> dict:
    """The passive joints (labels) and the note that says them (see the module)."""
    J, cols, members = closure_jacobian(F, geometry, loops)
    index = {k: i for i, k in enumerate(cols)}
    scale = max(1.0, float(np.abs(J).max(initial=0.0)))
    tol = RANK_TOL * scale

    def rank(ks):
        M = J[:, [index[k] for k in ks]]
        return int(np.linalg.matrix_rank(M, tol=tol)) if M.size else 0

    in_loops = set().union(*members)
    label = {k: names[k] for k in cols}
    number = {v: k for k, v in label.items()}
    where = cuts[0].where

    def Problem(_file, _line, _col, opt, message):  # noqa: N802 (the option's place)
        if at is not None and opt == "--actuated":
            return _Problem(at[0], at[1], at[2], at[3], message)
        return _Problem(_file, _line, _col, opt, message)
    total = rank(cols)
    problems = []
    for opt, given in (("--actuated", actuated), ("--passive", passive)):
        for n in given or []:
            if n not in number:
                problems.append(Problem(where[0], 1, 1, opt, f"no joint {n!r} in the tree "
                                        f"(its joints: {', '.join(label[k] for k in cols)})"))
            elif opt == "--passive" and number[n] not in in_loops:
                problems.append(Problem(where[0], 1, 1, opt, f"joint {n} is in no loop: "
                                        "nothing determines it"))
            elif n in sub:
                problems.append(Problem(where[0], 1, 1, opt, f"joint {n} is added for a "
                                        "spherical or universal cut: always passive"))
    if actuated is not None and passive is not None:
        problems.append(Problem(where[0], 1, 1, "--passive", "give --actuated or "
                                "--passive, not both"))
    if problems:
        raise R.URDFError(problems)
    order = _loop_order(geometry, loops, members)
    subs = [k for k in order if label[k] in sub]
    how = ""
    if actuated is not None or passive is not None:
        if actuated is not None:
            chosen = [k for k in order if label[k] not in actuated]
        else:
            chosen = subs + [k for k in order if label[k] in passive]
        r = rank(chosen)
        opt = "--actuated" if actuated is not None else "--passive"
        if r < len(chosen):
            raise R.URDFError([Problem(where[0], 1, 1, opt, (
                f"the loops determine {r} of the {len(chosen)} passive joints ("
                + ", ".join(label[k] for k in chosen) + f"): {len(chosen) - r} more must be "
                "actuated; the structure has " f"{freedom(len(cols) - total)}"))])
        if r < total:
            raise R.URDFError([Problem(where[0], 1, 1, opt, (
                f"the loops also constrain the actuated joints: {total - r} more must be "
                f"passive (the structure has {freedom(len(cols) - total)}; the "
                "loops' joints: " + ", ".join(label[k] for k in order) + ")"))])
        how = f"as given ({opt})"
    else:
        plain = [k for k in order if label[k] not in sub and label[k] not in hints]
        hinted = [k for k in order if label[k] in hints]
        chosen: list[int] = []
        for k in subs + plain + hinted:
            if rank(chosen + [k]) > len(chosen):
                chosen.append(k)
            if len(chosen) == total:
                break
        how = (f"chosen by the importer ({kind.upper()} does not say which joints are "
               "actuated): from each cut joint outwards, each joint whose column raises the "
               "rank of the closure Jacobian at q = 0"
               + (", joints with " + "/".join(sorted(set(hints.values()))) + " last"
                  if hinted else "")
               + "; --actuated J1,J2,... or --passive chooses")
    chosen_names = [label[k] for k in chosen]
    act_loops = [label[k] for k in order if k not in chosen]
    kinds = [f"{c.name} ({c.type}" + (", as revolute joints " + ", ".join(
        n for n, _ in _sub_joints(c)) + " of the tree and the cut frame"
        if _sub_joints(c) else "") + ")" for c in cuts]
    note = (f"{len(cuts)} loop{'s' * (len(cuts) > 1)} closed by cut joints "
            + "; ".join(kinds) + f"; the structure has {freedom(len(cols) - total)}; "
            f"passive joints (determined by the loops) {how}: "
            + ", ".join(chosen_names) + "; the loops' other joints actuated: "
            + (", ".join(act_loops) or "none"))
    return {"passive": set(chosen_names), "note": note}
