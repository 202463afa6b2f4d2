"""The closure equations of closed loops written into programs, and the generated solver of
"these unknown joints given those known ones" on all of them (Khalil & Dombre, ch. 7, closed
chains: geometric constraints solved numerically, kinematic constraints by the loops'
Jacobian).

Every loop contributes its live solver rows (``symgen.multibody.loops``: the origins and the
axes of the cut frame and of frame ``closes`` coincide, in the loop's root frame; rows that
vanish identically dropped), and loops that share joints are solved together. Written out
as straight-line code, a fixed cost as a real-time controller wants:

- :class:`LoopSystem`: at one configuration (an expression per joint), the placements of
  the loops' frames (course eq. [3], every element named), the rows E, their Jacobian
  column dE/dq_k of any joint k by the joint's screw as in the kinematic Jacobian (course
  eqs. [24]-[25]: a revolute joint moves a point P of its side by z_k x (P - O_k) and an
  axis u by z_k x u, a prismatic joint moves P by z_k; the joints of the ``closes`` side
  with the opposite sign), and the second-order term dJ/dt qd (the accelerations of the
  cut point and axes at qdd = 0, by the forward recursion of the course's Newton-Euler
  model along each side, the composition of velocities [56], [57] and its derivatives
  [71], [72], in the loop's root frame);
- :class:`LeastSquares`: x with J x = b in the least-squares sense, J a set of columns on
  all rows of some loops: the normal equations (J'J) x = J'b by an LDL' factorization
  written out (no pivoting: J'J is positive definite when J has full column rank), the
  unknowns ordered by minimum degree so that decoupled legs cost what they cost alone; on a
  consistent system (a closed configuration) this is the exact solution, the
  pseudo-inverse's (course eq. [38]): -Jp^+ Ja. With
  ``guard``, each pivot d_k is checked relative to its column (d_k / (J'J)_kk is the squared
  sine of the angle between column k and the span of the earlier ones): status 1 exactly
  where J loses column rank (Gosselin & Angeles 1990, type 2 for these joints), whatever
  the units. As many rows as unknowns (up to 3): the adjugate, its determinant checked
  relative to the product of the columns' norms at the reference configuration;
- :func:`write_newton`: Gauss-Newton on all rows from a seed (the previous control
  period's solution), ``steps`` iterations q_u <- q_u - (J'J + lambda diag(J'J))^-1 J'E
  (Levenberg-Marquardt's scaling with a fixed lambda = 1e-9: every pivot stays positive, so
  no division by zero whatever the seed, and the convergence stays quadratic to 1e-15),
  then the status: 0 only when the sum of squares of every loop's rows at the final values
  is below tol^2 (1e-20), so that every closure equation is below 1e-10; a NaN or a seed
  too far fails the test (the outputs are then zero, not NaN).

The API another builder calls (the parallel robots' direct and inverse geometric models are
this solver with other unknowns)::

    from symgen.models.loop_solver import closure_program, write_newton, LoopSystem

    prog = closure_program(an, unknown=[...], name="dgm_parallel", doc="...")
    # inputs qk (every other tree joint, in the tree's order) and qu0 (the seed), output qu;
    # returns 1 unless every closure equation of every loop is below 1e-10 at qu

    finals = write_newton(prog, an, unknown, known={k: expr}, seed={k: expr})
    # the same inside a program being written (finals: joint index -> final value)

    ls = LoopSystem(prog, an, {k: expr for every joint of the loops}, tag="K")
    cols = ls.columns(unknown)       # d rows / d q_k, joint k -> list over the rows
    x = LeastSquares(prog, [cols[k] for k in unknown], "W", guard=True).solve(rhs)

``an`` is the ``LoopAnalysis`` of ``symgen.multibody.loops.analyze``; joints are indices in
the tree's joint order (``robot.joints``); ``loops`` (a subset of ``an.loops``) restricts
the equations.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import sympy as sp

from ..multibody.loops import Loop, LoopAnalysis
from ..multibody.robot import Robot, index_label, symbol
from ..symbolic import trig
from ..symbolic.program import Input, Program

NEWTON_STEPS = 6  # Gauss-Newton iterations of the generated solver
CLOSURE_TOL = 1e-10  # every closure equation below this (m, rad) at status 0
DAMPING = 1e-9  # Marquardt's lambda: (J'J + lambda diag(J'J)) in each step
FLOOR = 1e-30  # added to every damped pivot: positive even for a vanishing column


def named_trig(prog: Program, e: sp.Expr) -> sp.Expr:
    """sin/cos of joint angles under the course's names (S1, C23, ...)."""
    reps = {a: trig.named(prog, a)
            for a in sorted(e.atoms(sp.sin, sp.cos), key=sp.default_sort_key)}
    return e.xreplace(reps) if reps else e


