"""URDF <-> Khalil-Kleinfinger tables.

Import (``symgen import-urdf``): the serial chain of movable joints between two links
becomes a table. At q = 0 every joint axis is a line in the base link's frame; frame j is
placed with z_j on axis j and x_j along the common perpendicular of axes j and j+1 (course
section 1.2.1): through the intersection point for intersecting axes (x_j = z_j x z_j+1),
with r_j = 0 for parallel axes, x_n = x_n-1 for the last frame, frame 0 = frame 1 at q = 0.
The base link -> frame 0 placement becomes Z, frame n -> tip link becomes E. Links rigidly
attached (fixed joints, and branches whose joints are locked at 0) are merged into the link
they ride on; their inertia is moved to Khalil's parameters (about O_j, in frame j, first
moments MS = M S_j). Numbers within 1e-12 of 0, +-pi/2, +-pi are written exactly.

Export (``symgen export-urdf``): one URDF link per frame, frames as link frames.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .errors import Problem, TableError
from .numeric import kk


class URDFError(TableError):
    pass


def _err(path, what, message):
    return URDFError([Problem(str(path), 1, 1, what, message)])


def _rpy(r, p, y):
    cr, sr, cp, sp_, cy, sy = (math.cos(r), math.sin(r), math.cos(p), math.sin(p),
                               math.cos(y), math.sin(y))
    return np.array([[cy * cp, cy * sp_ * sr - sy * cr, cy * sp_ * cr + sy * sr],
                     [sy * cp, sy * sp_ * sr + cy * cr, sy * sp_ * cr - cy * sr],
                     [-sp_, cp * sr, cp * cr]])


# An angle of the URDF within this of a multiple of pi/2 is read as that multiple whatever
# the digits written (3.1415926535849 for pi): its effect on a pose is below SNAP_ANGLE
# times the arm's reach, within the 1e-11 the import keeps against the URDF.
SNAP_ANGLE = 1e-11
# An angle written with at least this many decimals that is a multiple of pi/2 rounded at
# those decimals (1.5708, 3.1416, -1.571) is the author's rounding of it, read exactly too
# (unless import-urdf --literal-angles); the poses then differ from the file's literal
# numbers by the amount the table's note gives.
ROUNDED_DECIMALS = 3
# A length below this (m) is rounding noise of a frame computation and is written as 0.
SNAP_LENGTH = 1e-11


@dataclass
class Snaps:
    """What reading numbers as exact changed, for the table's comments."""

    angle: float = 0.0  # largest change of an angle within SNAP_ANGLE
    length: float = 0.0
    rounded: float = 0.0  # largest change of an author-rounded angle (1.5708 -> pi/2)
    literal: bool = False  # --literal-angles: keep author-rounded angles as written
    pose: float = 0.0  # measured effect of the rounded ones on the tool pose (m)

    def note(self) -> str | None:
        parts = ([f"angles moved by at most {self.angle:.1e} rad (to multiples of pi/2)"]
                 if self.angle else [])
        parts += [f"lengths by at most {self.length:.1e} m (to 0)"] if self.length else []
        out = "numbers read as exact: " + ", ".join(parts) if parts else ""
        if self.rounded:
            out += ("; " if out else "") + (
                f"angles the URDF rounds (1.5708 for pi/2) read as multiples of pi/2, "
                f"changed by up to {self.rounded:.1e} rad: the tool pose differs from the "
                f"file's literal numbers by up to {self.pose:.1e} m (import-urdf "
                "--literal-angles keeps them)")
        return out or None


def _decimals(text: str) -> int:
    """Digits written after the decimal point (0 for exponent forms)."""
    t = text.strip().lstrip("+-")
    if "e" in t.lower() or "." not in t:
        return 0
    return len(t.split(".", 1)[1])


def _snap_angle(x: float, snaps: Snaps | None = None, text: str | None = None) -> float:
    k = round(x / (math.pi / 2))
    exact = k * (math.pi / 2)
    if x == exact:
        return x
    if abs(x - exact) <= SNAP_ANGLE:
        if snaps is not None and abs(x - exact) > 1e-14:  # below: a double's last digits
            snaps.angle = max(snaps.angle, abs(x - exact))
        return exact
    if text is not None and snaps is not None and not snaps.literal:
        dec = _decimals(text)
        if dec >= ROUNDED_DECIMALS and abs(x - exact) <= 0.5 * 10.0 ** -dec * (1 + 1e-9):
            snaps.rounded = max(snaps.rounded, abs(x - exact))
            return exact
    return x


