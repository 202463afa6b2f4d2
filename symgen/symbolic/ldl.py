"""A symmetric system written out by its LDL' factorization (A = L D L', L unit lower
triangular): no inverse formed, each pivot a guarded denominator of the program. Used by the
direct dynamic models (q̈ = A⁻¹(Γ − H) without A⁻¹), their derivatives (the factors shared
with A⁻¹) and the parallel robots' projected systems; each caller names the intermediates."""

from __future__ import annotations

import sympy as sp

from .names import index_label
from .program import Program


def ldl_factors(prog: Program, A: sp.Matrix, pivot: str = "DL", inverse: str = "DI",
                lower: str = "L") -> tuple[sp.Matrix, list]:
    """(L, the inverse pivots) of A = L D L', named ``<pivot>k`` (guarded),
    ``<inverse>k`` = 1 / pivot and ``<lower>ij``."""
    n = A.shape[0]
    L = sp.eye(n)
    D = [None] * n
    inv = [None] * n
    for j in range(n):
        dj = A[j, j] - sum(L[j, k] ** 2 * D[k] for k in range(j))
        D[j] = prog.guard(f"{pivot}{index_label(j + 1)}", dj)
        inv[j] = prog.assign(f"{inverse}{index_label(j + 1)}", 1 / D[j])
        for i in range(j + 1, n):
            lij = (A[i, j] - sum(L[i, k] * L[j, k] * D[k] for k in range(j))) * inv[j]
            L[i, j] = prog.assign(f"{lower}{index_label(i + 1, j + 1)}", lij)
    return L, inv


def ldl_substitute(prog: Program, L: sp.Matrix, inv, rhs, y_names, x_names) -> list:
    """x with L D L' x = rhs: forward substitution (y, named ``y_names``), then the
    diagonal and backward substitution (x, named ``x_names``)."""
    n = len(rhs)
    y = [None] * n
    for i in range(n):
        y[i] = prog.assign(y_names[i], rhs[i] - sum(L[i, k] * y[k] for k in range(i)))
    x = [None] * n
    for i in reversed(range(n)):
        x[i] = prog.assign(x_names[i],
                           y[i] * inv[i] - sum(L[k, i] * x[k] for k in range(i + 1, n)))
    return x
