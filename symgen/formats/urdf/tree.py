"""URDF trees -> Khalil-Kleinfinger tables (``symgen import-urdf --tips A,B,...``).

The subtree of movable joints spanned by the paths from the base link to the tips is
numbered depth first, branch by branch in the order of the tips, so that ant(j) < j. At
q = 0 every joint axis is a line in the base link's frame. Frame j has z_j on axis j and x_j
on the common perpendicular of axis j and the axis of one successor (the one the URDF link
frame fits, else the first), the valid frame closest to the link frame (``frames.py``, as
for a chain). Every other successor k is placed through an intermediate frame i' of frame
i, Rot(z_i, gamma) Trans(z_i, b), whose x axis is the common perpendicular of z_i and z_k
(Khalil and Kleinfinger's branch parameters, Khalil & Dombre section 7.2;
``frames.decompose``). A tip gets a fixed frame (sigma = 2), placed the same way and
carrying the tip link, unless the tip is its last joint's own link and that joint's frame
is the link frame. Frame 0 is the link carrying the first joints when valid, else frame 1
at q = 0, or for a floating base the base link's frame; the base link -> frame 0 placement
is Z. Links off the subtree are locked at 0 and merged into the link they ride on.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ...description.physical import body_defect
from ...numerics.numeric_robot import kk
from . import chain as U
from . import frames
from . import mimic as M
from . import read as R


def _snapped(params, snaps: R.Snaps) -> tuple[float, ...]:
    """(gamma, b, alpha, d, theta, r) with the angles and lengths that are noise around 0,
    +-pi/2, +-pi written exactly."""
    gamma, b, alpha, d, theta, r = params
    return (U._snap(gamma, "angle", snaps), U._snap(b, "length", snaps),
            U._snap(alpha, "angle", snaps), U._snap(d, "length", snaps),
            U._snap(theta, "angle", snaps), U._snap(r, "length", snaps))


def import_tree(path, base: str | None, tips: list[str] | None, name: str | None = None,
                gravity=None, literal_angles: bool = False, floating: bool = False,
                strict: bool = False) -> tuple[dict, list[str]]:
    """The table of the subtree spanned by ``tips`` (None: every movable joint below the
    base) and warnings. ``floating``: the base link floats (``base: floating``); frame 0 is
    then the base link's own frame (no Z: the base's velocity is given in it), every frame
    on the base is placed from it with gamma and b, the base link's inertia (and that of the
    links fixed to it) is ``base_inertia``, and gravity is the world's. ``strict``: a link's
    inertia outside the triangle inequality is refused (``chain.vendor_inertias``)."""
    snaps = R.Snaps(literal=literal_angles)
    robot_name, links, joints = R.parse(path, snaps)
    warnings: list[str] = []
    by_child = {j.child: j for j in joints.values()}
    children: dict[str, list] = {}
    for j in joints.values():
        children.setdefault(j.parent, []).append(j)
    roots = [n for n in links if n not in by_child]
    if base is None:
        if len(roots) != 1:
            raise R._err(path, "urdf", f"several root links {roots}: choose one with --base"
                         if roots else "no root link: every link is a joint's child")
        base = roots[0]
    if base not in links:
        raise R._err(path, "--base", f"no link named {base!r}")
    if tips is None:  # --tree: the leaves below the base reached through a movable joint
        leaves = [n for n in links if n not in children and base in U._ancestors(n, by_child)]
        tips = [n for n in leaves if any(j.type != "fixed" for j in
                                         U.joints_on(n, base, by_child))]
        # a leaf whose movable joints all lie on another leaf's path adds nothing
        sets = {t: {j.name for j in U.joints_on(t, base, by_child) if j.type != "fixed"}
                for t in tips}
        tips = [t for t in tips if not any(sets[t] < sets[o] for o in tips if o != t)]
        seen: set = set()
        unique = []
        for t in tips:  # in the order of the file's links
            key = frozenset(sets[t])
            if key not in seen:
                seen.add(key)
                unique.append(t)
        tips = unique
        if not tips:
            raise R._err(path, "urdf", f"no movable joint below {base!r}: nothing to model "
                         "(a table has at least one joint)", links[base].where.get("link"))
    for t in tips:
        if t not in links:
            raise R._err(path, "--tips", f"no link named {t!r}")
        if base not in U._ancestors(t, by_child):
            raise R._err(path, "--tips", f"link {t!r} is not below {base!r}")
    # mimic joints: those off the tips' paths that follow a joint on them are modelled
    # with the links they carry, as branches to the leaves below them (``mimic``)
    cps = M.couplings(path, joints, warnings)
    tips = M.extra_tips(base, tips, joints, by_child, children, cps, U._ancestors,
                        U.joints_on) + tips
    paths = {t: U.joints_on(t, base, by_child) for t in tips}
    used = {j.name for t in tips for j in paths[t] if j.type != "fixed"}
    if floating:  # said at the URDF's joint, not at the table that would be written
        for name in sorted(set(cps) & used, key=lambda n: joints[n].where.get("joint", (0, 0))):
            raise R._err(path, f"joint {name}", f"follows joint {cps[name].master} (<mimic>): "
                         "mimic joints on a floating base are not supported: import the "
                         "coupled joints' subtree on a fixed base (--base, --tips), or without "
                         "--floating", joints[name].where.get("joint"))
    for t in tips:
        for j in paths[t]:
            if j.type not in (*U.MOVABLE, "fixed"):
                raise R._err(path, f"joint {j.name}", f"type {j.type!r} on the path from "
                             f"{base} to {t} cannot be modelled (symgen handles revolute, "
                             "continuous, prismatic and fixed joints)", j.where.get("joint"))
            if j.name in cps and cps[j.name].master not in used:
                raise R._err(path, f"joint {j.name}", f"follows joint {cps[j.name].master} "
                             "(<mimic>), which is not on the tree: add a tip below "
                             f"{cps[j.name].master} (--tips), or choose tips without "
                             f"{j.name}")
    movable_of_tip = {t: [j for j in paths[t] if j.type in U.MOVABLE] for t in tips}
    for t in tips:
        if not movable_of_tip[t]:
            raise R._err(path, "--tips", f"no movable joint between {base!r} and {t!r}")
        others = [o for o in tips if o != t and set(j.name for j in movable_of_tip[t])
                  >= set(j.name for j in movable_of_tip[o])]
        if others:
            raise R._err(path, "--tips", f"{others[0]!r} is on the way to {t!r}: give the "
                         "ends of the branches")
    # the joint tree: each used joint's nearest used ancestor, children in the tips' order
    parent: dict[str, str | None] = {}
    kids: dict[str | None, list[str]] = {None: []}
    for t in tips:
        prev = None
        for j in movable_of_tip[t]:
            if j.name not in parent:
                parent[j.name] = prev
                kids.setdefault(prev, []).append(j.name)
                kids.setdefault(j.name, [])
            prev = j.name
    order: list[str] = []

    def visit(node):
        for c in kids.get(node, []):
            order.append(c)
            visit(c)

    visit(None)
    number = {jn: k + 1 for k, jn in enumerate(order)}
    W, queue = U.link_poses(base, children)
    # which frame each link rides on (0 = base)
    owner: dict[str, int] = {base: 0}
    for n in queue[1:]:
        j = by_child[n]
        if j.name in number:
            owner[n] = number[j.name]
            continue
        owner[n] = owner.get(j.parent, 0)
        if j.name in cps and cps[j.name].master in used:
            raise R._err(path, f"joint {j.name}", f"follows joint {cps[j.name].master} of "
                         "the tree (<mimic>), but the links below it also hang on joints "
                         "off the tree: add a tip below it (--tips)")
        if j.type != "fixed":
            warnings.append(f"joint {j.name} ({j.type}) is off the tree: locked at 0, link "
                            f"{n} merged into frame {owner[n]}")
    for jn in order:
        if links[joints[jn].child].mass is None:
            raise R._err(path, f"link {joints[jn].child}", "no <inertial>: the dynamic model "
                         "needs the mass and inertia of every link moved by a joint",
                         links[joints[jn].child].where.get("link"))
    # the frames: on the axis lines at q = 0, closest to the URDF's link frames; x_k on the
    # common perpendicular with a successor (the one the link frame fits, else the first)
    P = {jn: W[joints[jn].child][:3, 3] for jn in order}
    Uz = {jn: W[joints[jn].child][:3, :3] @ (joints[jn].axis / np.linalg.norm(
        joints[jn].axis)) for jn in order}
    size = max(1e-3, max(float(np.linalg.norm(p)) for p in P.values()))
    for jn in order:  # nearly parallel axes whose exact frame would be less accurate
        if parent[jn]:
            Uz[jn] = frames.snap_parallel(P[parent[jn]], Uz[parent[jn]], P[jn], Uz[jn], size,
                                          snaps)
    F: dict[int, np.ndarray] = {}
    for jn in order:
        ant = number[parent[jn]] if parent[jn] else 0
        F[number[jn]] = frames.place_joint(W[joints[jn].child], P[jn], Uz[jn],
                                           [(P[c], Uz[c]) for c in kids[jn]],
                                           F[ant][:3, 0] if ant in F else None)
    if floating:
        F[0] = np.eye(4)  # the base link's frame
    else:
        carriers = {joints[jn].parent for jn in kids[None]}
        guides = [W[c] for c in carriers if c != base and len(carriers) == 1] + [W[base]]
        F[0] = frames.place_base(guides, [(P[c], Uz[c]) for c in kids[None]],
                                 F[number[kids[None][0]]])
    U.far_frames(path, [joints[jn] for jn in order], [F[number[jn]] for jn in order],
                 [P[jn] for jn in order], [Uz[jn] for jn in order], warnings,
                 [number[kids[jn][0]] - 1 if kids[jn] else None for jn in order])
    # a fixed frame at every tip whose link is not the frame of its last joint: it carries
    # the tip link and what is fixed to it
    tip_frame: dict[str, int] = {}
    fixed: list[str] = []
    for t in tips:
        last = movable_of_tip[t][-1]
        k = number[last.name]
        scale = 1.0 + float(np.abs(W[t][:3, 3]).max())
        if last.child == t and np.abs(F[k][:3, :3] - W[t][:3, :3]).max() <= 1e-12 \
                and np.abs(F[k][:3, 3] - W[t][:3, 3]).max() <= frames.VALID * scale:
            tip_frame[t] = k
            continue
        fixed.append(t)
        tip_frame[t] = len(order) + len(fixed)
        F[tip_frame[t]] = W[t]
        for n in queue:
            if n == t or t in U._ancestors(n, by_child):
                owner[n] = tip_frame[t]
    defects = U.link_defects(links, owner, base_counts=floating)
    geometry: dict[int, tuple] = {}
    entries: list[dict] = []
    for jn in order:
        k, j = number[jn], joints[jn]
        ant = number[parent[jn]] if parent[jn] else 0
        gamma, b, alpha, d, theta, r = _snapped(frames.decompose(F[ant], F[k], j.hints, size,
                                                                 snaps), snaps)
        sigma = U.MOVABLE[j.type]
        geometry[k] = (ant, sigma, gamma, b, alpha, d, theta, r)
        head: dict = {"j": k, "ant": ant}
        if gamma or b:
            head.update(gamma=U._exact(gamma), b=U._exact(b))
        entry = U.joint_entry(head, j, sigma, (alpha, d, theta, r),
                              U._inertia(k, F[k], links, owner, W, j))
        if jn in cps:
            entry["mimic"] = M.table_key(cps[jn], number)
        entries.append(entry)
    for t in fixed:
        k, ant = tip_frame[t], number[movable_of_tip[t][-1].name]
        hints = by_child[t].hints if by_child[t].type == "fixed" else {}
        gamma, b, alpha, d, theta, r = _snapped(frames.decompose(F[ant], W[t], hints, size,
                                                                 snaps), snaps)
        geometry[k] = (ant, 2, gamma, b, alpha, d, theta, r)
        entry = {"j": k, "ant": ant, "label": t, "sigma": 2}
        if gamma or b:
            entry.update(gamma=U._exact(gamma), b=U._exact(b))
        entry.update(alpha=U._exact(alpha), d=U._exact(d), theta=U._exact(theta),
                     r=U._exact(r))
        body = U._inertia(k, F[k], links, owner, W, None)
        entry["inertia"] = {**body, "IA": 0, "FS": 0, "FV": 0}
        entries.append(entry)
    for k, (ant, _, _, b, *_rest) in sorted(geometry.items()):  # far branch frames
        if abs(b) > U.FAR * size:
            angle = float(np.linalg.norm(np.cross(F[ant][:3, 2], F[k][:3, 2])))
            who = next((jn for jn in order if number[jn] == k), None) or f"frame {k}"
            warnings.append(f"joint {who}: placed from frame {ant} through an intermediate "
                            f"frame {abs(b):.3g} m away (b), where the common perpendicular "
                            f"is: its axis is {angle:.2g} rad from parallel to z_{ant}; the "
                            "table is exact but carries lengths that large, so its rounding "
                            "errors are about 1e-15 of them")
    body = U._inertia(0, F[0], links, owner, W, None)
    body = {k: body[k] for k in ("XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ", "M")}
    U.vendor_inertias(path, links, defects, entries + ([{"j": 0, "inertia": body}]
                                                       if floating else []), strict, warnings)
    Z = U._snap_matrix(F[0], snaps)
    _self_check_tree(path, tips, paths, geometry, Z, tip_frame, snaps)
    if snaps.rounded:  # what the author-rounded angles read exactly change in the poses
        _, _, literal = R.parse(path)
        snaps.pose = _self_check_tree(path, tips, {t: [literal[j.name] for j in paths[t]]
                                                   for t in tips}, geometry, Z, tip_frame,
                                      snaps, check=False)
    if floating:  # gravity in the world, the base's orientation an input of the models
        g0 = [U._exact(float(v)) for v in (gravity if gravity is not None
                                             else (0.0, 0.0, -9.81))]
    else:
        g0 = U.gravity_in_frame0(base, by_child, Z, gravity, warnings)
    note = snaps.note()
    if note:
        warnings.append(note)
    table = {
        "name": name or U._c_name(robot_name),
        "title": f"{robot_name} (imported from URDF, {base} to {', '.join(tips)})",
        "source": f"symgen import-urdf {Path(path).name} --base {base} --tips "
                  f"{','.join(tips)}",
        "gravity": g0,
        "frames": entries,
        "Z": [[U._exact(v) for v in row] for row in Z[:3]] + [[0, 0, 0, 1]],
    }
    if floating:
        del table["Z"]
        check = ({"base_inertia_check": "warn"} if not strict and body_defect(body) is not None
                 and body_defect(body)[0] == "triangle" else {})
        table = {**{k: v for k, v in table.items() if k != "frames"}, "base": "floating",
                 "base_inertia": body, **check, "frames": entries}
        table["source"] += " --floating"
    return table, warnings


def _tree_pose(geometry, Z, q_of, upto: int) -> np.ndarray:
    """0T_upto of the table (through Z), with joint k at q_of[k]."""
    chain = []
    k = upto
    while k != 0:
        chain.append(k)
        k = geometry[k][0]
    T = Z.copy()
    for k in reversed(chain):
        ant, sigma, gamma, b, alpha, d, theta, r = geometry[k]
        qk = q_of.get(k, 0.0)
        T = T @ kk(gamma=gamma, b=b, alpha=alpha, d=d,
                     theta=theta + (qk if sigma == 0 else 0.0),
                     r=r + (qk if sigma == 1 else 0.0))
    return T


def _self_check_tree(path, tips, paths, geometry, Z, tip_frame, snaps: R.Snaps,
                     check: bool = True) -> float:
    """The table's pose of every tip (its fixed frame, or the frame of its last joint)
    against the URDF's chain to that tip at random q: to the rounding of both products
    (``check``, as chain._self_check), or the largest difference."""
    rng = np.random.default_rng(0)
    n = sum(1 for g in geometry.values() if g[1] != 2)
    reach = 1.0 + sum(abs(g[3]) + abs(g[5]) + abs(g[7]) for g in geometry.values()) \
        + float(np.abs(Z[:3, 3]).sum())
    tol = 1e-13 * reach + 4 * n * (snaps.length + snaps.parallel * reach)
    worst = 0.0
    for _ in range(20):
        qv = rng.uniform(-math.pi, math.pi, n + 1)
        q_of = {k: qv[k] for k in range(1, n + 1)}
        for t in tips:
            chain = paths[t]
            got = _tree_pose(geometry, Z, q_of, tip_frame[t])
            ks = _branch(geometry, tip_frame[t])
            qs = np.array([q_of[k] for k in ks if geometry[k][1] != 2])
            worst = max(worst, float(np.abs(got - U._chain_pose(chain, qs)).max()))
    if check and worst > tol:
        raise R._err(path, "urdf", f"the frames built for this tree reproduce its poses only "
                     f"to {worst:.1e} (> {tol:.1e}): internal error, please report it")
    return worst


def _branch(geometry, k: int) -> list[int]:
    """The frames from the base to frame k, in order."""
    out = []
    while k != 0:
        out.append(k)
        k = geometry[k][0]
    return out[::-1]
