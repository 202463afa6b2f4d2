"""Dynamics of a parallel robot in its platform coordinates, in Khalil & Ibrahim's form
("General solution of the dynamic model of parallel robots", J. Intell. Robot. Syst.
2007; Khalil & Dombre, ch. 7 and 9).

In symgen's table form the equivalent tree is the platform on its chain of virtual joints
(massless: their torques are the platform's Newton-Euler wrench projected on them) and
every leg as a free branch from the base. With q(x) every tree joint from the platform
coordinates (the closed-form inverse geometric model, ``parallel_igm``) and
K = dq/dx (n x m; identity rows for the virtual joints, the legs' inverse kinematic
models L_i below them), virtual work gives the generalized forces in x of the tree's
Newton-Euler torques Gamma_tree(q, qd, qdd) (qd = K xd, qdd = K xdd + K' xd):

    F_x = K' Gamma_tree = J_P' W_P + sum_i L_i' Gamma_i

(J_P' W_P: the platform's Newton-Euler wrench on the virtual chain; Gamma_i: leg i's
inverse dynamic model as a free chain), and the actuators produce them through
qd_a = B^-1 A xd (Gosselin-Angeles): F_x = A' B^-T Gamma_a, so

    Gamma_a = B' A^-T F_x                                          (idm_parallel)
    Lambda(x) = K' M K,  Lambda xdd = A' B^-T Gamma_a - K' Gamma_tree(q, qd, K' xd)  (ddm)

M the tree's inertia matrix (composite links); B is diagonal, so B^-T Gamma_a divides each
actuator torque by its leg's B_ii (a type-1 singularity refused), and A^-T is a type-2 one
refused. The identification model is Gamma_a = B' A^-T K' Phi_tree chi, on the closed
structure's base parameters. The rates qd, qdd of the tree come from differentiating the
inverse geometric model's straight-line program along x (``symbolic.rates``), not from
inverting any leg Jacobian.
"""

from __future__ import annotations

import sympy as sp

from ..multibody import parallel_legs as pl
from ..multibody.parallel import ParallelStructure
from ..multibody.robot import index_label, symbol
from ..symbolic.program import Program
from ..symbolic.rates import forward
from . import dynamics
from . import parallel_igm as igm
from .parallel_jacobians import Constraints
from .parallel_linalg import ldl_solve_spd, solve


class PlatformState:
    """Every tree joint from x (and its rates) written into ``prog``: q, qd, qdd assigned
    to the tree's symbols, K = dq/dx, and the constraints' A and B."""

    def __init__(self, prog: Program, st: ParallelStructure, xs, xd=None, xdd=None,
                 jacobian: bool = True):
        robot = st.robot
        start = len(prog.assignments)
        totals = igm.assign_virtual(prog, st, xs)
        alg = pl.Sym(prog)
        poses = pl.platform_pose(alg, robot, st.coordinates, st.platform, totals)
        self.legs = igm.write_legs(prog, st, totals, poses=poses)
        stop = len(prog.assignments)
        if xd is not None:
            first = dict(zip(xs, xd))
            second = dict(zip(xs, xdd)) if xdd is not None else None
            d1, d2 = forward(prog, start, first, second, label="_t", stop=stop,
                             rules=igm.rate_rules(st, self.legs))
            for f in robot.joints:
                prog.assignments.append((symbol(f"qd{f.j}"), d1.get(f.q, sp.Integer(0))))
            if second is not None:
                for f in robot.joints:
                    prog.assignments.append((symbol(f"qdd{f.j}"), d2.get(f.q, sp.Integer(0))))
        self.K = None
        if jacobian:
            K = [[sp.Integer(0)] * st.m for _ in robot.joints]
            for k in range(st.m):
                first = {x: (1 if m == k else 0) for m, x in enumerate(xs)}
                d1, _ = forward(prog, start, first, label=f"_x{k + 1}", stop=stop,
                                rules=igm.rate_rules(st, self.legs))
                for r, f in enumerate(robot.joints):
                    K[r][k] = d1.get(f.q, sp.Integer(0))
            self.K = K
            at = [self.legs[j] for j in st.actuated_legs()]
            self.c = Constraints(prog, st, totals, at, poses=poses)


