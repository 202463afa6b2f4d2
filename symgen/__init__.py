"""symgen: symbolic models of robots in the Khalil-Kleinfinger notation, generated as C99
and Python (see :mod:`symgen.api` for the Python API)."""

__version__ = "0.1.0"

from .api import build, generated_module, load, loads, programs, render, write  # noqa: E402
from .errors import Problem, TableError  # noqa: E402
from .program import Program  # noqa: E402
from .robot import Robot  # noqa: E402
from .writer import OutputError  # noqa: E402

__all__ = ["__version__", "build", "generated_module", "load", "loads", "programs", "render",
           "write", "Problem", "TableError", "Program", "Robot", "OutputError"]
