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


def igm_parallel(st: ParallelStructure) -> Program:
    robot = st.robot
    prog = new_program(robot, "igm_parallel", "Inverse geometric model of the parallel "
                       "robot: every joint of the equivalent tree (virtual, actuated, "
                       "passive) from the platform coordinates x, in closed form leg by leg "
                       "(a distance: the type-2 equation; a pointing; a wrist orientation), "
                       "on the branches of the reference configuration; returns 1 where a "
                       "leg cannot reach the pose.")
    xs = add_coordinates(prog, st)
    write_legs(prog, st, assign_virtual(prog, st, xs))
    prog.add_output("q", (robot.dof,), [f.q for f in robot.joints],
                    "every tree joint variable [" + ", ".join(f"q{f.j}" for f in robot.joints)
                    + "]")
    return prog
