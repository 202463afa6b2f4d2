"""The inverse geometric model as generated code: Paul's solution laid out as nested branches.

:func:`igm` turns a :class:`~symgen.models.paul.PaulSolution` into an :class:`IgmProgram`:
a list of blocks, one per solved joint, each opening a loop over its branches (the sign eps
of a square root, theta or theta + pi) when it has two. Every named quantity sits in the
outermost block where its inputs are known, so the eight RX-90 solutions share what they
have in common. Validity flags (``ok``) follow radicands, denominators and joint limits;
singular flags (``sg``) record when atan2 got two zeros and the current joint value was
used instead, as the course recommends for the shoulder and wrist singularities.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import sympy as sp

from ..multibody.robot import Robot, symbol
from . import paul

TOL = sp.Float(1e-10)  # radicands above -TOL, denominators beyond TOL
# a solution is valid only if the forward model puts every task element of Z 0Tn E within
# CHECK_TOL of T (lengths in the table's unit)
CHECK_TOL = sp.Float(1e-9)
# atan2(y, x) is undetermined when |y| and |x| are below REL_TOL times their typical size
# (measured on the solver's random configurations: x and y of a derived equation carry
# products of lengths, so an absolute threshold would not do)
REL_TOL = 1e-9


def _typical(sol: paul.PaulSolution, step: paul.Step, exprs) -> float:
    """sqrt(y^2 + x^2) at the solver's sample configurations (geometric mean)."""
    import math

    mags = []
    for vals in sol.samples:
        v = dict(vals)
        if step.solution.eps is not None:
            v[step.solution.eps] = sp.Integer(1)
        for s, e in step.solution.pre + step.solution.inner:
            v[s] = e.xreplace(v).evalf(30)
        ys, xs = (float(sp.re(e.xreplace(v).evalf(30))) for e in exprs)
        mags.append(max(math.hypot(ys, xs), 1e-300))
    return math.exp(sum(math.log(m) for m in mags) / len(mags)) if mags else 1.0


@dataclass
class Block:
    branches: int  # 1: straight-line code; 2: a loop over eps = +1, -1
    eps: sp.Symbol | None
    comment: str
    reals: list[tuple[sp.Symbol, sp.Expr]] = field(default_factory=list)
    flags: list[tuple[sp.Symbol, sp.Expr]] = field(default_factory=list)  # booleans, after reals


@dataclass
class IgmProgram:
    name: str
    doc: str
    n: int  # joints of the robot
    max_solutions: int
    T: list[sp.Symbol]
    q_current: list[sp.Symbol]
    blocks: list[Block]
    q_out: list[sp.Expr]  # per robot joint, in the innermost block
    ok: sp.Expr  # validity flag of a solution
    singular: sp.Expr
    constants: dict[sp.Symbol, float]
    solution: paul.PaulSolution
    geom: tuple[sp.Symbol, ...] = ()

    def assignments(self):
        for b in self.blocks:
            yield from b.reals

    def input_arrays(self) -> list[tuple[str, tuple[sp.Symbol, ...]]]:
        """The generated function's input arrays, in order: name and the symbol of each
        element."""
        out = [("T", tuple(self.T)), ("q_current", tuple(self.q_current))]
        return out + ([("geom", self.geom)] if self.geom else [])

    def used_symbols(self) -> set[sp.Symbol]:
        """Symbols read by the assignments (the constants the code must define)."""
        return set().union(*(e.free_symbols for _, e in self.assignments()))


def _placed(items, level_of, nblocks):
    """Each (symbol, expr) goes to the block after which all its inputs are known."""
    out = [[] for _ in range(nblocks)]
    for s, e in items:
        lv = max([level_of.get(x, 0) for x in e.free_symbols] + [0])
        level_of[s] = lv
        out[lv].append((s, e))
    return out


