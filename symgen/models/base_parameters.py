"""Base inertial parameters: the minimal set that determines the dynamic model.

1. Symbolic regrouping, from the last frame to the first (Khalil & Bennis, Gautier &
   Khalil). The part of link j's parameters whose effect does not depend on q_j is moved
   into its antecedent i = ant(j), with the constant transform iT_j (q_j = 0):
   - revolute j: YY_j diag(1, 1, 0), MZ_j along z_j and M_j move, leaving XXR_j = XX_j - YY_j
     (this part is invariant under Rot(z, q_j));
   - prismatic j: the inertia tensor J_j moves (link j only translates relative to i);
   - fixed frame j: everything moves.
   Moving (J, MS, M) from frame j to frame i (parallel-axis theorem with first moments):
       J_i += R J R' - (s^ p^ + p^ s^) - M p^ p^,   MS_i += s + M p,   M_i += M
   with R = iA_j, p = iP_j, s = R MS. Whatever reaches frame 0 has no effect.
2. The special cases near the base (axes parallel to the first joint axis or to gravity,
   rotor inertia of the first joint, ...) are found exactly from the regressor of the
   regrouped parameters on random states: a column that vanishes is dropped, a column equal
   to a combination of kept ones (coefficients checked constant across two random
   geometries) is regrouped into them.
3. Ties: the grouping relations of step 2's base parameters are independent functions of
   the standard parameters only when every standard parameter is free. Where the table
   fixes some at 0 (massless, zero-length links: the virtual joints of a parallel robot,
   the axes of a spherical joint), a relation can be a combination of earlier ones (the
   hexapod's Euler chain: XXR5 = -ZZR4 and ZZR5 = ZZR4, all three frame 6's YY). Such a
   parameter is no base parameter: its slot in the Newton-Euler model holds that
   combination of the earlier base parameters (coefficients found on the table with its
   nonzero parameters as unknowns, checked constant across two random geometries).
The result: the base parameters in order (frame, then XX..M, IA, FS, FV), each with its
grouping relation in the standard parameters, and the per-frame slots the Newton-Euler
model uses.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import sympy as sp

from ..multibody.robot import INERTIAL_KEYS, Robot, symbol
from ..multibody.transforms import kk_matrix
from ..numerics.numeric_robot import NumericRobot, sample_states
from ..symbolic.vectors import hat as _hat

INERTIA_KEYS = INERTIAL_KEYS[:6]


class BaseParameterError(RuntimeError):
    pass


@dataclass
class BaseParameters:
    robot: Robot
    names: list[str]  # in order
    values: list[sp.Expr]  # grouping relation of each, in standard parameters
    slots: dict[int, dict[str, sp.Expr]]  # frame -> key -> base symbol or 0
    eliminated: list[str] = field(default_factory=list)
    regrouped: dict[int, dict[str, sp.Expr]] = field(default_factory=dict)
    # step 3: a parameter tied to earlier base parameters -> its expression in their symbols
    ties: dict[str, sp.Expr] = field(default_factory=dict)
    # frame -> key -> base symbol, tie expression or 0 (the table's fixed values not written in)
    symbol_slots: dict[int, dict[str, sp.Expr]] = field(default_factory=dict)

    @property
    def symbols(self) -> list[sp.Symbol]:
        return [symbol(n) for n in self.names]

    def is_fixed(self, value: sp.Expr) -> bool:
        """A value known at generation time: numbers and the table's constants only."""
        return value.free_symbols <= self.robot.constant_symbols.keys()

    @property
    def inputs(self) -> list[str]:
        """Names of the base parameters that stay symbolic (inputs of generated code)."""
        return [n for n, v in zip(self.names, self.values) if not self.is_fixed(v)]

    def counts(self) -> dict[str, int]:
        kinds = {"inertial": 0, "IA": 0, "friction": 0}
        for n in self.names:
            key = n.rstrip("0123456789").rstrip("R").rstrip("_")
            if key.startswith(("FS", "FV")):
                kinds["friction"] += 1
            elif key.startswith("IA"):
                kinds["IA"] += 1
            else:
                kinds["inertial"] += 1
        return kinds