def _origin(el, snaps: Snaps | None = None) -> np.ndarray:
    T = np.eye(4)
    if el is None:
        return T
    xyz = [float(v) for v in el.get("xyz", "0 0 0").split()]
    rpy = [_snap_angle(float(v), snaps, v) for v in el.get("rpy", "0 0 0").split()]
    T[:3, :3] = _rpy(*rpy)
    T[:3, 3] = xyz
    return T


@dataclass
class Link:
    name: str
    mass: float | None = None
    com: np.ndarray = field(default_factory=lambda: np.eye(4))
    inertia: np.ndarray = field(default_factory=lambda: np.zeros((3, 3)))


@dataclass
class Joint:
    name: str
    type: str
    parent: str
    child: str
    origin: np.ndarray
    axis: np.ndarray
    lower: float | None = None
    upper: float | None = None
    velocity: float | None = None
    damping: float = 0.0
    friction: float = 0.0
    mimic: str | None = None  # the joint this one follows (q = k q_master + c)
    rotor_inertia: float = 0.0  # IA, from symgen's own <symgen rotor_inertia=".."/>


def as_read(path: str | Path, literal_angles: bool = False) -> str:
    """The URDF's text with every rpy angle as import-urdf reads it (author-rounded
    multiples of pi/2 exact): a reference for other tools (Pinocchio) on the same numbers."""
    tree = ET.parse(path)
    snaps = Snaps(literal=literal_angles)
    for el in tree.iter("origin"):
        if el.get("rpy"):
            el.set("rpy", " ".join(repr(_snap_angle(float(v), snaps, v))
                                   for v in el.get("rpy").split()))
    return ET.tostring(tree.getroot(), encoding="unicode")


