"""Closed loops: the equivalent tree, the loop-closure equations and what they determine
(Khalil & Dombre, *Modeling, identification and control of robots*, ch. 7, closed chains;
Khalil & Kleinfinger 1986 for the description).

A closed structure is described by its equivalent tree (frames 1..n: every link and every
joint but one per loop) and one cut frame per loop (frames n+1..n+B). Cut frame k is carried
by link i = ant(n+k) through the cut joint, and coincides with frame j = ``closes`` (on the
link at the other side of the cut joint) when the loop is closed. Expressed in the frame of
the loop's root (the nearest common ancestor c of i and j), loop k closes when

    revolute cut:   c_P_(n+k) - c_P_j = 0,          c_z_(n+k) x c_z_j = 0
    prismatic cut:  (c_P_(n+k) - c_P_j) x c_z_j = 0, vee(c_A_j' c_A_(n+k)) = 0

with the cut frame taken at its own joint value 0 (its joint is free: only these six
equations constrain the tree). These are the *closure equations* (the README's form).

Solvers work on an equivalent smooth set, the *solver rows*, whose zero also fixes the
orientation of the axes (z_c = -z_j closes the first set but not a loop):

    revolute cut:   P_c - P_j (3),  z_c - z_j (3)
    prismatic cut:  (P_c - P_j) x z_j (3),  z_c - z_j (3),  x_c - x_j (3)

in the loop's root frame. Their Jacobian follows from the screw of each joint, as the
kinematic Jacobian's columns (course eqs. [24]-[25]): a revolute joint k moves a point P of
its side by z_k x (P - O_k) and an axis u by z_k x u, a prismatic joint moves P by z_k;
joints of the ``closes`` side enter with the opposite sign. At a closed configuration this
Jacobian has the rank (and, for a revolute cut, the singular values) of the closure
equations'. Rows that vanish for every value of the joints (a planar loop's out-of-plane
rows) are dropped once here (``live``).

This module checks a closed structure numerically (numpy placements of the frames, no
symbolic loop equations, so that long loops stay cheap): every loop closes at the
reference configuration (every q = 0); the mobility is n minus the rank of the Jacobian of
all closure equations of all loops at a regular closed configuration near the reference,
and must equal the number of actuated joints; the passive Jacobian on all equations has
full column rank there and at the reference (Gosselin & Angeles 1990: where it does not,
the passive joints are not determined, a singularity of the second type). It also finds
what closed-form solutions can rely on: loops whose passive joints are integer
combinations of the actuated ones (parallelograms) and planar loops.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from functools import cached_property

import numpy as np
import sympy as sp

from .robot import GEOMETRIC_KEYS, Cut, Robot
from .transforms import frame_matrix

CLOSE_TOL = 1e-9  # a loop closes at the reference configuration to this (m or rad)
RANK_TOL = 1e-8  # relative to the largest Jacobian entry (and to 1)
ZERO_ROW = 1e-12  # a solver row below this at random configurations is identically zero


class LoopError(ValueError):
    """A closed structure that cannot be modelled: which frame (and key) and why."""

    def __init__(self, message: str, frame: int | None = None, key: str | None = None):
        super().__init__(message)
        self.message, self.frame, self.key = message, frame, key


@dataclass(frozen=True)
class Loop:
    k: int  # loop number, 1..B
    cut: Cut
    root: int  # nearest common ancestor of the cut frame's carrier and of frame `closes`
    side_a: tuple[int, ...]  # tree frames from the root (excluded) to ant(cut) (included)
    side_b: tuple[int, ...]  # tree frames from the root (excluded) to `closes` (included)
    live: tuple[int, ...] = ()  # the solver rows that are not identically zero
    rank: int = 0  # rank of the loop's rows at a regular closed configuration

    @property
    def prismatic(self) -> bool:
        """A prismatic cut joint (nine solver rows instead of six)."""
        return self.cut.frame.sigma == 1

    @property
    def size(self) -> int:
        return 9 if self.prismatic else 6

    def joints(self, robot: Robot) -> tuple[int, ...]:
        return tuple(j for j in self.side_a + self.side_b if robot.frame(j).is_joint)


def _product(robot: Robot, frames) -> sp.Matrix:
    T = sp.eye(4)
    for j in frames:
        T = T * frame_matrix(robot.frame(j))
    return T


def transform_a(robot: Robot, side_a, cut: Cut) -> sp.Matrix:
    """rootT(n+k) through the cut frame's carrier, the cut joint at 0."""
    f = cut.frame
    return _product(robot, side_a) * frame_matrix(f).subs(f.q, 0)


