"""C99 printer: programs -> function bodies for ``templates/c``."""

from __future__ import annotations

import math

import sympy as sp
from sympy.codegen.ast import float32, float64, real
from sympy.printing.c import C99CodePrinter

from ...symbolic.opcount import count_assignments, count_program
from ...symbolic.program import Program
from ..function import Arg, Function, rename_elements, signature, used_symbols
from ..numbers import CachedTermOrder, small_power


def _float_literal(value: float, suffix: str) -> str:
    text = repr(float(value))
    if "e" not in text and "." not in text and "inf" not in text and "nan" not in text:
        text += ".0"
    return text + suffix


class CExprPrinter(CachedTermOrder, C99CodePrinter):
    """Expressions to C: arrays for inputs, small powers as products, exact doubles."""

    def __init__(self, symbol_map: dict[sp.Symbol, str], scalar: str = "double"):
        super().__init__({"type_aliases": {real: float32 if scalar == "float" else float64}})
        # sympy would write M_PI_2, M_SQRT2, M_LN2, ...: POSIX macros that strict C99 does
        # not define. Irrational constants print as plain literals instead (_irrational).
        self.math_macros = {}
        self._map = symbol_map
        self._suffix = "f" if scalar == "float" else ""

    def _irrational(self, expr) -> str | None:
        """A number that is not a rational (pi/2, sqrt(2), 3*sqrt(3)/2): its double literal."""
        # is_number first: it stops at the first symbol, where free_symbols walks the tree
        if isinstance(expr, sp.Expr) and expr.is_number and not expr.free_symbols \
                and not expr.is_Rational and not expr.is_Float:
            try:
                return _float_literal(float(expr), self._suffix)
            except TypeError:  # not real
                return None
        return None

    def _print_Mul(self, expr):
        # an irrational factor (sqrt(2), pi) is written as one literal before the rest;
        # without one (the usual product of a rational or float and symbols), sympy's own
        if any(a.is_number and not a.is_Rational and not a.is_Float for a in expr.args):
            num, rest = expr.as_independent(*expr.free_symbols, as_Add=False)
            if rest != 1 and self._irrational(num) is not None:
                return f"{self._irrational(num)}*{self.parenthesize(rest, 50, strict=True)}"
        return self._irrational(expr) or super()._print_Mul(expr)

    def _print_Add(self, expr, order=None):
        return self._irrational(expr) or super()._print_Add(expr, order)

    def _print_Symbol(self, expr):
        return self._map.get(expr, expr.name)

    def _print_Float(self, expr):
        return _float_literal(float(expr), self._suffix)

    def _print_Rational(self, expr):
        if abs(expr.p) < 2**53 and expr.q < 2**53:  # both exact doubles: one rounding
            return _float_literal(float(expr.p) / float(expr.q), self._suffix)
        return _float_literal(float(expr), self._suffix)

    def _print_Integer(self, expr):
        if abs(expr.p) >= 2**53:  # no C integer type holds it: its double
            return _float_literal(float(expr), self._suffix)
        return str(int(expr))

    def _print_Pi(self, expr):
        return _float_literal(math.pi, self._suffix)

    def _print_Piecewise(self, expr):
        """One-line nested conditional expressions."""
        *pairs, (last, cond) = expr.args
        if cond != sp.true:
            raise ValueError("Piecewise without a default")
        out = self._print(last)
        for e, c in reversed(pairs):
            out = f"({self._print(c)} ? {self._print(e)} : {out})"
        return out

    def _print_Or(self, expr):
        # parentheses around && inside || (gcc -Wparentheses)
        return " || ".join(f"({self._print(a)})" if isinstance(a, sp.And) else self._print(a)
                           for a in sorted(expr.args, key=sp.default_sort_key))

    def _print_BooleanTrue(self, expr):
        return "1"

    def _print_BooleanFalse(self, expr):
        return "0"

    def _print_Pow(self, expr):
        if self._irrational(expr) is not None:
            return self._irrational(expr)
        base, exp = expr.base, expr.exp
        small = small_power(self, base, exp, _float_literal(1.0, self._suffix))
        if small is not None:
            return small
        if exp == sp.Rational(-1, 2):
            return f"{_float_literal(1.0, self._suffix)}/{self._print(sp.sqrt(base))}"
        return super()._print_Pow(expr)


