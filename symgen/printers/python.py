"""Python printer: programs -> function bodies for ``templates/python`` (math + numpy)."""

from __future__ import annotations

import math

import sympy as sp
from sympy.printing.numpy import NumPyPrinter
from sympy.printing.pycode import PythonCodePrinter

from ..opcount import count_assignments, count_program
from ..program import Program
from .function import Arg, Function

MATH_FUNCTIONS = ("sin", "cos", "sqrt", "atan2", "copysign")


class PyExprPrinter(PythonCodePrinter):
    def __init__(self, symbol_map: dict[sp.Symbol, str]):
        super().__init__({"fully_qualified_modules": False, "standard": "python3"})
        self._map = symbol_map

    def _print_Symbol(self, expr):
        return self._map.get(expr, expr.name)

    def _print_Float(self, expr):
        return repr(float(expr))

    def _print_Rational(self, expr):
        return repr(float(expr.p) / float(expr.q))

    def _print_Pi(self, expr):
        return repr(math.pi)

    def _print_Pow(self, expr, rational=False):
        base, exp = expr.base, expr.exp
        if exp.is_Integer and 2 <= abs(int(exp)) <= 8:
            b = self.parenthesize(base, 100)
            prod = "*".join([b] * abs(int(exp)))
            return prod if exp > 0 else f"1.0/({prod})"
        if exp == -1:
            return f"1.0/{self.parenthesize(base, 100)}"
        if exp == sp.Rational(1, 2):
            return f"sqrt({self._print(base)})"
        if exp == sp.Rational(-1, 2):
            return f"1.0/sqrt({self._print(base)})"
        return super()._print_Pow(expr, rational)

    def _print_sign(self, expr):
        return f"_sign({self._print(expr.args[0])})"

    def _print_Function(self, expr):
        return super()._print_Function(expr)


class PyBatchPrinter(NumPyPrinter):
    """The same straight-line code on NumPy arrays: a state input's element k is the column
    ``q[:, k]`` of an (N, n) array, functions are NumPy's (np.sin, np.sign, ...)."""

    def __init__(self, symbol_map: dict[sp.Symbol, str]):
        super().__init__({"fully_qualified_modules": True})
        self._map = symbol_map

    def doprint(self, expr, assign_to=None):
        return super().doprint(expr, assign_to).replace("numpy.", "np.")

    def _print_Symbol(self, expr):
        return self._map.get(expr, expr.name)

    def _print_Float(self, expr):
        return repr(float(expr))

    def _print_Rational(self, expr):
        return repr(float(expr.p) / float(expr.q))

    def _print_Pi(self, expr):
        return repr(math.pi)

    def _print_Pow(self, expr, rational=False):
        base, exp = expr.base, expr.exp
        if exp.is_Integer and 2 <= abs(int(exp)) <= 8:
            b = self.parenthesize(base, 100)
            prod = "*".join([b] * abs(int(exp)))
            return prod if exp > 0 else f"1.0/({prod})"
        if exp == -1:
            return f"1.0/{self.parenthesize(base, 100)}"
        if exp == sp.Rational(1, 2):
            return f"np.sqrt({self._print(base)})"
        if exp == sp.Rational(-1, 2):
            return f"1.0/np.sqrt({self._print(base)})"
        return super()._print_Pow(expr, rational)


