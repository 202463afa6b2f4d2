"""Singular configurations (course section 1.3.1.4) for square and non-square Jacobians:
every set reported singular is one where the Jacobian loses rank, and no singular
configuration found on the zero set of a factor is left out of the reported sets.

Reference: the 6 x n geometric Jacobian built by numpy from the table's elementary
transforms (tests/helpers/edges.py), its rank by SVD; points on a set found by scipy's
least squares from random starts. The reported equations are read by name (Sj, Cjk: sine
and cosine of theta_j, of theta_j + theta_k; the table's constants and lengths)."""

from __future__ import annotations

import re

import numpy as np
import pytest
import sympy as sp
from helpers.edges import EDGE_TABLES, ROOT, jacobian_numpy, symgen_cli, values_of

import symgen
from symgen.review.report import singular_blocks
from symgen.review.report_math import latex_equation, mathml_equation
from symgen.review.singularities import analyse

TABLES = {name: ROOT / "robots" / name for name in (
    "rx90.yaml", "puma560.yaml", "stanford.yaml", "ur5.yaml", "lwr4.yaml", "planar3r.yaml",
    "scara.yaml")}
TABLES.update({name: EDGE_TABLES / name for name in ("rrp.yaml", "scara_tool.yaml")})


def _numeric(robot, exprs, names):
    """numpy functions of q for the analysis' expressions: Sjk, Cjk as the analysis says
    they are defined (``names``: sin and cos of sums of joint variables, checked here to be
    that), the table's constants and lengths at their values."""
    by_name = {s.name: s for s in robot.q}
    by_name.update({s.name: v for s, v in values_of(robot).items()})
    subs = {}
    for s in set().union(*(sp.sympify(e).free_symbols for e in exprs)):
        if s.name in names:
            m = re.fullmatch(r"([SC])(\d+)", s.name)
            angle = sum(sp.Symbol(f"q{c}", real=True) for c in m.group(2))
            want = sp.sin(angle) if m.group(1) == "S" else sp.cos(angle)
            assert names[s.name] == want, (s.name, names[s.name])
            subs[s] = want
        else:
            assert s.name in by_name, f"unknown name {s.name}"
            subs[s] = by_name[s.name]
    return sp.lambdify([list(robot.q)], [sp.sympify(e).xreplace(subs) for e in exprs],
                       "numpy")


def _points(robot, f, rng, want=3, tries=40):
    from scipy.optimize import least_squares

    out = []
    for _ in range(tries):
        sol = least_squares(lambda q: np.atleast_1d(np.array(f(q), dtype=float)),
                            rng.uniform(-2, 2, robot.dof), xtol=1e-15, ftol=1e-15,
                            gtol=1e-15)
        if np.max(np.abs(sol.fun)) < 1e-10:
            out.append(sol.x)
            if len(out) >= want:
                break
    return out


def _drops(robot, q) -> bool:
    s = np.linalg.svd(jacobian_numpy(robot, q), compute_uv=False)
    return int(np.sum(s > 1e-7 * s[0])) < min(6, robot.dof)


@pytest.mark.parametrize("name", list(TABLES))
def test_reported_sets_are_singular_and_none_is_missed(name):
    robot = symgen.load(TABLES[name])
    s = analyse(robot)
    assert not s.unfactored
    rng = np.random.default_rng(11)
    for eqs in s.sets:
        pts = _points(robot, _numeric(robot, eqs, s.names), rng)
        assert pts, f"{eqs}: no configuration found"
        assert all(_drops(robot, q) for q in pts), f"{eqs}: J keeps full rank"
    sets = [_numeric(robot, eqs, s.names) for eqs in s.sets]
    for factor in s.factors:
        for q in _points(robot, _numeric(robot, [factor], s.names), rng, want=4):
            if _drops(robot, q):
                assert any(np.max(np.abs(f(q))) < 1e-6 for f in sets), (
                    f"J loses rank at q = {np.round(q, 4).tolist()} ({factor} = 0), on no "
                    f"reported set")


def test_rrp_arm_is_never_singular_and_says_why():
    """The RRP arm of issue 28: its 6 x 3 Jacobian keeps rank 3 (the two revolute axes
    are never parallel, the prismatic axis moves the point): the choice of one factor of
    each minor needs C2 = S2 = 0."""
    robot = symgen.load(EDGE_TABLES / "rrp.yaml")
    s = analyse(robot)
    assert not s.square and s.sets == []
    assert any("Groebner" in why for _, why in s.rejected)
    rng = np.random.default_rng(2)
    assert not any(_drops(robot, rng.uniform(-3, 3, 3)) for _ in range(200))
    res = symgen_cli("singularities", EDGE_TABLES / "rrp.yaml")
    assert res.rc == 0, res.text
    assert "3x3 minors of 1J3" in res.out and "never" in res.out
    assert "det(" not in res.out


def test_lwr4_sets_are_intersections():
    """The LWR4 (7 joints, 6 x 7 J): singular where every 6 x 6 minor vanishes, that is on
    S4 = 0 (the elbow), and on sets of two equations (each alone leaves J of rank 6)."""
    robot = symgen.load(ROOT / "robots" / "lwr4.yaml")
    s = analyse(robot)
    names = {tuple(sorted(map(str, eqs))) for eqs in s.sets}
    assert ("S4",) in names
    assert any(len(k) == 2 for k in names)
    assert s.conditions == [sp.Symbol("S4")]


def test_report_writes_sets_of_equations_in_every_format():
    robot = symgen.load(ROOT / "robots" / "lwr4.yaml")
    blocks = singular_blocks(robot)
    sets = [e for b in blocks if b.kind == "equations" for e in b.equations
            if isinstance(e[1], tuple) and len(e[1]) > 1]
    assert sets
    tex = latex_equation(*sets[0])
    assert tex.startswith("0 = ") and r",\quad " in tex
    assert mathml_equation(*sets[0]).count("<mo separator") == len(sets[0][1]) - 1
