"""URDF -> Khalil-Kleinfinger table: the serial chain of movable joints between two links.

At q = 0 every joint axis is a line in the base link's frame; frame j has z_j on axis j and
x_j on the common perpendicular of axes j and j+1 (course section 1.2.1), the valid frame
closest to the URDF link frame joint j moves (``frames.py``: the sign of x_j nearest the
link's x, the free origin and x_j of parallel axes and of the last frame the link's); frame
0 is the link carrying joint 1 when valid, else frame 1 at q = 0. The base link -> frame 0
placement becomes Z, frame n -> tip link becomes E. Links rigidly attached (fixed joints,
and branches whose joints are locked at 0) are merged into the link they ride on; their
inertia is moved to Khalil's parameters (about O_j, in frame j, first moments MS = M S_j),
and checked there (``vendor_inertias``). Numbers within 1e-13 of 0, +-pi/2, +-pi are
written exactly. A table is written only when its DGM reproduces the chain (``_self_check``).
Trees are in ``tree.py``, the reading of the file in ``read.py``, the export in
``write.py``.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ...numerics.numeric_robot import kk
from . import frames
from . import mimic as coupling
from .read import SNAP_LENGTH, Joint, Snaps, _err, as_read, parse

MOVABLE = {"revolute": 0, "continuous": 0, "prismatic": 1}
__all__ = ["chain_table", "Branches", "as_read", "to_yaml"]





_EXACT = ((0.0, 0), (math.pi / 2, "pi/2"), (-math.pi / 2, "-pi/2"), (math.pi, "pi"),
          (-math.pi, "-pi"))
# A derived angle (alpha, theta offset) within this of 0, +-pi/2, +-pi is that value: with
# the URDF's angles read exactly, what is left is floating-point noise of the construction.
_NOISE = 1e-13


def _exact(x: float) -> str | float | int:
    """The YAML value of a number: 0, pi/2, ... as exact text, 1 and -1 as integers."""
    for val, text in _EXACT:
        if x == val:
            return text
    if x in (1.0, -1.0):
        return int(x)
    # 0.39225, not 0.39225000000000004: 15 significant digits when that moves x by at
    # most two units in its last place, else every digit
    short = float(f"{float(x):.15g}")
    return short if abs(short - x) <= max(2 * np.spacing(abs(x)), 2e-16) else float(x)


def _snap(x: float, kind: str, snaps: Snaps) -> float:
    """x, or the exact value it is noise around: an angle near a multiple of pi/2, a length
    (or a matrix entry) near zero, a matrix entry near +-1."""
    if kind == "angle":
        for val, _ in _EXACT:
            if abs(x - val) <= _NOISE:
                return val
        return x
    if kind == "length":
        if x != 0 and abs(x) <= SNAP_LENGTH:
            if abs(x) > 1e-15:  # below, plain floating-point noise of the construction
                snaps.length = max(snaps.length, abs(x))
            return 0.0
        return x
    for val in (0.0, 1.0, -1.0):  # a rotation entry
        if abs(x - val) <= _NOISE:
            return val
    return x


def _chain_pose(chain: list[Joint], q: np.ndarray) -> np.ndarray:
    """Tip link in the base link's frame, straight from the URDF's joints."""
    T = np.eye(4)
    k = 0
    for j in chain:
        T = T @ j.origin
        if j.type in MOVABLE:
            a = j.axis / np.linalg.norm(j.axis)
            M = np.eye(4)
            if MOVABLE[j.type] == 0:  # Rodrigues about the unit axis a
                K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
                M[:3, :3] = np.eye(3) + math.sin(q[k]) * K + (1 - math.cos(q[k])) * K @ K
            else:
                M[:3, 3] = a * q[k]
            T = T @ M
            k += 1
    return T


class Branches(Exception):
    """The chain asked for has mimic joints whose links branch off it: the import is a
    tree's (``base``, ``tips``), with ``note`` first among its warnings (the package's
    ``import_chain`` does so, the one entry point; this module does not import the tree's)."""

    def __init__(self, base, tips: list[str], note: str):
        super().__init__(note)
        self.base, self.tips, self.note = base, tips, note


