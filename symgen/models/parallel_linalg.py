"""Small dense linear algebra written out into programs, for the parallel-robot models:
determinants without division (Laplace's expansion by complementary minors), and the
solution of M y = b (or M' y = b) for several right-hand sides: by the adjugate over a
guarded determinant up to 3 x 3, by an LDL' factorization of M'M (or M M') beyond, each
pivot guarded (a singular M is refused with a status, never divided by)."""

from __future__ import annotations

import itertools

import sympy as sp

from ..symbolic.ldl import ldl_factors, ldl_substitute
from ..symbolic.names import index_label
from ..symbolic.program import Program


def det(prog: Program, M: sp.Matrix, label: str) -> sp.Expr:
    """det M, exact, no division: up to 3 x 3 by cofactors, beyond by Laplace's expansion
    over the first k = n // 2 columns, det M = sum over row sets R (|R| = k) of
    sign(R) det M[R, :k] det M[R', k:]; each minor named (shared through the program)."""
    n = M.shape[0]
    if n <= 3:
        return M.det(method="berkowitz") if n == 3 else M.det()
    k = n // 2
    total = []
    for rows in itertools.combinations(range(n), k):
        rest = [r for r in range(n) if r not in rows]
        sign = (-1) ** (sum(rows) + sum(range(k)))
        a = prog.assign(f"{label}M{''.join(str(r + 1) for r in rows)}",
                        det(prog, M.extract(list(rows), list(range(k))), label + "a"))
        b = prog.assign(f"{label}N{''.join(str(r + 1) for r in rest)}",
                        det(prog, M.extract(rest, list(range(k, n))), label + "b"))
        total.append(sign * a * b)
    return sp.Add(*total)


def _ldl(prog: Program, N: sp.Matrix, label: str):
    return ldl_factors(prog, N, f"{label}D", f"{label}I", f"{label}L")


def _ldl_apply(prog: Program, L, inv, b, label: str) -> list:
    n = len(b)
    return ldl_substitute(prog, L, inv, b, [f"{label}Y{index_label(i + 1)}" for i in range(n)],
                          [f"{label}X{index_label(i + 1)}" for i in range(n)])


def solve(prog: Program, M: sp.Matrix, rhs: list[list], label: str,
          transpose: bool = False) -> list[list]:
    """y with M y = b (``transpose``: M' y = b) for each b of ``rhs``. Up to 3 x 3: the
    adjugate over det M (guarded ``<label>DET``); beyond: normal equations, M'M y = M'b
    (M M' y = M b for M' y = b), by one LDL' factorization, pivots guarded."""
    n = M.shape[0]
    A = M.T if transpose else M
    if n <= 3:
        d = prog.guard(f"{label}DET", det(prog, A, label))
        idet = prog.assign(f"{label}ID", 1 / d)
        adj = A.adjugate()
        adj = sp.Matrix(n, n, lambda r, c: prog.assign(f"{label}C{index_label(r + 1, c + 1)}",
                                                       adj[r, c]))
        return [[prog.assign(f"{label}S{index_label(m + 1, r + 1)}",
                             sum(adj[r, c] * b[c] for c in range(n)) * idet)
                 for r in range(n)] for m, b in enumerate(rhs)]
    N = sp.Matrix(n, n, lambda r, c: sum(A[k, r] * A[k, c] for k in range(n)))
    N = sp.Matrix(n, n, lambda r, c: prog.assign(
        f"{label}G{index_label(min(r, c) + 1, max(r, c) + 1)}", N[r, c]))
    L, inv = _ldl(prog, N, label)
    out = []
    for m, b in enumerate(rhs):
        Ab = [prog.assign(f"{label}B{index_label(m + 1, r + 1)}",
                          sum(A[k, r] * b[k] for k in range(n))) for r in range(n)]
        out.append(_ldl_apply(prog, L, inv, Ab, f"{label}{index_label(m + 1)}"))
    return out


def ldl_solve_spd(prog: Program, N: sp.Matrix, b: list, label: str) -> list:
    """y with N y = b, N symmetric positive definite, by LDL' (pivots guarded)."""
    L, inv = _ldl(prog, N, label)
    return _ldl_apply(prog, L, inv, b, label)
