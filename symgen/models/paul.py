"""Inverse geometric model by Paul's method (course section 1.2.3, eqs. [14]-[17]).

The desired pose U0 = 0Tn is pre-multiplied step by step by jT(j-1): at stage j the
equation ``jT0 U0 = jTn`` (eq. [16]) has the known joints and U0 on the left and the
remaining joints on the right. Every element of the 3x4 upper part, and the squared norm of
the position column (the invariant Pieper uses for the elbow), is an equation. The solver
looks, for the first unknown joint, for the equations that contain it alone or with one other
unknown, recognizes their type (:mod:`symgen.models.paul_types`) and solves it; then it goes
on with the next unknown. The left members are named as in eq. [17] (``U1_14`` is element
(1, 4) of 1T0 U0), so that the solution reads like the course's eq. [18].

A task (the pose elements a robot with fewer than six joints controls) names elements of
T = Z 0Tn E. When the same elements of U0 = Z^-1 T E^-1 are not a function of those of T
alone (a tool offset with a position task), Z and E are put on the chain as fixed links and
the stages are written on T itself, ``jT0 T = jTE``; their elements are then also combined,
with constant coefficients, to cancel a joint (the SCARA's wrist position P - R4 p_E from
Px, Py, sx, sy).

Equations are polynomials in the sine S and cosine C of each revolute joint variable (with
the table's constant offsets expanded) and in each prismatic variable. Numbers from the table
are made exact rationals so that zero tests are exact.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import sympy as sp
from sympy.polys.matrices import DomainMatrix

from ..multibody.robot import Frame, Robot, index_label, symbol
from ..multibody.transforms import ELEMENT_NAMES, kk_matrix, trans
from . import paul_types as pt
from .paul_equations import (
    Joint,
    PaulSolution,
    Stalled,
    Step,
    inverse,
    link_matrix,
    rational,
    reduce_poly,
    reduce_trig,
    symbols_of,
)

U_SYMBOLS = [[symbol(n) for n in row] for row in ELEMENT_NAMES]
ALL_U = {s for row in U_SYMBOLS for s in row}


MAX_TERMS = 40  # longer equations are not worth the elimination's expansion
MAX_PIECE = 12  # terms in a coefficient of an equation that is squared to eliminate an angle


@dataclass
class _Eq:
    expr: sp.Expr
    source: str
    unknowns: frozenset[int]  # joint positions in the chain
    stage: tuple[int, int]
    order: int  # creation order: ties are broken by it


class _Solver:
    def __init__(self, robot: Robot, fixed=(), task=None):
        self.robot = robot
        n = robot.frames[-1].j
        chain = [robot.frame(j) for j in robot.chain(n)]
        joint_of = {f.j: k for k, f in enumerate(robot.joints)}
        self.joints: list[Joint] = []
        links: list[tuple[Frame, Joint | None]] = []
        for f in chain:
            jt = None
            if f.is_joint:
                lab = index_label(f.j)
                rev = f.sigma == 0
                jt = Joint(joint_of[f.j], f, rev, symbol(f"S{lab}") if rev else None,
                           symbol(f"C{lab}") if rev else None)
                self.joints.append(jt)
            links.append((f, jt))
        # fixed frames before the first joint join Z, after the last one they join E
        Zm = robot.Z if robot.Z is not None else sp.eye(4)
        Em = robot.E if robot.E is not None else sp.eye(4)
        Zm, Em = Zm.applyfunc(rational), Em.applyfunc(rational)
        while links and links[0][1] is None:
            Zm = Zm * kk_matrix(**{k: rational(v) for k, v in links.pop(0)[0].geometry().items()})
        while links and links[-1][1] is None:
            Em = kk_matrix(**{k: rational(v) for k, v in links.pop()[0].geometry().items()}) * Em
        # r of a last revolute joint commutes with its rotation: move it to the right side, so
        # that the position column is that of the wrist centre
        last_f, last_j = links[-1]
        self.mats = [link_matrix(f, j) for f, j in links]
        self.link_joint = [j for _, j in links]
        if last_j.revolute and rational(last_f.r) != 0:
            r = rational(last_f.r)
            Em = trans(z=r) * Em
            self.mats[-1] = (self.mats[-1] * trans(z=-r)).applyfunc(sp.expand)
        self.T = [symbol(f"T{i}{k}") for i in range(4) for k in range(4)]
        Tm = sp.Matrix(4, 4, self.T)
        self.task = set(task) if task else None
        # frame of each link boundary, for the stage names: 0 before the first link
        self.frame_no: list = [0] + [f.j for f, _ in links]
        if self.task is not None and not task_survives(Zm, Em, Tm, self.task):
            # The task's elements of T = Z 0Tn E are not those of Z^-1 T E^-1 (E^-1 brings
            # the orientation of T, outside the task, into the position): Z and E become
            # fixed links of the chain and the equations are written on T itself, so that
            # its stage (0, m) is the task's elements of Z 0Tn E (the tool point's position
            # P_n + R_n p_E for a position task).
            if Zm != sp.eye(4):
                self.mats.insert(0, Zm)
                self.link_joint.insert(0, None)
                self.frame_no = ["w"] + self.frame_no
            if Em != sp.eye(4):
                self.mats.append(Em)
                self.link_joint.append(None)
                self.frame_no.append("E")
            Zm = Em = sp.eye(4)
        # what stays outside the chain: T = Zm (product of the links) Em
        self.outer = (Zm, Em)
        U = (inverse(Zm) * Tm * inverse(Em)).applyfunc(sp.expand)
        self.pose = [(U_SYMBOLS[i][k], U[i, k]) for i in range(3) for k in range(4)]
        self.fixed = [self.joints[k] for k in fixed]
        self.known: set[int] = {self.joints.index(j) for j in self.fixed}
        self.steps: list[Step] = []
        # named left members: stage -> 3x4 matrix of symbols, and their raw U dependencies
        self.lhs: list[tuple[sp.Symbol, sp.Expr]] = []
        self.named: dict[tuple[int, int], sp.Matrix] = {
            (0, len(self.mats)): sp.Matrix(3, 4, lambda i, k: U_SYMBOLS[i][k])}
        self.deps: dict[sp.Symbol, frozenset[sp.Symbol]] = {s: frozenset([s]) for s in ALL_U}
        self._rhs: dict[int, sp.Matrix] = {}
        self._lin: dict = {}
        # (stage, left member) -> its 12 equations expanded (None where not allowed) and
        # that of the position's squared norm (None when not allowed)
        self._expanded: dict = {}
        self._combos: dict = {}  # (stage key, joint) -> combinations eliminating the joint
        self.tool_in_chain = "E" in self.frame_no or "w" in self.frame_no
        # named left members whose value is known once the joints are: U1_24 = 0 for the RX-90
        self.subs: dict[sp.Symbol, sp.Expr] = {}
        self.pairs = [(j.S, j.C) for j in self.joints if j.revolute]
        self.constant_values = {symbol(k): sp.Float(v, 30)
                                for k, v in sorted(robot.constants.items())}
        self.samples = [self._sample(seed) for seed in (1, 2)]
        self.state = set(ALL_U) | {s for j in self.joints for s in (j.S, j.C, j.q) if s}

    # -- numeric samples: a test for expressions that vanish on every solution ---------------
    def _sample(self, seed: int) -> dict[sp.Symbol, sp.Expr]:
        """Values of every symbol at one random configuration (and its pose U0)."""
        import random

        rnd = random.Random(seed)
        vals: dict[sp.Symbol, sp.Expr] = {}
        for s in sorted(self.robot.parameters, key=lambda s: s.name):
            vals[s] = sp.Float(rnd.uniform(0.5, 1.5), 30)
        vals.update(self.constant_values)
        for j in self.joints:
            v = sp.Float(rnd.uniform(-3, 3), 30)
            vals[j.q] = v
            if j.revolute:
                th = v + j.offset.evalf(30)
                vals[j.S], vals[j.C] = sp.sin(th).evalf(30), sp.cos(th).evalf(30)
        m = sp.eye(4)
        for a in self.mats:
            m = m * a.xreplace(vals)
        for i in range(3):
            for k in range(4):
                vals[U_SYMBOLS[i][k]] = m[i, k].evalf(30)
        return vals

    def vanishes(self, e: sp.Expr) -> bool:
        """True if e is zero at both sample solutions (to 1e-15 relative to its terms)."""
        for vals in self.samples:
            v = sp.expand(e).xreplace(vals)
            terms = sp.Add.make_args(v)
            scale = max([abs(float(t)) for t in terms] + [1.0])
            if abs(float(v)) > 1e-15 * scale:
                return False
        return True

    def sign_of(self, e: sp.Expr) -> int | None:
        """+1/-1 for a constant whose value the table fixes, None for symbolic parameters."""
        v = e.xreplace(self.constant_values)
        if not v.is_number or v == 0:
            return None
        return 1 if float(v) > 0 else -1

    def _bind(self, s: sp.Symbol, e: sp.Expr) -> None:
        for vals in self.samples:
            vals[s] = e.xreplace(vals).evalf(30)

    # -- the two members of eq. [16] ----------------------------------------------------------
    # A stage (j, k) is the equation  inv(L1..Lj) U0 inv(L(k+1)..Lm) = L(j+1)..Lk  on the
    # chain's links L1..Lm; (j, m) is the course's jT0 U0 = jTn, k < m post-multiplies by the
    # inverse of known links at the tip (Paul's method from both ends).
    def rhs(self, stage: tuple[int, int]) -> sp.Matrix:
        if stage not in self._rhs:
            j, k = stage
            # L(j+1) times the stage's next one: the products share their tails (expanded
            # polynomials, so the grouping does not show in the result)
            self._rhs[stage] = (sp.eye(4) if j == k else
                                (self.mats[j] * self.rhs((j + 1, k))).applyfunc(sp.expand))
        return self._rhs[stage]

    def stage_name(self, stage: tuple[int, int]) -> str:
        j, k = stage
        fj, fk, fn = self.frame_no[j], self.frame_no[k], self.frame_no[-1]
        pose = "U0" if self.frame_no[0] == 0 and fn != "E" else "T"
        left = f"{fj}T{self.frame_no[0]} {pose}" if j else pose
        if k < len(self.mats):
            left += f" {fn}T{fk}"
        return f"{left} = {fj}T{fk}"

    def unknown_links(self, lo: int, hi: int) -> list[int]:
        """Chain joints (positions) among links [lo, hi) that are still unknown."""
        return [self.joints.index(j) for j in self.link_joint[lo:hi]
                if j is not None and self.joints.index(j) not in self.known]

    def _name_matrix(self, stage, m: sp.Matrix) -> sp.Matrix:
        j, k = stage
        tag = f"U{j}" if k == len(self.mats) else f"U{j}_{k}"
        out = sp.zeros(3, 4)
        for i in range(3):
            for c in range(4):
                e = sp.expand(m[i, c])
                if e.is_Symbol or e.is_Number or (-e).is_Symbol:
                    out[i, c] = e
                    continue
                s = symbol(f"{tag}_{i + 1}{c + 1}")
                self.lhs.append((s, e))
                self._bind(s, e)
                self.deps[s] = frozenset().union(*(self.deps.get(x, frozenset())
                                                   for x in e.free_symbols))
                out[i, c] = s
        return out

    def named_lhs(self, stage: tuple[int, int]) -> sp.Matrix:
        """The left member with every element named; its links are all known."""
        if stage in self.named:
            return self.named[stage]
        j, k = stage
        bottom = sp.Matrix([[0, 0, 0, 1]])
        if k < len(self.mats):
            prev = self.named_lhs((j, k + 1)).xreplace(self.subs).col_join(bottom)
            m = prev * inverse(self.mats[k])
        else:
            prev = self.named_lhs((j - 1, k)).xreplace(self.subs).col_join(bottom)
            m = inverse(self.mats[j - 1]) * prev
        self.named[stage] = self._name_matrix(stage, m[:3, :])
        return self.named[stage]

    def lhs_matrix(self, stage: tuple[int, int]) -> sp.Matrix | None:
        j, k = stage
        if self.unknown_links(k, len(self.mats)):
            return None
        unknown = self.unknown_links(0, j)
        if not unknown:
            return self.named_lhs(stage)
        if len(unknown) > 1 or k < len(self.mats):
            return None
        first = next(i for i in range(j) if self.link_joint[i] is not None
                     and self.joints.index(self.link_joint[i]) == unknown[0])
        m = self.named_lhs((first, k)).col_join(sp.Matrix([[0, 0, 0, 1]]))
        for i in range(first, j):
            m = (inverse(self.mats[i]) * m).applyfunc(sp.expand)
        return m[:3, :]

    def stages(self) -> list[tuple[int, int]]:
        m = len(self.mats)
        out = [(j, m) for j in range(m)]
        tip = m
        while tip > 0 and not self.unknown_links(tip - 1, tip):
            tip -= 1
        if tip < m:
            out += [(j, tip) for j in range(tip)]
        return out

    def _allowed(self, e: sp.Expr) -> bool:
        if self.task is None:
            return True
        raw = frozenset().union(*(self.deps.get(s, frozenset()) for s in e.free_symbols))
        return {s.name for s in raw} <= self.task

    def _unknowns(self, e: sp.Expr) -> frozenset[int]:
        fs = e.free_symbols
        return frozenset(k for k, j in enumerate(self.joints)
                         if k not in self.known and fs & j.unknown_symbols())

    def equations(self) -> list[_Eq]:
        eqs: list[_Eq] = []
        for stage in self.stages():
            L = self.lhs_matrix(stage)
            if L is None:
                continue
            L = L.xreplace(self.subs)
            R = self.rhs(stage)
            name = self.stage_name(stage)
            # a stage's equations are the same until a solved joint changes its left member:
            # expanded once, not at every step of the search
            key = (stage, tuple(L))
            if key not in self._expanded:
                self._expanded[key] = (
                    [sp.expand(L[i, k] - R[i, k]) if self._allowed(L[i, k]) else None
                     for i in range(3) for k in range(4)],
                    reduce_trig(sum(L[i, 3] ** 2 - R[i, 3] ** 2 for i in range(3)),
                                self.pairs) if self._allowed(L[:, 3]) else None)
            expanded, norm = self._expanded[key]
            for i in range(3):
                for k in range(4):
                    e = expanded[4 * i + k]
                    if e is None:
                        continue
                    u = self._unknowns(e)
                    if u and len(u) <= 2:
                        eqs.append(_Eq(e, f"{name}, element ({i + 1},{k + 1})", u, stage,
                                       len(eqs)))
                    elif not u and L[i, k].is_Symbol and pt.is_constant(R[i, k], self.state):
                        self.subs[L[i, k]] = R[i, k]  # an identity once the joints are known
            if norm is not None:
                u = self._unknowns(norm)
                if u and len(u) <= 2:
                    eqs.append(_Eq(norm, f"{name}, squared norm of the position", u, stage,
                                   len(eqs)))
            if self.tool_in_chain:
                for e, src in self._combinations(key, expanded):
                    u = self._unknowns(e)
                    if u and len(u) <= 2:
                        eqs.append(_Eq(e, f"{name}, {src}", u, stage, len(eqs)))
        return eqs

    def _combinations(self, key, expanded) -> list[tuple[sp.Expr, str]]:
        """Combinations with constant coefficients of a stage's element equations in which
        one unknown joint cancels. With the tool frame on the chain, the task's position
        holds the last joints through R_n p_E; the orientation elements of the task hold
        them the same way, and a combination removes them (for a SCARA with a tool offset,
        the position of the wrist, P - R_n p_E, from Px, Py, sx, sy)."""
        out = []
        for u in range(len(self.joints)):
            if u in self.known:
                continue
            ck = (key, u)
            if ck not in self._combos:
                self._combos[ck] = self._eliminate(u, expanded)
            out += self._combos[ck]
        return out

    def _eliminate(self, u: int, expanded) -> list[tuple[sp.Expr, str]]:
        """The equations (12 elements of a stage) that hold joint u, as polynomials in the
        state (pose elements, named left members, S, C, q): the null space of the matrix of
        their coefficients on the monomials holding u gives the combinations free of u."""
        mine = self.joints[u].unknown_symbols()
        rows = [(k, e) for k, e in enumerate(expanded)
                if e is not None and e.free_symbols & mine]
        if len(rows) < 2:
            return []
        variable = set(self.state) | set(self.deps)
        for j in self.joints:
            variable |= {s for s in (j.S, j.C, j.q) if s is not None}
        gens = sorted(set().union(*(e.free_symbols for _, e in rows)) & variable,
                      key=lambda s: s.name)
        polys = [sp.Poly(e, *gens).as_dict() for _, e in rows]
        where = [k for k, g in enumerate(gens) if g in mine]
        monos = sorted({m for p in polys for m in p if any(m[k] for k in where)})
        M = DomainMatrix.from_Matrix(
            sp.Matrix([[p.get(m, 0) for p in polys] for m in monos])).to_field()
        found = []
        for row in M.nullspace().to_Matrix().tolist():
            v = sp.Matrix(row)
            # no denominator (a symbolic length in one would leave a polynomial equation),
            # then the largest numeric factor 1 (the table's decimals make huge integers)
            v = (v * sp.lcm([sp.fraction(sp.together(c))[1] for c in v])).applyfunc(sp.cancel)
            big = max((abs(c.as_coeff_Mul()[0]) for c in v if c != 0), key=float)
            v = (v / big).applyfunc(sp.expand)
            combo = reduce_trig(sum(c * e for c, (_, e) in zip(v, rows)), self.pairs)
            if combo == 0 or combo.free_symbols & mine:
                continue
            used = ", ".join(f"({k // 4 + 1},{k % 4 + 1})" for c, (k, _) in zip(v, rows)
                             if c != 0)
            found.append((combo, f"elements {used} combined to eliminate "
                          f"q{self.joints[u].label}"))
        return found

    # -- candidates -------------------------------------------------------------------------
    def _single(self, t: int, eqs: list[_Eq]):
        jt = self.joints[t]
        lab = jt.label
        mine = [e for e in eqs if e.unknowns == {t}]
        out = []
        if jt.revolute:
            lin = []
            for e in mine:
                c = pt.linear_coeffs(reduce_trig(e.expr, self.pairs), jt.S, jt.C)
                if c is not None:
                    lin.append((c, e))
            for (c1, e1), (c2, e2) in itertools.combinations(lin, 2):
                if e1.stage != e2.stage:
                    continue
                det = reduce_trig(c1[0] * c2[1] - c2[0] * c1[1], self.pairs)
                if det != 0 and not self.vanishes(det):
                    sol = pt.type3(lab, jt.S, jt.C, c1, c2, self.state, self.sign_of)
                    if sol is not None:
                        out.append((sol, f"{e1.source} and {e2.source}"))
            for c, e in lin:
                sol = self._angle(jt, c)
                if sol is not None:
                    out.append((sol, e.source))
        else:
            for e in mine:
                sol = self._length(jt, e.expr)
                if sol is not None:
                    out.append((sol, e.source))
        return out

    def _angle(self, jt: Joint, c) -> pt.Solution | None:
        """Type 2 from (X, Y, Z) of X S + Y C = Z, unless X and Y vanish on every solution."""
        if c is None or (self.vanishes(c[0]) and self.vanishes(c[1])):
            return None
        return pt.type2(jt.label, jt.S, jt.C, *c, self.state)

    def _length(self, jt: Joint, e: sp.Expr) -> pt.Solution | None:
        """Type 1 (X r = Y) or the quadratic for a prismatic variable, if e is one."""
        p = sp.Poly(e, jt.q)
        if p.degree() == 1 and not self.vanishes(p.coeff_monomial(jt.q)):
            return pt.type1(jt.label, jt.q, p.coeff_monomial(jt.q), -p.coeff_monomial(1),
                            self.state)
        if p.degree() == 2 and pt.is_constant(p.coeff_monomial(jt.q**2), self.state):
            a, b, c = (p.coeff_monomial(m) for m in (jt.q**2, jt.q, 1))
            return pt.quadratic(jt.label, jt.q, a, b, c, self.state)
        return None

    def lin(self, e: sp.Expr, S: sp.Symbol, C: sp.Symbol):
        """pt.linear_coeffs, remembered: the same equations meet in many pairs."""
        key = (e, S)
        if key not in self._lin:
            self._lin[key] = pt.linear_coeffs(e, S, C)
        return self._lin[key]

    def _derived(self, t: int, u: int, e1: _Eq, e2: _Eq) -> sp.Expr | None:
        """Eliminate joint u between e1 and e2: an equation in t alone."""
        ju = self.joints[u]
        if ju.revolute:
            c1 = self.lin(e1.expr, ju.S, ju.C)
            c2 = self.lin(e2.expr, ju.S, ju.C)
            if c1 is None or c2 is None:
                return None
            (a1, b1, A1), (a2, b2, A2) = c1, c2
            if max(len(sp.Add.make_args(x)) for x in (a1, b1, A1, a2, b2, A2)) > MAX_PIECE:
                return None  # squaring it would not give a usable equation anyway
            gens = symbols_of(a1, b1, A1, a2, b2, A2)
            if not gens:
                return None
            P = [sp.Poly(x, *gens) for x in (a1, b1, A1, a2, b2, A2)]
            det = reduce_trig((P[0] * P[4] - P[3] * P[1]).as_expr(), self.pairs)
            if det != 0:
                # M [S C]' = A, so adj(M) A = det [S C]' and |adj(M) A|^2 = det^2; in
                # polynomial arithmetic, much faster than expanding expressions
                D = sp.Poly(det, *gens)
                F = (P[4] * P[2] - P[1] * P[5]) ** 2 + (P[0] * P[5] - P[3] * P[2]) ** 2 - D**2
                F = reduce_poly(F, self.pairs)
                if F == 0 or self._unknowns(F) != {t}:
                    return None
                return F
            elif (a1, a2) != (0, 0):
                F = a2 * e1.expr - a1 * e2.expr  # proportional rows: S and C both vanish
            else:
                F = b2 * e1.expr - b1 * e2.expr
        else:
            p1, p2 = sp.Poly(e1.expr, ju.q), sp.Poly(e2.expr, ju.q)
            if p1.degree() != 1 or p2.degree() != 1:
                return None
            a1, a2 = p1.coeff_monomial(ju.q), p2.coeff_monomial(ju.q)
            F = a2 * e1.expr - a1 * e2.expr
        F = reduce_trig(F, self.pairs)
        if F == 0 or self._unknowns(F) != {t}:
            return None
        return F

    def _pairs(self, t: int, eqs: list[_Eq]):
        jt = self.joints[t]
        out = []
        two = [e for e in eqs if len(e.unknowns) == 2 and t in e.unknowns]
        for e1, e2 in itertools.combinations(two, 2):
            if e1.unknowns != e2.unknowns or e1.stage != e2.stage:
                continue
            (u,) = e1.unknowns - {t}
            src = f"{e1.source} and {e2.source}"
            F = self._derived(t, u, e1, e2)
            if F is not None:
                if jt.revolute:
                    sol = self._angle(jt, pt.linear_coeffs(F, jt.S, jt.C))
                    src_f = f"{src}, eliminating q{self.joints[u].label}"
                else:
                    sol, src_f = self._length(jt, F), src
                if sol is not None:
                    out.append((sol, src_f))
            if jt.revolute:
                r = self._ratio(t, e1, e2)
                if r is not None:
                    out.append((r, src))
        return out

    def _ratio(self, t: int, e1: _Eq, e2: _Eq):
        """W (a1 S + b1 C) = Z1, W (a2 S + b2 C) = Z2 with W a function of the other
        unknown of the pair and a, b constant: theta from the ratio (the wrist)."""
        jt = self.joints[t]
        c1 = self.lin(e1.expr, jt.S, jt.C)
        c2 = self.lin(e2.expr, jt.S, jt.C)
        if c1 is None or c2 is None:
            return None
        if self._unknowns(c1[2]) or self._unknowns(c2[2]):
            return None  # the right-hand sides must be known
        coeffs = [c1[0], c1[1], c2[0], c2[1]]
        W = next(c for c in coeffs if c != 0)
        if not self._unknowns(W):
            return None
        norm = [sp.cancel(c / W) for c in coeffs]
        if any(self._unknowns(c) or not pt.is_constant(c, self.state) for c in norm):
            return None
        if sp.nsimplify(norm[0] * norm[3] - norm[1] * norm[2]) == 0:
            return None
        if self.vanishes(c1[2]) and self.vanishes(c2[2]):
            return None
        return pt.ratio(jt.label, jt.S, jt.C, [(norm[0], norm[1]), (norm[2], norm[3])],
                        [c1[2], c2[2]], self.state)

    # -- the loop ---------------------------------------------------------------------------
    def _stage_groups(self, t: int) -> list[set[tuple[int, int]]]:
        """Stages to search for joint t. Clean stages first, those whose right member holds
        no solved joint: their equations do not mix a solved joint's sine or cosine into
        the coefficients, which would make them vanish at regular configurations (S1 = 0).
        Within each kind, Paul's natural stages first: the one whose right member starts
        with q_t, then the one whose left member ends with it."""
        m = len(self.mats)
        p = next(k for k, j in enumerate(self.link_joint) if j is self.joints[t])
        fixed = {self.joints.index(j) for j in self.fixed}

        def clean(stage):
            return not (set(self.unknown_or_known(stage)) & (self.known - fixed))

        natural = [s for s in ((p, m), (p + 1, m)) if s in self.stages()]
        others = [s for s in self.stages() if s not in natural]
        groups = []
        for want in (True, False):
            nat = {s for s in natural if clean(s) == want}
            if nat:
                groups.append(nat)
            groups += [{s} for s in others if clean(s) == want]
        return groups

    def unknown_or_known(self, stage: tuple[int, int]) -> list[int]:
        """Chain joints (positions) in the right member of a stage."""
        j, k = stage
        return [self.joints.index(x) for x in self.link_joint[j:k] if x is not None]

    def candidates(self, t: int, eqs: list[_Eq]):
        """Solutions for joint t from the first stages that give one, or a unique one."""
        found = []
        for group in self._stage_groups(t):
            mine = [e for e in eqs if e.stage in group and len(e.expr.args) <= MAX_TERMS]
            cands = self._single(t, mine) + self._pairs(t, mine)
            if any(c[0].branches == 1 for c in cands):
                return [c for c in cands if c[0].branches == 1]
            if cands and not found:
                found = cands
        return found

    def solve(self) -> PaulSolution:
        while len(self.known) < len(self.joints):
            eqs = self.equations()
            for t in range(len(self.joints)):
                if t in self.known:
                    continue
                cands = self.candidates(t, eqs)
                if cands:
                    break
            else:
                fixed = {self.joints.index(j) for j in self.fixed}
                done = ", ".join(f"q{self.joints[k].label}" for k in sorted(self.known - fixed))
                given = ", ".join(f"q{self.joints[k].label}" for k in sorted(fixed))
                left = ", ".join(f"q{j.label}" for k, j in enumerate(self.joints)
                                 if k not in self.known)
                raise Stalled("Paul's method stalled: "
                              + (f"fixed {given}; " if given else "")
                              + f"solved {done or 'none'}; no equation of a known type "
                              f"(1-8, ratio) in {left} at any stage "
                              + ("jT0 T = jTE (the task's elements of Z 0Tn E)"
                                 if self.tool_in_chain else "jT0 U0 = jTn"))

            def cost(c):
                sol = c[0]
                ops = sum(sp.count_ops(e) for _, e in sol.pre)
                return (sol.branches, ops)

            sol, src = min(cands, key=cost)
            self.steps.append(Step(self.joints[t], src, sol))
            self.known.add(t)
        return PaulSolution(self.robot, self.joints, self.fixed, self.pose, self.T,
                            self.lhs, self.steps, tuple(sorted(self.task or ())),
                            {k: float(v) for k, v in self.constant_values.items()},
                            self.samples,
                            [self.outer[0], *self.mats, self.outer[1]], self.tool_in_chain)


def task_survives(Zm: sp.Matrix, Em: sp.Matrix, Tm: sp.Matrix, task) -> bool:
    """True when the task's elements of U0 = Z^-1 T E^-1 are an invertible (affine) function
    of the task's elements of T alone: then solving the task on U0 solves it on T. Not so
    for a position task with a tool offset (the position of U0 is P - R p_E, which holds
    the orientation R of T)."""
    if Zm == sp.eye(4) and Em == sp.eye(4):
        return True
    U = (inverse(Zm) * Tm * inverse(Em)).applyfunc(sp.expand)
    where = {n: (i, k) for i, row in enumerate(ELEMENT_NAMES) for k, n in enumerate(row)}
    names = sorted(task)
    t_syms = [Tm[where[n]] for n in names]
    inputs = set(Tm[:3, :])
    rows = []
    for n in names:
        e = U[where[n]]
        if (e.free_symbols & inputs) - set(t_syms):
            return False
        rows.append([e.coeff(t) for t in t_syms])
    return sp.Matrix(rows).det() != 0


def solve(robot: Robot, fixed=(), task=None) -> PaulSolution:
    """Paul's method for the chain of the terminal frame. ``fixed``: chain joint positions
    given as inputs (redundant robots); ``task``: names of the elements of U0 that the
    solution may use (robots with fewer than six joints)."""
    return _Solver(robot, fixed, task).solve()