def _sides(robot: Robot, i: int, j: int) -> tuple[int, tuple[int, ...], tuple[int, ...]]:
    ca, cb = robot.chain(i) if i else [], robot.chain(j)
    m = 0
    while m < min(len(ca), len(cb)) and ca[m] == cb[m]:
        m += 1
    root = ca[m - 1] if m else 0
    return root, tuple(ca[m:]), tuple(cb[m:])


def _kk(g: float, b: float, a: float, d: float, t: float, r: float) -> np.ndarray:
    """Rz(gamma) Tz(b) Rx(alpha) Tx(d) Rz(theta) Tz(r) in numbers (course eq. [3])."""
    cg, sg, ca, sa, ct, st = np.cos(g), np.sin(g), np.cos(a), np.sin(a), np.cos(t), np.sin(t)
    R = np.array([[cg, -sg * ca, sg * sa], [sg, cg * ca, -cg * sa], [0.0, sa, ca]]) @ \
        np.array([[ct, -st, 0.0], [st, ct, 0.0], [0.0, 0.0, 1.0]])
    p = np.array([cg * d, sg * d, b]) + R[:, 2] * r
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, p
    return T


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a x b of two 3-vectors (np.cross is slow on single vectors)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]])


class _Placements:
    """numpy placements of every frame (the tree's, and the cut frames at their joint 0)
    as functions of the tree's joint values; picklable (no lambdas)."""

    def __init__(self, robot: Robot, values: dict):
        index = {f.j: k for k, f in enumerate(robot.joints)}
        self.order = []  # (j, ant, joint index or None, constant params, variable key)
        frames = [(f, False) for f in robot.frames] + [(c.frame, True) for c in robot.cuts]
        for f, is_cut in frames:
            exprs = {k: sp.sympify(getattr(f, k)).subs(values) for k in GEOMETRIC_KEYS}
            if f.q is not None:
                exprs = {k: e.subs(f.q, 0) if is_cut else e for k, e in exprs.items()}
            var, params = None, []
            for k in GEOMETRIC_KEYS:
                e = exprs[k]
                if not is_cut and f.q is not None and e.has(f.q):
                    slope = sp.diff(e, f.q)
                    if slope.free_symbols or sp.diff(slope, f.q) != 0:
                        raise LoopError(f"frame {f.j}: {k} = {e} must be q{f.j} times a "
                                        "number plus a constant", f.j, k)
                    var = (k, float(slope))
                    e = e.subs(f.q, 0)
                # a symbolic parameter is refused in a loop's frames (``analyze``); elsewhere
                # it only places the loop's root, which its equations do not see
                params.append(float(e.subs({s: 0 for s in e.free_symbols})))
            self.order.append((f.j, f.ant, None if is_cut else index.get(f.j), params, var))

    def __call__(self, q) -> dict[int, np.ndarray]:
        T = {0: np.eye(4)}
        for j, ant, k, params, var in self.order:
            p = list(params)
            if var is not None and k is not None:
                m = GEOMETRIC_KEYS.index(var[0])
                p[m] += var[1] * q[k]
            T[j] = T[ant] @ _kk(*p)
        return T


