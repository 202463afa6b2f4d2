"""What Paul's method works with (course section 1.2.3): the chain's joints with the sine
and cosine symbols of each revolute one (the course's S1, C1), the link matrices written with
them, polynomials in S and C reduced modulo S^2 + C^2 - 1, and the solution as steps (one
solved joint each, of a type of :mod:`symgen.models.paul_types`). The search itself is in
``paul.py``."""

from __future__ import annotations

from dataclasses import dataclass, field

import sympy as sp

from ..multibody.robot import Frame, Robot, index_label, symbol
from ..multibody.transforms import Placement, kk_matrix, trans
from . import paul_types as pt


class Stalled(Exception):
    """No closed form: the message says after which joints and for which unknowns."""


@dataclass
class Joint:
    index: int  # position in robot.joints, the index into q
    frame: Frame
    revolute: bool
    S: sp.Symbol | None  # revolute: sin and cos of q
    C: sp.Symbol | None

    @property
    def q(self) -> sp.Symbol:
        return self.frame.q

    @property
    def offset(self) -> sp.Expr:
        """theta = q + offset (revolute), r = q + offset (prismatic)."""
        return sp.expand((self.frame.theta if self.revolute else self.frame.r) - self.q)

    @property
    def theta(self) -> sp.Symbol:
        """The angle the solver finds (q itself when there is no offset)."""
        return self.q if self.offset == 0 else symbol(f"th{self.label}")

    @property
    def label(self) -> str:
        return index_label(self.frame.j)

    def unknown_symbols(self) -> set[sp.Symbol]:
        return {self.S, self.C} if self.revolute else {self.q}


@dataclass
class Step:
    joint: Joint
    source: str  # which equation(s) of which stage
    solution: pt.Solution


@dataclass
class PaulSolution:
    robot: Robot
    joints: list[Joint]  # the chain's joints, base to tip
    fixed: list[Joint]  # given (redundant joints fixed at their current value)
    pose: list[tuple[sp.Symbol, sp.Expr]]  # U0 elements from T (Z^-1 T E^-1 ...)
    T: list[sp.Symbol]  # the 16 input symbols of T
    lhs: list[tuple[sp.Symbol, sp.Expr]]  # named elements of jT0 U0
    steps: list[Step] = field(default_factory=list)
    task: tuple[str, ...] = ()
    # named numeric constants of the robot
    constants: dict[sp.Symbol, float] = field(default_factory=dict)
    # every symbol's value at two random configurations (for scales of the generated tests)
    samples: list[dict] = field(default_factory=list)
    # the forward model T = M0 M1 ... Mk as matrices in S, C (revolute) and q (prismatic):
    # what stayed outside the chain (Z), the chain's links, then E
    forward: list[sp.Matrix] = field(default_factory=list)
    # the stages are written on T itself, Z and E fixed links of the chain (a task whose
    # elements of Z^-1 T E^-1 are not those of T)
    on_T: bool = False

    @property
    def n_solutions(self) -> int:
        n = 1
        for s in self.steps:
            n *= s.solution.branches
        return n


def rational(e: sp.Expr) -> sp.Expr:
    return sp.nsimplify(e, rational=True) if e.atoms(sp.Float) else e


def link_matrix(f: Frame, joint: Joint | None) -> sp.Matrix:
    """The link's transform; a revolute joint's rotation is written with S and C, the sine and
    cosine of theta = q + offset (the course's S1, C1): the solver finds theta."""
    geo = {k: rational(v) for k, v in f.geometry().items()}
    if joint is None or not joint.revolute:
        return kk_matrix(**geo)
    c, s = joint.C, joint.S
    rz = sp.Matrix([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])
    # kk(theta) = Rot(z,g)Trans(z,b)Rot(x,a)Trans(x,d) Rot(z,theta) Trans(z,r)
    head = kk_matrix(geo["gamma"], geo["b"], geo["alpha"], geo["d"], 0, 0)
    return (head * rz * trans(z=geo["r"])).applyfunc(sp.expand)


def inverse(m: sp.Matrix) -> sp.Matrix:
    return Placement.from_matrix(m).inverse().matrix().applyfunc(sp.expand)


def symbols_of(*exprs) -> list[sp.Symbol]:
    return sorted(set().union(*(sp.sympify(e).free_symbols for e in exprs)),
                  key=lambda s: s.name)


def reduce_poly(p: sp.Poly, pairs) -> sp.Expr:
    """Reduce a polynomial modulo S^2 + C^2 - 1 for every (S, C) pair: C^2 -> 1 - S^2
    until every C has degree < 2 (a normal form: those polynomials are a Groebner basis)."""
    index = {g: k for k, g in enumerate(p.gens)}
    idx = [(index[S], index[C]) for S, C in pairs if S in index and C in index]
    if not idx:
        return p.as_expr()
    terms = dict(p.as_dict())
    out: dict[tuple, object] = {}
    while terms:
        m, c = terms.popitem()
        for iS, iC in idx:
            if m[iC] >= 2:
                m1 = list(m)
                m1[iC] -= 2
                m2 = list(m1)
                m2[iS] += 2
                for mm, cc in ((tuple(m1), c), (tuple(m2), -c)):
                    terms[mm] = terms.get(mm, 0) + cc
                    if terms[mm] == 0:
                        del terms[mm]
                break
        else:
            out[m] = out.get(m, 0) + c
            if out[m] == 0:
                del out[m]
    return sp.Poly.from_dict(out, *p.gens, domain=p.domain).as_expr() if out else sp.Integer(0)


def reduce_trig(e: sp.Expr, pairs) -> sp.Expr:
    """``e`` expanded and reduced modulo S^2 + C^2 - 1 for every (S, C) pair it contains."""
    gens = symbols_of(e)
    if not gens:
        return sp.expand(e)
    return reduce_poly(sp.Poly(e, *gens), pairs)