def _tensor(p):
    return sp.Matrix([[p["XX"], p["XY"], p["XZ"]], [p["XY"], p["YY"], p["YZ"]],
                      [p["XZ"], p["YZ"], p["ZZ"]]])


def regroup(robot: Robot) -> dict[int, dict[str, sp.Expr]]:
    """Step 1: symbolic regrouping; frame -> key -> expression in standard parameters."""
    P = {f.j: dict(f.inertia) for f in robot.frames}
    for f in reversed(robot.frames):
        p = P[f.j]
        zero = sp.Integer(0)
        if f.sigma == 0:
            Jm = sp.diag(p["YY"], p["YY"], 0)
            MSm = sp.Matrix([0, 0, p["MZ"]])
            Mm = p["M"]
            p["XX"] = p["XX"] - p["YY"]
            p["YY"] = zero
            p["MZ"] = zero
            p["M"] = zero
        elif f.sigma == 1:
            Jm = _tensor(p)
            MSm = sp.zeros(3, 1)
            Mm = zero
            for k in INERTIA_KEYS:
                p[k] = zero
        else:
            Jm = _tensor(p)
            MSm = sp.Matrix([p["MX"], p["MY"], p["MZ"]])
            Mm = p["M"]
            for k in INERTIAL_KEYS:
                p[k] = zero
        if f.ant == 0:
            continue
        geo = f.geometry()
        if f.q is not None:
            geo = {k: sp.sympify(v).subs(f.q, 0) for k, v in geo.items()}
        T = kk_matrix(**geo)
        R, pos = T[:3, :3], T[:3, 3]
        s = R * MSm
        Jnew = R * Jm * R.T - (_hat(s) * _hat(pos) + _hat(pos) * _hat(s)) \
            - Mm * _hat(pos) * _hat(pos)
        q = P[f.ant]
        # q[k] is expanded already: adding the expanded new part keeps it so (expanding
        # the whole sum again made the regrouping quadratic in the number of frames)
        for (r, c), k in zip(((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)), INERTIA_KEYS):
            q[k] = q[k] + sp.expand(Jnew[r, c])
        ms = s + Mm * pos
        for k, key in enumerate(("MX", "MY", "MZ")):
            q[key] = q[key] + sp.expand(ms[k])
        q["M"] = q["M"] + sp.expand(Mm)
    return P


def _numeric_values(robot: Robot, rng) -> dict:
    vals = {symbol(k): v for k, v in robot.constants.items()}
    for s in robot.parameters:
        vals[s] = float(rng.uniform(0.3, 1.0))
    for g in robot.gravity:
        for s in sp.sympify(g).free_symbols:
            vals[s] = float(rng.uniform(-10.0, -5.0))
    return vals


def _stacked(robot: Robot, values, rng, samples: int) -> np.ndarray:
    nr = NumericRobot(robot, values)
    return np.vstack([nr.regressor(q, qd, qdd)
                      for q, qd, qdd in sample_states(robot, samples, rng)])


class _Span:
    """An orthonormal basis of the kept columns of one draw, grown one column at a time
    (classical Gram-Schmidt applied twice, which keeps the basis orthogonal to working
    precision): the rest of a column outside the span costs O(rows x kept), where a least
    squares fit on every candidate made the search cubic in the number of parameters."""

    def __init__(self, rows: int, columns: int):
        self.Q = np.empty((rows, columns))
        self.k = 0

    def rest(self, col: np.ndarray) -> np.ndarray:
        Q = self.Q[:, :self.k]
        v = col - Q @ (Q.T @ col)
        return v - Q @ (Q.T @ v)

    def add(self, rest: np.ndarray) -> None:
        norm = np.linalg.norm(rest)
        if norm > 0:
            self.Q[:, self.k] = rest / norm
            self.k += 1


def _structure(robot: Robot) -> Robot:
    """``robot`` with every inertial parameter the table does not fix at 0 an unknown
    (its own symbol): what the ties of step 3 are found on."""
    import dataclasses

    frames = [dataclasses.replace(f, inertia={
        k: (v if sp.sympify(v).is_zero else symbol(f"{k}{f.j}")) for k, v in f.inertia.items()})
        for f in robot.frames]
    return dataclasses.replace(robot, frames=tuple(frames))


