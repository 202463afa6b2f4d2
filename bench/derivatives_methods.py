"""Operation counts of the ways to dtau/dq and dtau/dqd (symgen/models/derivatives.py),
after the full optimization, against the IDM's: what ``passes.cheapest`` chooses from.

    python bench/derivatives_methods.py [robots/rx90.yaml ...] [--numeric]

- ``recursion``: the differentiated Newton-Euler recursion in local frames (composite
  inertias, momenta and inertia rates of the subtrees);
- ``forward``: forward-mode differentiation of the Newton-Euler program in the 2n
  directions, with CSE across them;
- ``rec q + 2C``: the recursion's dtau/dq, and dtau/dqd = 2 C(q, qd) + diag(FV) with C the
  Christoffel Coriolis matrix (``coriolis``, from A(q)'s derivatives) or the Newton-Euler
  one (``coriolis_from_newton_euler``), inlined in the same program.

``--numeric``: the robots as the benchmark times them (random consistent inertia where
the table is symbolic, no friction: ``builds.numeric_robot``). Every row's programs are
checked equal on random inputs before they are counted."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "bench"))

import symgen  # noqa: E402
from symgen.codegen.build import python_functions  # noqa: E402
from symgen.models import derivatives as D  # noqa: E402
from symgen.models import dynamics  # noqa: E402
from symgen.models.base_parameters import compute  # noqa: E402
from symgen.symbolic import passes  # noqa: E402
from symgen.symbolic.opcount import count_program  # noqa: E402

DEFAULT = ("rx90", "puma560", "ur5", "lwr4", "panda", "stanford", "tree5", "solo12")


def with_coriolis(robot, base, gyro, form: str):
    """The recursion's dtau/dq with dtau/dqd = 2 C + diag(FV), C of ``form``."""
    prog = D.idm_derivatives(robot, "recursion", gyro, base)
    n = robot.dof
    sub = (dynamics.coriolis(robot, base) if form == "christoffel" else
           dynamics.coriolis_from_newton_euler(robot, gyro, base))
    C = D.inline(prog, sub, list(sub.outputs[0].exprs))
    fv = [base.slots[f.j]["FV"] for f in robot.joints]
    out = prog.outputs[1]
    out.exprs = [2 * C[r * n + c] + (fv[r] if r == c else 0) for r in range(n)
                 for c in range(n)]
    prog.name = f"idm_derivatives_{form}"
    return prog


def row(robot):
    base = compute(robot)
    gyro, idm = dynamics.best_idm(robot, base)
    progs, seconds = {}, {}
    builders = {
        "recursion": lambda: D.idm_derivatives(robot, "recursion", gyro, base),
        "forward": lambda: D.idm_derivatives(robot, "forward", gyro, base),
        "rec q + 2C (Christoffel)": lambda: with_coriolis(robot, base, gyro, "christoffel"),
        "rec q + 2C (Newton-Euler)": lambda: with_coriolis(robot, base, gyro, "ne"),
    }
    for label, build in builders.items():
        t0 = time.perf_counter()
        p = passes.optimize(build())
        p.name = "m" + str(len(progs))
        progs[label] = p
        seconds[label] = time.perf_counter() - t0
    # the same matrices (random inputs; parameters and geometry at 0.5)
    ns = python_functions(robot, list(progs.values()))
    rng = np.random.default_rng(0)
    first = next(iter(progs.values()))
    args = [rng.uniform(0.2, 0.9, len(i.symbols)) for i in first.inputs]
    outs = [np.concatenate([np.ravel(x) for x in ns[p.name](*args)]) for p in progs.values()]
    for o in outs[1:]:
        np.testing.assert_allclose(o, outs[0], rtol=1e-9, atol=1e-9 * np.abs(outs[0]).max())
    ops = {k: count_program(p) for k, p in progs.items()}
    return count_program(idm), gyro, ops, seconds


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("robots", nargs="*")
    ap.add_argument("--numeric", action="store_true")
    args = ap.parse_args()
    paths = [Path(p) for p in args.robots] or [ROOT / "robots" / f"{r}.yaml" for r in DEFAULT]
    header = None
    for path in paths:
        if args.numeric:
            from derivatives_bench import bench_robot

            robot = bench_robot(path)
        else:
            robot = symgen.load(path)
        idm, gyro, ops, seconds = row(robot)
        if header is None:
            header = list(ops)
            print("| robot | n | IDM (mul/add) | " + " | ".join(header) + " |")
            print("|---|---:|---:|" + "---:|" * len(header))
        cells = []
        best = min(ops.values(), key=lambda o: (o.total, o.mul))
        for k in header:
            o = ops[k]
            cell = f"{o.mul}/{o.add} ({o.total / idm.total:.1f}x, {seconds[k]:.1f} s)"
            cells.append(f"**{cell}**" if o is best else cell)
        print(f"| {robot.name} | {robot.dof} | {idm.mul}/{idm.add} | " + " | ".join(cells)
              + " |", flush=True)


if __name__ == "__main__":
    main()
