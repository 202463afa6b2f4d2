"""Where a Jacobian loses rank, from the factors of its determinant or of its maximal minors,
each answer checked numerically (course section 1.3.1.4, for J square or not).

A configuration is singular when every maximal minor of J vanishes. A minor vanishes where
one of its factors does, so the common zeros of the minors are the union, over the ways of
choosing one factor of each minor (the minimal hitting sets of the minors' factor sets), of
the common zeros of the chosen factors. A choice may have no real zero (C2 = 0 and S2 = 0):
a Groebner basis equal to {1} (with S^2 + C^2 = 1 for each angle) proves it empty; the others
are sampled: one factor is solved for one joint at random values of the others (a scan and
bisection), several by Gauss-Newton from random starts. A set is reported singular only if
points of it are found and the numeric Jacobian drops rank at every one of them.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
import sympy as sp

MAX_SETS = 200  # hitting sets enumerated at most (the minors of a 7-joint arm give a few dozen)
POINTS = 3  # configurations sampled on each set
RANK_TOL = 1e-7  # rank drop: smallest singular value below RANK_TOL times the largest


@dataclass
class SetCheck:
    factors: tuple[int, ...]  # indices into the factor list
    points: int = 0  # configurations found on the set
    dropped: int = 0  # of which the Jacobian lost rank
    reason: str = ""  # why the set is not reported singular ('' when it is)
    inside: tuple[int, ...] = ()  # a smaller singular set that holds every point of it

    @property
    def singular(self) -> bool:
        return not self.reason


def minimal_hitting_sets(families: list[frozenset[int]]) -> list[frozenset[int]] | None:
    """Every minimal set of factors that meets each family (one family per nonzero minor:
    the indices of its factors); None when there are more than MAX_SETS."""
    families = sorted(set(families), key=len)
    found: set[frozenset[int]] = set()

    def grow(chosen: frozenset[int]) -> bool:
        if len(found) > MAX_SETS:
            return False
        missed = next((f for f in families if not f & chosen), None)
        if missed is None:
            found.add(chosen)
            return True
        return all(grow(chosen | {k}) for k in sorted(missed))

    if not grow(frozenset()):
        return None
    return sorted((h for h in found if not any(o < h for o in found)),
                  key=lambda h: (len(h), sorted(h)))


def _basis(polys: list[sp.Expr], pairs, variables, extra=()):
    """Groebner basis of the polynomials with S^2 + C^2 - 1 for each sine-cosine pair
    among them (and the symbols of ``extra``), or None when sympy cannot compute it."""
    fs = set().union(*(p.free_symbols for p in list(polys) + list(extra)))
    rel = [S**2 + C**2 - 1 for S, C in pairs if S in fs or C in fs]
    gens = sorted((fs | {s for r in rel for s in r.free_symbols}) & variables,
                  key=lambda s: s.name)
    if not gens:
        return None
    # lengths are coefficients (a generic design): the field of fractions in them
    coeffs = sorted(fs - set(gens), key=lambda s: s.name)
    domain = sp.QQ.frac_field(*coeffs) if coeffs else sp.QQ
    try:
        return sp.groebner(list(polys) + rel, *gens, order="grevlex", domain=domain)
    except (sp.PolynomialError, sp.CoercionFailed, ValueError):
        return None


def no_common_zero(polys: list[sp.Expr], pairs, variables) -> bool:
    """True when the polynomials (with S^2 + C^2 - 1 for each sine-cosine pair among them)
    have no common zero, real or complex: their reduced Groebner basis is {1}."""
    basis = _basis(polys, pairs, variables)
    return basis is not None and list(basis.exprs) == [1]


def simplify_sets(sets: list[frozenset[int]], raw: list[sp.Expr], pairs,
                  variables) -> list[frozenset[int]]:
    """Each set without the factors that the others imply (C5 = 0 and S6 = 0 make
    C4 RL3 S6 - C5 C6 RL3 S4 + RL5 S6 vanish: ideal membership, by a Groebner basis), then
    without repeats and supersets."""
    out = []
    for h in sets:
        keep = sorted(h, key=lambda k: -sp.count_ops(raw[k]))
        for k in list(keep):
            rest = [raw[i] for i in keep if i != k]
            if not rest:
                break
            basis = _basis(rest, pairs, variables, extra=[raw[k]])
            try:
                implied = basis is not None and list(basis.exprs) != [1] and \
                    basis.contains(raw[k])
            except (sp.PolynomialError, sp.CoercionFailed):
                implied = False
            if implied:
                keep.remove(k)
        out.append(frozenset(keep))
    out = list(dict.fromkeys(out))
    return [h for h in out if not any(o < h for o in out)]


class Numeric:
    """The factors and the Jacobian as numpy functions of q: the sine and cosine symbols
    replaced by sin and cos of the joint angles, constants by their values and symbolic
    lengths by sample values (``params``)."""

    def __init__(self, robot, J: sp.Matrix, factors: list[sp.Expr], to_q: dict, params: dict,
                 seed: int = 0):
        self.robot = robot
        self.q = list(robot.q)
        subs = dict(params)

        def numeric(e):
            return e.xreplace(to_q).xreplace(subs)

        self.J = sp.lambdify([self.q], numeric(J), "numpy")
        self.f = [sp.lambdify([self.q], numeric(f), "numpy") for f in factors]
        self.vars = [[k for k, s in enumerate(self.q) if s in numeric(f).free_symbols]
                     for f in factors]
        scale = [abs(float(v)) for v in subs.values() if sp.sympify(v).is_number]
        self.length = 10.0 * max([1.0] + scale)
        self.rng = np.random.default_rng(seed)

    def _range(self, k: int) -> tuple[float, float]:
        """Where joint k is sampled: a turn, or a length far beyond the table's; not its
        limits (the structure's singularities, as the course's det, reachable or not)."""
        f = self.robot.joints[k]
        return (-np.pi, np.pi) if f.sigma == 0 else (-self.length, self.length)

    def random_q(self) -> np.ndarray:
        return np.array([self.rng.uniform(*self._range(k)) for k in range(len(self.q))])

    def rank_drops(self, q: np.ndarray) -> bool:
        s = np.linalg.svd(np.atleast_2d(np.asarray(self.J(q), dtype=float)),
                          compute_uv=False)
        return bool(s[-1] <= RANK_TOL * s[0])

    def _scan(self, i: int, k: int, q: np.ndarray) -> list[np.ndarray]:
        """Zeros of factor i along joint k, the other joints at q (sign changes on a grid,
        then bisection)."""
        lo, hi = self._range(k)
        grid = np.linspace(lo, hi, 2001)
        Q = np.repeat(q[None, :], grid.size, axis=0)
        Q[:, k] = grid
        v = np.broadcast_to(np.asarray(self.f[i](Q.T), dtype=float), grid.shape)
        out = []
        for a in np.nonzero(np.sign(v[:-1]) * np.sign(v[1:]) <= 0)[0]:
            x0, x1, f0 = grid[a], grid[a + 1], v[a]
            for _ in range(80):
                xm = 0.5 * (x0 + x1)
                p = q.copy()
                p[k] = xm
                fm = float(self.f[i](p))
                if np.sign(fm) == np.sign(f0) and fm != 0:
                    x0, f0 = xm, fm
                else:
                    x1 = xm
            p = q.copy()
            p[k] = 0.5 * (x0 + x1)
            out.append(p)
        return out

    def _newton(self, idx: tuple[int, ...], q: np.ndarray) -> np.ndarray | None:
        """Gauss-Newton (minimum-norm steps) on the factors idx, moving the joints they
        hold, from q."""
        ks = sorted(set().union(*(self.vars[i] for i in idx)))
        x = q.copy()
        for _ in range(60):
            r = np.array([float(self.f[i](x)) for i in idx])
            if np.max(np.abs(r)) < 1e-13:
                return x
            A = np.empty((len(idx), len(ks)))
            for c, k in enumerate(ks):
                h = 1e-7 * max(1.0, abs(x[k]))
                xp = x.copy()
                xp[k] += h
                A[:, c] = (np.array([float(self.f[i](xp)) for i in idx]) - r) / h
            step = np.linalg.lstsq(A, -r, rcond=None)[0]
            x[ks] += step
            if not np.all(np.isfinite(x)):
                return None
        return None

    def points(self, idx: tuple[int, ...], want: int = POINTS, tries: int = 30):
        """Configurations where every factor of idx vanishes."""
        out: list[np.ndarray] = []
        for t in range(tries):
            q = self.random_q()
            if len(idx) == 1:
                ks = self.vars[idx[0]]
                if not ks:
                    break
                out += self._scan(idx[0], ks[t % len(ks)], q)[:1]
            else:
                p = self._newton(idx, q)
                if p is not None:
                    out.append(p)
            if len(out) >= want:
                break
        return out[:want]

    def vanish(self, idx, q: np.ndarray, tol: float = 1e-8) -> bool:
        return all(abs(float(self.f[i](q))) < tol for i in idx)


def check_sets(sets: list[frozenset[int]], raw: list[sp.Expr], pairs, variables,
               numeric: Numeric) -> list[SetCheck]:
    """Each candidate set: empty (Groebner), or sampled and the Jacobian's rank tested at
    its points; a set contained in a smaller singular one is dropped."""
    checks, samples = [], {}
    for h in sets:
        idx = tuple(sorted(h))
        c = SetCheck(idx)
        if len(idx) > 1 and no_common_zero([raw[i] for i in idx], pairs, variables):
            c.reason = "no common zero (Groebner basis {1})"
        else:
            pts = numeric.points(idx)
            c.points = len(pts)
            c.dropped = sum(numeric.rank_drops(p) for p in pts)
            samples[idx] = pts
            if not pts:
                c.reason = "no real configuration found"
            elif c.dropped < c.points:
                c.reason = (f"J keeps full rank at {c.points - c.dropped} of {c.points} "
                            "configurations of it")
        checks.append(c)
    singular = [c for c in checks if c.singular]
    for c, d in itertools.product(singular, singular):
        if len(d.factors) < len(c.factors) and not d.inside and samples.get(c.factors) \
                and all(numeric.vanish(d.factors, p) for p in samples[c.factors]):
            c.inside = d.factors
            c.reason = "inside a smaller singular set"
    return checks