def print_function(prog: Program, robot_name: str, scalar: str = "double") -> Function:
    symbol_map, args = signature(
        prog, lambda name, size, out: f"{'' if out else 'const '}{scalar} {name}[{size}]",
        lambda name, k: f"{name}[{k}]")
    pr = CExprPrinter(symbol_map, scalar)
    body: list[str] = []
    used = used_symbols(prog)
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
    trig = _vector_trig(prog)
    if trig:
        body += _trig_block(trig, pr, robot_name, scalar)
    done = {t[0] for t in trig}
    guard = robot_name.upper()
    printed: dict[sp.Symbol, str] = {}  # every other assignment's expression, for the lanes
    single: set[str] = set()
    for sym, e in prog.assignments:
        if sym in done:
            continue
        if isinstance(e, (sp.sin, sp.cos)) and sym not in guards:
            # a sine or cosine outside the block: the kernel one at a time, as the
            # across-state batches compute it
            kind = "sin" if isinstance(e, sp.sin) else "cos"
            single.add(kind)
            body += [f"#if {guard}_VECTOR_TRIG",
                     f"const {scalar} {sym.name} = {robot_name}_{kind}1({pr.doprint(e.args[0])});",
                     "#else", f"const {scalar} {sym.name} = {pr.doprint(e)};", "#endif"]
            continue
        printed[sym] = pr.doprint(e)
        body.append(f"const {scalar} {sym.name} = {printed[sym]};")
        if sym in guards:
            fabs = "fabsf" if scalar == "float" else "fabs"
            body.append(f"if (!({fabs}({sym.name}) > {eps})) {{ {zero_outputs} return 1; }}")
    outputs = []
    for o in prog.outputs:
        outputs.append([pr.doprint(e) for e in o.exprs])
        body += [f"{o.name}[{k}] = {text};" for k, text in enumerate(outputs[-1])]
    lanes = None
    if any(not i.parameter for i in prog.inputs):
        lanes = print_lanes(prog, robot_name, scalar, printed, outputs)
    return Function(
        name=f"{robot_name}_{prog.name}",
        doc=prog.doc,
        args=tuple(args),
        body=tuple(body),
        ops=str(count_program(prog)),
        status=bool(prog.guards),
        # which kernels the vector-trig path calls: the block of the inputs' angles, and
        # the lone sines and cosines
        extra={"lanes": lanes, "trig_block": bool(trig), "trig_single": tuple(sorted(single))},
    )


LANE = "{name}_[{k}][l]"  # element k of a state input, in the lanes' local arrays


