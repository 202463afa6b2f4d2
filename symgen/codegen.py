"""Programs -> optimized programs -> printed functions -> files, through jinja2 templates."""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

import jinja2

from . import __version__, passes
from .describe import parameter_table
from .models.registry import DEFAULT_MODELS, MODELS
from .opcount import OpCount, count_program
from .printers import c as c_printer
from .printers import python as py_printer
from .program import Program
from .robot import Robot

LANGUAGES = ("c", "python")


def templates_dir() -> Path:
    """Templates ship inside the wheel as ``symgen/templates``; in a checkout they are
    ``templates/`` at the repository root."""
    here = Path(__file__).resolve().parent
    for candidate in (here / "templates", here.parent / "templates"):
        if (candidate / "c").is_dir():
            return candidate
    raise FileNotFoundError("symgen templates not found")


def _env() -> jinja2.Environment:
    return jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(templates_dir())),
        keep_trailing_newline=True,
        trim_blocks=True,
        lstrip_blocks=True,
        undefined=jinja2.StrictUndefined,
        autoescape=False,
    )


@dataclass
class BuiltModel:
    program: Program  # optimized
    ops: OpCount
    seconds: float


def build_models(robot: Robot, models=DEFAULT_MODELS, progress=None) -> list[BuiltModel]:
    built = []
    for key in models:
        t0 = time.perf_counter()
        for alternatives in MODELS[key](robot):
            best = None
            for prog in alternatives:
                opt = passes.optimize(prog)
                ops = count_program(opt)
                if best is None or (ops.total, ops.mul) < (best[1].total, best[1].mul):
                    best = (opt, ops)
            built.append(BuiltModel(best[0], best[1], time.perf_counter() - t0))
        if progress:
            progress(key, time.perf_counter() - t0)
    return built


def render(robot: Robot, built: list[BuiltModel], languages=LANGUAGES,
           scalar: str = "double") -> dict[str, str]:
    """File name (relative to the robot's output folder) -> text."""
    env = _env()
    source = Path(robot.path).name if robot.path else "<string>"
    common = dict(
        version=__version__,
        robot=robot,
        source=source,
        table=parameter_table(robot),
        scalar=scalar,
        guard=robot.name.upper(),
        constants=sorted(robot.constants.items()),
    )
    files: dict[str, str] = {}
    if "c" in languages:
        functions = [c_printer.print_function(b.program, robot.name, scalar) for b in built]
        files[f"{robot.name}.h"] = env.get_template("c/header.h.j2").render(
            functions=functions, **common)
        files[f"{robot.name}.c"] = env.get_template("c/source.c.j2").render(
            functions=functions, **common)
    if "python" in languages:
        functions = [py_printer.print_function(b.program) for b in built]
        files[f"{robot.name}.py"] = env.get_template("python/module.py.j2").render(
            functions=functions, math_functions=py_printer.MATH_FUNCTIONS, **common)
    return files
