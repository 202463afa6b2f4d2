"""A parallel robot's loops solved through its structure, for the models of the closed
structure in its actuated joints (``closed_models``: each tree model closed by
q = (q_a, q_p(q_a)) and projected by G = [I; W], Khalil & Dombre ch. 7).

The passive joints (the virtual ones, whose values are the platform's coordinates, and the
legs' passive joints) follow from the platform pose: x from q_a by the direct geometric
model (closed form: spheres or circles; else x is an input, the ``dgm_parallel`` solution),
then each leg's joints from x and its actuated joint (``parallel_igm.write_legs``). Their
rates: xd = J qd_a, J = A^-1 B (Gosselin-Angeles, ``parallel_jacobians``), and
xdd = A^-1 (B qdd_a - F''), F'' the constraints' second derivative along (xd, qd_a) at zero
accelerations; the legs' rates by differentiating their solution along (x, q_a)
(``symbolic.rates``). So W = dq_p/dq_a is exact for any number of passive joints, with no
choice of closure equations.

The same interface as ``closed_loop.Closure`` (``write_positions``, ``write_w``,
``write_rates``, ``iterative``), and the functions ``passive``, ``loop_jacobian`` and
``loop_rates`` of the closed structure.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from ..multibody import parallel_legs as pl
from ..multibody.parallel import ParallelStructure
from ..multibody.robot import Robot, index_label, symbol
from ..symbolic.program import Input, Program
from ..symbolic.rates import forward
from . import parallel_dgm, parallel_igm
from .parallel_jacobians import Constraints, actuated_totals
from .parallel_linalg import solve


@dataclass
class ParallelKinematics:
    W: dict  # (passive index, actuated index) -> expression
    J: list  # J[k][a] = dx_k/dq_a
    constraints: Constraints
    start: int  # index of the first position assignment after x is known
    x: list  # the platform coordinates' symbols


class _Indices:
    def __init__(self, robot: Robot):
        self.robot = robot
        self.actuated = [k for k, f in enumerate(robot.joints) if f.mu == 1]
        self.passive = [k for k, f in enumerate(robot.joints) if f.mu == 0]


class ParallelClosure:
    """``closed_loop.Closure``'s interface for a parallel robot."""

    def __init__(self, st: ParallelStructure):
        self.st = st
        self.robot: Robot = st.robot
        self.an = _Indices(st.robot)
        self.iterative = st.dgm == "newton"
        self._state: dict[int, dict] = {}

    def __getstate__(self) -> dict:
        """Picklable (a build's results go back from a worker process with their
        ``RobotData``): without the per-program scratch of the programs being written (their
        rate rules are local functions), which no finished program needs."""
        return {**self.__dict__, "_state": {}}

    # -- geometry -------------------------------------------------------------------------------
    def write_positions(self, prog: Program) -> None:
        """q_p: the virtual joints from x (the closed-form DGM, or the input x of an
        iterative one), the legs' passive joints from x and q_a."""
        st = self.st
        if self.iterative:
            xs = parallel_igm.coordinate_symbols(st)
            k = next((m for m, i in enumerate(prog.inputs) if i.name == "qa"), -1) + 1
            prog.inputs.insert(k, Input("x", xs, "platform coordinates (from dgm_parallel)"))
            prog.reserve("x", *(s.name for s in xs))
            x = list(xs)
        else:
            modes = parallel_dgm.closed_form(prog, st)
            x = []
            for k, e in enumerate(modes[0]):
                s = prog.fresh(f"XP{index_label(k + 1)}")
                prog.assignments.append((s, sp.sympify(e)))
                x.append(s)
        start = len(prog.assignments)
        totals = parallel_igm.assign_virtual(prog, st, x)
        alg = pl.Sym(prog)
        poses = pl.platform_pose(alg, self.robot, st.coordinates, st.platform, totals)
        legs = parallel_igm.write_legs(prog, st, totals, known=True, poses=poses)
        self._state[id(prog)] = {"x": x, "totals": totals, "poses": poses, "start": start,
                                 "pos_end": len(prog.assignments),
                                 "rules": parallel_igm.rate_rules(st, legs)}

    # -- kinematic constraints ------------------------------------------------------------------
    def write_w(self, prog: Program) -> ParallelKinematics:
        st, robot = self.st, self.robot
        state = self._state[id(prog)]
        x, start = state["x"], state["start"]
        alg = pl.Sym(prog)
        c = Constraints(prog, st, state["totals"], actuated_totals(alg, st),
                        poses=state["poses"])
        end = len(prog.assignments)
        m = st.m
        cols = solve(prog, c.A, [[c.B[i, i] if i == a else 0 for i in range(m)]
                                 for a in range(m)], "JX")
        J = [[cols[a][k] for a in range(m)] for k in range(m)]
        act = [robot.frame(j) for j in st.actuated_legs()]
        index = {f.j: k for k, f in enumerate(robot.joints)}
        W: dict = {}
        for a, fa in enumerate(act):
            first = {xk: J[k][a] for k, xk in enumerate(x)}
            first.update({f.q: (1 if f is fa else 0) for f in act})
            d1, _ = forward(prog, start, first, label=f"_{index_label(fa.j)}",
                            stop=state["pos_end"], rules=state["rules"])
            for k in self.an.passive:
                q = robot.joints[k].q
                W[k, index[fa.j]] = d1.get(q, sp.Integer(0))
        state.update(constraints=c, J=J, end=end)
        return ParallelKinematics(W, J, c, start, x)

    def write_rates(self, prog: Program, kin: ParallelKinematics, qda, qdda=None) -> None:
        """qd_p (and qdd_p) assigned to the passive rate symbols."""
        st, robot = self.st, self.robot
        state = self._state[id(prog)]
        m = st.m
        act = [robot.frame(j) for j in st.actuated_legs()]
        xd = [prog.assign(f"XD{index_label(k + 1)}",
                          sum(kin.J[k][a] * qda[a] for a in range(m))) for k in range(m)]
        first = {xk: v for xk, v in zip(kin.x, xd)}
        first.update({f.q: v for f, v in zip(act, qda)})
        if qdda is None:
            d1, _ = forward(prog, kin.start, first, label="_t", stop=state["pos_end"],
                            rules=state["rules"])
            for k in self.an.passive:
                f = robot.joints[k]
                prog.assignments.append((symbol(f"qd{f.j}"), d1.get(f.q, sp.Integer(0))))
            return
        # the constraints' drift F'' (zero accelerations), then xdd = A^-1 (B qdda - F'')
        zero = {s: 0 for s in first}
        # over the constraints only (and the platform's pose they read), not the legs
        _, d2 = forward(prog, state["pos_end"], first, zero, label="_z", stop=state["end"])
        c = kin.constraints
        rhs = [c.B[i, i] * qdda[i] - d2.get(c.F[i], 0) for i in range(m)]
        (xdd,) = solve(prog, c.A, [rhs], "XA")
        second = {xk: v for xk, v in zip(kin.x, xdd)}
        second.update({f.q: v for f, v in zip(act, qdda)})
        d1, d2 = forward(prog, kin.start, first, second, label="_t", stop=state["pos_end"],
                         rules=state["rules"])
        for k in self.an.passive:
            f = robot.joints[k]
            prog.assignments.append((symbol(f"qd{f.j}"), d1.get(f.q, sp.Integer(0))))
        for k in self.an.passive:
            f = robot.joints[k]
            prog.assignments.append((symbol(f"qdd{f.j}"), d2.get(f.q, sp.Integer(0))))