def parse(path: str | Path, snaps: Snaps | None = None
          ) -> tuple[str, dict[str, Link], dict[str, Joint]]:
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as exc:
        raise _err(path, "urdf", f"cannot read: {exc}") from None
    links, joints = {}, {}
    for el in root.findall("link"):
        link = Link(el.get("name"))
        inertial = el.find("inertial")
        if inertial is not None:
            link.mass = float(inertial.find("mass").get("value"))
            link.com = _origin(inertial.find("origin"), snaps)
            i = inertial.find("inertia")
            g = {k: float(i.get(k, 0)) for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")}
            link.inertia = np.array([[g["ixx"], g["ixy"], g["ixz"]],
                                     [g["ixy"], g["iyy"], g["iyz"]],
                                     [g["ixz"], g["iyz"], g["izz"]]])
        links[link.name] = link
    for el in root.findall("joint"):
        axis = el.find("axis")
        limit = el.find("limit")
        dyn = el.find("dynamics")
        j = Joint(
            name=el.get("name"), type=el.get("type"), parent=el.find("parent").get("link"),
            child=el.find("child").get("link"), origin=_origin(el.find("origin"), snaps),
            axis=np.array([float(v) for v in (axis.get("xyz") if axis is not None
                                              else "1 0 0").split()]),
        )
        if limit is not None:
            j.lower = float(limit.get("lower")) if limit.get("lower") else None
            j.upper = float(limit.get("upper")) if limit.get("upper") else None
            j.velocity = float(limit.get("velocity")) if limit.get("velocity") else None
        if dyn is not None:
            j.damping = float(dyn.get("damping", 0) or 0)
            j.friction = float(dyn.get("friction", 0) or 0)
        mimic = el.find("mimic")
        if mimic is not None:
            j.mimic = mimic.get("joint")
        extra = el.find("symgen")  # written by export-urdf; other URDF readers ignore it
        if extra is not None and extra.get("rotor_inertia"):
            j.rotor_inertia = float(extra.get("rotor_inertia"))
        joints[j.name] = j
    return root.get("name", Path(path).stem), links, joints


MOVABLE = {"revolute": 0, "continuous": 0, "prismatic": 1}


def _closest(p1, u1, p2, u2):
    """Closest points of two lines; (None, None) if parallel."""
    w = p1 - p2
    b = u1 @ u2
    den = 1 - b * b
    if den < 1e-12:
        return None, None
    d, e = u1 @ w, u2 @ w
    s = (b * e - d) / den
    t = (e - b * d) / den
    return p1 + s * u1, p2 + t * u2


def common_normal(p1, z1, p2, z2):
    """(foot on line 1, unit x, foot on line 2) of the common perpendicular of two lines,
    or None when they are parallel. x is exactly +-z1 x z2, well conditioned however close
    the lines pass; the feet give only its sign (towards line 2), and none when the lines
    (nearly) meet."""
    a, b = _closest(p1, z1, p2, z2)
    if a is None:
        return None
    c = np.cross(z1, z2)
    x = c / np.linalg.norm(c)
    if (b - a) @ x < -SNAP_LENGTH:
        x = -x
    return a, x, b


def _frame(origin, z, x):
    y = np.cross(z, x)
    T = np.eye(4)
    T[:3, 0], T[:3, 1], T[:3, 2], T[:3, 3] = x, y, z, origin
    return T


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


def import_chain(path, base: str | None = None, tip: str | None = None,
                 name: str | None = None, gravity=None, literal_angles: bool = False
                 ) -> tuple[dict, list[str]]:
    """The table (as plain data for YAML) and warnings.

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
            raise _err(path, "urdf", f"several root links {roots}: choose one with --base")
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
                       "prismatic and fixed joints)")
        if j.mimic is not None:
            raise _err(path, f"joint {j.name}", f"follows joint {j.mimic} (<mimic>): coupled "
                       "joints are not modelled, and making it independent would change the "
                       "robot; choose a chain without it (--base/--tip)")
    chain_links = [base] + [j.child for j in path_joints]
    chain_names = {j.name for j in path_joints if j.type in MOVABLE}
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
        if j.mimic in chain_names:
            raise _err(path, f"joint {j.name}", f"follows joint {j.mimic} of the chain "
                       "(<mimic>): the link it carries moves with that joint, which symgen "
                       "does not model; choose a chain without it")
        if j.type != "fixed":
            warnings.append(f"joint {j.name} ({j.type}) is off the chain: locked at 0, "
                            f"link {n} merged into frame {owner[n]}")
    for j in movable:
        if links[j.child].mass is None:
            raise _err(path, f"link {j.child}", "no <inertial>: the dynamic model needs the "
                       "mass and inertia of every link moved by a joint")
    # axis lines at q = 0
    P = [W[j.child][:3, 3] for j in movable]
    U = []
    for j in movable:
        a = j.axis / np.linalg.norm(j.axis)
        U.append(W[j.child][:3, :3] @ a)
    n = len(movable)
    F = []
    x_prev = None
    for i in range(n):
        z = U[i]
        if i + 1 < n:
            normal = common_normal(P[i], z, P[i + 1], U[i + 1])
            if normal is None:  # parallel: O_i at the foot of x_(i-1), r_i = 0
                o = P[i] if i == 0 else _foot(F[i - 1], P[i], z)
                v = (P[i + 1] - o) - ((P[i + 1] - o) @ z) * z
                x = v / np.linalg.norm(v) if np.linalg.norm(v) > SNAP_LENGTH else \
                    (x_prev if x_prev is not None else _any_perp(z))
            else:
                o, x, _ = normal
        else:
            o = _foot(F[i - 1], P[i], z) if i > 0 else P[i]
            x = x_prev if x_prev is not None else _any_perp(z)
            x = x - (x @ z) * z
            x = x / np.linalg.norm(x)
        F.append(_frame(o, z, x))
        x_prev = x
    frames = []
    geometry = []  # the numbers written, for the self-check
    for i, j in enumerate(movable):
        sigma = MOVABLE[j.type]
        if i == 0:
            alpha = d = theta0 = r0 = 0.0
        else:
            M = np.linalg.inv(F[i - 1]) @ F[i]
            alpha = _snap(math.atan2(-M[1, 2], M[2, 2]), "angle", snaps)
            theta0 = _snap(math.atan2(-M[0, 1], M[0, 0]), "angle", snaps)
            d = _snap(M[0, 3], "length", snaps)
            r0 = _snap(-M[1, 3] * math.sin(alpha) + M[2, 3] * math.cos(alpha), "length", snaps)
        geometry.append((sigma, alpha, d, theta0, r0))
        frames.append(joint_entry({"j": i + 1}, j, sigma, (alpha, d, theta0, r0),
                                  _inertia(i + 1, F[i], links, owner, W, j)))
    Z = _snap_matrix(F[0], snaps)
    E = _snap_matrix(np.linalg.inv(F[-1]) @ W[tip], snaps)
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
        "frames": frames,
        "Z": [[_exact(v) for v in row] for row in Z[:3]] + [[0, 0, 0, 1]],
        "E": [[_exact(v) for v in row] for row in E[:3]] + [[0, 0, 0, 1]],
    }
    return table, warnings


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
    if joint.velocity:
        entry["kv"] = float(joint.velocity)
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
    random q: a table is written only when they agree to 1e-13 (plus the lengths dropped as
    noise)."""
    rng = np.random.default_rng(0)
    n = len(geometry)
    reach = 1.0 + sum(abs(g[2]) + abs(g[4]) for g in geometry) + np.abs(Z[:3, 3]).sum() \
        + np.abs(E[:3, 3]).sum()
    tol = 1e-13 * reach + 4 * n * snaps.length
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


def _foot(Fprev, p, z):
    """Where x of the previous frame meets the line (p, z)."""
    o, x = Fprev[:3, 3], Fprev[:3, 0]
    a, b = _closest(o, x, p, z)
    if a is None:
        return p
    return b


def _any_perp(z):
    v = np.cross(z, [1.0, 0, 0])
    if np.linalg.norm(v) < 1e-6:
        v = np.cross(z, [0, 1.0, 0])
    return v / np.linalg.norm(v)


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


def export(robot, path: str | Path, values: dict[str, float] | None = None) -> list[str]:
    """Write a URDF with one link per frame; returns notes for the user.

    Every symbol needs a number: the table's constants, then ``values`` (symbol name ->
    number) for symbolic lengths, inertial parameters and gravity. Z becomes a fixed joint
    from a ``world`` link, E a fixed joint to a ``tool`` link, the rotor inertia IA an element
    ``<symgen rotor_inertia=".."/>`` of the joint (ignored by other URDF readers), so that
    ``import-urdf --tip tool`` gives back every model of the table."""
    import sympy as sp

    from .transforms import kk_matrix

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
        if f.sigma != 2:
            ET.SubElement(joint, "axis", xyz="0 0 1")
            lim = {"effort": "100", "velocity": repr(float(f.kv or 10.0))}
            if f.limits:
                lim.update(lower=repr(float(f.limits[0])), upper=repr(float(f.limits[1])))
            ET.SubElement(joint, "limit", **lim)
            if p["FV"] or p["FS"]:
                ET.SubElement(joint, "dynamics", damping=repr(float(p["FV"])),
                              friction=repr(float(p["FS"])))
            if p["IA"]:
                ET.SubElement(joint, "symgen", rotor_inertia=repr(float(p["IA"])))
    if robot.E is not None:
        E = np.array(sp.Matrix(robot.E).subs(values), dtype=float)
        ET.SubElement(root, "link", name="tool")
        _fixed(root, f"frame{robot.frames[-1].j}_to_tool", f"frame{robot.frames[-1].j}",
               "tool", E)
    ET.indent(root)
    from .writer import write_file

    write_file(Path(path), ET.tostring(root, encoding="unicode") + "\n")
    return notes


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
    """URDF roll-pitch-yaw of a rotation matrix (R = Rz(y) Ry(p) Rx(r))."""
    p = math.asin(max(-1.0, min(1.0, -R[2, 0])))
    if abs(math.cos(p)) > 1e-9:
        r = math.atan2(R[2, 1], R[2, 2])
        y = math.atan2(R[1, 0], R[0, 0])
    else:
        r = math.atan2(-R[1, 2], R[1, 1])
        y = 0.0
    return f"{float(r)!r} {float(p)!r} {float(y)!r}"


def _fixed(root, name: str, parent: str, child: str, T: np.ndarray) -> None:
    joint = ET.SubElement(root, "joint", name=name, type="fixed")
    ET.SubElement(joint, "parent", link=parent)
    ET.SubElement(joint, "child", link=child)
    ET.SubElement(joint, "origin", xyz=" ".join(repr(float(v)) for v in T[:3, 3]),
                  rpy=_rpy_text(T[:3, :3]))