def chain_table(path, base: str | None = None, tip: str | None = None,
                 name: str | None = None, gravity=None, literal_angles: bool = False,
                 strict: bool = False) -> tuple[dict, list[str]]:
    """The table (as plain data for YAML) and warnings. ``strict``: a link's inertia
    outside the triangle inequality is refused (see :func:`vendor_inertias`).

    ``gravity``: the gravity vector in the URDF's root link (the world), default
    (0, 0, -9.81); the table gets it in frame 0 (Khalil: Vdot0 = -g)."""
    snaps = Snaps(literal=literal_angles)
    robot_name, links, joints = parse(path, snaps)
    warnings: list[str] = []
    by_child = {j.child: j for j in joints.values()}
    children: dict[str, list[Joint]] = {}
    for j in joints.values():
        children.setdefault(j.parent, []).append(j)
    roots = [n for n in links if n not in by_child]
    if base is None:
        if len(roots) != 1:
            raise _err(path, "urdf", f"several root links {roots}: choose one with --base"
                       if roots else "no root link: every link is a joint's child")
        base = roots[0]
    if base not in links:
        raise _err(path, "--base", f"no link named {base!r}")
    if tip is None:
        leaves = [n for n in links if n not in children]
        below = [n for n in leaves if base in _ancestors(n, by_child)]
        movable_leaves = sorted({n for n in below if any(
            j.type != "fixed" for j in joints_on(n, base, by_child))})
        if not movable_leaves:
            raise _err(path, "urdf", f"no movable joint below {base!r}")
        if len(movable_leaves) != 1:
            raise _err(path, "--tip", "the chain from the base branches (ends: "
                       f"{', '.join(movable_leaves)}): choose the end link with --tip")
        tip = movable_leaves[0]
    if tip not in links:
        raise _err(path, "--tip", f"no link named {tip!r}")
    if base not in _ancestors(tip, by_child):
        raise _err(path, "--tip", f"link {tip!r} is not below {base!r}")
    path_joints = joints_on(tip, base, by_child)  # base -> tip order
    for j in path_joints:  # joints off the chain are locked, whatever their type
        if j.type not in (*MOVABLE, "fixed"):
            raise _err(path, f"joint {j.name}", f"type {j.type!r} on the chain from {base} "
                       f"to {tip} cannot be modelled (symgen handles revolute, continuous, "
                       "prismatic and fixed joints)", j.where.get("joint"))
    chain_links = [base] + [j.child for j in path_joints]
    chain_names = {j.name for j in path_joints if j.type in MOVABLE}
    cps = coupling.couplings(path, joints, warnings)  # mimic joints: the mimic key
    for j in path_joints:
        if j.name in cps and cps[j.name].master not in chain_names:
            raise _err(path, f"joint {j.name}", f"follows joint {cps[j.name].master} "
                       f"(<mimic>), which is not on the chain from {base} to {tip}: making "
                       "it independent would change the robot; choose a chain with both, "
                       "or import a tree (--tips) reaching both")
    extra = coupling.extra_tips(base, [tip], joints, by_child, children, cps, _ancestors,
                                joints_on)
    if extra:  # followers of chain joints carry links that move: modelled as branches
        followers = sorted(n for n, c in cps.items() if c.master in chain_names
                           and n not in chain_names)
        raise Branches(base, extra + [tip], (
            f"mimic joints {', '.join(followers)} follow joints of the chain: the links they "
            f"carry are modelled, as branches of a tree with tips {', '.join(extra + [tip])}"))
    W, order = link_poses(base, children)
    movable = [j for j in path_joints if j.type in MOVABLE]
    if not movable:
        raise _err(path, "urdf", f"no movable joint between {base!r} and {tip!r}")
    # which Khalil link each URDF link rides on (0 = base)
    owner: dict[str, int] = {}
    k = 0
    for n, j in zip(chain_links, [None, *path_joints]):
        if j is not None and j.type in MOVABLE:
            k += 1
        owner[n] = k
    for n in order:
        if n in owner:
            continue
        j = by_child[n]
        owner[n] = owner[j.parent]
        if j.name in cps and cps[j.name].master in chain_names:
            raise _err(path, f"joint {j.name}", f"follows joint {cps[j.name].master} of the "
                       "chain (<mimic>), but the links below it also hang on joints off the "
                       "chain: import a tree (--tips) reaching them")
        if j.type != "fixed":
            warnings.append(f"joint {j.name} ({j.type}) is off the chain: locked at 0, "
                            f"link {n} merged into frame {owner[n]}")
    for j in movable:
        if links[j.child].mass is None:
            raise _err(path, f"link {j.child}", "no <inertial>: the dynamic model needs the "
                       "mass and inertia of every link moved by a joint",
                       links[j.child].where.get("link"))
    defects = link_defects(links, owner)
    # the frames: on the axis lines at q = 0, closest to the URDF's link frames
    P = [W[j.child][:3, 3] for j in movable]
    U = [W[j.child][:3, :3] @ (j.axis / np.linalg.norm(j.axis)) for j in movable]
    n = len(movable)
    size = max(1e-3, max(float(np.linalg.norm(p)) for p in P))  # the robot's, from the base
    for i in range(1, n):  # nearly parallel axes whose exact frame would be less accurate
        U[i] = frames.snap_parallel(P[i - 1], U[i - 1], P[i], U[i], size, snaps)
    F = []
    for i, j in enumerate(movable):
        succ = [(P[i + 1], U[i + 1])] if i + 1 < n else []
        F.append(frames.place_joint(W[j.child], P[i], U[i], succ,
                                    F[i - 1][:3, 0] if i else None))
    carrier = movable[0].parent  # the link joint 1 is mounted on, then the base link
    F0 = frames.place_base([W[carrier], W[base]] if carrier != base else [W[base]],
                           [(P[0], U[0])], F[0])
    far_frames(path, movable, F, P, U, warnings)
    F = [F0, *F]
    entries = []
    geometry = []  # the numbers written, for the self-check
    for i, j in enumerate(movable):
        sigma = MOVABLE[j.type]
        gamma, b, alpha, d, theta0, r0 = frames.decompose(F[i], F[i + 1], None, size, snaps)
        if abs(gamma) > 1e-9 or abs(b) > 1e-9 + 1e-13 * float(np.abs(F[i][:3, 3]).max()):
            # frame i's x axis was built on axis i + 1: only rounding is left
            raise _err(path, f"joint {j.name}", f"frame {i} needs branch parameters "
                       f"(gamma {gamma:.3g}, b {b:.3g}) in a chain: internal error, please "
                       "report it", j.where.get("joint"))
        alpha, theta0 = (_snap(v, "angle", snaps) for v in (alpha, theta0))
        d, r0 = (_snap(v, "length", snaps) for v in (d, r0))
        geometry.append((sigma, alpha, d, theta0, r0))
        entries.append(joint_entry({"j": i + 1}, j, sigma, (alpha, d, theta0, r0),
                                   _inertia(i + 1, F[i + 1], links, owner, W, j)))
        if j.name in cps:
            entries[-1]["mimic"] = coupling.table_key(cps[j.name], {m.name: k + 1 for k, m in
                                                              enumerate(movable)})
    vendor_inertias(path, links, defects, entries, strict, warnings)
    frames_out = entries
    Z = _snap_matrix(F[0], snaps)
    E = _snap_matrix(frames.rigid_inverse(F[-1]) @ W[tip], snaps)
    _self_check(path, path_joints, geometry, Z, E, snaps)
    if snaps.rounded:  # what the author-rounded angles read exactly change in the poses
        _, _, literal = parse(path)
        snaps.pose = _pose_change([literal[j.name] for j in path_joints], geometry, Z, E)
    g0 = gravity_in_frame0(base, by_child, Z, gravity, warnings)
    note = snaps.note()
    if note:
        warnings.append(note)
    table = {
        "name": name or _c_name(robot_name),
        "title": f"{robot_name} (imported from URDF, {base} to {tip})",
        "source": f"symgen import-urdf {Path(path).name} --base {base} --tip {tip}",
        "gravity": g0,
        "frames": frames_out,
        "Z": [[_exact(v) for v in row] for row in Z[:3]] + [[0, 0, 0, 1]],
        "E": [[_exact(v) for v in row] for row in E[:3]] + [[0, 0, 0, 1]],
    }
    return table, warnings


