"""What the expression printers of several backends print the same way."""

from __future__ import annotations

import functools
import math

import sympy as sp


@functools.lru_cache(maxsize=1 << 16)
def _ordered_terms(expr: sp.Expr, order) -> tuple:
    return tuple(expr.as_ordered_terms(order=order))


class CachedTermOrder:
    """Printer mixin: the canonical order of a sum's terms (sympy's ``as_ordered_terms``,
    most of a printer's time) computed once per sum and shared by every printer of the
    process, so that printing a program in C and in Python orders each sum once. The
    order is sympy's own, unchanged. (Keyed by sympy's equality, under which, since sympy
    1.13, a Float never equals an Integer or a Rational: x + 1.0 and x + 1 stay apart.)
    Also: an expression without re() goes to the printer as it is."""

    def _handle_UnevaluatedExpr(self, expr):
        # sympy's code printers rebuild every expression to take re() off UnevaluatedExpr
        # (a seventh of the printing time); a program's expressions hold no re() node
        return super()._handle_UnevaluatedExpr(expr) if expr.has(sp.re) else expr

    def _print_Mul(self, expr):
        # sympy prints a product's denominator factors with Mul's precedence: x / y**2
        # becomes "x/" + the power, which small_power prints as a product: "x/y*y", that is
        # x. Inside a product with such a divisor, small powers get their parentheses.
        if any(a.is_Pow and a.exp.is_Integer and -8 <= a.exp <= -2 for a in expr.args):
            old = getattr(self, "_divisor", False)
            self._divisor = True
            try:
                return super()._print_Mul(expr)
            finally:
                self._divisor = old
        return super()._print_Mul(expr)

    def _as_ordered_terms(self, expr, order=None):
        order = order or self.order
        if order in ("old", "none"):
            return super()._as_ordered_terms(expr, order)
        return list(_ordered_terms(expr, order))


class ExactNumbers:
    """Printer mixin: every number as the shortest double literal that reads back to the
    same double (Python's repr), pi included."""

    def _print_Float(self, expr):
        return repr(float(expr))

    def _print_Rational(self, expr):
        if abs(expr.p) < 2**53 and expr.q < 2**53:  # both exact doubles: one rounding
            return repr(float(expr.p) / float(expr.q))
        return repr(float(expr))  # correctly rounded (float(p) would overflow past 1e308)

    def _print_Pi(self, expr):
        return repr(math.pi)


def small_power(printer, base: sp.Expr, exp: sp.Expr, one: str = "1.0") -> str | None:
    """x**k for 2 <= |k| <= 8 as a product (x*x*x, one/(x*x)), and x**-1 as one/x: cheaper
    and exact where pow() is neither; None for any other power."""
    if exp.is_Integer and 2 <= abs(int(exp)) <= 8:
        b = printer.parenthesize(base, 100)  # atoms print bare, anything else in parentheses
        prod = "*".join([b] * abs(int(exp)))
        if exp > 0:  # parenthesized where it may be a divisor (CachedTermOrder._print_Mul)
            return f"({prod})" if getattr(printer, "_divisor", False) else prod
        return f"{one}/({prod})"
    if exp == -1:
        return f"{one}/{printer.parenthesize(base, 100)}"
    return None