def print_lanes(prog: Program, robot_name: str, scalar: str, printed: dict[sp.Symbol, str],
                outputs: list[list[str]]) -> dict:
    """The body of ``<name>_<model>_lanes``: the function on <NAME>_LANES states at once, one
    loop over the lanes whose body is the scalar body, written so that the compiler
    vectorizes it across states. State inputs and outputs sit in lane-minor local arrays
    (``q_[j][l]``), parameters are shared; every sine and cosine goes through the inline
    kernel ``<name>_sincos1`` instead of libm, and a guard or an angle beyond the kernel's
    range sets ``bad_`` instead of branching (the batch then evaluates that block with the
    scalar function). ``printed`` and ``outputs`` hold the scalar function's printed
    expressions (every assignment but its sines and cosines, and the outputs), translated
    here instead of printed again."""
    guard = robot_name.upper()
    lanes = f"{guard}_LANES"
    states = [i for i in prog.inputs if not i.parameter]
    names = [i.name for i in states]
    symbol_map: dict[sp.Symbol, str] = {}
    for inp in prog.inputs:
        for k, s in enumerate(inp.symbols):
            symbol_map[s] = f"{inp.name}_[{k}][l]" if not inp.parameter else f"{inp.name}[{k}]"
    pr = CExprPrinter(symbol_map, scalar)
    used = used_symbols(prog)
    head: list[str] = []
    for c, v in sorted(prog.constants.items(), key=lambda kv: kv[0].name):
        if c in used:
            head.append(f"const {scalar} {c.name} = {_float_literal(v, pr._suffix)};")
    loads: list[tuple[str, int]] = []
    for inp in prog.inputs:
        if not any(s in used for s in inp.symbols):
            head.append(f"(void){inp.name};")
        elif not inp.parameter:
            loads.append((inp.name, len(inp.symbols)))
    fabs = "fabsf" if scalar == "float" else "fabs"
    limit = _float_literal(1000.0, pr._suffix)
    eps = f"{guard}_SINGULAR_EPS"
    guards = set(prog.guards)
    body: list[str] = []
    angles: list[sp.Expr] = []
    for sym, e in prog.assignments:
        if isinstance(e, (sp.sin, sp.cos)) and sym not in guards:  # as print_function does
            a = e.args[0]
            if a not in angles:
                angles.append(a)
                i = len(angles) - 1
                body.append(f"const {scalar} TRA{i}_ = {pr.doprint(a)};")
                body.append(f"const {robot_name}_sc TR{i}_ = {robot_name}_sincos1(TRA{i}_);")
                body.append(f"bad_ |= !({fabs}(TRA{i}_) <= {limit});")
            part = "s" if isinstance(e, sp.sin) else "c"
            body.append(f"const {scalar} {sym.name} = TR{angles.index(a)}_.{part};")
        else:
            text = printed[sym] if sym in printed else pr.doprint(e)  # (a sin/cos guard)
            body.append(f"const {scalar} {sym.name} = {rename_elements(text, names, LANE)};")
        if sym in guards:
            body.append(f"bad_ |= !({fabs}({sym.name}) > {eps});")
    for o, texts in zip(prog.outputs, outputs):
        body += [f"{o.name}_[{k}][l] = {rename_elements(t, names, LANE)};"
                 for k, t in enumerate(texts)]
    stores = [(o.name, o.size) for o in prog.outputs]
    return dict(head=head, body=body, loads=loads, stores=stores, lanes=lanes,
                kernel=bool(angles),
                decl=", ".join([*(f"const {scalar} *{guard}_RESTRICT {i.name}"
                                  if not i.parameter else
                                  f"const {scalar} {i.name}[{len(i.symbols)}]"
                                  for i in prog.inputs),
                                *(f"{scalar} *{guard}_RESTRICT {o.name}"
                                  for o in prog.outputs)]),
                states=[i.name for i in states])


def _vector_trig(prog: Program) -> list[tuple]:
    """The sines and cosines of the inputs (the ``hoist`` pass put them first): (symbol,
    "sin" or "cos", angle, expression), to be evaluated together; none when fewer than
    two."""
    leaves = prog.input_symbols() | set(prog.constants)
    guards = set(prog.guards)
    out = []
    for sym, e in prog.assignments:
        if isinstance(e, (sp.sin, sp.cos)) and e.args[0].free_symbols <= leaves \
                and sym not in guards:
            out.append((sym, "sin" if isinstance(e, sp.sin) else "cos", e.args[0], e))
    return out if len(out) >= 2 else []