# A frame this many times the robot's size from its joint is noted: the table then carries
# lengths that large (frames.read_as_parallel has found the exact frame the more accurate).
FAR = 100.0


def far_frames(path, joints: list[Joint], F, P, U, warnings: list[str],
               partners: list[int | None] | None = None) -> None:
    """Frames whose origin is far from their joint's origin in the URDF: nearly parallel
    axes meet far away, and a Khalil-Kleinfinger frame must be on the common perpendicular,
    there. The frames are exact (frames.py) and the table well defined, but its lengths
    are large: a note per such joint. ``partners[i]``: the index of the joint whose axis
    placed frame i (default: the next, as in a chain)."""
    size = max(1e-3, max(float(np.linalg.norm(p)) for p in P))
    for i, j in enumerate(joints):
        dist = float(np.linalg.norm(F[i][:3, 3] - P[i]))
        if dist <= FAR * size:
            continue
        k = partners[i] if partners is not None else (i + 1 if i + 1 < len(joints) else None)
        if k is not None:  # the successor whose common perpendicular placed the frame
            angle = math.asin(min(1.0, float(np.linalg.norm(np.cross(U[i], U[k])))))
            why = (f"its axis and that of joint {joints[k].name} are {angle:.2g} rad from "
                   f"parallel and meet {dist:.3g} m away (the robot spans {size:.3g} m), "
                   "where its Khalil-Kleinfinger frame must be")
        else:
            why = f"its frame is {dist:.3g} m away (the robot spans {size:.3g} m)"
        warnings.append(f"joint {j.name}: {why}; the table is exact but carries lengths of "
                        f"{dist:.3g} m, so its rounding errors are about 1e-15 of that; if "
                        "the axes are meant to be parallel, write the angle exactly in the "
                        "URDF (pi/2 as 1.5707963267948966)")


