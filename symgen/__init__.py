"""symgen: symbolic models of robots in the Khalil-Kleinfinger notation, generated as C99
and Python (see :mod:`symgen.api` for the Python API)."""

from . import _sympy_cache  # noqa: F401 (first: sets sympy's cache size before sympy loads)
from .api import build, generated_module, load, loads, programs, render, write
from .errors import Problem, TableError
from .program import Program
from .robot import Robot
from .version import __version__
from .writer import OutputError

__all__ = ["__version__", "build", "generated_module", "load", "loads", "programs", "render",
           "write", "Problem", "TableError", "Program", "Robot", "OutputError"]
