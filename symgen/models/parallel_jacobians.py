"""Kinematic Jacobians of a parallel robot (Gosselin & Angeles 1990, "Singularity analysis
of closed-loop kinematic chains"): with the legs' constraint equations

    F_i(x, q_a) = |W_i(x) - S_i(q_ai)|^2 - l_i(q_ai)^2 = 0     (one per leg)

(W_i the leg's platform joint centre, S_i the centre of its pointing joints, l_i their
distance: ``symgen.multibody.parallel_legs``), differentiating along a motion gives
A xd = B qd_a with A = dF/dx (m x m) and B = -dF/dq_a, diagonal since each leg has one
actuated joint:

    A_ik = 2 (W_i - S_i) . dW_i/dx_k     (dW/dx_k: the k-th virtual joint's screw)
    B_ii = 2 (W_i - S_i) . dS_i/dq_ai + d(l_i^2)/dq_ai

Type-1 (serial) singularities are det B = prod B_ii = 0 (a leg at the boundary of its
workspace: the two roots of its distance equation meet); type-2 (parallel) ones det A = 0
(the platform gains a motion with the actuators locked). Both determinants are written in
closed form (det A by Laplace's expansion beyond 3 x 3); the inverse kinematic model
qd_a = B^-1 A xd refuses a type-1 singularity, the direct one xd = A^-1 B qd_a a type-2
one, each with a status as ``ijacobian`` does. With revolute platform coordinates (Euler
angles) A also vanishes where the angles do (pitch +-pi/2 for Rz Ry Rx).
"""

from __future__ import annotations

import sympy as sp

from ..multibody import parallel_legs as pl
from ..multibody.parallel import ParallelStructure
from ..multibody.robot import symbol
from ..symbolic.names import index_label
from ..symbolic.program import Program
from . import parallel_igm as igm
from .parallel_linalg import det, solve


def actuated_inputs(prog: Program, st: ParallelStructure, name="qa", prefix="q",
                    doc="actuated joint variables") -> list:
    robot = st.robot
    act = [robot.frame(j) for j in st.actuated_legs()]
    syms = tuple(symbol(f"{prefix}{f.j}") for f in act)
    prog.add_input(name, syms, f"{doc} [" + ", ".join(f"{prefix}{f.j}" for f in act) + "]")
    return list(syms)


def actuated_totals(alg, st: ParallelStructure) -> list:
    """Each leg's actuated joint total from its q_j symbol: an Angle or r."""
    out = []
    for j in st.actuated_legs():
        f = st.robot.frame(j)
        t = f.q + pl.offset(f)
        out.append(pl.Angle(alg.cos(t), alg.sin(t)) if f.sigma == 0 else t)
    return out


class Constraints:
    """F, A and B written into a program at platform totals ``xt`` and actuated totals
    ``at`` (``actuated_totals``); ``poses``: the platform's frames when already written."""

    def __init__(self, prog: Program, st: ParallelStructure, xt, at, poses=None,
                 label: str = ""):
        alg = pl.Sym(prog)
        robot = st.robot
        T = poses if poses is not None else pl.platform_pose(alg, robot, st.coordinates,
                                                              st.platform, list(xt))
        m = st.m
        self.T = T
        self.F, self.d, self.S = [], [], []
        A = sp.zeros(m, m)
        B = sp.zeros(m, m)
        for i, (lp, tot) in enumerate(zip(st.legs, at)):
            lab = f"{label}{index_label(i + 1)}"
            S, l2, dS, dl2 = pl.distance_terms(alg, robot, lp, st.geometry[lp.index], tot)
            S = pl.named_vec(alg, f"SD{lab}_", S)
            W = T[lp.target][1]
            d = pl.named_vec(alg, f"DD{lab}_", pl.sub(W, S))
            self.S.append(S)
            self.d.append(d)
            self.F.append(prog.assign(f"FC{lab}", pl.dot(d, d) - l2))
            for k in range(m):
                A[i, k] = prog.assign(f"AJ{label}{index_label(i + 1, k + 1)}",
                                      2 * pl.dot(d, pl.point_rate(T, st.coordinates, robot, W,
                                                                  k)))
            B[i, i] = prog.assign(f"BJ{label}{index_label(i + 1)}",
                                  2 * pl.dot(d, dS) + dl2)
        self.A, self.B = A, B


def _state(prog: Program, st: ParallelStructure):
    xs = igm.add_coordinates(prog, st)
    qa = actuated_inputs(prog, st)
    alg = pl.Sym(prog)
    xt = igm.assign_virtual(prog, st, xs)
    return xs, qa, Constraints(prog, st, xt, actuated_totals(alg, st))


def jacobians_parallel(st: ParallelStructure) -> Program:
    m = st.m
    prog = igm.new_program(st.robot, "jacobians_parallel", "Kinematic Jacobians of the "
                           "parallel robot, A xd = B qd_a (Gosselin-Angeles): A = dF/dx, "
                           "B = -dF/dq_a of the legs' constraints F_i = |W_i - S_i|^2 - "
                           "l_i^2 at the platform coordinates x and the actuated joints q_a.")
    _, _, c = _state(prog, st)
    prog.add_output("A", (m, m), list(c.A), f"A, {m} x {m} row-major (legs, coordinates)")
    prog.add_output("B", (m, m), list(c.B), f"B, {m} x {m} row-major, diagonal")
    return prog


def ikm_parallel(st: ParallelStructure) -> Program:
    m = st.m
    prog = igm.new_program(st.robot, "ikm_parallel", "Inverse kinematic model of the "
                           "parallel robot: qd_a = B^-1 A xd (Gosselin-Angeles); returns 1 "
                           "at a type-1 singularity (a B_ii vanishes: a leg at its "
                           "workspace boundary).")
    _, _, c = _state(prog, st)
    xd = igm.add_coordinates(prog, st, "xd", "xd", "platform coordinate rates")
    out = []
    for i in range(m):
        b = prog.guard(f"BI{index_label(i + 1)}", c.B[i, i])
        out.append(sum(c.A[i, k] * xd[k] for k in range(m)) / b)
    prog.add_output("qda", (m,), out, "actuated joint rates")
    return prog


def dkm_parallel(st: ParallelStructure) -> Program:
    m = st.m
    prog = igm.new_program(st.robot, "dkm_parallel", "Direct kinematic model of the "
                           "parallel robot: xd = A^-1 B qd_a (Gosselin-Angeles); returns 1 at "
                           "a type-2 singularity (det A vanishes: the platform moves with the "
                           "actuators locked).")
    _, _, c = _state(prog, st)
    qda = actuated_inputs(prog, st, "qda", "qd", "actuated joint rates")
    if m > 3:
        prog.guard("DETA", det(prog, c.A, "DA"))
    rhs = [c.B[i, i] * qda[i] for i in range(m)]
    (xd,) = solve(prog, c.A, [rhs], "KA")
    prog.add_output("xd", (m,), xd, "platform coordinate rates")
    return prog


def singularity_parallel(st: ParallelStructure) -> Program:
    prog = igm.new_program(st.robot, "singularity_parallel", "Singularity tests of the "
                           "parallel robot, in closed form: det B (type 1, serial: a leg at "
                           "its workspace boundary) and det A (type 2, parallel: the platform "
                           "gains a motion with the actuators locked), Gosselin-Angeles.")
    _, _, c = _state(prog, st)
    m = st.m
    dB = sp.Mul(*[c.B[i, i] for i in range(m)])
    prog.add_output("s", (2,), [dB, det(prog, c.A, "DA")], "[det B, det A]")
    return prog