@dataclass
class LoopAnalysis:
    """The loops of a closed structure and the numeric facts symgen relies on."""

    robot: Robot
    loops: list[Loop]
    values: dict = field(default_factory=dict)  # constant symbol -> value

    @property
    def q(self) -> tuple[sp.Symbol, ...]:
        return self.robot.q

    @property
    def actuated(self) -> list[int]:
        """Indices (in the tree's joint order) of the actuated joints."""
        return [k for k, f in enumerate(self.robot.joints) if f.mu == 1]

    @property
    def passive(self) -> list[int]:
        return [k for k, f in enumerate(self.robot.joints) if f.mu == 0]

    @cached_property
    def placements(self) -> _Placements:
        return _Placements(self.robot, self.values)

    @cached_property
    def _axes(self) -> dict[int, tuple[int, int]]:
        """Tree frame j -> (joint index, sigma) for every joint frame."""
        return {f.j: (k, f.sigma) for k, f in enumerate(self.robot.joints)}

    # -- numbers ---------------------------------------------------------------------------
    def residual(self, q) -> np.ndarray:
        """The six closure equations of every loop (README form, each loop in its root
        frame), stacked."""
        T = self.placements(np.asarray(q, dtype=float))
        out = []
        for lp in self.loops:
            R0 = T[lp.root][:3, :3].T
            Tc, Tj = T[lp.cut.frame.j], T[lp.cut.closes]
            dp = R0 @ (Tc[:3, 3] - Tj[:3, 3])
            zc, zj = R0 @ Tc[:3, 2], R0 @ Tj[:3, 2]
            if not lp.prismatic:
                out += [dp, _cross(zc, zj)]
            else:
                R = Tj[:3, :3].T @ Tc[:3, :3]
                out += [_cross(dp, zj),
                        0.5 * np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])]
        return np.concatenate(out) if out else np.zeros(0)

    def rows(self, q, live: bool = True) -> tuple[np.ndarray, np.ndarray]:
        """The solver rows of every loop in its root frame and their Jacobian (every tree
        joint, by the joints' screws), stacked loop after loop; only the live rows unless
        ``live`` is False."""
        T = self.placements(np.asarray(q, dtype=float))
        n = self.robot.dof
        E, J = [], []
        for lp in self.loops:
            R0 = T[lp.root][:3, :3].T
            o0 = T[lp.root][:3, 3]
            Tc, Tj = T[lp.cut.frame.j], T[lp.cut.closes]
            Pc, Pj = R0 @ (Tc[:3, 3] - o0), R0 @ (Tj[:3, 3] - o0)
            zc, zj, xc, xj = R0 @ Tc[:3, 2], R0 @ Tj[:3, 2], R0 @ Tc[:3, 0], R0 @ Tj[:3, 0]
            d = Pc - Pj
            Jl = np.zeros((lp.size, n))
            for side, sgn in ((lp.side_a, 1.0), (lp.side_b, -1.0)):
                P, z, x = (Pc, zc, xc) if sgn > 0 else (Pj, zj, xj)
                for j in side:
                    if j not in self._axes:
                        continue
                    k, sigma = self._axes[j]
                    zk, ok = R0 @ T[j][:3, 2], R0 @ (T[j][:3, 3] - o0)
                    if sigma == 0:
                        dP, dz, dx = _cross(zk, P - ok), _cross(zk, z), _cross(zk, x)
                    else:
                        dP, dz, dx = zk, np.zeros(3), np.zeros(3)
                    if not lp.prismatic:
                        Jl[:3, k], Jl[3:, k] = sgn * dP, sgn * dz
                    else:
                        dd = sgn * dP
                        dzj = dz if sgn < 0 else np.zeros(3)
                        Jl[:3, k] = _cross(dd, zj) + _cross(d, dzj)
                        Jl[3:6, k], Jl[6:, k] = sgn * dz, sgn * dx
            e = np.r_[d, zc - zj] if not lp.prismatic else np.r_[_cross(d, zj), zc - zj,
                                                                   xc - xj]
            keep = list(lp.live) if live else list(range(lp.size))
            E.append(e[keep])
            J.append(Jl[keep])
        if not E:
            return np.zeros(0), np.zeros((0, n))
        return np.concatenate(E), np.vstack(J)

    def jacobian(self, q) -> np.ndarray:
        """d(live solver rows)/dq, every tree joint."""
        return self.rows(q)[1]

    def loop_slices(self) -> list[slice]:
        """Where each loop's live rows are in ``rows``."""
        out, a = [], 0
        for lp in self.loops:
            out.append(slice(a, a + len(lp.live)))
            a += len(lp.live)
        return out

    def solve(self, qa, q_start=None, steps: int = 8) -> np.ndarray | None:
        """Every tree joint for the actuated values ``qa``: Gauss-Newton (least squares on
        all solver rows) on the passive joints, continued from ``q_start`` (default the
        reference configuration); None if it does not converge (a configuration the loops
        cannot reach)."""
        n = self.robot.dof
        q = np.zeros(n) if q_start is None else np.array(q_start, dtype=float)
        a, p = self.actuated, self.passive
        qa0 = q[a].copy()
        for s in range(1, steps + 1):
            q[a] = qa0 + (np.asarray(qa, dtype=float) - qa0) * s / steps
            for _ in range(30):
                r, J = self.rows(q)
                if np.abs(r).max(initial=0.0) < 1e-14:
                    break
                q[p] -= np.linalg.lstsq(J[:, p], r, rcond=None)[0]
            else:
                if np.abs(self.rows(q)[0]).max(initial=0.0) > 1e-10:
                    return None
        return q

    def samples(self, count: int, rng, spread: float = 0.5) -> list[np.ndarray]:
        """Closed configurations around the reference one (actuated joints within
        +-spread of it, inside their limits)."""
        out = []
        joints = self.robot.joints
        for _ in range(4 * count):
            qa = []
            for k in self.actuated:
                lo, hi = joints[k].limits or (-np.pi, np.pi)
                qa.append(rng.uniform(max(lo, -spread), min(hi, spread)))
            q = self.solve(np.array(qa))
            if q is not None:
                out.append(q)
            if len(out) == count:
                break
        return out

    @cached_property
    def linear(self) -> dict[int, dict[int, dict[int, int]]]:
        """Loops whose passive joints are integer combinations of the actuated joints (a
        parallelogram: q_p = +-q_a1 +-q_a2 ...): loop number -> {passive index: {actuated
        index: coefficient}} for every passive joint of the loop. Fitted on closed
        configurations, then checked on all the loop's equations on others over the whole
        range."""
        if all(self.planar(lp) is None for lp in self.loops):
            return {}  # a parallelogram is planar
        rng = np.random.default_rng(0)
        fit = self.samples(10, rng)
        check = self.samples(40, np.random.default_rng(1), spread=np.pi)
        if len(fit) < 10:
            return {}
        a = self.actuated
        X = np.array([q[a] for q in fit])
        out = {}
        solved: set[int] = set()
        slices = self.loop_slices()
        for lp, sl in zip(self.loops, slices):
            if self.planar(lp) is None:  # a parallelogram is planar; spatial loops are not
                continue
            unknown = [k for k, f in enumerate(self.robot.joints)
                       if f.j in lp.joints(self.robot) and f.mu == 0 and k not in solved]
            rel = {}
            for k in unknown:
                y = np.array([q[k] for q in fit])
                coef, *_ = np.linalg.lstsq(np.c_[X, np.ones(len(X))], y, rcond=None)
                ints = np.round(coef[:-1])
                if np.abs(coef[:-1] - ints).max() > 1e-7 or abs(coef[-1]) > 1e-7:
                    break
                rel[k] = {a[m]: int(c) for m, c in enumerate(ints) if c != 0}
            else:
                ok = True
                for q in check:
                    qq = q.copy()
                    for k, comb in rel.items():
                        qq[k] = sum(c * q[m] for m, c in comb.items())
                    if np.abs(self.rows(qq)[0][sl]).max(initial=0.0) > 1e-11:
                        ok = False
                        break
                if ok and rel:
                    out[lp.k] = rel
                    solved |= set(rel)
        return out

    def planar(self, lp: Loop) -> np.ndarray | None:
        """The common direction of the loop's joint axes (and of the cut frame's and frame
        ``closes``' z) in the root frame (a planar loop), or None."""
        rng = np.random.default_rng(2)
        u = None
        frames = [j for j in lp.side_a + lp.side_b] + [lp.cut.frame.j, lp.cut.closes]
        for _ in range(3):
            T = self.placements(rng.uniform(-np.pi, np.pi, self.robot.dof))
            R0 = T[lp.root][:3, :3].T
            for j in frames:
                v = R0 @ T[j][:3, 2]
                if u is None:
                    u = v
                elif np.linalg.norm(_cross(u, v)) > 1e-12:
                    return None
        return u