def igm(robot: Robot, sol: paul.PaulSolution) -> IgmProgram:
    qcur = [symbol(f"qc{k}") for k in range(robot.dof)]
    steps = sol.steps
    nb = len(steps) + 1
    level_of: dict[sp.Symbol, int] = {}
    blocks = [Block(1, None, "the wanted pose U0 from T")]
    ok_prev, sg_prev = sp.true, sp.false
    own: list[tuple[list, list]] = [([], [])]  # per block: reals, flags defined by the step
    # fixed joints are inputs
    for jt in sol.fixed:
        own[0][0].append((jt.q, qcur[jt.index]))
        if jt.revolute:
            th = jt.q + jt.offset
            own[0][0].extend([(jt.S, sp.sin(th)), (jt.C, sp.cos(th))])
    hoisted: list[tuple[sp.Symbol, sp.Expr]] = list(sol.pose) + list(sol.lhs)
    for level, st in enumerate(steps, start=1):
        jt, s = st.joint, st.solution
        hoisted += s.pre
        reals: list[tuple[sp.Symbol, sp.Expr]] = list(s.inner)
        conds = [sp.GreaterThan(r, -TOL) for r in s.radicands]
        conds += [sp.StrictGreaterThan(sp.Abs(d), TOL) for d in s.denominators]
        sing = sp.false
        if jt.revolute:
            ny, nx = symbol(f"NS{jt.label}"), symbol(f"NC{jt.label}")
            tol = sp.Float(float("%.3g" % (REL_TOL * _typical(sol, st, (s.y, s.x)))))
            off = jt.offset
            th = jt.theta
            ir = symbol(f"IR{jt.label}")
            if s.pair is not None:
                # theta and theta + pi: one atan2 and one sqrt before the branch loop
                A, B = s.pair
                a0 = symbol(f"A{jt.label}")
                degenerate = sp.And(sp.LessThan(sp.Abs(A), tol), sp.LessThan(sp.Abs(B), tol))
                hoisted += [(a0, sp.atan2(A, B)),
                            (ir, sp.Piecewise((0, degenerate), (1 / sp.sqrt(A**2 + B**2), True)))]
                raw = sp.Piecewise((qcur[jt.index] + off, degenerate), (a0, s.eps > 0),
                                   (a0 - sp.pi, a0 > 0), (a0 + sp.pi, True))
                reals += [(ny, s.eps * A), (nx, s.eps * B)]
            else:
                reals += [(ny, s.y), (nx, s.x)]
                degenerate = sp.And(sp.LessThan(sp.Abs(ny), tol), sp.LessThan(sp.Abs(nx), tol))
                raw = sp.Piecewise((qcur[jt.index] + off, degenerate), (sp.atan2(ny, nx), True))
            sing = degenerate
            if off != 0:  # theta = q + offset: S and C are those of theta, as in the course
                reals.append((th, raw))
                raw = th - off
            lim = jt.frame.limits
            if lim is not None:
                qa = symbol(f"QA{jt.label}")
                reals.append((qa, raw))
                lo, hi = sp.Float(lim[0]), sp.Float(lim[1])
                raw = sp.Piecewise((qa + 2 * sp.pi, qa < lo), (qa - 2 * sp.pi, qa > hi),
                                   (qa, True))
            # S and C from atan2's arguments (one sqrt instead of sin and cos), unless the
            # angle came from q_current
            reals.append((jt.q, raw))
            if s.pair is None:
                reals.append((ir, sp.Piecewise((0, degenerate),
                                               (1 / sp.sqrt(ny**2 + nx**2), True))))
            reals += [(jt.S, sp.Piecewise((sp.sin(th), degenerate), (ny * ir, True))),
                      (jt.C, sp.Piecewise((sp.cos(th), degenerate), (nx * ir, True)))]
        else:
            reals.append((jt.q, s.value))
            lim = jt.frame.limits
        if lim is not None:
            conds += [sp.GreaterThan(jt.q, sp.Float(lim[0]) - TOL),
                      sp.LessThan(jt.q, sp.Float(lim[1]) + TOL)]
        ok = symbol(f"ok{jt.label}")
        sg = symbol(f"sg{jt.label}")
        flags = [(ok, sp.And(ok_prev, *conds)), (sg, sp.Or(sg_prev, sing))]
        ok_prev, sg_prev = ok, sg
        blocks.append(Block(s.branches, s.eps, f"q{jt.label}: {s.kind}, from {st.source}"))
        own.append((reals, flags))
        for x, _ in reals + flags:
            level_of[x] = level
        if s.eps is not None:
            level_of[s.eps] = level
    for x, _ in own[0][0]:
        level_of[x] = 0
    # the check: every element the solution claims, by the forward model
    fk, residuals = forward_check(sol)
    hoisted += fk
    okT = symbol("okT")
    last = own[-1][1]
    last.append((okT, sp.And(ok_prev, *[sp.LessThan(sp.Abs(r), CHECK_TOL)
                                        for r in residuals])))
    level_of[okT] = len(steps)
    ok_prev = okT
    # hoisted items are placed after each block's own definitions
    placed = _placed(hoisted, level_of, nb)
    for k, b in enumerate(blocks):
        b.reals = own[k][0] + placed[k]
        b.flags = own[k][1]
    q_out = []
    by_index = {j.index: j for j in sol.joints}
    for k in range(robot.dof):
        q_out.append(by_index[k].q if k in by_index else qcur[k])
    prog = IgmProgram(
        name="igm",
        doc=_doc(robot, sol),
        n=robot.dof,
        max_solutions=sol.n_solutions,
        T=sol.T,
        q_current=qcur,
        blocks=blocks,
        q_out=q_out,
        ok=ok_prev,
        singular=sg_prev if steps else sp.false,
        constants={s: v for s, v in sol.constants.items()},
        solution=sol,
        geom=tuple(robot.parameters),
    )
    _dead_code(prog)
    return prog


