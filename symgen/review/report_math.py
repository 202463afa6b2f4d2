"""Equations for reports: LaTeX and presentation MathML strings (no algebra here)."""

from __future__ import annotations

import html

import sympy as sp
from sympy.printing.mathml import mathml


def _lhs(name: str) -> sp.Symbol:
    return sp.Symbol(name)


def latex_equation(lhs: str, expr) -> str:
    """``lhs = expr``; a tuple of expressions is a set of equations ``lhs = e`` for each
    (written ``0 = C5, S6``: both vanish)."""
    left = sp.latex(_lhs(lhs)) if lhs.isidentifier() else lhs.replace("_", r"\_")
    items = expr if isinstance(expr, tuple) else (expr,)
    return f"{left} = " + r",\quad ".join(sp.latex(e, mul_symbol=' ') for e in items)


def mathml_equation(lhs: str, expr) -> str:
    left = (mathml(_lhs(lhs), printer="presentation") if lhs.isidentifier()
            else f"<mi>{html.escape(lhs)}</mi>")
    items = expr if isinstance(expr, tuple) else (expr,)
    body = '<mo separator="true">,</mo><mspace width="1em"/>'.join(
        mathml(e, printer="presentation") for e in items)
    return f'<math display="block">{left}<mo>=</mo>{body}</math>'


def html_escape(text: str) -> str:
    return html.escape(text)


def tex_escape(text: str) -> str:
    out = text
    for a, b in (("\\", r"\textbackslash{}"), ("_", r"\_"), ("%", r"\%"), ("&", r"\&"),
                 ("#", r"\#"), ("$", r"\$"), ("{", r"\{"), ("}", r"\}"), ("^", r"\^{}"),
                 ("σ", r"$\sigma$"), ("μ", r"$\mu$"), ("γ", r"$\gamma$"), ("α", r"$\alpha$"),
                 ("θ", r"$\theta$"), ("ω", r"$\omega$")):
        out = out.replace(a, b)
    return out