def _live_rows(an: LoopAnalysis, rng) -> list[tuple[int, ...]]:
    """Per loop, the solver rows that do not vanish at every configuration (tried at random
    configurations of every joint, the loops open)."""
    big = np.zeros(sum(lp.size for lp in an.loops))
    for _ in range(4):
        r, J = an.rows(rng.uniform(-np.pi, np.pi, an.robot.dof), live=False)
        big = np.maximum(big, np.abs(r))
        big = np.maximum(big, np.abs(J).max(axis=1, initial=0.0))
    out, a = [], 0
    for lp in an.loops:
        out.append(tuple(r for r in range(lp.size) if big[a + r] > ZERO_ROW))
        a += lp.size
    return out


def analyze(robot: Robot) -> LoopAnalysis:
    """The loops of ``robot``, checked: each closes at the reference configuration, the
    closure equations of all loops determine the passive joints, and the actuated joints
    are as many as the structure's degrees of freedom. Raises :class:`LoopError`."""
    values = dict(robot.constant_symbols)
    loop_frames: set[int] = set()
    loops = []
    for k, cut in enumerate(robot.cuts, start=1):
        root, side_a, side_b = _sides(robot, cut.frame.ant, cut.closes)
        loop_frames |= set(side_a) | set(side_b)
        loops.append(Loop(k, cut, root, side_a, side_b))
    symbolic = set(robot.parameters)
    for lp in loops:
        for j in lp.side_a + lp.side_b + (lp.cut.frame.j,):
            f = robot.frame(j) if j != lp.cut.frame.j else lp.cut.frame
            used = {s for e in f.geometry().values()
                    for s in sp.sympify(e).free_symbols} & symbolic
            if used:
                raise LoopError(f"frame {j} is in loop {lp.k}, whose geometry must be "
                                f"numeric (constants) to be solved: "
                                f"{', '.join(sorted(s.name for s in used))} is a parameter",
                                j)
    if not loops:
        f = robot.passive[0]
        raise LoopError(f"joint {f.j} is passive (mu: 0) in an open structure: nothing "
                        "determines it; actuate it (mu: 1) or close a loop through it",
                        f.j, "mu")
    an = LoopAnalysis(robot, loops, values)
    n = robot.dof
    r0 = an.residual(np.zeros(n))
    for lp in loops:
        err = r0[6 * (lp.k - 1):6 * lp.k]
        if np.abs(err).max() > CLOSE_TOL:
            pos = np.linalg.norm(err[:3])
            raise LoopError(f"loop {lp.k} does not close at the reference configuration "
                            f"(every q = 0): frame {lp.cut.frame.j} is {pos:.4g} m from "
                            f"frame {lp.cut.closes} (axis error {np.linalg.norm(err[3:]):.3g})",
                            lp.cut.frame.j, "closes")
    joints = robot.joints
    p = an.passive
    outside = [joints[k].j for k in p if joints[k].j not in loop_frames]
    if outside:
        raise LoopError(f"joint {outside[0]} is passive (mu: 0) but in no loop: nothing "
                        "determines it", outside[0], "mu")
    live = _live_rows(an, np.random.default_rng(5))
    an.loops = [replace(lp, live=rows) for lp, rows in zip(loops, live)]
    # the ranks at a closed configuration near the reference (the reference itself may be
    # special), on all the loops' equations
    J0 = an.jacobian(np.zeros(n))
    q1 = an.solve(np.full(len(an.actuated), 0.05)) if an.actuated else None
    J = an.jacobian(q1) if q1 is not None else J0
    scale = max(1.0, np.abs(J).max(initial=0.0))
    tol = RANK_TOL * scale

    def rank(M):
        return int(np.linalg.matrix_rank(M, tol=tol)) if M.size else 0

    rank_all = rank(J)
    rank_p = rank(J[:, p]) if p else 0
    dof = n - rank_all
    if rank_p < len(p):
        free = len(p) - rank_p
        first = joints[p[-1]].j
        raise LoopError(f"the loops determine {rank_p} of the {len(p)} passive joints: "
                        f"{free} more must be actuated (mu: 1) for a structure with "
                        f"{dof} degrees of freedom", first, "mu")
    if rank_all > rank_p:
        extra = rank_all - rank_p
        first = joints[an.actuated[-1]].j
        raise LoopError(f"the loops constrain the actuated joints: the structure has "
                        f"{dof} degrees of freedom, {len(an.actuated)} joints "
                        f"are actuated; {extra} must be passive (mu: 0)", first, "mu")
    if p and rank(J0[:, p]) < len(p):
        sv = np.linalg.svd(J0[:, p], compute_uv=False)
        raise LoopError("the reference configuration (every q = 0) is singular for the "
                        f"loops (smallest singular value of the passive joints' Jacobian on "
                        f"all closure equations {sv[-1]:.3g}, largest {sv[0]:.3g}): choose "
                        "the theta/r offsets so that the loops are assembled away from a "
                        "singular (flat) configuration", loops[0].cut.frame.j, "closes")
    slices = an.loop_slices()
    an.loops = [replace(lp, rank=rank(J[sl])) for lp, sl in zip(an.loops, slices)]
    return an