def _vec(prog: Program, base: str, v) -> list[sp.Expr]:
    return [prog.assign(f"{base}{c}", sp.sympify(x)) for c, x in zip("xyz", v)]


def _cross(a, b) -> list[sp.Expr]:
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def _sub(a, b) -> list[sp.Expr]:
    return [x - y for x, y in zip(a, b)]


def _add(*vs) -> list[sp.Expr]:
    return [sum(c) for c in zip(*vs)]


def _scale(s, a) -> list[sp.Expr]:
    return [s * x for x in a]


class LoopSystem:
    """The live solver rows of some loops at one configuration, written into ``prog``.

    ``q``: joint index -> the expression of that joint's value (a symbol of the program)
    for every joint of the loops; ``tag`` makes the names of this configuration unique
    (an iteration number)."""

    def __init__(self, prog: Program, an: LoopAnalysis, q: dict[int, sp.Expr],
                 loops: Sequence[Loop] | None = None, tag: str = ""):
        self.prog, self.an, self.robot = prog, an, an.robot
        self.loops = list(an.loops if loops is None else loops)
        self.q, self.tag = q, tag
        self._index = {f.j: k for k, f in enumerate(self.robot.joints)}
        self._placed: dict[tuple[int, int], tuple[sp.Matrix, list]] = {}
        self._ends = {}  # loop number -> the named end vectors of both sides
        for lp in self.loops:
            self._ends[lp.k] = self._end_vectors(lp)
        self._rows = None
        self._cols: dict[int, list[sp.Expr]] = {}

    # -- placements ------------------------------------------------------------------------
    def _label(self, *idx: int) -> str:
        return index_label(*idx) + self.tag

    def _local(self, j: int, cut: bool = False) -> sp.Matrix:
        """ant(j)Tj (course eq. [3]) with the joint's value substituted (a cut frame: its
        joint at 0), written element by element."""
        f = self.robot.frame(j) if not cut else next(
            c.frame for c in self.robot.cuts if c.frame.j == j)
        sub = {} if f.q is None else {f.q: 0 if cut else self.q[self._index[j]]}
        g, b, a, d, t, r = (sp.sympify(getattr(f, k)).xreplace(sub)
                            for k in ("gamma", "b", "alpha", "d", "theta", "r"))
        cg, sg, ca, sa = sp.cos(g), sp.sin(g), sp.cos(a), sp.sin(a)
        ct, st = (named_trig(self.prog, e) for e in (sp.cos(t), sp.sin(t)))
        A = sp.Matrix([[cg, -sg * ca, sg * sa], [sg, cg * ca, -cg * sa], [0, sa, ca]])
        R = (A[:, 0] * ct + A[:, 1] * st).row_join(A[:, 1] * ct - A[:, 0] * st).row_join(
            A[:, 2])
        p = sp.Matrix([cg * d, sg * d, b]) + A[:, 2] * r
        return R.row_join(p).col_join(sp.Matrix([[0, 0, 0, 1]]))

    def placement(self, root: int, j: int, cut: bool = False) -> tuple[sp.Matrix, list]:
        """(R, p) of frame j in frame ``root`` (an ancestor), every element named."""
        key = (root, j)
        if j == root:
            return sp.eye(3), [sp.Integer(0)] * 3
        if key in self._placed:
            return self._placed[key]
        ant = self.robot.frame(j).ant if not cut else next(
            c.frame.ant for c in self.robot.cuts if c.frame.j == j)
        R0, p0 = self.placement(root, ant)
        M = self._local(j, cut)
        R = R0 * M[:3, :3]
        p = [p0[r] + sum(R0[r, c] * M[c, 3] for c in range(3)) for r in range(3)]
        lab = self._label(root, j)
        R = sp.Matrix(3, 3, lambda r, c: self.prog.assign(f"{'snar'[c]}{'xyz'[r]}{lab}",
                                                            R[r, c]))
        p = [self.prog.assign(f"P{'xyz'[r]}{lab}", p[r]) for r in range(3)]
        self._placed[key] = (R, p)
        return R, p

    def _end_vectors(self, lp: Loop) -> dict:
        c = lp.cut
        Rc, Pc = self.placement(lp.root, c.frame.j, cut=True)
        Rj, Pj = self.placement(lp.root, c.closes)
        return {"Pc": Pc, "zc": list(Rc[:, 2]), "xc": list(Rc[:, 0]),
                "Pj": Pj, "zj": list(Rj[:, 2]), "xj": list(Rj[:, 0])}

    def _joints(self, lp: Loop):
        """(joint index, sigma, z_k, O_k, side sign) of the loop's joints, root frame."""
        for side, sgn in ((lp.side_a, 1), (lp.side_b, -1)):
            for j in side:
                f = self.robot.frame(j)
                if not f.is_joint:
                    continue
                R, p = self.placement(lp.root, j)
                yield self._index[j], f.sigma, list(R[:, 2]), p, sgn

    # -- rows and columns ------------------------------------------------------------------
    def _row_names(self, lp: Loop) -> list[str]:
        names = ["X", "Y", "Z", "U", "V", "W", "A", "B", "C"][:lp.size]
        return [f"E{n}{self._label(lp.k)}" for n in names]

    def residual(self) -> list[sp.Expr]:
        """The live rows of every loop (named), loop after loop."""
        if self._rows is None:
            self._rows = []
            for lp in self.loops:
                e = self._ends[lp.k]
                d = _sub(e["Pc"], e["Pj"])
                full = (d + _sub(e["zc"], e["zj"]) if not lp.prismatic else
                        _cross(d, e["zj"]) + _sub(e["zc"], e["zj"]) + _sub(e["xc"], e["xj"]))
                names = self._row_names(lp)
                self._rows += [self.prog.assign(names[r], full[r]) for r in lp.live]
        return self._rows

    def columns(self, ks: Sequence[int]) -> dict[int, list[sp.Expr]]:
        """d(rows)/dq_k for each joint k of ``ks`` (zero rows where a loop does not hold k),
        by the joints' screws."""
        todo = [k for k in ks if k not in self._cols]
        for k in todo:
            self._cols[k] = []
        for lp in self.loops:
            e = self._ends[lp.k]
            d = _sub(e["Pc"], e["Pj"])
            mine = {}
            for k, sigma, z, o, sgn in self._joints(lp):
                if k not in todo:
                    continue
                P, u, x = (e["Pc"], e["zc"], e["xc"]) if sgn > 0 else (e["Pj"], e["zj"],
                                                                        e["xj"])
                if sigma == 0:
                    dP, du, dx = _cross(z, _sub(P, o)), _cross(z, u), _cross(z, x)
                else:
                    dP, du, dx = z, [0, 0, 0], [0, 0, 0]
                dP, du, dx = _scale(sgn, dP), _scale(sgn, du), _scale(sgn, dx)
                if not lp.prismatic:
                    full = dP + du
                else:
                    dzj = _scale(-1, du) if sgn < 0 else [0, 0, 0]
                    full = _add(_cross(dP, e["zj"]), _cross(d, dzj)) + du + dx
                lab = self._label(lp.k)
                j = self.robot.joints[k].j
                mine[k] = [self.prog.assign(f"J{'XYZUVWABC'[r]}{lab}_{j}", full[r])
                           for r in lp.live]
            for k in todo:
                self._cols[k] += mine.get(k, [sp.Integer(0)] * len(lp.live))
        return {k: self._cols[k] for k in ks}

    # -- second order ------------------------------------------------------------------------
    def _side_motion(self, lp: Loop, side, end_R, end_p, qd, lab: str):
        """Velocity and acceleration (at qdd = 0) of the side's end point, and the first
        and second derivatives of its axes, from the root along the side (the forward
        recursion of Newton-Euler, eqs. [56], [57], [71], [72], in the root frame)."""
        prog = self.prog
        zero = [sp.Integer(0)] * 3
        w, dw, v, a, o = zero, zero, zero, zero, zero
        for j in side:
            f = self.robot.frame(j)
            R, p = self.placement(lp.root, j)
            r = _sub(p, o)
            v = _add(v, _cross(w, r))
            a = _add(a, _cross(dw, r), _cross(w, _cross(w, r)))
            o = p
            if f.is_joint:
                qdk = qd[self._index[j]]
                zq = _scale(qdk, list(R[:, 2]))
                if f.sigma == 0:
                    dw = _add(dw, _cross(w, zq))
                    w = _add(w, zq)
                else:
                    a = _add(a, _scale(2, _cross(w, zq)))
                    v = _add(v, zq)
            w = _vec(prog, f"WL{lab}_{j}", w)
            dw = _vec(prog, f"DWL{lab}_{j}", dw)
            v = _vec(prog, f"VL{lab}_{j}", v)
            a = _vec(prog, f"AL{lab}_{j}", a)
        r = _sub(end_p, o)
        vp = _add(v, _cross(w, r))
        ap = _add(a, _cross(dw, r), _cross(w, _cross(w, r)))
        axes = {}
        for name, u in (("z", list(end_R[:, 2])), ("x", list(end_R[:, 0]))):
            du = _cross(w, u)
            axes[name] = (du, _add(_cross(dw, u), _cross(w, du)))
        return vp, ap, axes

    def bias(self, qd: dict[int, sp.Expr]) -> list[sp.Expr]:
        """dJ/dt qd on the live rows (the rows' second derivative at qdd = 0), named; ``qd``
        the rate of every joint of the loops."""
        out = []
        for lp in self.loops:
            e = self._ends[lp.k]
            lab = self._label(lp.k)
            Rc, Pc = self.placement(lp.root, lp.cut.frame.j, cut=True)
            Rj, Pj = self.placement(lp.root, lp.cut.closes)
            vc, ac, axc = self._side_motion(lp, lp.side_a, Rc, Pc, qd, lab + "a")
            vj, aj, axj = self._side_motion(lp, lp.side_b, Rj, Pj, qd, lab + "b")
            dz = _sub(axc["z"][1], axj["z"][1])
            if not lp.prismatic:
                full = _sub(ac, aj) + dz
            else:
                d = _sub(Pc, Pj)
                vd, ad = _sub(vc, vj), _sub(ac, aj)
                zj = e["zj"]
                y = _add(_cross(ad, zj), _scale(2, _cross(vd, axj["z"][0])),
                         _cross(d, axj["z"][1]))
                full = y + dz + _sub(axc["x"][1], axj["x"][1])
            out += [self.prog.assign(f"G{'XYZUVWABC'[r]}{lab}", full[r]) for r in lp.live]
        return out


