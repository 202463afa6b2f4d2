"""Optimization passes over programs. Each takes a program and returns a new one.

``optimize`` runs the standard pipeline: propagation of numbers, symbols and negated symbols
(zero/one elimination is done by sympy as expressions are built), dead-code removal,
common-subexpression elimination across all outputs, factoring of numbers that sympy
distributed over sums, then propagation and dead-code removal again. Passes never change
what a program computes; tests check it numerically.
"""

from __future__ import annotations

import sympy as sp

from .program import Program, is_trivial


def propagate(prog: Program) -> Program:
    """Inline assignments whose value is trivial; merge assignments with equal values."""
    out = prog.copy()
    subs: dict[sp.Symbol, sp.Expr] = {}
    seen: dict[sp.Expr, sp.Symbol] = {}
    kept = []
    guards = set(prog.guards)
    for sym, expr in prog.assignments:
        e = expr.xreplace(subs) if subs else expr
        if sym in guards:
            seen.setdefault(e, sym)
            kept.append((sym, e))
            continue
        if is_trivial(e):
            subs[sym] = e
            continue
        if e in seen:
            subs[sym] = seen[e]
            continue
        if -e in seen:
            subs[sym] = -seen[-e]
            continue
        seen[e] = sym
        kept.append((sym, e))
    out.assignments = kept
    for o in out.outputs:
        o.exprs = [e.xreplace(subs) if subs else e for e in o.exprs]
    return out


def dead_code(prog: Program) -> Program:
    """Keep only the assignments that the outputs need."""
    out = prog.copy()
    needed: set[sp.Symbol] = set(prog.guards)
    for o in prog.outputs:
        for e in o.exprs:
            needed |= e.free_symbols
    kept = []
    for sym, expr in reversed(prog.assignments):
        if sym in needed:
            kept.append((sym, expr))
            needed |= expr.free_symbols
    out.assignments = kept[::-1]
    return out


def cse(prog: Program, prefix: str = "t") -> Program:
    """Common-subexpression elimination across every assignment and output."""
    out = prog.copy()
    exprs = [e for _, e in prog.assignments] + [e for o in prog.outputs for e in o.exprs]
    if not exprs:
        return out

    replacements, reduced = sp.cse(exprs, symbols=_numbered(out, prefix), order="canonical")
    temps = dict(replacements)
    order = [s for s, _ in replacements]
    emitted: set[sp.Symbol] = set()
    assignments = []

    def emit_deps(e: sp.Expr) -> None:
        for s in sorted(e.free_symbols & temps.keys() - emitted, key=order.index):
            if s in emitted:
                continue
            emit_deps(temps[s])
            emitted.add(s)
            assignments.append((s, temps[s]))

    k = 0
    for sym, _ in prog.assignments:
        e = reduced[k]
        k += 1
        emit_deps(e)
        assignments.append((sym, e))
    for o in out.outputs:
        new = []
        for _ in o.exprs:
            e = reduced[k]
            k += 1
            emit_deps(e)
            new.append(e)
        o.exprs = new
    out.assignments = assignments
    return inline_single_use(out, set(order))


def inline_single_use(prog: Program, candidates: set[sp.Symbol]) -> Program:
    """Inline the candidate temporaries that are read exactly once (they save nothing)."""
    uses: dict[sp.Symbol, int] = {}
    for e in [e for _, e in prog.assignments] + [e for o in prog.outputs for e in o.exprs]:
        for s in e.free_symbols & candidates:
            uses[s] = uses.get(s, 0) + 1
    inline = {s for s in candidates if uses.get(s, 0) == 1} - set(prog.guards)
    if not inline:
        return prog
    out = prog.copy()
    subs: dict[sp.Symbol, sp.Expr] = {}
    kept = []
    for sym, expr in prog.assignments:
        e = expr.xreplace(subs) if subs else expr
        if sym in inline:
            subs[sym] = e
        else:
            kept.append((sym, e))
    out.assignments = kept
    for o in out.outputs:
        o.exprs = [e.xreplace(subs) for e in o.exprs]
    return out


def _numbered(prog: Program, prefix: str):
    k = 0
    while True:
        k += 1
        name = f"{prefix}{k}"
        if name in prog._names:
            continue
        prog.reserve(name)
        yield sp.Symbol(name, real=True)


def factor_numbers(prog: Program, prefix: str = "t") -> Program:
    """Undo sympy's distribution of a number over a sum: in every sum, the terms that share
    a numeric factor c (|c| != 1), such as ``0.4331*t10 - 0.4331*t11``, become ``c*tk`` with
    ``tk = t10 - t11`` named (a name keeps sympy from distributing c again). Saves one
    multiplication per extra term and never adds an operation."""
    out = prog.copy()
    names = _numbered(out, prefix)
    emitted: list[tuple[sp.Symbol, sp.Expr]] = []

    def walk(e: sp.Expr) -> sp.Expr:
        if not (e.is_Add or e.is_Mul or e.is_Pow):
            return e
        args = [walk(a) for a in e.args]
        if not e.is_Add:
            return e.func(*args)
        groups: dict[sp.Number, list[sp.Expr]] = {}
        rest = []
        for a in args:
            c, r = a.as_coeff_Mul()
            if c.is_Number and abs(c) != 1 and not r.is_Number:
                groups.setdefault(abs(c), []).append(sp.sign(c) * r)
            else:
                rest.append(a)
        if all(len(g) < 2 for g in groups.values()):
            return e.func(*args)
        for c in sorted(groups, key=sp.default_sort_key):
            terms = groups[c]
            if len(terms) < 2:
                rest.append(c * terms[0])
                continue
            total = sp.Add(*terms)
            sign = -1 if total.could_extract_minus_sign() else 1
            sym = next(names)
            emitted.append((sym, sign * total))
            rest.append(sign * c * sym)
        return sp.Add(*rest)

    assignments = []
    for sym, expr in prog.assignments:
        e = walk(expr)
        assignments.extend(emitted)
        emitted.clear()
        assignments.append((sym, e))
    for o in out.outputs:
        exprs = []
        for expr in o.exprs:
            exprs.append(walk(expr))
        o.exprs = exprs
    assignments.extend(emitted)  # from the outputs: every output follows all assignments
    out.assignments = assignments
    return out


def hoist(prog: Program) -> Program:
    """Move assignments that read only inputs (S1, C1, ...) to the top, keeping order."""
    out = prog.copy()
    leaves = prog.input_symbols() | set(prog.constants)
    first = [(s, e) for s, e in prog.assignments if e.free_symbols <= leaves]
    rest = [(s, e) for s, e in prog.assignments if not e.free_symbols <= leaves]
    out.assignments = first + rest
    return out


def optimize(prog: Program) -> Program:
    p = dead_code(propagate(prog))
    p = factor_numbers(cse(p))
    p = dead_code(propagate(p))
    return hoist(p)