def link_poses(base: str, children: dict) -> tuple[dict[str, np.ndarray], list[str]]:
    """Every link below ``base`` at q = 0, in the base link's frame, and the links in the
    order visited (parents first, siblings by joint name)."""
    W = {base: np.eye(4)}
    order = [base]
    for n in order:
        for j in sorted(children.get(n, []), key=lambda j: j.name):
            W[j.child] = W[n] @ j.origin
            order.append(j.child)
    return W, order


def joint_entry(head: dict, joint: Joint, sigma: int, kk_params, inertia: dict) -> dict:
    """A table frame for a movable URDF joint: ``head`` (j, ant, gamma, b), then the label,
    alpha, d, theta, r with the joint variable, the inertia, the limits and kv."""
    alpha, d, theta, r = kk_params
    entry = {**head, "label": joint.name, "sigma": sigma, "alpha": _exact(alpha),
             "d": _exact(d)}
    q = f"q{head['j']}"
    if sigma == 0:
        entry["theta"] = _offset(q, theta)
        entry["r"] = _exact(r)
    else:
        entry["theta"] = _exact(theta)
        entry["r"] = _offset(q, r)
    entry["inertia"] = inertia
    if joint.type != "continuous" and joint.lower is not None and joint.upper is not None \
            and joint.lower < joint.upper:
        entry["limits"] = [float(joint.lower), float(joint.upper)]
    if joint.velocity:  # 0: no limit (what export-urdf writes when the table has none)
        entry["kv"] = float(joint.velocity)
    if joint.ka:
        entry["ka"] = float(joint.ka)
    return entry


def gravity_in_frame0(base, by_child, Z, gravity, warnings) -> list:
    """Gravity in frame 0: given in the root link of the URDF (the world), not in the base
    link, which may be tilted (an arm on a torso); joints between the two are taken at 0."""
    root = ([base] + _ancestors(base, by_child))[-1]
    above = joints_on(base, root, by_child)
    R_root_base = np.eye(3)
    for j in above:
        R_root_base = R_root_base @ j.origin[:3, :3]
    if any(j.type in MOVABLE for j in above):
        warnings.append("gravity assumes the joints between the root link "
                        f"{root} and the base link {base} at 0: "
                        + ", ".join(j.name for j in above if j.type in MOVABLE))
    g_root = np.array([0.0, 0.0, -9.81] if gravity is None else gravity, dtype=float)
    g0 = (R_root_base @ Z[:3, :3]).T @ g_root
    g0 = [_exact(v) for v in (0.0 if abs(v) <= 1e-12 * np.linalg.norm(g_root) else float(v)
                              for v in g0)]
    if np.abs(R_root_base[:, 2] - [0, 0, 1]).max() > 1e-12:
        warnings.append(f"the base link {base} is tilted in the root link {root}: gravity in "
                        f"frame 0 is {g0}")
    return g0