def _min_degree(pattern: list[set[int]], n: int) -> list[int]:
    """An elimination order of the unknowns 0..n-1 of a symmetric matrix with the sparsity
    ``pattern`` (pattern[i]: the j != i with a structural nonzero), by minimum degree
    (George & Liu): few fill-ins, so that independent legs stay independent."""
    adj = [set(p) for p in pattern]
    left = set(range(n))
    order = []
    while left:
        m = min(left, key=lambda i: (len(adj[i] & left), i))
        nb = adj[m] & left
        for i in nb:
            adj[i] |= nb - {i}
        order.append(m)
        left.remove(m)
    return order


class LeastSquares:
    """x with J x = b in the least-squares sense for several right-hand sides, J given by
    its columns on the same rows (one list of expressions per unknown), factorized once.

    As many rows as unknowns, 3 at most: the adjugate, det guarded relative to ``scale``
    (the product of the columns' norms at the reference configuration). Otherwise the
    normal equations J'J x = J'b by LDL' in a minimum-degree order; ``guard``: each pivot
    checked relative to its diagonal (status 1 where J loses column rank); ``damping``: the
    pivots of J'J + damping diag(J'J) + FLOOR (never zero, no guard)."""

    def __init__(self, prog: Program, cols: list[list[sp.Expr]], tag: str,
                 guard: bool = True, damping: float | None = None,
                 scale: float | None = None):
        self.prog, self.cols, self.tag = prog, cols, tag
        n = len(cols)
        m = len(cols[0]) if cols else 0
        self.n = n
        self.square = n == m and n <= 3 and damping is None
        if self.square:
            M = sp.Matrix(m, n, lambda r, c: cols[c][r])
            det = M.det()
            c = 1.0 / scale if scale else 1.0
            if guard:
                g = prog.guard(f"DJ{tag}", det * sp.Float(c) if c != 1.0 else det)
                idet = prog.assign(f"IJ{tag}", sp.Float(c) / g if c != 1.0 else 1 / g)
            else:
                idet = prog.assign(f"IJ{tag}", 1 / det)
            adj = M.adjugate()
            self.inv = sp.Matrix(n, n, lambda i, k: prog.assign(
                f"MI{tag}{index_label(i + 1, k + 1)}", adj[i, k] * idet))
            return
        pattern = [set() for _ in range(n)]
        nz = [[r for r in range(m) if cols[c][r] != 0] for c in range(n)]
        for a in range(n):
            for b in range(a + 1, n):
                if set(nz[a]) & set(nz[b]):
                    pattern[a].add(b)
                    pattern[b].add(a)
        self.order = _min_degree(pattern, n)
        N = {}
        for i, a in enumerate(self.order):
            for b in self.order[:i + 1]:
                e = sum(cols[a][r] * cols[b][r] for r in set(nz[a]) & set(nz[b]))
                N[a, b] = N[b, a] = e
        self.L: dict[tuple[int, int], sp.Expr] = {}
        self.inv_d: dict[int, sp.Expr] = {}
        D: dict[int, sp.Expr] = {}
        o = self.order
        for jj, j in enumerate(o):
            diag = prog.assign(f"NJ{tag}{index_label(j + 1)}", N[j, j])
            if damping is not None:
                base = diag * (1 + sp.Float(damping)) + sp.Float(FLOOR)
            else:
                base = diag
            dj = base - sum(self.L.get((j, k), 0) ** 2 * D[k] for k in o[:jj])
            if guard and damping is None:
                dj = prog.assign(f"DL{tag}{index_label(j + 1)}", dj)
                prog.guard(f"DR{tag}{index_label(j + 1)}", dj / diag)
                D[j] = dj
            else:
                D[j] = prog.assign(f"DL{tag}{index_label(j + 1)}", dj)
            self.inv_d[j] = prog.assign(f"DI{tag}{index_label(j + 1)}", 1 / D[j])
            for i in o[jj + 1:]:
                s = N[i, j] - sum(self.L.get((i, k), 0) * self.L.get((j, k), 0) * D[k]
                                  for k in o[:jj])
                if s != 0:
                    self.L[i, j] = prog.assign(f"LJ{tag}{index_label(i + 1, j + 1)}",
                                               s * self.inv_d[j])
        self._solves = 0

    def solve(self, rhs: list[sp.Expr], names: list[str] | None = None) -> list[sp.Expr]:
        """x (one expression per unknown, in the order of the columns) for the right-hand
        side ``rhs`` (one expression per row)."""
        prog, n = self.prog, self.n
        if self.square:
            x = [sum(self.inv[i, r] * rhs[r] for r in range(n)) for i in range(n)]
            return [prog.assign(names[i], x[i]) if names else x[i] for i in range(n)]
        self._solves += 1
        s = index_label(self._solves)
        g = {c: prog.assign(f"RJ{self.tag}{s}_{c + 1}",
                            sum(self.cols[c][r] * rhs[r] for r in range(len(rhs))))
             for c in range(n)}
        o = self.order
        y: dict[int, sp.Expr] = {}
        for jj, j in enumerate(o):
            y[j] = prog.assign(f"YJ{self.tag}{s}_{j + 1}",
                               g[j] - sum(self.L.get((j, k), 0) * y[k] for k in o[:jj]))
        x: dict[int, sp.Expr] = {}
        for jj in reversed(range(n)):
            j = o[jj]
            e = y[j] * self.inv_d[j] - sum(self.L.get((k, j), 0) * x[k] for k in o[jj + 1:])
            x[j] = prog.assign(names[j] if names else f"XJ{self.tag}{s}_{j + 1}", e)
        return [x[c] for c in range(n)]


