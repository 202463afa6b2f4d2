"""What templates receive: a generated function as printed strings."""

from __future__ import annotations

import re
from dataclasses import dataclass, field


@dataclass(frozen=True)
class Arg:
    name: str
    decl: str  # language-specific declaration ("const double q[6]")
    doc: str
    size: int
    is_output: bool


@dataclass(frozen=True)
class Function:
    name: str  # full name in the target language (rx90_dgm / dgm)
    doc: str
    args: tuple[Arg, ...]
    body: tuple[str, ...]  # statements, one per line, without indentation
    ops: str  # operation count summary
    status: bool = False  # returns 0 (ok) or 1 (singular) instead of nothing
    extra: dict = field(default_factory=dict)


def signature(prog, declare, index) -> tuple[dict, list[Arg]]:
    """(symbol -> printed array element, arguments) of a program, the same for every
    backend: ``index(name, k)`` prints element k of input ``name`` (``q[0]``, ``q(1)``),
    ``declare(name, size, is_output)`` its declaration in the language."""
    symbol_map, args = {}, []
    for inp in prog.inputs:
        for k, s in enumerate(inp.symbols):
            symbol_map[s] = index(inp.name, k)
        args.append(Arg(inp.name, declare(inp.name, len(inp.symbols), False), inp.doc,
                        len(inp.symbols), False))
    for out in prog.outputs:
        args.append(Arg(out.name, declare(out.name, out.size, True), out.doc, out.size, True))
    return symbol_map, args


def used_symbols(prog) -> set:
    """Every symbol the program's assignments and outputs read."""
    used: set = set()
    for _, e in prog.assignments:
        used |= e.free_symbols
    for o in prog.outputs:
        for e in o.exprs:
            used |= e.free_symbols
    return used


def rename_elements(text: str, arrays: list[str], form: str) -> str:
    """A printed expression with the elements ``name[k]`` of the given input arrays
    written as ``form.format(name=name, k=k)`` (``q[3]`` -> ``q[:, 3]`` for the Python batch
    form, ``q_[3][l]`` for the C lanes): the same operations in the same order. No local
    of a generated function bears an input's name, which every target language refuses."""
    for name in arrays:
        text = re.sub(rf"(?<![\w.]){name}\[(\d+)\]",
                      lambda m, name=name: form.format(name=name, k=m.group(1)), text)
    return text
