"""MATLAB/Octave: one function file ``<name>_<model>.m`` per model, column vectors."""

from __future__ import annotations

from pathlib import Path

from .. import Backend, RenderInput, environment
from . import printer

KEYWORDS = frozenset(
    "break case catch classdef continue else elseif end for function global if otherwise "
    "parfor persistent return spmd switch try while".split())


def render(inp: RenderInput) -> dict[str, str]:
    env = environment(Path(__file__).parent)
    template = env.get_template("function.m.j2")
    out = {}
    for b in inp.built:
        f = inp.function(BACKEND, b.program)
        out[f"{f.name}.m"] = template.render(**inp.common, f=f)
    return out


def print_program(prog, robot, scalar: str):
    return printer.print_function(prog, robot.name)


BACKEND = Backend("matlab", "MATLAB/Octave function files", render, KEYWORDS,
                  print_program=print_program)