def _linear_rows(robot: Robot, values, unknowns, rng) -> np.ndarray:
    """The coefficients of each relation in the unknowns, at one random geometry."""
    geo = _numeric_values(robot, rng)
    rows = np.zeros((len(values), len(unknowns)))
    col = {u: c for c, u in enumerate(unknowns)}
    for r, v in enumerate(values):
        for term in sp.Add.make_args(sp.expand(sp.sympify(v).xreplace(geo))):
            coef, rest = term.as_independent(*unknowns, as_Add=False)
            if rest in col:
                rows[r, col[rest]] += float(coef)
            elif rest != 1 or coef.free_symbols:
                raise BaseParameterError(f"grouping relation not linear: {v}")
    return rows


def ties(robot: Robot, names, values, seed: int = 20241) -> dict[str, sp.Expr]:
    """Step 3: base parameters whose relation is a combination of earlier ones' for every
    value of the parameters the table leaves nonzero; name -> the combination, in the
    earlier base symbols. Found on two random geometries (the combination's coefficients
    must agree: constant, then rationalized), as the dependencies of step 2."""
    unknowns = sorted({x for v in values for x in sp.sympify(v).free_symbols}
                      - set(robot.constant_symbols) - set(robot.parameters)
                      - {x for g in robot.gravity for x in sp.sympify(g).free_symbols},
                      key=lambda x: x.name)
    if not unknowns:
        return {}
    rng = np.random.default_rng(seed)
    draws = [_linear_rows(robot, values, unknowns, rng) for _ in range(2)]
    out: dict[str, sp.Expr] = {}
    kept: list[int] = []
    for k in range(len(names)):
        rows = [D[k] for D in draws]
        if not kept or all(np.linalg.norm(r) == 0 for r in rows):
            kept.append(k)
            continue
        fits = []
        for D, r in zip(draws, rows):
            B = D[kept].T
            beta, *_ = np.linalg.lstsq(B, r, rcond=None)
            fits.append((beta, np.linalg.norm(B @ beta - r) / np.linalg.norm(r)))
        if not all(res < 1e-10 for _, res in fits) or not np.allclose(
                fits[0][0], fits[1][0], rtol=1e-9, atol=1e-12):
            kept.append(k)
            continue
        expr = sp.Integer(0)
        for m, coef in zip(kept, fits[0][0]):
            if abs(coef) > 1e-12:
                exact = sp.nsimplify(coef, rational=True, tolerance=1e-12)
                if abs(float(exact) - coef) > 1e-12 * max(1.0, abs(coef)):
                    break  # no exact coefficient: keep the parameter
                expr += exact * symbol(names[m])
        else:
            out[names[k]] = expr
            continue
        kept.append(k)
    return out


