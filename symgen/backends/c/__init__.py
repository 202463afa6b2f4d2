"""C99: one ``<name>.h`` / ``<name>.c`` pair per robot (every model in one translation
unit), ``double`` or ``float`` (``--float``), strict C99 for gcc and clang."""

from __future__ import annotations

from pathlib import Path

from .. import Backend, RenderInput, environment
from ..function import Arg
from . import printer

KEYWORDS = frozenset(
    "auto break case char const continue default do double else enum extern float for goto if "
    "inline int long register restrict return short signed sizeof static struct switch typedef "
    "union unsigned void volatile while _Bool _Complex _Imaginary".split())


def declare(a: Arg, scalar: str = "double") -> Arg:
    """``a`` with its C declaration: ``const double q[6]`` or ``double tau[6]``."""
    decl = (f"{scalar} {a.name}[{a.size}]" if a.is_output
            else f"const {scalar} {a.name}[{a.size}]")
    return Arg(a.name, decl, a.doc, a.size, a.is_output)


def _ikm(data: dict | None) -> dict | None:
    if data is None:
        return None
    args = [declare(a) for a in data["params"]]
    return {**data, "args": args, "c_args": ", ".join(a.decl for a in args),
            "jacobian_call": "q, geom, J" if data["geom"] else "q, J"}


def _ctc(data: dict | None, scalar: str) -> dict | None:
    if data is None:
        return None
    args = [declare(a, scalar) for a in data["params"]]
    return {**data, "args": args, "c_args": ", ".join(a.decl for a in args),
            "idm_call": ", ".join(["q", "qd", "w"] + data["idm_params"] + ["tau"])}


def _igm(data: dict | None, robot) -> dict | None:
    if data is None or data.get("program") is None:
        return data
    return {**data, "function": printer.print_igm(data["program"], robot.name)}


def _batch(prog, f, scalar: str, robot_name: str) -> dict | None:
    """``<name>_<model>_batch(count, ...)``: the function on ``count`` states, each state
    input and output holding ``count`` rows of its size one after the other, parameters
    shared; None for a function without a state input."""
    states = {i.name for i in prog.inputs if not i.parameter}
    if not states:
        return None
    decls, guard = ["int count"], robot_name.upper()
    restrict = f"{guard}_RESTRICT"  # restrict in C99, nothing for a C++ includer
    for a in f.args:
        if a.is_output:
            decls.append(f"{scalar} *{restrict} {a.name}")
        elif a.name in states:
            decls.append(f"const {scalar} *{restrict} {a.name}")
        else:
            decls.append(a.decl)

    def call(k: str) -> str:
        """The arguments of state ``k``: its rows of the state inputs and outputs."""
        return ", ".join(f"{a.name} + (long){k} * {a.size}"
                         if a.is_output or a.name in states else a.name for a in f.args)

    return dict(decl=", ".join(decls), call=call("k"), call_i=call("i"),
                states=sorted(states), lanes=f.extra["lanes"])


def render(inp: RenderInput) -> dict[str, str]:
    robot, scalar = inp.robot, inp.scalar
    env = environment(Path(__file__).parent)
    functions = [inp.function(BACKEND, b.program) for b in inp.built]
    batches = {f.name: _batch(b.program, f, scalar, robot.name)
               for b, f in zip(inp.built, functions)}
    double = scalar == "double"  # the numeric solvers are written in double
    # the vectorizable sin/cos kernel, for the functions that use it (-D<NAME>_VECTOR_TRIG=1)
    vector_trig = any(f.extra["trig_block"] for f in functions)
    single_trig = sorted({kind for f in functions for kind in f.extra["trig_single"]})
    # the per-lane kernel, for the across-state batches that use it (-D<NAME>_VECTOR_BATCH=1)
    lane_kernel = any(b and b["lanes"]["kernel"] for b in batches.values())
    ctx = dict(inp.common, functions=functions, batches=batches, vector_trig=vector_trig,
               lane_kernel=lane_kernel, single_trig=single_trig,
               ikm=_ikm(inp.ikm) if double else None,
               igm=_igm(inp.igm, robot) if double else None, ctc=_ctc(inp.ctc, scalar))
    return {f"{robot.name}.h": env.get_template("header.h.j2").render(**ctx),
            f"{robot.name}.c": env.get_template("source.c.j2").render(**ctx)}


def print_program(prog, robot, scalar: str):
    return printer.print_function(prog, robot.name, scalar)


BACKEND = Backend("c", "C (C99 header and source)", render, KEYWORDS, ("double", "float"),
                  print_program)