def reference_scale(an: LoopAnalysis, loops: Sequence[Loop], unknown: Sequence[int]) -> float:
    """The product of the unknowns' column norms on the loops' rows at the reference
    configuration (the scale of a square system's determinant)."""
    J = an.jacobian(np.zeros(an.robot.dof))
    slices = dict(zip([lp.k for lp in an.loops], an.loop_slices()))
    rows = np.concatenate([np.arange(slices[lp.k].start, slices[lp.k].stop) for lp in loops])
    norms = np.linalg.norm(J[np.ix_(rows, list(unknown))], axis=0)
    s = float(np.prod(norms))
    return s if s > 0 else 1.0


def write_newton(prog: Program, an: LoopAnalysis, unknown: Sequence[int],
                 known: dict[int, sp.Expr], seed: dict[int, sp.Expr],
                 loops: Sequence[Loop] | None = None, steps: int = NEWTON_STEPS,
                 tol: float = CLOSURE_TOL, tag: str = "N") -> dict[int, sp.Expr]:
    """Gauss-Newton on every row of ``loops`` (default: all) over the joints ``unknown``
    from ``seed`` (joint index -> expression), the other joints of the loops at ``known``;
    then the guard ``<tag>OK``: the generated function returns 1 unless the sum of squares
    of all rows at the final values is below tol^2. Returns joint index -> final value.

    As many live rows as unknowns (up to 3): Newton's step by the adjugate, each
    determinant guarded. Otherwise the damped normal equations (never singular)."""
    loops = list(an.loops if loops is None else loops)
    joints = an.robot.joints
    cur = dict(seed)
    rows = sum(len(lp.live) for lp in loops)
    square = rows == len(unknown) and rows <= 3
    scale = reference_scale(an, loops, unknown) if square else None
    for it in range(1, steps + 1):
        ls = LoopSystem(prog, an, {**known, **cur}, loops, tag=f"{tag}{it}")
        E = ls.residual()
        cols = ls.columns(unknown)
        solver = LeastSquares(prog, [cols[k] for k in unknown], f"{tag}{it}",
                              guard=square, damping=None if square else DAMPING,
                              scale=scale)
        step = solver.solve(E)
        cur = {k: prog.assign(f"Q{index_label(joints[k].j)}_{it}", cur[k] - step[m])
               for m, k in enumerate(unknown)}
    final = LoopSystem(prog, an, {**known, **cur}, loops, tag=f"{tag}F").residual()
    res = sum(e ** 2 for e in final)
    prog.guard(f"{tag}OK", sp.Max(0, 1 - res * sp.Float(1 / tol ** 2)))
    return cur


