"""The loops of a closed structure solved, written into programs (Khalil & Dombre, ch. 7:
closed chains; the generated solver and the loops' Jacobian in ``loop_solver``):

- geometric constraints: the passive joints q_p(q_a). A loop whose passive joints are
  integer combinations of the actuated ones (a parallelogram, found by
  ``symgen.multibody.loops`` and checked there on all its equations over the whole range)
  gets them as such; a planar loop of revolute joints with two passive joints left is a
  triangle with two known vertices and two known sides: the third vertex is the
  intersection of two circles (the course's type-2 equation X S + Y C = Z, on the branch
  of the reference configuration), and each passive angle follows from the direction of
  the next vertex (atan2); its other four equations vanish identically (checked in
  ``loops``: only its two in-plane rows are live), so the closed form closes the loop on
  all six whenever the circles meet, and the function returns 1 where they do not. Loops
  are taken in whatever order makes them solvable (a loop whose other passive joints are
  known), not in the table's. Whatever is left, every remaining loop together (coupled
  loops share passive joints), is solved by the generated Gauss-Newton on all their
  closure equations from the seed ``qp0`` (``loop_solver.write_newton``), with a status
  that is 0 only when every closure equation is below 1e-10; every other closed model
  then takes ``qp`` as an input;
- kinematic constraints: with the loops' Jacobian on all their live rows Jc = [Ja Jp],
  qd_p = W qd_a, W = -Jp^+ Ja (least squares on the consistent system: the exact solution
  at a closed configuration), and qdd_p = W qdd_a + w, w = -Jp^+ (dJc/dt qd), solved in
  the plan's order (a later step's known passive joints enter through their own W and w);
  status 1 only where Jp loses column rank (``loop_solver.LeastSquares``).

The functions ``passive``, ``loop_jacobian`` and ``loop_rates``; the models of the closed
structure in its actuated joints are in ``closed_models.py``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import sympy as sp

from ..multibody.loops import Loop, LoopAnalysis, transform_a
from ..multibody.robot import Robot, index_label, symbol
from ..multibody.transforms import frame_matrix, kk_matrix
from ..symbolic.program import Input, Program
from .loop_solver import (
    CLOSURE_TOL,
    NEWTON_STEPS,
    LeastSquares,
    LoopSystem,
    named_trig,
    reference_scale,
    write_newton,
)


def _exact(x: float):
    r = round(x)
    return sp.Integer(r) if abs(x - r) < 1e-12 else sp.Float(x)


def _plane(u: np.ndarray) -> tuple[sp.Matrix, sp.Matrix]:
    """An orthonormal basis (e1, e2) of the plane normal to u, e1 x e2 = u."""
    k = int(np.argmax(np.abs(u)))
    if abs(abs(u[k]) - 1.0) < 1e-12:  # a coordinate axis: the next two, in cyclic order
        e1, e2 = np.eye(3)[(k + 1) % 3], np.eye(3)[(k + 2) % 3]
        if u[k] < 0:
            e1, e2 = e2, e1
        return (sp.Matrix([_exact(x) for x in e1]), sp.Matrix([_exact(x) for x in e2]))
    m = int(np.argmin(np.abs(u)))
    e = np.zeros(3)
    e[m] = 1.0
    e1 = np.cross(u, e)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(u, e1)
    return (sp.Matrix([_exact(x) for x in e1]), sp.Matrix([_exact(x) for x in e2]))


@dataclass
class Step:
    """One step of the solution: ``kind`` linear (a parallelogram), triangle (two circles)
    or iterative (Gauss-Newton), the loops whose equations it solves and the passive joints
    (indices in the tree's joint order) it determines."""

    kind: str
    loops: list[Loop]
    unknown: list[int]


@dataclass
class LoopKinematics:
    W: dict  # (passive index, actuated index) -> expression
    # per non-linear step: (the loops' system at q, its unknowns' least squares)
    steps: list = field(default_factory=list)


class Closure:
    """The solution of a structure's loops, written into programs."""

    def __init__(self, analysis: LoopAnalysis):
        self.an = analysis
        self.robot: Robot = analysis.robot
        self._refused: set[int] = set()  # loops whose closed form failed its check
        self.plan = self._plan()
        while self._check_closed_forms():
            self.plan = self._plan()
        # some loops without a closed form: the passive joints come from Gauss-Newton
        # (``passive`` from a seed) and every other model takes them as an input
        self.iterative = any(s.kind == "iterative" for s in self.plan)

    # -- which loop solves which passive joints, how --------------------------------------
    def _triangle_ok(self, lp: Loop, mine: list[int]) -> bool:
        joints = self.robot.joints
        robot = self.robot
        if len(mine) != 2 or lp.cut.frame.sigma != 0 or not set(lp.live) <= {0, 1, 2}:
            return False
        if any(robot.frame(j).sigma == 1 for j in lp.joints(robot)):
            return False
        return all(joints[k].sigma == 0 for k in mine) and self.an.planar(lp) is not None

    def _plan(self) -> list[Step]:
        robot, an = self.robot, self.an
        joints = robot.joints
        solved: set[int] = set()
        plan: list[Step] = []
        for lp in an.loops:  # parallelograms: linear in the actuated joints only
            if lp.k in an.linear:
                plan.append(Step("linear", [lp], list(an.linear[lp.k])))
                solved |= set(an.linear[lp.k])
        pending = [lp for lp in an.loops if lp.k not in an.linear]

        def unknown(lp):
            return [k for k, f in enumerate(joints)
                    if f.j in lp.joints(robot) and f.mu == 0 and k not in solved]

        progress = True
        while progress:
            progress = False
            for lp in list(pending):
                mine = unknown(lp)
                if not mine:
                    pending.remove(lp)
                    continue
                if lp.k not in self._refused and self._triangle_ok(lp, mine):
                    plan.append(Step("triangle", [lp], mine))
                    solved |= set(mine)
                    pending.remove(lp)
                    progress = True
                    break
        rest = [k for k in an.passive if k not in solved]
        if rest:
            # every loop without a closed form: those that hold one of them, and those
            # whose joints are all known by now, so that the status covers them too
            done = {q.k for s in plan for q in s.loops}
            loops = [lp for lp in an.loops if lp.k not in done]
            plan.append(Step("iterative", loops, rest))
        return plan

    def _check_closed_forms(self) -> bool:
        """The closed forms checked once, in numbers, on every equation of their loops: at
        closed configurations around the reference one (the continued Gauss-Newton of
        ``loops``), each triangle must give the same passive joints and close its loop to
        1e-10 on all its rows (the others vanish identically). A loop that fails is solved
        by Gauss-Newton instead (returns True: plan again)."""
        steps = [s for s in self.plan if s.kind == "triangle"]
        if not steps:
            return False
        prog = _closure_program(self.robot, "check", "", ("qa",))
        self._closed_forms(prog)
        names = [i.symbols for i in prog.inputs if i.name == "qa"][0]
        fns = [(s, sp.lambdify(sorted(e.free_symbols, key=lambda x: x.name), e, "math"),
                sorted(e.free_symbols, key=lambda x: x.name))
               for s, e in prog.assignments]
        consts = {k: float(v) for k, v in prog.constants.items()}
        joints = self.robot.joints
        slices = dict(zip([lp.k for lp in self.an.loops], self.an.loop_slices()))
        bad: set[int] = set()
        for q in self.an.samples(12, np.random.default_rng(3)):
            vals = dict(consts)
            vals.update({s: float(q[k]) for s, k in zip(names, self.an.actuated)})
            try:
                for s, fn, args in fns:
                    vals[s] = float(fn(*[vals[a] for a in args]))
            except (ValueError, ZeroDivisionError):
                bad |= {st.loops[0].k for st in steps}
                break
            qq = q.copy()
            for st in steps:
                for k in st.unknown:
                    qq[k] = vals[joints[k].q]
            rows = self.an.rows(qq)[0]
            for st in steps:
                lp = st.loops[0]
                off = np.angle(np.exp(1j * (qq[st.unknown] - q[st.unknown])))
                if np.abs(rows[slices[lp.k]]).max(initial=0.0) > CLOSURE_TOL or \
                        np.abs(off).max() > 1e-8:
                    bad.add(lp.k)
        self._refused |= bad
        return bool(bad)

    def _values(self) -> dict[int, sp.Expr]:
        return {k: f.q for k, f in enumerate(self.robot.joints)}

    # -- geometry ---------------------------------------------------------------------------
    def write_positions(self, prog: Program) -> None:
        """Assignments q_p = ... (the passive joints' symbols), step by step; with an
        iterative step, the passive joints are an input ``qp`` instead."""
        if self.iterative:
            pas = self.robot.passive
            k = next((m for m, i in enumerate(prog.inputs) if i.name == "qa"), -1) + 1
            prog.inputs.insert(k, Input("qp", tuple(f.q for f in pas), "passive joint "
                                        "variables [" + ", ".join(f"q{f.j}" for f in pas)
                                        + "] (from passive)"))
            return
        self._closed_forms(prog)

    def _closed_forms(self, prog: Program) -> None:
        joints = self.robot.joints
        for step in self.plan:
            lp = step.loops[0]
            if step.kind == "linear":
                for k in step.unknown:
                    comb = self.an.linear[lp.k][k]
                    e = sum(c * joints[m].q for m, c in comb.items())
                    prog.assignments.append((joints[k].q, sp.sympify(e)))
            elif step.kind == "triangle":
                self._triangle(prog, lp, step.unknown)

    def write_newton(self, prog: Program) -> None:
        """The passive joints from the seed ``qp0``: the closed-form steps, then
        ``loop_solver.write_newton`` on every remaining loop together (status 1 unless
        every closure equation of those loops is below CLOSURE_TOL at the end)."""
        joints = self.robot.joints
        pas = self.an.passive
        seed = [symbol(f"QS{joints[k].j}") for k in pas]
        prog.inputs.insert(1, Input("qp0", tuple(seed), "seed of the passive joints (the "
                                    "previous solution; the joints of closed-form loops "
                                    "are not read)"))
        prog.reserve("qp0", *(s.name for s in seed))
        self._closed_forms(prog)
        step = next(s for s in self.plan if s.kind == "iterative")
        known = {k: v for k, v in self._values().items() if k not in step.unknown}
        seeds = dict(zip(pas, seed))
        final = write_newton(prog, self.an, step.unknown, known,
                             {k: seeds[k] for k in step.unknown}, step.loops)
        for k in step.unknown:
            prog.assignments.append((joints[k].q, final[k]))

    def _path(self, side, upto: int, start: int | None = None) -> sp.Matrix:
        """Product of the frames of ``side`` after ``start`` up to ``upto`` (included)."""
        frames = list(side)
        a = 0 if start is None else frames.index(start) + 1
        T = sp.eye(4)
        for j in frames[a:frames.index(upto) + 1]:
            T = T * frame_matrix(self.robot.frame(j))
        return T

    def _triangle(self, prog: Program, lp, mine: list[int]) -> None:
        robot, joints = self.robot, self.robot.joints
        e1, e2 = _plane(self.an.planar(lp))

        def proj(v):
            return sp.Matrix([e1.dot(v), e2.dot(v)])

        cut = lp.cut.frame
        a_pass = [joints[k].j for k in mine if joints[k].j in lp.side_a]
        b_pass = [joints[k].j for k in mine if joints[k].j in lp.side_b]
        cycle = a_pass + ["X"] + b_pass[::-1]
        cut_on_a = transform_a(robot, lp.side_a, lp.cut)
        side_b_end = self._path(lp.side_b, lp.side_b[-1]) if lp.side_b else sp.eye(4)

        def origin(v):  # root-frame position of a vertex known from the tree
            if v == "X":
                return (cut_on_a if not a_pass else side_b_end)[:3, 3]
            side = lp.side_a if v in lp.side_a else lp.side_b
            return self._path(side, v)[:3, 3]

        def in_owner(owner, target):  # target vertex in the owner joint's frame
            if owner in lp.side_a:
                if target == "X":
                    T = self._path(lp.side_a, lp.side_a[-1], owner) * \
                        frame_matrix(cut).subs(cut.q, 0) if owner != lp.side_a[-1] else \
                        frame_matrix(cut).subs(cut.q, 0)
                else:
                    T = self._path(lp.side_a, target, owner)
            else:
                end = lp.side_b[-1] if target == "X" else target
                T = self._path(lp.side_b, end, owner) if owner != end else sp.eye(4)
            return T[:3, 3]

        owners = {}  # passive joint -> the vertex it carries (its target)
        for a, b in ((cycle[0], cycle[1]), (cycle[1], cycle[2])):
            if a in a_pass:
                owners[a] = b
            elif b in b_pass:
                owners[b] = a
            elif a == "X":
                owners[b] = a
            else:
                owners[a] = b
        k = lp.k
        lab = index_label
        # the two known vertices and the two sides
        v0 = [prog.assign(f"PL{lab(k, 1, c)}", named_trig(prog, x))
              for c, x in enumerate(proj(origin(cycle[0])), start=1)]
        v2 = [prog.assign(f"PL{lab(k, 3, c)}", named_trig(prog, x))
              for c, x in enumerate(proj(origin(cycle[2])), start=1)]

        def side_sq(p, q):
            owner, target = (p, q) if owners.get(p) == q else (q, p)
            w = in_owner(owner, target)
            sq = w[0] ** 2 + w[1] ** 2
            return sq if sq.free_symbols else sp.nsimplify(sq)

        r01 = prog.assign(f"RL{lab(k, 1)}", named_trig(prog, side_sq(cycle[0], cycle[1])))
        r21 = prog.assign(f"RL{lab(k, 2)}", named_trig(prog, side_sq(cycle[2], cycle[1])))
        dx = prog.assign(f"DL{lab(k, 1)}", v2[0] - v0[0])
        dy = prog.assign(f"DL{lab(k, 2)}", v2[1] - v0[1])
        dd = prog.guard(f"DD{lab(k)}", dx ** 2 + dy ** 2)
        k1 = prog.assign(f"KL{lab(k, 1)}", (r01 - r21 + dd) / (2 * dd))
        h2 = prog.assign(f"HL{lab(k)}", r01 / dd - k1 ** 2)
        # the loop cannot be assembled (the circles do not meet) or is at its singular,
        # flat configuration (they touch): h2 <= 0
        prog.guard(f"AL{lab(k)}", h2 + sp.Abs(h2))
        root = sp.sqrt(h2)
        ref = self._reference_vertex(lp, cycle, origin, proj)
        sign = self._branch(v0, v2, dx, dy, k1, root, ref, prog)
        k2 = prog.assign(f"KL{lab(k, 2)}", sign * root)
        v1 = [prog.assign(f"PL{lab(k, 2, 1)}", v0[0] + k1 * dx - k2 * dy),
              prog.assign(f"PL{lab(k, 2, 2)}", v0[1] + k1 * dy + k2 * dx)]
        pos = {cycle[0]: v0, cycle[1]: v1, cycle[2]: v2}
        # each passive angle from the direction of the vertex it carries
        for j in a_pass + b_pass:
            f = robot.frame(j)
            side = lp.side_a if j in lp.side_a else lp.side_b
            i = side.index(j)
            before = sp.eye(4)
            for m in side[:i]:
                before = before * frame_matrix(robot.frame(m))
            F = before * kk_matrix(f.gamma, f.b, f.alpha, f.d, 0, 0)
            o = [named_trig(prog, x) for x in proj(F[:3, 3])]
            target = owners[j]
            n2 = pos[target] if target in pos else [
                named_trig(prog, x) for x in proj(origin(target))]
            d = [n2[0] - o[0], n2[1] - o[1]]
            xf = [named_trig(prog, x) for x in proj(F[:3, 0])]
            yf = [named_trig(prog, x) for x in proj(F[:3, 1])]
            px = prog.assign(f"XL{lab(j)}", d[0] * xf[0] + d[1] * xf[1])
            py = prog.assign(f"YL{lab(j)}", d[0] * yf[0] + d[1] * yf[1])
            w = [named_trig(prog, x) for x in in_owner(j, target)[:2]]
            c = w[0] * px + w[1] * py
            s = w[0] * py - w[1] * px
            off = sp.sympify(f.theta - f.q)
            co, so = sp.cos(off), sp.sin(off)
            if off != 0:
                c, s = c * co + s * so, s * co - c * so
            prog.assignments.append((f.q, sp.atan2(s, c)))

    def _reference_vertex(self, lp, cycle, origin, proj):
        """The unknown vertex at the reference configuration (every q = 0)."""
        v = cycle[1]
        zero = {q: 0 for q in self.robot.q}
        zero.update(self.an.values)
        if v == "X":
            p = transform_a(self.robot, lp.side_a, lp.cut)[:3, 3]
        else:
            p = origin(v)
        return np.array([float(x) for x in proj(p).subs(zero)])

    def _branch(self, v0, v2, dx, dy, k1, root, ref, prog) -> int:
        """+1 or -1: the circle intersection of the reference configuration (the program so
        far evaluated in numbers there, every q = 0)."""
        known: dict = {q: sp.Integer(0) for q in self.robot.q}
        known.update({k: sp.Float(v) for k, v in self.an.values.items()})
        known.update({k: sp.Float(v) for k, v in prog.constants.items()})
        for s, e in prog.assignments:
            known[s] = sp.N(e.xreplace(known))

        def num(e):
            return float(sp.N(sp.sympify(e).xreplace(known)))

        best = None
        for sign in (1, -1):
            x = num(v0[0] + k1 * dx - sign * root * dy)
            y = num(v0[1] + k1 * dy + sign * root * dx)
            err = abs(x - ref[0]) + abs(y - ref[1])
            if best is None or err < best[0]:
                best = (err, sign)
        return best[1]

    # -- kinematic constraints -----------------------------------------------------------
    def write_w(self, prog: Program) -> LoopKinematics:
        """W (passive index, actuated index) -> expression, qd_p = W qd_a, and what it was
        built from, step by step (the rates reuse it)."""
        joints = self.robot.joints
        act = self.an.actuated
        W: dict[tuple[int, int], sp.Expr] = {}
        kin = LoopKinematics(W)
        q = self._values()
        for n, step in enumerate(self.plan, start=1):
            if step.kind == "linear":
                for k in step.unknown:
                    for a in act:
                        W[k, a] = sp.Integer(self.an.linear[step.loops[0].k][k].get(a, 0))
                continue
            tag = index_label(step.loops[0].k) if len(self.plan) == 1 or \
                step.kind == "triangle" else f"S{n}"
            ls = LoopSystem(prog, self.an, q, step.loops, tag="")
            others = [k for k in range(len(joints))
                      if k not in step.unknown and any(
                          joints[k].j in lp.joints(self.robot) for lp in step.loops)]
            cols = ls.columns(step.unknown + others)
            square = len(ls.residual()) == len(step.unknown) <= 3
            solver = LeastSquares(
                prog, [cols[k] for k in step.unknown], tag, guard=True,
                scale=reference_scale(self.an, step.loops, step.unknown) if square else None)
            kin.steps.append((step, ls, cols, solver))
            for a in act:
                rhs = list(cols[a]) if a in cols else [sp.Integer(0)] * len(cols[step.unknown[0]])
                for k2 in others:
                    if joints[k2].mu == 0:
                        rhs = [r + c * W[k2, a] for r, c in zip(rhs, cols[k2])]
                x = solver.solve(rhs)
                for m, k in enumerate(step.unknown):
                    W[k, a] = prog.assign(f"W{index_label(joints[k].j, joints[a].j)}", -x[m])
        return kin

    def write_rates(self, prog: Program, kin: LoopKinematics, qda, qdda=None) -> None:
        """qd_p = W qd_a (and qdd_p = W qdd_a + w) assigned to the passive rate symbols,
        with ``kin`` what ``write_w`` wrote into the same program."""
        W = kin.W
        joints = self.robot.joints
        act, pas = self.an.actuated, self.an.passive
        qd = {a: v for a, v in zip(act, qda)}
        for k in pas:
            e = sum(W[k, a] * qd[a] for a in act)
            prog.assignments.append((symbol(f"qd{joints[k].j}"), sp.sympify(e)))
            qd[k] = symbol(f"qd{joints[k].j}")
        if qdda is None:
            return
        qdd = {a: v for a, v in zip(act, qdda)}
        wterm: dict[int, sp.Expr] = {k: sp.Integer(0) for s in self.plan if s.kind == "linear"
                                     for k in s.unknown}
        for step, ls, cols, solver in kin.steps:
            gam = ls.bias(qd)
            for k2, col in cols.items():
                if k2 not in step.unknown and joints[k2].mu == 0:
                    gam = [g + c * wterm[k2] for g, c in zip(gam, col)]
            x = solver.solve(gam)
            for m, k in enumerate(step.unknown):
                wterm[k] = prog.assign(f"WD{index_label(joints[k].j)}", -x[m])
        for k in pas:
            e = sum(W[k, a] * qdd[a] for a in act) + wterm[k]
            prog.assignments.append((symbol(f"qdd{joints[k].j}"), sp.sympify(e)))


# -- programs ------------------------------------------------------------------------------
def _actuated_inputs(robot: Robot, which: tuple[str, ...]) -> list[Input]:
    act = robot.actuated
    docs = {"qa": "actuated joint variables [" + ", ".join(f"q{f.j}" for f in act) + "]",
            "qda": "actuated joint velocities", "qdda": "actuated joint accelerations"}
    prefix = {"qa": "q", "qda": "qd", "qdda": "qdd"}
    return [Input(w, tuple(symbol(f"{prefix[w]}{f.j}") for f in act), docs[w])
            for w in which]


def _closure_program(robot: Robot, name: str, doc: str, which) -> Program:
    prog = Program(name=name, doc=doc, constants=dict(robot.constant_symbols))
    prog.reserve(*(s.name for s in robot.constant_symbols))
    prog.reserve(*(f"{p}{f.j}" for f in robot.joints for p in ("q", "qd", "qdd")))
    for inp in _actuated_inputs(robot, which):
        prog.inputs.append(inp)
    return prog


def passive(cl: Closure) -> Program:
    r = cl.robot
    pas = r.passive
    prog = _closure_program(r, "passive", "Geometric constraints: the passive joints "
                            "q_p(q_a) of the closed loops, in closed form (returns 1 where "
                            "a loop cannot be assembled).", ("qa",))
    if cl.iterative:
        prog.doc = ("Geometric constraints: the passive joints q_p(q_a) of the closed loops, "
                    f"by {NEWTON_STEPS} Gauss-Newton steps on all closure equations of the "
                    "loops together from the seed qp0 (returns 1 unless every closure "
                    f"equation is below {CLOSURE_TOL:g} then).")
        cl.write_newton(prog)
    else:
        cl.write_positions(prog)
    prog.add_output("qp", (len(pas),), [f.q for f in pas],
                    "passive joint variables [" + ", ".join(f"q{f.j}" for f in pas) + "]")
    return prog


def loop_jacobian(cl: Closure) -> Program:
    r = cl.robot
    pas, act = cl.an.passive, cl.an.actuated
    prog = _closure_program(r, "loop_jacobian", "Kinematic constraints: qd_p = W qd_a, "
                            "W = -Jp^+ Ja from the Jacobian of all closure equations (returns "
                            "1 where Jp loses column rank).", ("qa",))
    cl.write_positions(prog)
    W = cl.write_w(prog).W
    if not prog.guards:  # parallelograms only: W is constant
        prog.doc = prog.doc.replace(" (returns 1 where Jp loses column rank)", "")
    prog.add_output("W", (len(pas), len(act)), [W[p, a] for p in pas for a in act],
                    f"W, {len(pas)} x {len(act)} row-major (passive rows, actuated columns)")
    return prog


def loop_rates(cl: Closure) -> Program:
    r = cl.robot
    pas = r.passive
    prog = _closure_program(r, "loop_rates", "Passive joint velocities and accelerations: "
                            "qd_p = W qd_a, qdd_p = W qdd_a + w (w = -Jp^+ dJc/dt qd).",
                            ("qa", "qda", "qdda"))
    cl.write_positions(prog)
    kin = cl.write_w(prog)
    rates = {i.name: i.symbols for i in prog.inputs}
    cl.write_rates(prog, kin, rates["qda"], rates["qdda"])
    prog.add_output("qdp", (len(pas),), [symbol(f"qd{f.j}") for f in pas],
                    "passive joint velocities")
    prog.add_output("qddp", (len(pas),), [symbol(f"qdd{f.j}") for f in pas],
                    "passive joint accelerations")
    return prog