def forward_check(sol: paul.PaulSolution):
    """The forward model Z 0Tn E (course eq. [10]) of a solution, as named products of the
    solver's link matrices written with the solved S, C and q (left to right, so that the
    products of the first joints are shared by the branches of the later ones), and the
    residuals T_ik - (Z 0Tn E)_ik of the elements the solution claims: the task's, or all
    twelve."""
    from ..multibody.transforms import ELEMENT_NAMES

    items: list[tuple[sp.Symbol, sp.Expr]] = []
    M = sol.forward[0][:3, :] if sol.forward else sp.eye(4)[:3, :]
    bottom = sp.Matrix([[0, 0, 0, 1]])
    for k, L in enumerate(sol.forward[1:], start=1):
        P = (M.col_join(bottom) * L)[:3, :].applyfunc(sp.expand)
        M = sp.zeros(3, 4)
        for i in range(3):
            for c in range(4):
                e = P[i, c]
                if e.is_Number or e.is_Symbol or (-e).is_Symbol:
                    M[i, c] = e
                else:
                    x = symbol(f"F{k}_{i + 1}{c + 1}")
                    items.append((x, e))
                    M[i, c] = x
    where = {n: (i, c) for i, row in enumerate(ELEMENT_NAMES) for c, n in enumerate(row)}
    claimed = sol.task or tuple(n for row in ELEMENT_NAMES for n in row)
    residuals = [sol.T[4 * i + c] - M[i, c] for i, c in (where[n] for n in claimed)]
    return items, residuals


def _doc(robot: Robot, sol: paul.PaulSolution) -> str:
    fixed = ", ".join(f"q{j.label}" for j in sol.fixed)
    text = (f"Inverse geometric model by Paul's method: every joint configuration that puts "
            f"the terminal frame at the pose T (the pose the DGM returns). "
            f"{sol.n_solutions} branches.")
    if fixed:
        text += f" Redundant joints fixed at q_current: {fixed}."
    if sol.task:
        text += f" Task: uses only {', '.join(sol.task)} of T."
    which = "each of these elements" if sol.task else "all twelve elements"
    text += (f" A solution is valid only when its forward model Z 0Tn E matches T to "
             f"{float(CHECK_TOL):.0e} on {which}.")
    return text


