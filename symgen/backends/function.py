"""What templates receive: a generated function as printed strings."""

from __future__ import annotations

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
