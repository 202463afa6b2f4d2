"""C++17: a header-only ``<name>.hpp``, every straight-line model a function template on
its scalar type in ``namespace <name>`` (the numeric solvers ikm, igm and ctc_step are the
C header's)."""

from __future__ import annotations

from pathlib import Path

from .. import Backend, RenderInput, environment
from ..c import KEYWORDS as C_KEYWORDS
from . import printer

KEYWORDS = C_KEYWORDS | frozenset(
    "alignas alignof and and_eq asm bitand bitor bool catch char16_t char32_t class compl "
    "constexpr const_cast decltype delete dynamic_cast explicit export false friend mutable "
    "namespace new noexcept not not_eq nullptr operator or or_eq private protected public "
    "reinterpret_cast static_assert static_cast template this thread_local throw true try "
    "typeid typename using virtual wchar_t xor xor_eq std".split())


def render(inp: RenderInput) -> dict[str, str]:
    env = environment(Path(__file__).parent)
    functions = [inp.function(BACKEND, b.program) for b in inp.built]
    return {f"{inp.robot.name}.hpp": env.get_template("header.hpp.j2").render(
        **inp.common, functions=functions)}


def print_program(prog, robot, scalar: str):
    return printer.print_function(prog)


BACKEND = Backend("cpp", "C++17 header-only, templated on the scalar type", render, KEYWORDS,
                  print_program=print_program)
