"""Inverse geometric model of a parallel robot: every joint of the equivalent tree (the
actuated ones and the passive ones) from the platform's operational coordinates x, in
closed form leg by leg (``symgen.multibody.parallel_legs``: a distance, a pointing and a
wrist orientation per leg; Khalil & Dombre's IGM of each leg as a serial chain to a known
target, the platform frame K_i it closes on).

The pieces are shared by the other parallel-robot models: the platform coordinates as an
input, the virtual joints q_j = x_k - offset_k, the legs' joints written into a program
(solved, or with the actuated joints given: the closure of the structure in its actuated
joints).
"""

from __future__ import annotations

import sympy as sp

from ..multibody import parallel_legs as pl
from ..multibody.parallel import ParallelStructure
from ..multibody.robot import Robot, symbol
from ..symbolic.program import Program

COORD_DOC = ("platform coordinates x: the virtual joints' theta or r, offsets included "
             "(frames {frames})")


def coordinate_symbols(st: ParallelStructure, prefix: str = "x") -> tuple[sp.Symbol, ...]:
    return tuple(symbol(f"{prefix}{k + 1}") for k in range(st.m))


def new_program(robot: Robot, name: str, doc: str) -> Program:
    prog = Program(name=name, doc=doc, constants=dict(robot.constant_symbols))
    prog.reserve(*(s.name for s in robot.constant_symbols))
    prog.reserve(*(f"{p}{f.j}" for f in robot.joints for p in ("q", "qd", "qdd")))
    return prog


def add_coordinates(prog: Program, st: ParallelStructure, name: str = "x", prefix: str = "x",
                    doc: str | None = None) -> tuple[sp.Symbol, ...]:
    xs = coordinate_symbols(st, prefix)
    prog.add_input(name, xs, doc or COORD_DOC.format(
        frames=", ".join(str(j) for j in st.coordinates)))
    return xs


def assign_virtual(prog: Program, st: ParallelStructure, xs) -> list[sp.Expr]:
    """q_j = x_k - offset_k for the virtual joints; returns their totals q_j + offset_k
    (the expressions the platform's pose is written with)."""
    totals = []
    for f, x in zip(st.coordinate_frames(), xs):
        off = pl.offset(f)
        prog.assignments.append((f.q, sp.sympify(x) - off))
        totals.append(f.q + off)
    return totals


def write_legs(prog: Program, st: ParallelStructure, totals, known: bool = False,
               poses: dict | None = None) -> dict[int, object]:
    """Every leg joint into ``prog`` (assignments q_j = ...) for the platform totals
    ``totals`` (``assign_virtual``). ``known``: the actuated joints are the program's q_j
    symbols (inputs), not solved. Returns the totals (Angle or r) of every leg joint."""
    alg = pl.Sym(prog)
    robot = st.robot
    T = poses if poses is not None else pl.platform_pose(alg, robot, st.coordinates,
                                                          st.platform, list(totals))
    out: dict[int, object] = {}
    for lp in st.legs:
        given = None
        if known:
            f = robot.frame(lp.actuated)
            t = f.q + pl.offset(f)
            given = pl.Angle(alg.cos(t), alg.sin(t)) if f.sigma == 0 else t
        tot = pl.solve_leg(alg, robot, lp, st.geometry[lp.index], st.branches, T[lp.target],
                           known=given)
        for j in lp.joints:
            f = robot.frame(j)
            if known and j == lp.actuated:
                continue
            prog.assignments.append((f.q, pl.joint_value(alg, f, tot[j])))
        out.update(tot)
    return out


def rate_rules(st: ParallelStructure, totals: dict) -> dict:
    """Rules for ``symbolic.rates.forward`` over the legs written by ``write_legs``: a
    revolute joint's q from its total's (cos, sin): q' = c s' - s c', q'' = c s'' - s c''
    (no atan2 differentiated); an angle solving X sin + Y cos = Z (type 2): implicitly,
    t' (X c - Y s) = Z' - X' s - Y' c with X c - Y s = -eps R, and
    t'' (X c - Y s) = Z'' - X'' s - Y'' c - 2 t' (X' c - Y' s) + t'^2 Z; then c' = -s t',
    s' = c t', c'' = -c t'^2 - s t'', s'' = -s t'^2 + c t''."""
    rules = {}
    for j, tot in totals.items():
        f = st.robot.frame(j)
        if f.sigma != 0 or not isinstance(tot, pl.Angle):
            continue
        c, s = tot.c, tot.s

        def angle(r1, r2, memo, c=c, s=s):
            return c * r1(s) - s * r1(c), (c * r2(s) - s * r2(c) if r2 else 0)

        rules[f.q] = angle
        if tot.eq is None or not (isinstance(c, sp.Symbol) and isinstance(s, sp.Symbol)):
            continue
        X, Y, Z, R, eps = tot.eq

        def theta(r1, r2, memo, X=X, Y=Y, Z=Z, R=R, eps=eps, c=c, s=s, j=j):
            def make():
                k = -eps / R
                t1 = (r1(Z) - r1(X) * s - r1(Y) * c) * k
                if r2 is None:
                    return [t1]
                t2 = (r2(Z) - r2(X) * s - r2(Y) * c
                      - 2 * t1 * (r1(X) * c - r1(Y) * s) + t1 * t1 * Z) * k
                return [t1, t2]

            return memo((f"TH{j}_", j), make)

        def cos_rule(r1, r2, memo, theta=theta, c=c, s=s):
            t = theta(r1, r2, memo)
            return -s * t[0], (-c * t[0] ** 2 - s * t[1] if r2 else 0)

        def sin_rule(r1, r2, memo, theta=theta, c=c, s=s):
            t = theta(r1, r2, memo)
            return c * t[0], (-s * t[0] ** 2 + c * t[1] if r2 else 0)

        rules[c], rules[s] = cos_rule, sin_rule
    return rules


def igm_parallel(st: ParallelStructure) -> Program:
    robot = st.robot
    prog = new_program(robot, "igm_parallel", "Inverse geometric model of the parallel "
                       "robot: every joint of the equivalent tree (virtual, actuated, "
                       "passive) from the platform coordinates x, in closed form leg by leg "
                       "(a distance: the type-2 equation; a pointing; a wrist orientation), "
                       "on the branches of the reference configuration; returns 1 where a "
                       "leg cannot reach the pose or a joint would be beyond its limits.")
    xs = add_coordinates(prog, st)
    write_legs(prog, st, assign_virtual(prog, st, xs))
    for f in robot.joints:  # the table's joint limits: a pose beyond them is refused too
        if f.limits is not None:
            lo, hi = (sp.Float(v) for v in f.limits)
            prog.guard(f"LIM{f.j}", sp.Max(0, f.q - lo) * sp.Max(0, hi - f.q))
    prog.add_output("q", (robot.dof,), [f.q for f in robot.joints],
                    "every tree joint variable [" + ", ".join(f"q{f.j}" for f in robot.joints)
                    + "]")
    return prog
