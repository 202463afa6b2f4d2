"""C99 printer: programs -> function bodies for ``templates/c``."""

from __future__ import annotations

import math

import sympy as sp
from sympy.codegen.ast import float32, float64, real
from sympy.printing.c import C99CodePrinter

from ..opcount import count_program
from ..program import Program
from .function import Arg, Function


def _float_literal(value: float, suffix: str) -> str:
    text = repr(float(value))
    if "e" not in text and "." not in text and "inf" not in text and "nan" not in text:
        text += ".0"
    return text + suffix


class CExprPrinter(C99CodePrinter):
    """Expressions to C: arrays for inputs, small powers as products, exact doubles."""

    def __init__(self, symbol_map: dict[sp.Symbol, str], scalar: str = "double"):
        super().__init__({"type_aliases": {real: float32 if scalar == "float" else float64}})
        self._map = symbol_map
        self._suffix = "f" if scalar == "float" else ""

    def _print_Symbol(self, expr):
        return self._map.get(expr, expr.name)

    def _print_Float(self, expr):
        return _float_literal(float(expr), self._suffix)

    def _print_Rational(self, expr):
        return _float_literal(float(expr.p) / float(expr.q), self._suffix)

    def _print_Integer(self, expr):
        return str(int(expr))

    def _print_Pi(self, expr):
        return _float_literal(math.pi, self._suffix)

    def _print_Pow(self, expr):
        base, exp = expr.base, expr.exp
        if exp.is_Integer and 2 <= abs(int(exp)) <= 8:
            b = self.parenthesize(base, 100)  # atoms print bare, anything else in parentheses
            prod = "*".join([b] * abs(int(exp)))
            return prod if exp > 0 else f"{_float_literal(1.0, self._suffix)}/({prod})"
        if exp == -1:
            return f"{_float_literal(1.0, self._suffix)}/{self.parenthesize(base, 100)}"
        if exp == sp.Rational(-1, 2):
            return f"{_float_literal(1.0, self._suffix)}/{self._print(sp.sqrt(base))}"
        return super()._print_Pow(expr)


def print_function(prog: Program, robot_name: str, scalar: str = "double") -> Function:
    symbol_map: dict[sp.Symbol, str] = {}
    args = []
    for inp in prog.inputs:
        for k, s in enumerate(inp.symbols):
            symbol_map[s] = f"{inp.name}[{k}]"
        args.append(Arg(inp.name, f"const {scalar} {inp.name}[{len(inp.symbols)}]", inp.doc,
                        len(inp.symbols), False))
    for out in prog.outputs:
        args.append(Arg(out.name, f"{scalar} {out.name}[{out.size}]", out.doc, out.size, True))
    pr = CExprPrinter(symbol_map, scalar)
    body: list[str] = []
    used: set[sp.Symbol] = set()
    for _, e in prog.assignments:
        used |= e.free_symbols
    for o in prog.outputs:
        for e in o.exprs:
            used |= e.free_symbols
    for c, v in sorted(prog.constants.items(), key=lambda kv: kv[0].name):
        if c in used:
            body.append(f"const {scalar} {c.name} = {_float_literal(v, pr._suffix)};")
    for inp in prog.inputs:
        if not any(s in used for s in inp.symbols):
            body.append(f"(void){inp.name};")
    guards = set(prog.guards)
    zero_outputs = " ".join(f"for (int k = 0; k < {o.size}; ++k) {o.name}[k] = 0;"
                            for o in prog.outputs)
    eps = f"{robot_name.upper()}_SINGULAR_EPS"
    for sym, e in prog.assignments:
        body.append(f"const {scalar} {sym.name} = {pr.doprint(e)};")
        if sym in guards:
            fabs = "fabsf" if scalar == "float" else "fabs"
            body.append(f"if (!({fabs}({sym.name}) > {eps})) {{ {zero_outputs} return 1; }}")
    for o in prog.outputs:
        for k, e in enumerate(o.exprs):
            body.append(f"{o.name}[{k}] = {pr.doprint(e)};")
    return Function(
        name=f"{robot_name}_{prog.name}",
        doc=prog.doc,
        args=tuple(args),
        body=tuple(body),
        ops=str(count_program(prog)),
        status=bool(prog.guards),
    )