def _snap_matrix(T: np.ndarray, snaps: Snaps) -> np.ndarray:
    out = T.copy()
    for r in range(3):
        for c in range(3):
            out[r, c] = _snap(T[r, c], "entry", snaps)
        out[r, 3] = _snap(T[r, 3], "length", snaps)
    return out


def _table_pose(geometry, Z, E, q) -> np.ndarray:
    T = Z.copy()
    for k, (sigma, alpha, d, theta0, r0) in enumerate(geometry):
        T = T @ kk(alpha=alpha, d=d, theta=theta0 + (q[k] if sigma == 0 else 0.0),
                   r=r0 + (q[k] if sigma == 1 else 0.0))
    return T @ E


def _pose_change(chain, geometry, Z, E) -> float:
    """Largest difference (position, m, and rotation entries) between the table's poses and
    the chain's at 200 random q."""
    rng = np.random.default_rng(1)
    return max(float(np.abs(_table_pose(geometry, Z, E, q) - _chain_pose(chain, q)).max())
               for q in rng.uniform(-math.pi, math.pi, (200, len(geometry))))


def _self_check(path, chain, geometry, Z, E, snaps: Snaps) -> None:
    """The table's DGM, from the numbers written, against the URDF's chain (as read) at
    random q: a table is written only when they agree to 1e-13 times the sum of the lengths
    the table multiplies (plus 1), plus the lengths dropped as noise. That is the rounding
    of either product of transforms (each factor adds a few 1e-16 of the lengths carried
    through it, 2e-14 for 50 factors), so that a failure is a construction error: relative
    to the robot's size for every robot, to the table's larger lengths where nearly
    parallel axes put a frame far away (``far_frames``)."""
    rng = np.random.default_rng(0)
    n = len(geometry)
    reach = 1.0 + sum(abs(g[2]) + abs(g[4]) for g in geometry) + np.abs(Z[:3, 3]).sum() \
        + np.abs(E[:3, 3]).sum()
    tol = 1e-13 * reach + 4 * n * (snaps.length + snaps.parallel * reach)
    worst = 0.0
    for _ in range(20):
        q = rng.uniform(-math.pi, math.pi, n)
        worst = max(worst, float(np.abs(_table_pose(geometry, Z, E, q)
                                        - _chain_pose(chain, q)).max()))
    if worst > tol:
        raise _err(path, "urdf", f"the frames built for this chain reproduce its poses only "
                   f"to {worst:.1e} (> {tol:.1e}): internal error, please report it")


def to_yaml(table: dict, warnings: list[str]) -> str:
    import yaml

    head = ["# Imported by symgen from a URDF: frames by the common perpendiculars of the joint",
            "# axes at q = 0 (Khalil-Kleinfinger), inertia about O_j in frame j."]
    head += [f"# note: {w}" for w in warnings]
    body = yaml.safe_dump(table, sort_keys=False, default_flow_style=None, width=100)
    return "\n".join(head) + "\n" + body


def _offset(q: str, x: float) -> str:
    """``q2 - pi/2``: the joint variable plus its offset at q = 0."""
    e = _exact(x)
    if e == 0:
        return q
    text = e if isinstance(e, str) else repr(e)
    return f"{q} - {text[1:]}" if text.startswith("-") else f"{q} + {text}"






def _c_name(text: str) -> str:
    out = "".join(c if c.isalnum() else "_" for c in text.lower())
    return out if out and not out[0].isdigit() else "r_" + out


def _ancestors(link, by_child):
    out = []
    while link in by_child:
        link = by_child[link].parent
        out.append(link)
    return out


def joints_on(tip, base, by_child) -> list[Joint]:
    """Joints from base to tip."""
    out = []
    n = tip
    while n != base and n in by_child:
        out.append(by_child[n])
        n = by_child[n].parent
    return out[::-1] if n == base else []


def link_defects(links, owner: dict[str, int], base_counts: bool = False
                 ) -> dict[int, list[tuple[str, str, list[float]]]]:
    """The links the table uses (``owner``: link -> frame) whose inertia about their centre
    of mass is unphysical (symgen.description.physical.inertia_defect: not positive
    semidefinite, or outside the triangle inequality), by frame: [(link, kind, principal
    moments)]. The links of frame 0 count only when the base floats (``base_counts``: the
    table then has their inertia)."""
    from ...description.physical import inertia_defect

    out: dict[int, list] = {}
    for name, k in sorted(owner.items(), key=lambda item: links[item[0]].where["link"]):
        link = links[name]
        if not link.mass or (k == 0 and not base_counts):
            continue
        defect = inertia_defect(link.inertia, max(1.0, float(np.abs(link.inertia).max())))
        if defect is not None:
            out.setdefault(k, []).append((name, *defect))
    return out


