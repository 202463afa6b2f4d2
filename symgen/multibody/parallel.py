"""A parallel robot's structure: the table form, checked, and how each leg is solved.

The table form (key ``parallel: {platform: P, coordinates: [j1, ..., jm]}``): the
equivalent tree holds a chain of massless, frictionless, passive *virtual* joints j1..jm
from the base (frame 0) to the platform frame P; their coordinates (theta or r, offsets
included) are the platform's operational coordinates x, in that order. P is the last
virtual joint's frame or a fixed frame after it, and carries the platform's body. Every
other branch of the tree is a *leg*: a serial chain from the base whose cut frame closes on
a frame K_i rigidly attached to P (P itself or a fixed frame on it). Spherical and universal
joints are 2 or 3 revolute joints with zero-length links (their bodies zero, given).

With x known, each leg is an independent loop (its joints from x alone, the inverse
geometric model leg by leg: ``parallel_legs``), and the closed structure's projection of
the tree's dynamics is Khalil & Ibrahim's form (``symgen.models.parallel_dynamics``). This
module checks the form, finds each leg's decomposition (F | D | Wr, ``parallel_legs``), the
root of every two-root equation that the reference configuration (every q = 0) takes, and
how the direct geometric model is solved: the intersection of three spheres (a platform
that translates in space, three legs), of two circles (a platform that translates in a
plane, two planar legs), or Newton iterations on the legs' distance equations. Every
property is checked numerically on random joint values, and every leg's solution on random
platform poses around the reference (its loop closed to 1e-9); what does not fit is a
:class:`ParallelError` naming the frame.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np
import sympy as sp

from . import parallel_legs as pl
from .robot import Robot

TOL = 1e-9  # geometric facts (axes through points, closure on sample poses), m or rad
SAMPLE_POSES = 12


class ParallelError(ValueError):
    """A table that is not a parallel robot symgen can solve: which frame (and key) and
    why."""

    def __init__(self, message: str, frame: int | None = None, key: str | None = None):
        super().__init__(message)
        self.message, self.frame, self.key = message, frame, key


@dataclass
class ParallelStructure:
    robot: Robot
    platform: int
    coordinates: tuple[int, ...]  # the virtual joints' frames, in the order of x
    legs: list[pl.LegPlan]
    geometry: dict[int, pl.LegGeometry]  # leg index -> its constants
    branches: dict[int, int]  # joint frame -> root (+1/-1) of its two-root equation
    dgm: str  # "spheres", "circles" or "newton"
    x_ref: np.ndarray  # the platform coordinates at the reference configuration
    values: dict = field(default_factory=dict)  # constant symbol -> value
    plane: tuple | None = None  # circles: (e1, e2, n) in frame 0
    _num: object = field(default=None, repr=False)

    @property
    def num(self) -> pl.Num:
        """Floats, the constant parts of the frames computed once."""
        if self._num is None:
            self._num = pl.Num(self.values)
        return self._num

    @property
    def m(self) -> int:
        return len(self.coordinates)

    def coordinate_frames(self):
        return [self.robot.frame(j) for j in self.coordinates]

    def offsets(self) -> list[float]:
        return [float(pl.offset(f).xreplace(self.values)) for f in self.coordinate_frames()]

    def actuated_legs(self) -> list[int]:
        """The actuated joint of each leg, in the order of the legs (the order of q_a in
        the table's joint order: legs come in table order)."""
        return [lp.actuated for lp in self.legs]

    # -- numbers ---------------------------------------------------------------------------
    def targets(self, x) -> dict:
        alg = self.num
        return pl.platform_pose(alg, self.robot, self.coordinates, self.platform, list(x))

    def solve(self, x, branches=None) -> dict[int, object]:
        """Totals of every leg joint at platform coordinates x (numbers); raises
        ``parallel_legs.Unreachable``."""
        alg = self.num
        T = self.targets(x)
        out = {}
        for lp in self.legs:
            out.update(pl.solve_leg(alg, self.robot, lp, self.geometry[lp.index],
                                    branches or self.branches, T[lp.target]))
        return out

    def tree_q(self, x) -> np.ndarray:
        """Every tree joint (table order) at platform coordinates x."""
        totals = self.solve(x)
        alg = self.num
        coord = dict(zip(self.coordinates, x))
        q = []
        for f in self.robot.joints:
            if f.j in coord:
                q.append(coord[f.j] - float(pl.offset(f).xreplace(self.values)))
            else:
                q.append(pl.joint_value(alg, f, totals[f.j]))
        return np.array(q, dtype=float)

    def closure_error(self, x, totals) -> float:
        """The largest closure error of the legs (origins in m, z axes as |z_c x z_K|)."""
        alg = self.num
        T = self.targets(x)
        worst = 0.0
        for lp in self.legs:
            Tc = pl.leg_frames(alg, self.robot, lp, totals)
            Rk, pk = T[lp.target]
            zc = np.array([Tc[0][i][2] for i in range(3)])
            zk = np.array([Rk[i][2] for i in range(3)])
            worst = max(worst, np.abs(np.subtract(Tc[1], pk)).max(),
                        np.abs(np.cross(zc, zk)).max())
        return worst

    def sample_poses(self, count: int, rng, spread: float = 1.0) -> list[np.ndarray]:
        """Platform coordinates around the reference (lengths within 0.02 spread m, angles
        within 0.05 spread rad) that every leg reaches."""
        out = []
        kinds = [f.sigma for f in self.coordinate_frames()]
        for _ in range(20 * count):
            dx = np.array([rng.uniform(-0.05, 0.05) if s == 0 else rng.uniform(-0.02, 0.02)
                           for s in kinds]) * spread
            x = self.x_ref + dx
            try:
                self.solve(x)
            except pl.Unreachable:
                continue
            out.append(x)
            if len(out) == count:
                break
        return out


def _numeric_frames(robot: Robot, q, values):
    """0T (4x4 numpy) of every tree frame at joint values q (table order), and of every
    cut frame with its cut joint at 0."""
    params = _frame_numbers(robot, values)
    qv = dict(zip((f.j for f in robot.joints), q))
    T = {0: np.eye(4)}
    for f in list(robot.frames) + [c.frame for c in robot.cuts]:
        g, b, a, d, th, r = params[f.j]
        v = qv.get(f.j, 0.0)
        T[f.j] = T[f.ant] @ _kk(g, b, a, d, th + v if f.sigma == 0 else th,
                                r + v if f.sigma == 1 else r)
    return T


def _frame_numbers(robot: Robot, values) -> dict:
    """gamma b alpha d theta r of every frame (tree and cut) with its joint at 0."""
    out = {}
    for f in list(robot.frames) + [c.frame for c in robot.cuts]:
        zero = {f.q: sp.Integer(0)} if f.q is not None else {}
        out[f.j] = tuple(float(sp.sympify(getattr(f, k)).xreplace(zero).xreplace(values))
                         for k in ("gamma", "b", "alpha", "d", "theta", "r"))
    return out


def _kk(g, b, a, d, th, r) -> np.ndarray:
    cg, sg, ca, sa, ct, st = (math.cos(g), math.sin(g), math.cos(a), math.sin(a),
                              math.cos(th), math.sin(th))
    Rz_g = np.array([[cg, -sg, 0, 0], [sg, cg, 0, 0], [0, 0, 1, b], [0, 0, 0, 1.0]])
    Rx_a = np.array([[1, 0, 0, d], [0, ca, -sa, 0], [0, sa, ca, 0], [0, 0, 0, 1.0]])
    Rz_t = np.array([[ct, -st, 0, 0], [st, ct, 0, 0], [0, 0, 1, r], [0, 0, 0, 1.0]])
    return Rz_g @ Rx_a @ Rz_t


def _line_distance(point, origin, axis) -> float:
    return float(np.linalg.norm(np.cross(point - origin, axis)))


def _zero_body(f) -> bool:
    return all(sp.sympify(f.inertia.get(k, 0)) == 0 for k in f.inertia)


def analyze(robot: Robot) -> ParallelStructure:
    """The parallel structure of ``robot`` (``robot.parallel`` given), checked. Raises
    :class:`ParallelError`."""
    spec = robot.parallel
    P, coords = spec["platform"], tuple(spec["coordinates"])
    values = dict(robot.constant_symbols)
    if robot.parameters:
        raise ParallelError("a parallel robot's geometry must be numeric (constants): "
                            f"{', '.join(s.name for s in robot.parameters)} is a parameter",
                            key="platform")
    # -- the virtual chain ---------------------------------------------------------------------
    for k, j in enumerate(coords):
        f = robot.frame(j)
        if not f.is_joint:
            raise ParallelError(f"coordinate {k + 1} is frame {j}, a fixed frame: the "
                                "coordinates are the virtual joints' frames",
                                key="coordinates")
        if f.mu != 0:
            raise ParallelError(f"frame {j} is a virtual joint of the platform "
                                "(parallel.coordinates): it must be passive (mu: 0)", j, "mu")
        if j != P and not _zero_body(f):
            nonzero = [key for key, v in f.inertia.items() if sp.sympify(v) != 0]
            raise ParallelError(f"frame {j} is a virtual joint: it must be massless and "
                                f"frictionless, its inertia given as 0 ({' '.join(nonzero)} "
                                "not 0)", j, "inertia")
        if j == P and any(sp.sympify(f.inertia[key]) != 0 for key in ("IA", "FS", "FV")):
            raise ParallelError(f"frame {j} is a virtual joint: no rotor inertia or friction "
                                "(IA, FS, FV 0)", j, "inertia")
        prev = coords[k - 1] if k else 0
        if [c for c in robot.chain(j) if robot.frame(c).is_joint] != list(coords[:k + 1]):
            raise ParallelError(f"the virtual joints must form a chain from the base: frame "
                                f"{j} (coordinate {k + 1}) does not follow frame {prev}", j,
                                "ant")
    chain_p = [c for c in robot.chain(P) if robot.frame(c).is_joint]
    if chain_p != list(coords):
        raise ParallelError(f"the platform frame {P} must be at the end of the virtual "
                            "joints' chain (the last one's frame, or a fixed frame after "
                            f"it): the joints from the base to it are {chain_p}",
                            key="platform")
    # what rides on the platform: fixed frames only
    on_platform = {P}
    for f in robot.frames:
        if f.j <= P or f.j in on_platform:
            continue
        if f.ant in on_platform:
            if f.is_joint:
                raise ParallelError(f"frame {f.j} is a joint on the platform: only fixed "
                                    "frames (sigma: 2) may ride on it", f.j, "sigma")
            on_platform.add(f.j)
    for f in robot.frames:
        ch = robot.chain(f.j)
        if set(ch) & set(coords) and f.j not in on_platform and f.j not in coords and \
                f.j != P:
            raise ParallelError(f"frame {f.j} hangs on the virtual joints but is not fixed "
                                "on the platform", f.j, "ant")
    # -- the legs -------------------------------------------------------------------------------
    legs: list[pl.LegPlan] = []
    in_legs: dict[int, int] = {}
    for k, cut in enumerate(robot.cuts):
        c = cut.frame
        if cut.closes not in on_platform:
            raise ParallelError(f"the cut frame {c.j} closes on frame {cut.closes}, which is "
                                f"not fixed on the platform (frame {P}): every leg closes on "
                                "the platform", c.j, "closes")
        if c.sigma != 0:
            raise ParallelError(f"the cut frame {c.j}: a leg ends with a revolute joint on "
                                "the platform (a universal or spherical joint's last axis)",
                                c.j, "sigma")
        chain = tuple(robot.chain(c.ant)) if c.ant else ()
        if set(chain) & (set(coords) | on_platform):
            raise ParallelError(f"the cut frame {c.j} is carried by frame {c.ant}, on the "
                                "platform's side: a leg is a branch from the base", c.j, "ant")
        joints = tuple(j for j in chain if robot.frame(j).is_joint)
        for j in joints:
            if j in in_legs:
                raise ParallelError(f"joint {j} is in legs {in_legs[j] + 1} and {k + 1}: the "
                                    "legs are independent branches from the base", j)
            in_legs[j] = k
        legs.append(_plan(robot, k, cut, chain, joints, values))
    # legs in the order of their actuated joints (the order of q_a in every model)
    legs = [dataclasses.replace(lp, index=k) for k, lp in
            enumerate(sorted(legs, key=lambda lp: lp.actuated))]
    for f in robot.joints:
        if f.j not in coords and f.j not in in_legs:
            raise ParallelError(f"joint {f.j} is neither a virtual joint nor in a leg (no cut "
                                "frame closes its branch on the platform)", f.j)
    m = len(coords)
    if len(legs) != m:
        raise ParallelError(f"{m} platform coordinates and {len(legs)} legs: symgen solves a "
                            "parallel robot with one actuated leg per coordinate",
                            key="coordinates")
    geo = {lp.index: pl.geometry(robot, lp) for lp in legs}
    st = ParallelStructure(robot, P, coords, legs, geo, {}, "newton", np.zeros(m), values)
    st.x_ref = np.array(st.offsets())
    st.branches = _branches(st)
    _verify(st)
    st.dgm, st.plane = _dgm_kind(st)
    return st


def _plan(robot: Robot, k: int, cut, chain, joints, values) -> pl.LegPlan:
    """A leg's decomposition F | D | Wr (``parallel_legs``), checked on random joint
    values."""
    c = cut.frame
    rng = np.random.default_rng(11 + k)
    samples = [_numeric_frames(robot, rng.uniform(-np.pi, np.pi, robot.dof), values)
               for _ in range(3)]
    leg = f"leg {k + 1} (cut frame {c.j})"

    def through(j, point_of) -> bool:
        return all(_line_distance(point_of(T), T[j][:3, 3], T[j][:3, 2]) < TOL
                   for T in samples)

    def origin(j):
        return lambda T: T[j][:3, 3]

    acts = [j for j in joints if robot.frame(j).mu == 1]
    if len(acts) != 1:
        raise ParallelError(f"{leg} has {len(acts)} actuated joints: one per leg",
                            joints[0] if joints else c.j, "mu")
    # Wr: the last revolute joints whose axes pass through the cut frame's origin
    w = len(joints)
    while w > 0 and robot.frame(joints[w - 1]).sigma == 0 and through(joints[w - 1],
                                                                        origin(c.j)):
        w -= 1
    wrist, arm = joints[w:], list(joints[:w])
    if len(wrist) > 2:
        raise ParallelError(f"{leg}: {len(wrist) + 1} revolute axes through the platform "
                            "joint's centre (a spherical joint and more): at most a "
                            "spherical joint (two joints and the cut)", wrist[0])
    if not arm:
        raise ParallelError(f"{leg}: no joint moves the platform joint's centre", c.j)
    prismatic = None
    if robot.frame(arm[-1]).sigma == 1:
        prismatic = arm.pop()
    if not arm or robot.frame(arm[-1]).sigma != 0:
        raise ParallelError(f"{leg}: no revolute joint before the platform side (the leg "
                            "must end with a universal or spherical joint pair, or one "
                            "revolute joint in a plane)", joints[-1])
    centre = arm[-1]
    pointing = [centre]
    if len(arm) >= 2 and robot.frame(arm[-2]).sigma == 0 and through(arm[-2], origin(centre)):
        pointing.insert(0, arm[-2])
        if len(arm) >= 3 and robot.frame(arm[-3]).sigma == 0 and \
                through(arm[-3], origin(centre)):
            raise ParallelError(f"{leg}: three revolute axes meet at frame {centre}'s origin "
                                "(a spherical joint in the leg): the rotation of the link "
                                "after it about itself is not determined; model a universal "
                                "joint there", arm[-3])
    if prismatic is not None:
        if not (through(prismatic, origin(centre)) and through(prismatic, origin(c.j))):
            raise ParallelError(f"{leg}: the prismatic joint {prismatic} must lie on the line "
                                f"from frame {centre}'s origin to the platform joint",
                                prismatic)
    first_part = arm[:len(arm) - len(pointing)]
    if len(first_part) > 1:
        raise ParallelError(f"{leg}: {len(first_part)} joints before the joints that point "
                            f"the leg (frames {', '.join(map(str, first_part))}): symgen "
                            "solves legs with one", first_part[0])
    first = first_part[0] if first_part else None
    unknown = prismatic if first is None else first
    if unknown is None:
        raise ParallelError(f"{leg}: nothing sets the distance from frame {centre}'s origin "
                            "to the platform joint (a joint before the pointing joints, or "
                            "a prismatic one after them)", pointing[0])
    if first is not None and prismatic is not None:
        raise ParallelError(f"{leg}: a joint before the pointing joints and a prismatic joint "
                            "after them: the distance equation has two unknowns", prismatic)
    if acts[0] != unknown:
        raise ParallelError(f"{leg}: its actuated joint must be joint {unknown}, which sets "
                            f"the distance from frame {centre}'s origin to the platform joint",
                            acts[0], "mu")
    # S is fixed on the link before D
    for d in pointing:
        if not through(d, origin(centre)):
            raise ParallelError(f"{leg}: the axes of joints {', '.join(map(str, pointing))} "
                                f"must meet at frame {centre}'s origin", d)
    return pl.LegPlan(k, c.j, cut.closes, tuple(chain), tuple(joints), first,
                      tuple(pointing), prismatic, tuple(wrist), unknown)


def _two_root_joints(lp: pl.LegPlan, robot: Robot) -> list[int]:
    out = []
    if lp.first is not None:
        out.append(lp.first)
    if len(lp.pointing) == 2:
        out.append(lp.pointing[1])
    if len(lp.wrist) == 2:
        out.append(lp.wrist[1])
    return out


def _branches(st: ParallelStructure) -> dict[int, int]:
    """Every two-root equation's root at the reference configuration (every q = 0), chosen
    step by step: the root whose joint value is 0 there."""
    robot = st.robot
    alg = st.num
    T = st.targets(st.x_ref)
    out: dict[int, int] = {}
    for lp in st.legs:
        for j in _two_root_joints(lp, robot):
            best = None
            for eps in (1, -1):
                trial = dict(out)
                trial[j] = eps
                for other in _two_root_joints(lp, robot):
                    trial.setdefault(other, 1)
                try:
                    tot = pl.solve_leg(alg, robot, lp, st.geometry[lp.index], trial,
                                       T[lp.target])
                except pl.Unreachable:
                    continue
                q = pl.joint_value(alg, robot.frame(j), tot[j])
                if best is None or abs(q) < best[0]:
                    best = (abs(q), eps)
            if best is None:
                raise ParallelError(f"leg {lp.index + 1} cannot be assembled at the reference "
                                    "configuration (every q = 0)", lp.cut, "closes")
            out[j] = best[1]
    return out


def _verify(st: ParallelStructure) -> None:
    """The legs' solution at the reference gives every q = 0, and closes every loop on
    sample poses around it."""
    robot = st.robot
    lab = {lp.index: f"leg {lp.index + 1} (cut frame {lp.cut})" for lp in st.legs}
    q0 = st.tree_q(st.x_ref)
    for f, v in zip(robot.joints, q0):
        if abs(v) > 1e-7:
            lp = next(lp for lp in st.legs if f.j in lp.joints) if f.j not in \
                st.coordinates else None
            where = lab[lp.index] if lp else "the platform"
            raise ParallelError(f"{where}: at the reference configuration (every q = 0) the "
                                f"leg's solution gives q{f.j} = {v:.6g}, not 0: the loops do "
                                "not close there as the legs' solution assumes", f.j)
    rng = np.random.default_rng(5)
    poses = st.sample_poses(SAMPLE_POSES, rng)
    if len(poses) < SAMPLE_POSES // 2:
        raise ParallelError("the legs cannot be assembled around the reference configuration",
                            key="platform")
    for x in poses:
        totals = st.solve(x)
        err = st.closure_error(x, totals)
        if err > TOL:
            for lp in st.legs:
                sub = {j: totals[j] for j in lp.joints}
                one = ParallelStructure(robot, st.platform, st.coordinates, [lp], st.geometry,
                                        st.branches, st.dgm, st.x_ref, st.values)
                if one.closure_error(x, sub) > TOL:
                    raise ParallelError(f"{lab[lp.index]}: its joints, solved as a distance, "
                                        "a pointing and a wrist orientation, leave the loop "
                                        f"open by {one.closure_error(x, sub):.3g} off the "
                                        "reference (a leg symgen cannot solve in closed form: "
                                        "see the README's parallel robots)", lp.cut)


def _dgm_kind(st: ParallelStructure):
    """'spheres': the platform translates (every coordinate prismatic) in space, three
    legs; 'circles': it translates in a plane (two prismatic coordinates) and each leg's
    centre S moves in that plane; else 'newton'."""
    kinds = [f.sigma for f in st.coordinate_frames()]
    if any(s != 1 for s in kinds):
        return "newton", None
    if st.m == 3:
        return "spheres", None
    if st.m != 2:
        return "newton", None
    # the plane of the two translations, and every leg's S and W in a plane parallel to it
    rng = np.random.default_rng(3)
    T0 = st.targets(st.x_ref)
    axes = []
    for k in range(2):
        e = np.zeros(2)
        e[k] = 0.01
        Tk = st.targets(st.x_ref + e)
        axes.append((np.array(Tk[st.platform][1]) - np.array(T0[st.platform][1])) / 0.01)
    nrm = np.cross(axes[0], axes[1])
    if np.linalg.norm(nrm) < 1e-9:
        return "newton", None
    nrm /= np.linalg.norm(nrm)
    e1 = axes[0] / np.linalg.norm(axes[0])
    e2 = np.cross(nrm, e1)
    for x in st.sample_poses(6, rng):
        alg = st.num
        totals = st.solve(x)
        for lp in st.legs:
            S = _centre(st, lp, totals)
            W = np.array(st.targets(x)[lp.target][1])
            S0 = _centre(st, lp, st.solve(st.x_ref))
            W0 = np.array(T0[lp.target][1])
            if abs((S - S0) @ nrm) > TOL or abs((W - W0) @ nrm) > TOL:
                return "newton", None
        del alg
    return "circles", (e1, e2, nrm)


def _centre(st: ParallelStructure, lp: pl.LegPlan, totals) -> np.ndarray:
    """S (frame 0) of a leg from its totals."""
    alg = st.num
    T = pl.identity(alg)
    for j in lp.chain:
        T = pl.mul(T, pl.frame_at(alg, st.robot.frame(j), totals.get(j)))
        if j == lp.centre:
            break
    return np.array(T[1])
