"""Singular configurations from the factored Jacobian determinant (course section 1.3.1.4).

The determinant is taken on the simplest projection iJn,j (rotations and Renaud's point
change have determinant 1, so det(iJn,j) = det(0Jn)); for a block-form Jacobian (eq. [36])
it is det(A) det(C). Redundant robots: det(J J^T) = sum of the squares of the 6x6 minors
(Cauchy-Binet), singular where every minor vanishes. Robots with fewer than six joints: the
rows of J that are not identically zero form the reachable task space (course remark 2).
"""

from __future__ import annotations

import itertools
import random
from dataclasses import dataclass, field

import sympy as sp

from ..models.geometry import new_program, terminal
from ..models.inverse_kinematics import block_form_candidates
from ..models.kinematics import projected_jacobian
from ..multibody.robot import Robot
from ..multibody.transforms import Chain
from ..symbolic.trigreduce import reduce, to_trig_level, trig_pairs
from . import singular_sets as sset


@dataclass
class Singularities:
    matrix: str  # what was computed: "det(3J6)", "6x6 minors of 3J7", ...
    determinant: sp.Expr | None  # square J: factored, in the course's S/C names
    minors: list[sp.Expr]  # J not square: its factored maximal minors
    rows: list[str]
    # the factors (with a joint variable) of the determinant or of the minors
    factors: list[sp.Expr] = field(default_factory=list)
    # the singular sets, each checked: every equation of a set 'factor = 0' holds there
    sets: list[tuple[sp.Expr, ...]] = field(default_factory=list)
    # candidate sets that are not singular, and why (no real configuration, ...)
    rejected: list[tuple[tuple[sp.Expr, ...], str]] = field(default_factory=list)
    points: int = 0  # configurations at which each reported set was checked (at least)
    # what the names in the factors stand for: S23 -> sin(q2 + q3) (functions of q: a
    # constant offset of theta is folded into the signs)
    names: dict[str, sp.Expr] = field(default_factory=dict)
    # minors left unfactored (over FACTOR_BUDGET): their index (from 1) and their size
    unfactored: list[tuple[int, int]] = field(default_factory=list)
    square: bool = True

    @property
    def conditions(self) -> list[sp.Expr]:
        """The factors that alone make J singular (a square J: every checked factor of
        its determinant)."""
        return [st[0] for st in self.sets if len(st) == 1]


# Expanding and factoring a determinant costs roughly its unexpanded size to a high power:
# the LWR4's minors (about 1200 operations) factor in a second, the Panda's (19 000: its
# offset links and numeric lengths) took minutes each. Above this budget a minor is kept
# whole (numerically useful, not factored) and the report says so.
FACTOR_BUDGET = 5000


ROWS = ("vx", "vy", "vz", "wx", "wy", "wz")


def _pretty_factor(f: sp.Expr, trig: dict[sp.Symbol, sp.Expr], names) -> sp.Expr:
    """Contract sums of angles back (C23 C3 + S23 S3 -> C2) when that shortens a factor."""
    g = f.xreplace(trig)
    h = sp.trigsimp(g)
    best = h if sp.count_ops(h) < sp.count_ops(g) else g
    return best.xreplace(names)


COUPLED = ("the singularities of a robot with mimic joints are not analysed symbolically "
           "(the couplings tie the tree Jacobian's columns: J G); the generated ikm reports "
           "the smallest singular value of J G")


