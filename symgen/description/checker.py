"""Reading typed values out of the located YAML nodes of a table, every problem collected
with its file, line, column and field (:class:`Checker`)."""

from __future__ import annotations

import sympy as sp

from . import expressions
from .errors import Problem
from .yamlnodes import Located


class Checker:
    def __init__(self, path: str):
        self.path = path
        self.problems: list[Problem] = []
        self.notes: list[Problem] = []

    def warn(self, node: Located, field: str, message: str) -> None:
        """Not an error: an assumption the user should know about (printed on stderr)."""
        self.notes.append(Problem(self.path, node.line, node.col, field, message))

    def error(self, node: Located | None, field: str, message: str, key: bool = False) -> None:
        if node is None:
            line, col = 1, 1
        elif key and node.key_line:
            line, col = node.key_line, node.key_col
        else:
            line, col = node.line, node.col
        self.problems.append(Problem(self.path, line, col, field, message))

    # -- scalar helpers ---------------------------------------------------------------------
    def integer(self, node: Located, field: str, allowed=None) -> int | None:
        v = node.value
        if isinstance(v, bool) or not isinstance(v, int):
            self.error(node, field, f"expected an integer, got {describe_value(v)}")
            return None
        if allowed is not None and v not in allowed:
            choices = ", ".join(str(a) for a in allowed)
            self.error(node, field, f"must be one of {choices}, got {v}")
            return None
        return v

    def real(self, node: Located, field: str) -> float | None:
        v = node.value
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            self.error(node, field, f"expected a number, got {describe_value(v)}")
            return None
        try:
            expressions.number(v)
        except expressions.ExpressionError as exc:
            self.error(node, field, str(exc))
            return None
        return float(v)

    def expr(self, node: Located, field: str, names: dict[str, sp.Symbol]) -> sp.Expr | None:
        v = node.value
        try:
            if isinstance(v, bool):
                raise expressions.ExpressionError(
                    "expected a number or an expression, got a boolean")
            if isinstance(v, (int, float)):
                return expressions.number(v)
            if isinstance(v, str):
                return expressions.parse(v, names)
            raise expressions.ExpressionError(
                f"expected a number or an expression, got {describe_value(v)}"
            )
        except expressions.ExpressionError as exc:
            self.error(node, field, str(exc))
            return None

    def mapping(self, node: Located, field: str, allowed: tuple[str, ...]) -> dict | None:
        if not node.is_map():
            self.error(node, field, f"expected a mapping, got {describe_value(node.value)}")
            return None
        for key, val in node.value.items():
            if key not in allowed:
                hint = closest(key, allowed)
                extra = f" (did you mean {hint!r}?)" if hint else ""
                self.error(val, f"{field}.{key}" if field else key, f"unknown key{extra}", key=True)
        return node.value


def describe_value(v) -> str:
    if v is None:
        return "nothing"
    if isinstance(v, dict):
        return "a mapping"
    if isinstance(v, list):
        return "a list"
    if isinstance(v, bool):
        return f"boolean {v}"
    if isinstance(v, str) and len(v) > 60:  # a whole file read as one string: not quoted
        return f"text of {len(v)} characters ({v[:40]!r}...)"
    return f"{type(v).__name__} {v!r}"


def closest(key: str, allowed: tuple[str, ...]) -> str | None:
    import difflib

    best = difflib.get_close_matches(key, allowed, n=1, cutoff=0.6)
    if best:
        return best[0]
    lower = {a.lower(): a for a in allowed}
    return lower.get(key.lower())


def unique_list(ck: Checker, lnode: Located, fld: str, expected: str, check,
                 twice) -> tuple | None:
    """The items of a YAML list, each read by ``check(item, field)`` (None: already
    reported), each at most once (``twice(value)`` says so otherwise)."""
    if not lnode.is_list():
        ck.error(lnode, fld, f"expected {expected}")
        return None
    vals = []
    for k, item in enumerate(lnode.value):
        ifld = f"{fld}[{k}]"
        v = check(item, ifld)
        if v is None:
            continue
        if v in vals:
            ck.error(item, ifld, twice(v))
        else:
            vals.append(v)
    return tuple(vals)
