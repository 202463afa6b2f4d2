"""Which models exist and how to build them, in the order they appear in generated files."""

from __future__ import annotations

from collections.abc import Callable

from ..program import Program
from ..robot import Robot
from . import geometry

MODELS: dict[str, Callable[[Robot], list[Program]]] = {
    "dgm": lambda r: [geometry.dgm(r)],
    "transforms": lambda r: [geometry.transforms(r)],
}

DEFAULT_MODELS = tuple(MODELS)