def analyse(robot: Robot) -> Singularities:
    if robot.coupled:
        raise ValueError(COUPLED)
    n = terminal(robot)
    cands = block_form_candidates(robot)
    i, j = cands[0] if cands else (len(robot.chain(n)) // 2, n)
    i = robot.chain(n)[i - 1] if i and i not in robot.chain(n) else i
    prog = new_program(robot, "det", "")
    J = projected_jacobian(prog, Chain(prog, robot), robot, i, j, n)
    Jt = J.applyfunc(lambda e: to_trig_level(prog, e))
    # numeric geometry (PUMA's 0.4318 m) would make factoring and trigsimp work on floats:
    # give each distinct number a placeholder symbol, put the numbers back at the end
    floats = sorted({a for e in Jt for a in e.atoms(sp.Float)}, key=float)
    placeholders = {f: sp.Symbol(f"_k{k}", real=True) for k, f in enumerate(floats)}
    Jt = Jt.xreplace(placeholders)
    pairs = trig_pairs(prog)
    consts = {s for s in robot.constant_symbols}
    trig, names = {}, {}
    for sym, e in prog.assignments:
        if isinstance(e, (sp.sin, sp.cos)):
            plain = sp.Symbol(sym.name)
            trig[sym] = e
            names[e] = plain
    for s in consts | set(robot.parameters):
        names[s] = sp.Symbol(s.name)
    for f, k in placeholders.items():
        names[k] = f
    variables = set(trig) | set(robot.q)

    def factored(expr):
        coeff, fl = sp.factor_list(sp.expand(expr))
        out = []
        for f, e in fl:
            c2, fl2 = sp.factor_list(reduce(f, pairs))
            coeff *= c2**e
            out += [(g, e * e2) for g, e2 in fl2]
        return coeff, out

    unfactored: list[tuple[int, int]] = []

    def determinant(M):
        d = M.det(method="berkowitz")
        size = sp.count_ops(d)
        if size > FACTOR_BUDGET:
            unfactored.append((len(dets) + 1, int(size)))
            return None
        return factored(d)

    rows = [r for r in range(6) if any(x != 0 for x in Jt[r, :])]
    ncol = robot.dof
    label = f"{i}J{n}" + (f",{j}" if j != n else "")
    minors, dets = [], []
    if len(rows) == ncol:
        blocks = [Jt.extract(rows, list(range(ncol)))]
        if cands and ncol == 6:
            blocks = [Jt[:3, :3], Jt[3:, 3:]]
        for b in blocks:
            dets.append(determinant(b))
        matrix = f"det({label})" if len(rows) == 6 else \
            f"det({label} rows {' '.join(ROWS[r] for r in rows)})"
    else:
        if len(rows) > ncol:  # n < 6: square minors of the reachable rows
            subsets = [(list(rs), list(range(ncol))) for rs in itertools.combinations(rows, ncol)]
        else:  # redundant: 6 x 6 minors over the columns
            subsets = [(rows, list(cs)) for cs in itertools.combinations(range(ncol), len(rows))]
        for rs, cs in subsets:
            dets.append(determinant(Jt.extract(rs, cs)))
        matrix = f"det({label} {label}^T)" if len(rows) < ncol else f"minors of {label}"

    def assemble(c, fl):
        return c * sp.Mul(*[_pretty_factor(f, trig, names) ** e for f, e in fl])

    square = len(rows) == ncol
    if not square:
        size = f"{min(len(rows), ncol)}x{min(len(rows), ncol)}"
        matrix = f"{size} minors of {label}" + (
            f" rows {' '.join(ROWS[r] for r in rows)}" if len(rows) > ncol else "")
    if unfactored:
        return Singularities(matrix, None, [], [ROWS[r] for r in rows],
                             unfactored=unfactored, square=square)
    # the distinct factors with a joint variable (up to sign), and for each determinant or
    # minor the factors it holds: a square J is singular where one factor of det vanishes,
    # any other where every minor does
    raw, pretty, families, never = [], [], [], False
    for c, fl in dets:
        if c == 0:
            continue  # an identically zero minor vanishes everywhere
        fam = set()
        for f, _ in fl:
            if not f.free_symbols & variables:
                continue  # lengths and constants: a design, not a configuration
            pf = _pretty_factor(f, trig, names)
            k = next((k for k, x in enumerate(pretty) if x in (pf, -pf)), None)
            if k is None:
                k = len(pretty)
                raw.append(f)
                pretty.append(pf)
            fam.add(k)
        if not fam and not square:
            never = True  # a minor that no configuration makes vanish
        families.append(frozenset(fam))
    if square:
        families = [frozenset().union(*families)]
        det = sp.Mul(*[assemble(c, fl) for c, fl in dets])
        minors = []
    else:
        det = None
        minors = [assemble(c, fl) for c, fl in dets]
    meaning = {v.name: k for k, v in names.items() if isinstance(k, (sp.sin, sp.cos))}
    used = set().union(*(sp.sympify(e).free_symbols for e in [det or 0, *minors, *pretty]))
    out = Singularities(matrix, det, minors, [ROWS[r] for r in rows], factors=pretty,
                        points=sset.POINTS, square=square,
                        names={n: meaning[n] for n in sorted({u.name for u in used} & set(meaning),
                                                             key=_name_order)})
    if never or not families or not any(families):
        return out
    if square:
        candidates = [frozenset([k]) for k in sorted(families[0])]
    else:
        candidates = sset.minimal_hitting_sets(families)
        if candidates is None:
            out.rejected.append(((), f"more than {sset.MAX_SETS} ways to choose one factor "
                                 "of each minor: not enumerated"))
            return out
        candidates = sset.simplify_sets(candidates, raw, pairs, variables)
    back = {k: f for f, k in placeholders.items()}
    rng = random.Random(0)
    params = {**{s: v for s, v in robot.constant_symbols.items()},
              **{s: rng.uniform(0.5, 1.5) for s in robot.parameters}}
    numeric = sset.Numeric(robot, Jt.extract(rows, list(range(ncol))).xreplace(back),
                           [f.xreplace(back) for f in raw], trig, params)
    for c in sset.check_sets(candidates, raw, pairs, variables, numeric):
        eqs = tuple(pretty[k] for k in c.factors)
        if c.singular:
            out.sets.append(eqs)
        else:
            why = c.reason
            if c.inside:
                why = "inside " + " and ".join(f"{pretty[k]} = 0" for k in c.inside)
            out.rejected.append((eqs, why))
    return out


def _name_order(name: str):
    return (len(name), name[1:], name[0])


def names_text(s: Singularities) -> str:
    """'S2 = sin(q2), C23 = cos(q2 + q3)': the names the factors use."""
    return ", ".join(f"{k} = {v}" for k, v in s.names.items())


def _set_text(eqs) -> str:
    return " and ".join(f"{e} = 0" for e in eqs)


def report(robot: Robot) -> str:
    """The text of ``symgen singularities``: what was computed, then the singular sets
    (each checked numerically), then the candidates that are not singular."""
    if robot.coupled:
        return f"{robot.name}: {COUPLED}"
    s = analyse(robot)
    lines = []
    if s.unfactored:
        lines.append(f"{robot.name}: {s.matrix}: not factored: "
                     + ", ".join(f"{'determinant' if s.square else 'minor'} "
                                 f"{k} has {size} operations" for k, size in s.unfactored)
                     + f" (over the budget of {FACTOR_BUDGET}; expanding would take minutes)")
        lines.append("singular where J loses rank: "
                     + ("the determinant vanishes" if s.square else
                        f"every {s.matrix.split()[0]} minor vanishes")
                     + "; nothing is claimed here; the generated ikm reports the smallest "
                     "singular value of J")
        return "\n".join(lines)
    checked = (f"each checked: J loses rank at {s.points} configurations of it, found "
               "numerically")
    if s.square:
        lines.append(f"{robot.name}: {s.matrix} = {s.determinant}")
        if s.names:
            lines.append(f"where {names_text(s)}")
        if s.sets:
            lines.append(f"singular when one of these vanishes ({checked}):")
        else:
            lines.append("singular when the determinant vanishes: never"
                         + (" (none of its factors has a real zero)" if s.rejected else ""))
    else:
        lines.append(f"{robot.name}: J is not square: {s.matrix} ({len(s.minors)})")
        for k, m in enumerate(s.minors, 1):
            lines.append(f"  minor {k} = {m}")
        if s.names:
            lines.append(f"where {names_text(s)}")
        if s.sets:
            lines.append("singular when every minor vanishes, that is on these sets (the "
                         f"common zeros of one factor of each minor; {checked}):")
        else:
            lines.append("singular when every minor vanishes: never (J keeps full rank "
                         f"{min(len(s.rows), robot.dof)})")
    for eqs in s.sets:
        lines.append(f"  {_set_text(eqs)}")
    if s.rejected:
        lines.append("not singular:" if s.sets else "candidates, not singular:")
        for eqs, why in s.rejected:
            lines.append(f"    {_set_text(eqs) + ': ' if eqs else ''}{why}")
    return "\n".join(lines)