def _trig_block(trig, pr, robot_name: str, scalar: str) -> list[str]:
    """With <NAME>_VECTOR_TRIG set, the angles go through <name>_sincos at once (a
    polynomial kernel the compiler can vectorize); otherwise one sin/cos call each."""
    guard = robot_name.upper()
    angles: list[sp.Expr] = []
    for _, _, a, _ in trig:
        if a not in angles:
            angles.append(a)
    k = len(angles)
    lines = [f"#if {guard}_VECTOR_TRIG", f"{scalar} TRA_[{k}], TRS_[{k}], TRC_[{k}];"]
    lines += [f"TRA_[{i}] = {pr.doprint(a)};" for i, a in enumerate(angles)]
    lines.append(f"{robot_name}_sincos({k}, TRA_, TRS_, TRC_);")
    for sym, kind, a, _ in trig:
        lines.append(f"const {scalar} {sym.name} = TR{'S' if kind == 'sin' else 'C'}_"
                     f"[{angles.index(a)}];")
    lines.append("#else")
    lines += [f"const {scalar} {sym.name} = {pr.doprint(e)};" for sym, _, _, e in trig]
    lines.append("#endif")
    return lines


def print_igm(prog, robot_name: str) -> Function:
    """The inverse geometric model: nested loops over the branches of each solved joint."""
    symbol_map = {s: f"{name}[{k}]" for name, syms in prog.input_arrays()
                  for k, s in enumerate(syms)}
    pr = CExprPrinter(symbol_map)
    n, m = prog.n, prog.max_solutions
    args = [Arg("T", "const double T[16]", "wanted pose, row-major 4x4 (as the DGM returns it)",
                16, False),
            Arg("q_current", f"const double q_current[{n}]",
                "current joints: used where atan2 is undetermined (singular), and for the "
                "joints fixed as inputs", n, False)]
    if prog.geom:
        args.append(Arg("geom", f"const double geom[{len(prog.geom)}]",
                        "symbolic geometric parameters", len(prog.geom), False))
    args += [Arg("q", f"double q[{m * n}]", f"solution s in q[{n}*s .. {n}*s+{n - 1}]",
                 m * n, True),
             Arg("valid", f"int valid[{m}]", "0: no solution on this branch (q zeroed), "
                 "1: solution, 2: solution at a singularity (some joint from q_current)",
                 m, True)]
    used = prog.used_symbols()
    body = ["int count = 0, s = 0;"]
    for c, v in sorted(prog.constants.items(), key=lambda kv: kv[0].name):
        if c in used:
            body.append(f"const double {c.name} = {_float_literal(v, '')};")
    if not any(s in used for s in prog.q_current) and not any(
            s in e.free_symbols for e in prog.q_out for s in prog.q_current):
        body.append("(void)q_current;")
    depth = 0
    for b in prog.blocks:
        pad = "    " * depth
        body.append(f"{pad}/* {b.comment} */")
        if b.branches > 1:
            loop = f"b{b.eps.name}"
            body.append(f"{pad}for (int {loop} = 0; {loop} < {b.branches}; ++{loop}) {{")
            depth += 1
            pad = "    " * depth
            body.append(f"{pad}const double {b.eps.name} = {loop} ? -1.0 : 1.0;")
        for s, e in b.reals:
            body.append(f"{pad}const double {s.name} = {pr.doprint(e)};")
        for s, e in b.flags:
            body.append(f"{pad}const int {s.name} = {pr.doprint(e)};")
    pad = "    " * depth
    ok, sg = pr.doprint(prog.ok), pr.doprint(prog.singular)
    for k, e in enumerate(prog.q_out):
        body.append(f"{pad}q[{n}*s + {k}] = {ok} ? {pr.doprint(e)} : 0.0;")
    body.append(f"{pad}valid[s] = {ok} ? ({sg} ? 2 : 1) : 0;")
    body.append(f"{pad}count += {ok};")
    body.append(f"{pad}++s;")
    while depth:
        depth -= 1
        body.append("    " * depth + "}")
    return Function(
        name=f"{robot_name}_igm",
        doc=prog.doc,
        args=tuple(args),
        body=tuple(body),
        ops=str(count_assignments(list(prog.assignments()))),
        status=False,
        extra={"max_solutions": m, "returns": "count"},
    )