def print_batch_function(prog: Program) -> Function | None:
    """``_batch_<name>``: the program evaluated on N states at once (state inputs of shape
    (N, size), parameters as for one state), outputs of shape (N, ...); None for a program
    without state input."""
    states = [inp for inp in prog.inputs if not inp.parameter]
    if not states:
        return None
    symbol_map: dict[sp.Symbol, str] = {}
    for inp in prog.inputs:
        for k, s in enumerate(inp.symbols):
            symbol_map[s] = f"{inp.name}[:, {k}]" if not inp.parameter else f"{inp.name}[{k}]"
    pr = PyBatchPrinter(symbol_map)
    body = [f"{inp.name} = np.asarray({inp.name}, dtype=float)" for inp in states]
    body.append(f"N = {states[0].name}.shape[0]")
    guards = set(prog.guards)
    for sym, e in prog.assignments:
        body.append(f"{sym.name} = {pr.doprint(e)}")
        if sym in guards:
            body.append(f"if not np.all(np.abs({sym.name}) > SINGULAR_EPS):")
            body.append(f"    raise Singular(\"{prog.name}: {sym.name} vanishes in a state\")")
    outputs = []
    for o in prog.outputs:
        items = ", ".join(pr.doprint(e) for e in o.exprs)
        shape = ", ".join(str(s) for s in o.shape)
        outputs.append((o.name, f"_columns(N, [{items}]).reshape(N, {shape})"))
    return Function(name=f"_batch_{prog.name}", doc=prog.doc,
                    args=tuple(Arg(i.name, i.name, i.doc, len(i.symbols), False)
                               for i in prog.inputs),
                    body=tuple(body), ops="", extra={"outputs": outputs,
                                                     "state": states[0].name})


def print_function(prog: Program) -> Function:
    symbol_map: dict[sp.Symbol, str] = {}
    args = []
    for inp in prog.inputs:
        for k, s in enumerate(inp.symbols):
            symbol_map[s] = f"{inp.name}[{k}]"
        args.append(Arg(inp.name, inp.name, inp.doc, len(inp.symbols), False))
    for out in prog.outputs:
        args.append(Arg(out.name, out.name, out.doc, out.size, True))
    pr = PyExprPrinter(symbol_map)
    body: list[str] = []
    guards = set(prog.guards)
    for sym, e in prog.assignments:
        body.append(f"{sym.name} = {pr.doprint(e)}")
        if sym in guards:
            body.append(f"if not abs({sym.name}) > SINGULAR_EPS:")
            body.append(f"    raise Singular(\"{prog.name}: {sym.name} = {e} vanishes\")")
    outputs = []
    for o in prog.outputs:
        items = ", ".join(pr.doprint(e) for e in o.exprs)
        shape = ", ".join(str(s) for s in o.shape)
        outputs.append((o.name, f"np.array([{items}]).reshape({shape})"))
    batch = print_batch_function(prog)
    return Function(
        name=prog.name,
        doc=prog.doc,
        args=tuple(args),
        body=tuple(body),
        ops=str(count_program(prog)),
        status=bool(prog.guards),
        extra={"outputs": outputs, "batch": batch},
    )


def print_igm(prog) -> Function:
    """The inverse geometric model: nested loops over the branches of each solved joint."""
    symbol_map = {s: f"{name}[{k}]" for name, syms in prog.input_arrays()
                  for k, s in enumerate(syms)}
    pr = PyExprPrinter(symbol_map)
    body: list[str] = []
    used = prog.used_symbols()
    for c, v in sorted(prog.constants.items(), key=lambda kv: kv[0].name):
        if c in used:
            body.append(f"{c.name} = {v!r}")
    depth = 0
    for b in prog.blocks:
        pad = "    " * depth
        body.append(f"{pad}# {b.comment}")
        if b.branches > 1:
            body.append(f"{pad}for {b.eps.name} in (1.0, -1.0):")
            depth += 1
            pad = "    " * depth
        for s, e in b.reals + b.flags:
            body.append(f"{pad}{s.name} = {pr.doprint(e)}")
    pad = "    " * depth
    ok, sg = pr.doprint(prog.ok), pr.doprint(prog.singular)
    items = ", ".join(pr.doprint(e) for e in prog.q_out)
    body.append(f"{pad}if {ok}:")
    body.append(f"{pad}    out.append([{items}])")
    body.append(f"{pad}    valid.append(2 if {sg} else 1)")
    body.append(f"{pad}else:")
    body.append(f"{pad}    out.append([0.0] * {prog.n})")
    body.append(f"{pad}    valid.append(0)")
    return Function(
        name="igm_all",
        doc=prog.doc,
        args=(),
        body=tuple(body),
        ops=str(count_assignments(list(prog.assignments()))),
        extra={"max_solutions": prog.max_solutions, "geom": bool(prog.geom)},
    )
