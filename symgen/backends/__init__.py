"""Output languages, one folder each (``symgen/backends/<lang>/``):

- ``printer.py``: expressions and whole functions of that language (no algebra: programs
  come optimized);
- ``templates/``: the jinja2 templates of its files (they only place printed strings);
- ``__init__.py``: ``BACKEND``, a :class:`Backend` saying which files it writes, how it
  prints one program (``print_program``, which a build may call in several processes
  before ``render``) and the words a robot's name must not be.

Adding a language: create the folder with those three, add its name to ``NAMES`` below,
its templates to ``[tool.setuptools.package-data]`` in pyproject.toml, and a test that
compiles or runs what it writes against another backend's output.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import jinja2

# in the order their files are rendered; --lang takes these names
NAMES = ("c", "python", "cpp", "matlab")
DEFAULT = ("c", "python")


@dataclass
class RenderInput:
    """What every backend gets: the robot, its built programs, the template values common
    to all languages, and language-neutral descriptions of the numeric solvers."""

    robot: object
    built: list
    models: tuple[str, ...]
    scalar: str
    common: dict
    ikm: dict | None = None  # symgen.codegen.ikm_data
    ctc: dict | None = None  # symgen.codegen.ctc_data
    igm: object = None  # symgen.codegen.BuiltIgm
    extra: dict = field(default_factory=dict)
    # (language, program name) -> that backend's printed function, printed ahead of the
    # render (by the workers of a parallel build, codegen.build_models with printing)
    printed: dict = field(default_factory=dict)

    def function(self, backend: Backend, program):
        """``program`` printed by ``backend``: ahead of time, or now."""
        f = self.printed.get((backend.name, program.name))
        return f if f is not None else backend.print_program(program, self.robot, self.scalar)


@dataclass(frozen=True)
class Backend:
    name: str
    description: str
    render: Callable[[RenderInput], dict[str, str]]  # file name -> text
    reserved: frozenset[str] = frozenset()  # a robot's name must not be one of these
    scalars: tuple[str, ...] = ("double",)  # --float is "float" where supported
    # (program, robot, scalar) -> the printed function ``render`` places; each program is
    # printed on its own, so that a build can print them in several processes
    print_program: Callable | None = None


def get(name: str) -> Backend:
    if name not in NAMES:
        raise KeyError(f"unknown language {name!r}; choose from {', '.join(NAMES)}")
    return importlib.import_module(f"{__name__}.{name}").BACKEND


def reserved_names() -> frozenset[str]:
    """Names that some language reserves (a robot's name prefixes its symbols)."""
    out: frozenset[str] = frozenset()
    for n in NAMES:
        out |= get(n).reserved
    return out


def environment(folder: Path) -> jinja2.Environment:
    """The jinja2 environment of one backend's ``templates/`` folder."""
    return jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(Path(folder) / "templates")),
        keep_trailing_newline=True,
        trim_blocks=True,
        lstrip_blocks=True,
        undefined=jinja2.StrictUndefined,
        autoescape=False,
    )