def _dead_code(prog: IgmProgram) -> None:
    need = set()
    for e in prog.q_out + [prog.ok, prog.singular]:
        need |= e.free_symbols
    for b in reversed(prog.blocks):
        keep_f = []
        for s, e in reversed(b.flags):
            if s in need:
                need |= e.free_symbols
                keep_f.append((s, e))
        keep = []
        for s, e in reversed(b.reals):
            if s in need:
                need |= e.free_symbols
                keep.append((s, e))
        b.reals, b.flags = keep[::-1], keep_f[::-1]
        if b.eps is not None:
            need.discard(b.eps)


def pose_program(robot: Robot, leaf: int | None = None):
    """``igm_pose``: the wanted pose of the terminal frame, Z^-1 T E^-1, for the iterative
    solver used when Paul's method finds no closed form; ``igm_pose_frame_<k>``: Z^-1 T for
    a tree's other leaf k (the pose dgm_frame_<k> returns), for its iterative IGM."""
    from ..multibody.transforms import Placement
    from ..symbolic.program import Program

    if leaf is None:
        prog = Program(name="igm_pose", doc="The pose 0Tn of the terminal frame wanted by "
                       "the iterative IGM: Z^-1 T E^-1 for the pose T that the DGM returns.",
                       constants=dict(robot.constant_symbols))
    else:
        prog = Program(name=f"igm_pose_frame_{leaf}", doc=f"The pose 0T{leaf} wanted by the "
                       f"iterative IGM of frame {leaf}: Z^-1 T for the pose T that "
                       f"dgm_frame_{leaf} returns.", constants=dict(robot.constant_symbols))
    prog.reserve(*(s.name for s in robot.constant_symbols))
    T = [symbol(f"T{i}{k}") for i in range(4) for k in range(4)]
    prog.add_input("T", T, "pose, row-major 4x4, as the DGM returns it")
    if robot.parameters:
        prog.add_input("geom", robot.parameters, "symbolic geometric parameters",
                       parameter=True)
    P = Placement.from_matrix(sp.Matrix(4, 4, T))
    if robot.Z is not None:
        P = Placement.from_matrix(robot.Z).inverse() * P
    if robot.E is not None and leaf is None:
        P = P * Placement.from_matrix(robot.E).inverse()
    prog.add_output("U", (4, 4), [sp.expand(e) for e in P.matrix()],
                    "0Tn wanted, row-major 4x4")
    return prog


@dataclass
class BuiltIgm:
    """Paul's closed-form solution, or why there is none (the iterative solver is used)."""

    program: IgmProgram | None
    stalled: str | None
    seconds: float


def build_igm(robot: Robot) -> BuiltIgm:
    t0 = time.perf_counter()
    if robot.coupled:  # the iterative solver, on the Jacobian in the independent joints
        return BuiltIgm(None, "the robot has mimic joints: Paul's method solves the tree's "
                        "joints one by one, which the couplings tie together; "
                        "Levenberg-Marquardt on the Jacobian in the independent joints "
                        "instead", 0.0)
    chain = robot.chain(robot.frames[-1].j)
    positions = [f for f in (robot.frame(j) for j in chain) if f.is_joint]
    fixed = [k for k, f in enumerate(positions) if f.j in robot.igm.get("fixed", ())]
    free = len(positions) - len(fixed)
    try:
        if free > 6:
            raise paul.Stalled(f"{free} joints for a 6-dimensional pose: fix {free - 6} of "
                               f"them in the table (igm: {{fixed: [...]}})")
        if free < 6 and not robot.igm.get("task"):
            # a closed form from some elements of U0 would return branches that miss the
            # others (a 4-joint arm's orientation solved, its position not): the task says
            # which elements the robot controls (course remark 2)
            raise paul.Stalled(f"{free} joints and no task: name the pose elements they "
                               "control in the table (igm: {task: [Px, Py, ...]})")
        sol = paul.solve(robot, fixed, robot.igm.get("task"))
        prog, why = igm(robot, sol), None
    except paul.Stalled as e:
        prog, why = None, str(e)
    return BuiltIgm(prog, why, time.perf_counter() - t0)