def _trig_map(st: ParallelStructure, legs: dict) -> dict:
    """sin/cos of every leg joint's angle (with and without its offset) -> the values the
    legs' solution already has (no libm call in the tree's part)."""
    out = {}
    for j, tot in legs.items():
        f = st.robot.frame(j)
        if f.sigma != 0:
            continue
        off = pl.offset(f)
        co, so = sp.cos(off), sp.sin(off)
        out[sp.sin(f.theta)], out[sp.cos(f.theta)] = tot.s, tot.c
        out.setdefault(sp.sin(f.q), tot.s * co - tot.c * so)
        out.setdefault(sp.cos(f.q), tot.c * co + tot.s * so)
    return out


def merge(prog: Program, tree: Program, trig: dict | None = None) -> dict:
    """The tree program's assignments after ``prog``'s (which assigns the tree's q, qd, qdd);
    its parameter inputs (base parameters, gravity) join prog's. A name the tree defines
    that ``prog`` already uses is renamed in the tree's part (the same definition is kept
    once). Returns the tree's outputs (name -> expressions), renamed."""
    have = dict(prog.assignments)
    rename: dict = {}
    out = []
    for s, e in tree.assignments:
        e = e.xreplace(rename)
        if trig:
            e = e.xreplace(trig)
        if s in have:
            if have[s] == e:
                continue
            s2 = prog.fresh(s.name)
            rename[s] = s2
            s = s2
        elif s.name in prog._names:
            s2 = prog.fresh(s.name)
            rename[s] = s2
            s = s2
        prog.reserve(s.name)
        out.append((s, e))
    prog.assignments += out
    prog.guards += [rename.get(g, g) for g in tree.guards]
    for inp in tree.inputs:
        if inp.parameter and inp.name not in {i.name for i in prog.inputs}:
            prog.add_input(inp.name, inp.symbols, inp.doc, parameter=True)
    return {o.name: [e.xreplace(rename) for e in o.exprs] for o in tree.outputs}


def _coords(prog, st):
    xs = igm.add_coordinates(prog, st)
    xd = igm.add_coordinates(prog, st, "xd", "xd", "platform coordinate rates")
    return xs, xd


def _project(prog, s: PlatformState, tau, label) -> list:
    """F_x = K' tau (the generalized forces in x of the tree's torques)."""
    m = len(s.K[0])
    return [prog.assign(f"{label}{index_label(k + 1)}",
                        sum(s.K[r][k] * tau[r] for r in range(len(tau)))) for k in range(m)]


def _actuators(prog, s: PlatformState, F, label) -> list:
    """Gamma_a = B' A^-T F_x."""
    c = s.c
    m = len(F)
    (y,) = solve(prog, c.A, [F], label, transpose=True)
    return [c.B[i, i] * y[i] for i in range(m)]


def idm_parallel(st: ParallelStructure, gyro: str, base) -> Program:
    m = st.m
    prog = igm.new_program(st.robot, "idm_parallel", "Inverse dynamic model of the parallel "
                           "robot in its platform coordinates (Khalil-Ibrahim): the actuated "
                           "torques Gamma_a = B' A^-T K' Gamma_tree(q, qd, qdd) for the "
                           "platform motion x, xd, xdd (q and its rates from the legs' "
                           "closed-form solution; returns 1 at a type-1 or type-2 "
                           "singularity or out of reach).")
    xs, xd = _coords(prog, st)
    xdd = igm.add_coordinates(prog, st, "xdd", "xdd", "platform coordinate accelerations")
    s = PlatformState(prog, st, xs, xd, xdd)
    tree = dynamics.idm(st.robot, gyro=gyro, base=base)
    tau = merge(prog, tree, _trig_map(st, s.legs))["tau"]
    F = _project(prog, s, tau, "FX")
    prog.add_output("tau", (m,), _actuators(prog, s, F, "GA"),
                    "actuated joint torques/forces, in the order of q_a")
    return prog


def inertia_parallel(st: ParallelStructure, base) -> Program:
    m = st.m
    n = st.robot.dof
    prog = igm.new_program(st.robot, "inertia_parallel", "Inertia matrix of the parallel "
                           "robot in its platform coordinates: Lambda(x) = K' A_tree K, "
                           "K = dq/dx (kinetic energy xd' Lambda xd / 2), symmetric positive "
                           "definite.")
    xs = igm.add_coordinates(prog, st)
    s = PlatformState(prog, st, xs)
    tree = dynamics.inertia(st.robot, "composite", base)
    M = merge(prog, tree, _trig_map(st, s.legs))["A"]
    prog.add_output("Lambda", (m, m), _congruence(prog, s.K, M, n, m),
                    f"Lambda, {m} x {m} row-major")
    return prog


