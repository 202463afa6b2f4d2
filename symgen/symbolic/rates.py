"""Time derivatives of a program's assignments along a path (forward mode, first and
second order), written into the same program.

Along a path t -> (inputs(t)), an assignment s = e(y1, y2, ...) moves with

    s' = sum_y de/dy y',     s'' = sum_y de/dy y'' + sum_y sum_z d2e/dy dz y' z'

where y, z run over the symbols e reads that move. The rates of the path's own symbols are
given (``first``, ``second``): inputs, or assigned symbols whose rates are known otherwise
(their expressions are then not differentiated, e.g. a Newton solution whose rate is the
implicit function's). With unit first rates and no second ones this is a Jacobian column
(the derivative with respect to one input). The tests of a radicand's or a residual's sign
are no part of the path (nothing reads them); guarded denominators are.
"""

from __future__ import annotations

import sympy as sp

from .program import Program


def forward(prog: Program, start: int, first: dict, second: dict | None = None,
            label: str = "", stop: int | None = None,
            rules: dict | None = None) -> tuple[dict, dict]:
    """(first rates, second rates) of the symbols assigned in
    ``prog.assignments[start:stop]``, of the earlier ones they read, and of the given ones,
    each named in ``prog`` after its symbol (``dq9``/``ddq9`` plus ``label``). ``second``
    None: first order only. ``rules``: symbol -> rule(rate1, rate2, memo) returning its
    (first, second) rates from the rates of others (``rate1(e)``, ``rate2(e)`` of an
    expression), instead of the derivatives of its expression (an atan2 by its cosine and
    sine, an implicit function by its equation); ``memo`` is shared by the rules of one
    pass."""
    rules = rules or {}
    memo: dict = {}
    d1 = {s: sp.sympify(v) for s, v in first.items()}
    d2 = None if second is None else {s: sp.sympify(v) for s, v in second.items()}
    if d2 is not None:
        for s in d1:
            d2.setdefault(s, sp.Integer(0))
    # the tests of radicands and residuals (h + |h|, max(0, ...)): nothing reads them
    tests = {g for g, e in prog.assignments if g in set(prog.guards) and e.has(sp.Abs, sp.Max)}
    items = list(prog.assignments[:stop])
    # the assignments of [start, stop) and the earlier ones they read (a sine named before
    # start may depend on a moving symbol)
    needed: set = set()
    for k in range(len(items) - 1, -1, -1):
        sym, e = items[k]
        if k >= start or sym in needed:
            needed.add(sym)
            needed |= e.free_symbols
    for sym, e in items:
        if sym in first or sym in tests or sym not in needed:
            continue
        ys = sorted((y for y in e.free_symbols if y in d1 and d1[y] != 0
                     or (d2 is not None and y in d2 and d2[y] != 0)),
                    key=lambda s: s.name)
        if not ys:
            continue
        if sym in rules:
            def r1(x):
                return _rate1(x, d1)

            def r2(x):
                return _rate2(x, d1, d2)

            v1, v2 = rules[sym](r1, r2 if d2 is not None else None,
                                lambda key, make: _memo(prog, memo, key, make, label))
            d1[sym] = prog.assign(f"d{sym.name}{label}", v1) if v1 != 0 else sp.Integer(0)
            if d2 is not None:
                d2[sym] = prog.assign(f"dd{sym.name}{label}", v2) if v2 != 0 else sp.Integer(0)
            continue
        de = {y: sp.diff(e, y) for y in ys}
        v1 = sp.Add(*[de[y] * d1.get(y, 0) for y in ys])
        if v1 != 0:
            d1[sym] = prog.assign(f"d{sym.name}{label}", v1)
        else:
            d1[sym] = sp.Integer(0)
        if d2 is None:
            continue
        terms = [de[y] * d2.get(y, 0) for y in ys]
        for y in ys:
            if d1.get(y, 0) == 0:
                continue
            for z in ys:
                if d1.get(z, 0) == 0:
                    continue
                dd = sp.diff(de[y], z)
                if dd != 0:
                    terms.append(dd * d1[y] * d1[z])
        v2 = sp.Add(*terms)
        d2[sym] = prog.assign(f"dd{sym.name}{label}", v2) if v2 != 0 else sp.Integer(0)
    return d1, (d2 if d2 is not None else {})


def _rate1(e, d1) -> sp.Expr:
    e = sp.sympify(e)
    return sp.Add(*[sp.diff(e, y) * d1[y] for y in e.free_symbols if d1.get(y, 0) != 0])


def _rate2(e, d1, d2) -> sp.Expr:
    e = sp.sympify(e)
    ys = [y for y in e.free_symbols if d1.get(y, 0) != 0 or d2.get(y, 0) != 0]
    terms = [sp.diff(e, y) * d2.get(y, 0) for y in ys]
    for y in ys:
        dy = sp.diff(e, y)
        for z in ys:
            if d1.get(y, 0) != 0 and d1.get(z, 0) != 0:
                terms.append(sp.diff(dy, z) * d1[y] * d1[z])
    return sp.Add(*terms)


def _memo(prog, memo, key, make, label):
    """A value shared by several rules of one pass (named once)."""
    if key not in memo:
        memo[key] = [prog.assign(f"{key[0]}{label}", v) if v != 0 else v for v in make()]
    return memo[key]
