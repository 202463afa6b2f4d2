"""Programs: ordered, named assignments with declared inputs and outputs.

Models write into a :class:`Program` as they compute (SYMORO's way): every non-trivial
sub-expression gets a name when it is created, so that expressions stay small. The same
expression, or its negative, reuses the existing name. Optimization passes
(:mod:`symgen.symbolic.passes`) and printers (:mod:`symgen.backends`) work on programs.
"""

from __future__ import annotations

import pickle
from dataclasses import dataclass, field

import sympy as sp


@dataclass(frozen=True)
class Input:
    """A read-only array argument: ``name[k]`` holds ``symbols[k]``."""

    name: str
    symbols: tuple[sp.Symbol, ...]
    doc: str
    parameter: bool = False  # parameter arrays (geom, ...) come after the state arrays


@dataclass
class Output:
    """A written array argument, row-major, with one expression per element."""

    name: str
    shape: tuple[int, ...]
    exprs: list[sp.Expr]
    doc: str

    @property
    def size(self) -> int:
        n = 1
        for s in self.shape:
            n *= s
        return n


@dataclass
class Program:
    """One generated function."""

    name: str  # function name without the robot prefix: "dgm"
    doc: str
    inputs: list[Input] = field(default_factory=list)
    outputs: list[Output] = field(default_factory=list)
    assignments: list[tuple[sp.Symbol, sp.Expr]] = field(default_factory=list)
    constants: dict[sp.Symbol, float] = field(default_factory=dict)  # named numeric constants
    # symbols that must not vanish (denominators): the generated function checks each one
    # right after computing it and returns a "singular" status instead of dividing by zero
    guards: list[sp.Symbol] = field(default_factory=list)
    _by_expr: dict[sp.Expr, sp.Symbol] = field(default_factory=dict, repr=False)
    _names: set[str] = field(default_factory=set, repr=False)

    def __setattr__(self, name, value):
        # ``assign`` reuses the name of an equal expression from ``_by_expr``, which holds
        # the expressions the program's builder assigned. A pass that replaces the
        # assignments (dead code, propagation, CSE, inlining) may drop or merge names that
        # it still lists: from then on the cache is checked against the assignments before
        # it is used (``_index``), so that differentiating or extending an optimized
        # program never hands back a name the program no longer defines.
        object.__setattr__(self, name, value)
        if name == "assignments":
            object.__setattr__(self, "_stale", True)

    # -- naming ------------------------------------------------------------------------------
    def reserve(self, *names: str) -> None:
        self._names.update(names)

    def fresh(self, base: str) -> sp.Symbol:
        name = base
        k = 1
        while name in self._names:
            k += 1
            name = f"{base}_{k}"
        self._names.add(name)
        return sp.Symbol(name, real=True)

    def assign(self, base: str, expr: sp.Expr) -> sp.Expr:
        """Name ``expr`` unless it is trivial; reuse the name of an equal or opposite one."""
        expr = sp.sympify(expr)
        if is_trivial(expr):
            return expr
        index = self._index()
        hit = index.get(expr)
        if hit is not None:
            return hit
        hit = index.get(-expr)
        if hit is not None:
            return -hit
        sym = self.fresh(base)
        self.assignments.append((sym, expr))
        self._by_expr[expr] = sym
        return sym

    def _index(self) -> dict[sp.Expr, sp.Symbol]:
        """The expression -> name cache, restricted to names the assignments define once
        (a name assigned twice, a closed loop's Newton iteration, holds no single value),
        with every such assignment's own expression added; rebuilt after the assignments
        were replaced. Passes never change the value of a name they keep, so a kept
        entry still holds."""
        if self._stale:
            count: dict[sp.Symbol, int] = {}
            for s, _ in self.assignments:
                count[s] = count.get(s, 0) + 1
            inputs = self.input_symbols()
            alive = {s for s, k in count.items() if k == 1 and s not in inputs}
            index = {e: s for e, s in self._by_expr.items() if s in alive}
            for s, e in self.assignments:
                if s in alive:
                    index.setdefault(e, s)
            object.__setattr__(self, "_by_expr", index)
            object.__setattr__(self, "_stale", False)
        return self._by_expr

    def guard(self, base: str, expr: sp.Expr) -> sp.Symbol:
        """Name ``expr`` as a denominator that the generated code checks against zero."""
        sym = self.assign(base, expr)
        if not sym.is_Symbol:
            sym = self.fresh(base)
            self.assignments.append((sym, expr))
        if sym not in self.guards:
            self.guards.append(sym)
        return sym

    def assign_matrix(self, names: list[list[str]], m: sp.Matrix) -> sp.Matrix:
        return sp.Matrix(m.rows, m.cols, lambda i, k: self.assign(names[i][k], m[i, k]))

    # -- inputs and outputs ------------------------------------------------------------------
    def add_input(self, name: str, symbols, doc: str, parameter: bool = False) -> None:
        self.inputs.append(Input(name, tuple(symbols), doc, parameter))
        self.inputs.sort(key=lambda i: i.parameter)  # stable: state first, then parameters
        self.reserve(name, *(s.name for s in symbols))

    def add_output(self, name: str, shape: tuple[int, ...], exprs, doc: str) -> None:
        self.outputs.append(Output(name, tuple(shape), [sp.sympify(e) for e in exprs], doc))
        self.reserve(name)

    def input_symbols(self) -> set[sp.Symbol]:
        return {s for i in self.inputs for s in i.symbols}

    def copy(self) -> Program:
        return Program(
            name=self.name,
            doc=self.doc,
            inputs=list(self.inputs),
            outputs=[Output(o.name, o.shape, list(o.exprs), o.doc) for o in self.outputs],
            assignments=list(self.assignments),
            constants=dict(self.constants),
            guards=list(self.guards),
            _by_expr=dict(self._by_expr),
            _names=set(self._names),
        )

    def signature(self) -> Program:
        """The program without its body: name, documentation, inputs, output names and
        shapes, constants and the names of its guards, with ``assignments`` and every
        output's ``exprs`` set to None (reading them fails). What a render needs of a
        program printed elsewhere (``codegen.build_models`` with ``printing``), and cheap
        to send between processes, where a body of 15 000 assignments takes seconds to
        unpickle."""
        return Program(
            name=self.name,
            doc=self.doc,
            inputs=list(self.inputs),
            outputs=[Output(o.name, o.shape, None, o.doc) for o in self.outputs],
            assignments=None,
            constants=dict(self.constants),
            guards=list(self.guards),
        )

    # -- evaluation (tests, diff) --------------------------------------------------------------
    def expand_outputs(self, numeric_constants: bool = False) -> list[list[sp.Expr]]:
        """Outputs as expressions of the inputs only (substituting every intermediate).

        Named constants (``D3``) stay symbols unless ``numeric_constants``."""
        values: dict[sp.Symbol, sp.Expr] = (
            {k: sp.Float(v) for k, v in self.constants.items()} if numeric_constants else {}
        )
        for sym, expr in self.assignments:
            values[sym] = expr.xreplace(values)
        return [[e.xreplace(values) for e in o.exprs] for o in self.outputs]


@dataclass(frozen=True)
class Optimized:
    """A model builder's program that is already through the optimization passes (kept
    from a choice that optimized it): the build takes it as it is."""

    program: Program


def is_trivial(expr: sp.Expr) -> bool:
    """Numbers, symbols and negated symbols never get a name of their own."""
    if expr.is_Number or expr.is_Symbol or expr is sp.pi:
        return True
    if expr.is_Mul and len(expr.args) == 2:
        a, b = expr.args
        return (a == -1 and b.is_Symbol) or (b == -1 and a.is_Symbol)
    return False


class Packed:
    """An object carried as its pickle: a task's result that the parent only hands on to
    a later task. The parent never rebuilds it (unpickling sympy expressions in a process
    whose cache lacks them took the parent 30-100 ms for the RX-90's IDM, with a worker
    idle meanwhile); ``unpack`` rebuilds it where it is used."""

    def __init__(self, obj):
        self.data = pickle.dumps(obj, protocol=pickle.HIGHEST_PROTOCOL)

    def unpack(self):
        return pickle.loads(self.data)