def compute(robot: Robot, samples: int = 25, seed: int = 20240) -> BaseParameters:
    P = regroup(robot)
    cands = [(f.j, k) for f in robot.frames for k in INERTIAL_KEYS if P[f.j][k] != 0]
    index = {(f.j, k): 13 * c + i for c, f in enumerate(robot.frames)
             for i, k in enumerate(INERTIAL_KEYS)}
    rng = np.random.default_rng(seed)
    # two random geometries (symbolic lengths, gravity): a dependency must hold for both
    draws = [_stacked(robot, _numeric_values(robot, rng), rng, samples)
             [:, [index[c] for c in cands]] for _ in range(2)]
    top = max(1e-300, *(np.linalg.norm(W, axis=0).max() for W in draws))
    value = {c: P[c[0]][c[1]] for c in cands}
    kept: list[int] = []
    eliminated = []
    spans = [_Span(W.shape[0], len(cands)) for W in draws]
    for k, c in enumerate(cands):
        cols = [W[:, k] for W in draws]
        if all(np.linalg.norm(col) <= 1e-11 * top for col in cols):
            eliminated.append(c)  # no effect at all (e.g. MX1 with z1 along gravity)
            continue
        # the part of the column outside the span of the kept ones, in each draw: far from
        # zero in both, the column is independent, as the least squares below would find;
        # only the others (the dependent ones and any doubtful case) are fitted
        rests = [S.rest(col) for S, col in zip(spans, cols)]
        if not kept or min(np.linalg.norm(r) / np.linalg.norm(col)
                           for r, col in zip(rests, cols)) > 1e-4:
            kept.append(k)
            for S, r in zip(spans, rests):
                S.add(r)
            continue
        fits = []
        for W, col in zip(draws, cols):
            B = W[:, kept]
            beta, *_ = np.linalg.lstsq(B, col, rcond=None)
            fits.append((beta, np.linalg.norm(B @ beta - col) / np.linalg.norm(col)))
        dependent = [r < 1e-8 for _, r in fits]
        if not any(dependent):
            kept.append(k)
            for S, r in zip(spans, rests):
                S.add(r)
            continue
        if not all(dependent) or not np.allclose(fits[0][0], fits[1][0], rtol=1e-7,
                                                 atol=1e-9):
            raise BaseParameterError(
                f"{c[1]}{c[0]} regroups with coefficients that depend on the geometry; "
                "symgen regroups symbolically only with constant coefficients")
        for m, coef in zip(kept, fits[0][0]):
            if abs(coef) < 1e-9:
                continue
            exact = sp.nsimplify(coef, rational=True, tolerance=1e-9)
            value[cands[m]] = sp.expand(value[cands[m]] + exact * value[c])
        eliminated.append(c)
    names, values = [], []
    slots = {f.j: {k: sp.Integer(0) for k in INERTIAL_KEYS} for f in robot.frames}
    for k in kept:
        j, key = cands[k]
        std = robot.frame(j).inertia[key]
        v = value[cands[k]]
        name = f"{key}{j}" if sp.expand(v - std) == 0 else f"{key}R{j}"
        names.append(name)
        values.append(v)
        slots[j][key] = symbol(name)
    moved = [f"{k}{f.j}" for f in robot.frames for k in INERTIAL_KEYS
             if f.inertia[k] != 0 and P[f.j][k] == 0]  # regrouped into the antecedent
    elim_names = sorted(set(moved) | {f"{key}{j}" for j, key in eliminated},
                        key=lambda n: (int("".join(c for c in n if c.isdigit())), n))
    tied = _tied(robot, names, values, samples, seed)
    for name, expr in tied.items():
        k = names.index(name)
        j, key = cands[kept[k]]
        slots[j][key] = expr
    keep = [k for k, n in enumerate(names) if n not in tied]
    names, values = [names[k] for k in keep], [values[k] for k in keep]
    symbolic = {j: dict(keys) for j, keys in slots.items()}
    result = BaseParameters(robot, names, values, slots, elim_names, P, tied, symbolic)
    fixed = {symbol(n): v for n, v in zip(names, values) if result.is_fixed(v)}
    for keys in slots.values():  # values fixed by the table are written in directly
        for key, s in keys.items():
            if isinstance(s, sp.Symbol) and s in fixed:
                keys[key] = fixed[s]
            elif s != 0 and s.free_symbols & fixed.keys():
                keys[key] = sp.expand(s.xreplace(fixed))  # a tie on fixed parameters
    return result


def _tied(robot: Robot, names, values, samples: int, seed: int) -> dict[str, sp.Expr]:
    """Step 3 on the table's structure: its numeric parameters as unknowns (a table of
    numbers ties what its zeros tie), the ties kept where both sides are base parameters
    of the table itself (matched by their frame and key)."""
    structure = _structure(robot)
    if all(structure.frame(f.j).inertia == f.inertia for f in robot.frames):
        return ties(robot, names, values)
    s = compute(structure, samples, seed)
    if not s.ties:
        return {}
    here = {(j, k): n for n in names for j, k in [_position(n)]}
    out = {}
    for n, e in s.ties.items():
        pos = _position(n)
        terms = [(c, _position(x.name)) for x, c in e.as_coefficients_dict().items()]
        if pos in here and all(q in here for _, q in terms):
            out[here[pos]] = sp.Add(*(c * symbol(here[q]) for c, q in terms))
    return out


def _position(name: str) -> tuple[int, str]:
    """(frame, key) of a base parameter's name (XXR5 -> (5, 'XX'), MY15 -> (15, 'MY'))."""
    digits = len(name) - len(name.rstrip("0123456789"))
    key = name[:-digits]
    key = key[:-1] if key.endswith("R") and key[:-1] in INERTIAL_KEYS else key
    return int(name[-digits:]), key