def vendor_inertias(path, links, defects: dict, entries: list[dict], strict: bool,
                    warnings: list[str]) -> None:
    """Vendors' inertias that are not physical (Pinocchio reads them: a public xArm6's
    link3, the Mini Cheetah's thighs, the Allegro hand's links), checked where a table's
    are, on the frames they go into (``entries``, with {"j": 0, "inertia": ...} for a
    floating base), and named at their URDF line. A frame outside the triangle inequality
    is kept with ``inertia_check: warn`` (``base_inertia_check`` for the base) and a
    warning, or refused with ``strict`` (import-urdf --strict), as a table is; a frame not
    positive semidefinite is refused (the mass matrix needs it); a link whose frame is
    physical once merged with the others is a warning."""
    from ...description.errors import Problem
    from ...description.physical import body_defect
    from .read import URDFError

    problems = []
    for entry in entries:
        bad = defects.get(entry["j"])
        if not bad:
            continue
        frame_defect = body_defect(entry["inertia"])
        for name, kind, lam in bad:
            line, col = links[name].where.get("inertia", links[name].where["link"])
            text = ", ".join(f"{x:.6g}" for x in lam)
            what = (f"inertial inertia: principal moments {text} (kg m^2) violate the "
                    "triangle inequality (the largest exceeds the sum of the other two)"
                    if kind == "triangle" else f"inertial inertia: not positive semidefinite "
                    f"(principal moments {text} kg m^2)")
            where = f"frame {entry['j']}" if entry["j"] else "the base"
            if frame_defect is None:
                warnings.append(f"{path}:{line}:{col}: link {name}: warning: {what}; merged "
                                f"into {where}, whose inertia is physical")
            elif frame_defect[0] == "triangle" and not strict:
                warnings.append(f"{path}:{line}:{col}: link {name}: warning: {what}; imported "
                                f"as the URDF gives it (Pinocchio reads it), {where} marked "
                                "inertia_check: warn (import-urdf --strict refuses it)")
            elif frame_defect[0] == "triangle":
                problems.append(Problem(str(path), line, col, f"link {name}", f"{what}; "
                                        "import-urdf without --strict imports it with a "
                                        "warning"))
            else:
                problems.append(Problem(str(path), line, col, f"link {name}", f"{what}: "
                                        f"{where}, which holds it, is not positive "
                                        "semidefinite either, and the mass matrix needs it"))
        if frame_defect is not None and frame_defect[0] == "triangle" and not strict \
                and entry["j"]:
            items = list(entry.items())
            at = [k for k, _ in items].index("inertia") + 1
            entry.clear()
            entry.update(items[:at] + [("inertia_check", "warn")] + items[at:])
    if problems:
        raise URDFError(problems)


def _inertia(k, Fk, links, owner, W, joint) -> dict:
    J = np.zeros((3, 3))
    ms = np.zeros(3)
    m = 0.0
    inv = np.linalg.inv(Fk)
    for name, o in sorted(owner.items()):
        if o != k:
            continue
        link = links[name]
        if link.mass is None:
            continue
        T = inv @ W[name] @ link.com
        R, c = T[:3, :3], T[:3, 3]
        Ic = R @ link.inertia @ R.T
        J += Ic + link.mass * (c @ c * np.eye(3) - np.outer(c, c))
        ms += link.mass * c
        m += link.mass
    out = {"XX": J[0, 0], "XY": J[0, 1], "XZ": J[0, 2], "YY": J[1, 1], "YZ": J[1, 2],
           "ZZ": J[2, 2], "MX": ms[0], "MY": ms[1], "MZ": ms[2], "M": m}
    if joint is not None:  # None: the base link of a floating robot, which has no joint
        out.update(IA=joint.rotor_inertia, FS=joint.friction, FV=joint.damping)
    return {key: (0 if abs(v) < 1e-12 else float(v)) for key, v in out.items()}