# -- programs --------------------------------------------------------------------------------------
def _program(cl: ParallelClosure, name: str, doc: str, which) -> Program:
    from .closed_loop import _closure_program

    return _closure_program(cl.robot, name, doc, which)


def passive(cl: ParallelClosure) -> Program:
    r, st = cl.robot, cl.st
    pas = r.passive
    if cl.iterative:
        prog = _program(cl, "passive", "Geometric constraints: the passive joints q_p(q_a) "
                        "(the virtual ones, whose values are the platform's coordinates, and "
                        "the legs' passive joints) by the direct geometric model's "
                        f"{parallel_dgm.NEWTON_STEPS} Newton iterations from the seed x0, "
                        "then leg by leg (returns 1 if the legs' constraints are not met to "
                        f"{parallel_dgm.NEWTON_TOL:g}).", ("qa",))
        seed = parallel_igm.add_coordinates(prog, st, "x0", "xs", "seed of the platform "
                                            "coordinates (the previous solution)")
        x = parallel_dgm.newton(prog, st, seed)
        totals = parallel_igm.assign_virtual(prog, st, x)
        parallel_igm.write_legs(prog, st, totals, known=True)
    else:
        prog = _program(cl, "passive", "Geometric constraints: the passive joints q_p(q_a) "
                        "(the virtual ones, whose values are the platform's coordinates, and "
                        "the legs' passive joints) in closed form: the direct geometric "
                        "model, then leg by leg (returns 1 where a loop cannot be "
                        "assembled).", ("qa",))
        cl.write_positions(prog)
    prog.add_output("qp", (len(pas),), [f.q for f in pas],
                    "passive joint variables [" + ", ".join(f"q{f.j}" for f in pas) + "]")
    return prog


def loop_jacobian(cl: ParallelClosure) -> Program:
    pas, act = cl.an.passive, cl.an.actuated
    prog = _program(cl, "loop_jacobian", "Kinematic constraints: qd_p = W qd_a, W = "
                    "dq_p/dq_a through the platform: dx/dq_a = A^-1 B (Gosselin-Angeles), "
                    "then the legs' solution differentiated.", ("qa",))
    cl.write_positions(prog)
    W = cl.write_w(prog).W
    prog.add_output("W", (len(pas), len(act)), [W[p, a] for p in pas for a in act],
                    f"W, {len(pas)} x {len(act)} row-major (passive rows, actuated columns)")
    return prog


def loop_rates(cl: ParallelClosure) -> Program:
    r = cl.robot
    pas = r.passive
    prog = _program(cl, "loop_rates", "Passive joint velocities and accelerations: qd_p = "
                    "W qd_a, qdd_p = W qdd_a + w (the platform's xdd = A^-1 (B qdd_a - F''), "
                    "then the legs).", ("qa", "qda", "qdda"))
    cl.write_positions(prog)
    kin = cl.write_w(prog)
    rates = {i.name: i.symbols for i in prog.inputs}
    cl.write_rates(prog, kin, rates["qda"], rates["qdda"])
    prog.add_output("qdp", (len(pas),), [symbol(f"qd{f.j}") for f in pas],
                    "passive joint velocities")
    prog.add_output("qddp", (len(pas),), [symbol(f"qdd{f.j}") for f in pas],
                    "passive joint accelerations")
    return prog
