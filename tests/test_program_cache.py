"""A program's expression -> name cache after the optimization passes: ``assign`` and
``differentiate.derivatives`` on an optimized program must only hand back names that the
program still defines (the passes drop and merge names; the cache was the build's)."""

from __future__ import annotations

import numpy as np
import sympy as sp

import symgen
from symgen.codegen.build import python_functions
from symgen.symbolic import passes
from symgen.symbolic.differentiate import derivatives
from symgen.symbolic.program import Program


def _undefined(prog: Program) -> set[sp.Symbol]:
    """Symbols read before any assignment defines them (inputs and constants aside)."""
    known = prog.input_symbols() | set(prog.constants)
    missing = set()
    for s, e in prog.assignments:
        missing |= e.free_symbols - known
        known.add(s)
    for o in prog.outputs:
        for e in o.exprs:
            missing |= e.free_symbols - known
    return missing


def test_assign_after_the_passes_never_returns_a_removed_name():
    x, y = sp.symbols("x y", real=True)
    prog = Program(name="f", doc="")
    prog.add_input("u", [x, y], "")
    a = prog.assign("a", x * y)  # no output needs it: dead code
    b = prog.assign("b", sp.sin(x) + x)
    c = prog.assign("c", x + y)
    t = prog.assign("t", c + 0 * a)  # c itself (trivial: no name of its own)
    d = prog.assign("d", b * t)
    prog.add_output("out", (2,), [d, t], "")
    opt = passes.optimize(prog)
    assert a not in {s for s, _ in opt.assignments}, "the test needs a removed name"
    again = opt.assign("again", x * y)
    assert again != a
    assert again in {s for s, _ in opt.assignments}
    assert opt.assign("same", x + y) in {s for s, _ in opt.assignments}
    opt.add_output("more", (1,), [again * opt.assign("e", sp.sin(x * y) + x)], "")
    assert not _undefined(opt)


def test_derivatives_of_an_optimized_idm():
    """Forward-mode derivatives of the PUMA 560's optimized IDM (the build's program, as a
    user gets it from symgen.programs): every name defined, and dtau/dq equal to central
    differences of the IDM itself."""
    robot = symgen.load("robots/puma560.yaml")
    built = symgen.build(robot, ["idm"])
    idm = symgen.programs(built)["idm"]
    prog = idm.copy()
    x = {i.name: list(i.symbols) for i in prog.inputs}
    (d,) = derivatives(prog, x["q"])
    n = robot.dof
    prog.outputs = []
    prog.add_output("D", (n, n), [e for row in d for e in row], "")
    prog.name = "idm_dq"
    assert not _undefined(prog)
    ns = python_functions(robot, [passes.optimize(prog), idm])
    rng = np.random.default_rng(4)
    q, qd, qdd = (rng.uniform(-1, 1, n) for _ in range(3))
    qd = np.where(np.abs(qd) < 0.2, 0.5, qd)  # away from sign(qd)'s jump
    got = np.asarray(ns["idm_dq"](q, qd, qdd)).reshape(n, n)
    h = 1e-6
    fd = np.array([(np.asarray(ns["idm"](q + h * e, qd, qdd))
                    - np.asarray(ns["idm"](q - h * e, qd, qdd))) / (2 * h)
                   for e in np.eye(n)]).T
    np.testing.assert_allclose(got, fd, atol=1e-6 * (1 + np.abs(fd).max()))