def closure_program(an: LoopAnalysis, unknown: Sequence[int], name: str = "closure",
                    doc: str | None = None, loops: Sequence[Loop] | None = None,
                    steps: int = NEWTON_STEPS, tol: float = CLOSURE_TOL) -> Program:
    """A program solving the tree joints ``unknown`` (indices in the tree's joint order)
    from every other joint: inputs ``qk`` (the known joints, in the tree's order) and
    ``qu0`` (the seed of the unknowns), output ``qu``; status 1 unless every closure
    equation of ``loops`` (default: all) is below ``tol`` at ``qu``."""
    robot: Robot = an.robot
    joints = robot.joints
    unknown = list(unknown)
    knowns = [k for k in range(robot.dof) if k not in unknown]
    prog = Program(name=name, doc=doc or (
        f"Closure of the loops: joints [{', '.join(f'q{joints[k].j}' for k in unknown)}] "
        f"from the others by {steps} Gauss-Newton steps on all closure equations from the "
        f"seed qu0 (returns 1 unless every equation is below {tol:g} then)."),
        constants=dict(robot.constant_symbols))
    prog.reserve(*(s.name for s in robot.constant_symbols))
    prog.reserve(*(f"{p}{f.j}" for f in joints for p in ("q", "qd", "qdd")))
    qk = [symbol(f"q{joints[k].j}") for k in knowns]
    seed = [symbol(f"QS{joints[k].j}") for k in unknown]
    prog.inputs.append(Input("qk", tuple(qk), "known joint variables [" + ", ".join(
        f"q{joints[k].j}" for k in knowns) + "]"))
    prog.inputs.append(Input("qu0", tuple(seed), "seed of the unknown joints (the previous "
                             "solution)"))
    prog.reserve("qk", "qu0", *(s.name for s in seed))
    final = write_newton(prog, an, unknown, dict(zip(knowns, qk)), dict(zip(unknown, seed)),
                         loops, steps, tol)
    prog.add_output("qu", (len(unknown),), [final[k] for k in unknown],
                    "unknown joint variables [" + ", ".join(
                        f"q{joints[k].j}" for k in unknown) + "]")
    return prog