def _congruence(prog, K, M, n, m) -> list:
    MK = [[prog.assign(f"MK{index_label(r + 1, k + 1)}",
                       sum(M[r * n + c] * K[c][k] for c in range(n))) for k in range(m)]
          for r in range(n)]
    L = sp.zeros(m, m)
    for a in range(m):
        for b in range(a, m):
            L[a, b] = L[b, a] = prog.assign(f"LX{index_label(a + 1, b + 1)}",
                                            sum(K[r][a] * MK[r][b] for r in range(n)))
    return list(L)


def ddm_parallel(st: ParallelStructure, gyro: str, base) -> Program:
    m = st.m
    n = st.robot.dof
    prog = igm.new_program(st.robot, "ddm_parallel", "Direct dynamic model of the parallel "
                           "robot in its platform coordinates: xdd from the actuated torques, "
                           "Lambda xdd = A' B^-T Gamma_a - K' Gamma_tree(q, qd, K' xd) "
                           "(Khalil-Ibrahim), by LDL' (returns 1 at a singular configuration).")
    xs, xd = _coords(prog, st)
    tau = [symbol(f"GAMX{k + 1}") for k in range(m)]
    prog.add_input("tau", tau, "actuated joint torques/forces, in the order of q_a")
    s = PlatformState(prog, st, xs, xd, [0] * m)
    tree = dynamics.fused_dynamics(st.robot, gyro, "composite", base)
    outs = merge(prog, tree, _trig_map(st, s.legs))
    h = _project(prog, s, outs["tau"], "HX")
    c = s.c
    g = [prog.assign(f"GB{index_label(i + 1)}",
                     tau[i] / prog.guard(f"BD{index_label(i + 1)}", c.B[i, i]))
         for i in range(m)]
    rhs = [sum(c.A[i, k] * g[i] for i in range(m)) - h[k] for k in range(m)]
    Lam = sp.Matrix(m, m, _congruence(prog, s.K, outs["A"], n, m))
    prog.add_output("xdd", (m,), ldl_solve_spd(prog, Lam, rhs, "DX"),
                    "platform coordinate accelerations")
    return prog


def regressor_parallel_full(st: ParallelStructure, base) -> Program:
    """Gamma_a = Phi_x chi with a column per tree base parameter (restricted to the
    closed structure's base parameters by ``restrict``)."""
    m = st.m
    prog = igm.new_program(st.robot, "regressor_parallel", "")
    xs, xd = _coords(prog, st)
    xdd = igm.add_coordinates(prog, st, "xdd", "xdd", "platform coordinate accelerations")
    s = PlatformState(prog, st, xs, xd, xdd)
    tree = dynamics.regressor(st.robot, base)
    out = merge(prog, tree, _trig_map(st, s.legs))["Phi"]
    n = st.robot.dof
    cols = len(out) // n
    F = [[prog.assign(f"PX{index_label(k + 1, c + 1)}",
                      sum(s.K[r][k] * out[r * cols + c] for r in range(n))) for k in range(m)]
         for c in range(cols)]
    ys = solve(prog, s.c.A, F, "PA", transpose=True)
    phi = [[s.c.B[i, i] * ys[c][i] for c in range(cols)] for i in range(m)]
    prog.add_output("Phi", (m, cols), [v for row in phi for v in row],
                    f"Phi_x, {m} x {cols} row-major; column k multiplies the tree's base "
                    "parameter k")
    return prog


def restrict(prog: Program, cb, robot) -> Program:
    """The parallel regressor on the closed structure's base parameters (``cb``)."""
    prog = prog.copy()
    o = prog.outputs[0]
    rows, cols = o.shape
    exprs = [o.exprs[r * cols + c] for r in range(rows) for c in cb.kept]
    prog.outputs = []
    prog.add_output("Phi", (rows, len(cb.kept)), exprs,
                    f"Phi_x, {rows} x {len(cb.kept)} row-major; column k multiplies the "
                    "closed structure's base parameter k (base_parameters_closed)")
    prog.doc = ("Identification model of the parallel robot in its platform coordinates: "
                "Gamma_a = Phi_x(x, xd, xdd) chi_closed = B' A^-T K' Phi_tree chi, chi_closed "
                "the closed structure's base parameters (base_parameters_closed).")
    return prog
