"""symgen diff says only what it computed: a function that differs and cannot be evaluated
is 'not compared' (never 'equal'), --check fails on it; a function whose own text is the
same but that calls one that changed (ctc_step -> idm) is evaluated; IGM solutions are
compared as sets, revolute joints modulo 2 pi."""

from __future__ import annotations

import json

import numpy as np
from helpers.edges import EDGE_TABLES, ROOT, symgen_cli

from symgen.review.diff import _solution_sets

SCARA = ROOT / "robots" / "scara.yaml"


def _rewritten(tmp_path):
    """The SCARA with its constant D3 written as its number: every text changes, no model."""
    new = tmp_path / "scara.yaml"
    new.write_text(SCARA.read_text().replace("d: D3,", "d: 0.3,"))
    return new


def test_rewritten_models_equal_batches_not_compared_and_check_fails(tmp_path):
    new = _rewritten(tmp_path)
    res = symgen_cli("diff", SCARA, new, "--format", "json")
    assert res.rc == 0, res.text  # nothing changed in what was compared
    rep = json.loads(res.out)
    by = {f["name"]: f for f in rep["functions"]}
    assert by["dgm"]["status"] == "equal"
    assert by["dgm_batch"]["status"] == "not compared"
    assert "dgm_batch" in rep["not_compared"] and not rep["changed"]
    # the closed-form IGM: evaluated, its solution sets compared
    assert by["igm"]["status"] == "equal" and "solution sets" in by["igm"]["method"]
    # ctc_step's text is the same; idm's is not: evaluated, not 'unchanged'
    assert by["ctc_step"]["status"] == "equal"
    check = symgen_cli("diff", "--check", SCARA, new)
    assert check.rc == 1, check.text
    assert "not compared" in check.out and "functions not compared" in check.out


def test_a_new_length_changes_the_igm_solutions(tmp_path):
    """D2 of the SCARA: the IGM gives other solutions for the same pose. The poses are
    ones the old IGM solves (the DGM of a random q out of the prismatic joint's limits
    has no solution on either side: nothing learned from it)."""
    new = tmp_path / "scara.yaml"
    new.write_text(SCARA.read_text().replace("D2: 0.4", "D2: 0.45"))
    res = symgen_cli("diff", SCARA, new, "--format", "json")
    assert res.rc == 1, res.text
    by = {f["name"]: f for f in json.loads(res.out)["functions"]}
    assert by["igm"]["status"] == "changed", by["igm"]
    assert by["igm"]["max_rel_diff"] > 1e-3


def test_check_passes_when_nothing_differs(tmp_path):
    res = symgen_cli("diff", "--check", SCARA, SCARA)
    assert res.rc == 0, res.text
    assert "not compared" not in res.out


def test_iterative_igm_and_ctc_step_are_evaluated_when_what_they_call_changes(tmp_path):
    """r3skew has no closed form: its igm is the iterative solver around transforms and
    the Jacobian. A change of R3 changes them, not the igm's own C text."""
    text = (EDGE_TABLES / "r3skew.yaml").read_text()
    (tmp_path / "a.yaml").write_text(text)
    (tmp_path / "b.yaml").write_text(text.replace("R3: 0.07", "R3: 0.08"))
    res = symgen_cli("diff", "a.yaml", "b.yaml", "--format", "json", cwd=tmp_path)
    assert res.rc == 1, res.text
    by = {f["name"]: f for f in json.loads(res.out)["functions"]}
    assert by["igm"]["status"] == "changed", by["igm"]
    assert by["ctc_step"]["status"] == "changed", by["ctc_step"]


def test_solution_sets_ignore_order_and_turns():
    revolute = np.array([True, True, False])
    a = (np.array([[0.1, 3.0, 0.2], [0.4, -1.0, 0.3], [0, 0, 0]]), np.array([1, 1, 0]))
    b = (np.array([[0, 0, 0], [0.4 + 2 * np.pi, -1.0, 0.3], [0.1, 3.0 - 2 * np.pi, 0.2]]),
         np.array([0, 1, 1]))
    assert _solution_sets(a, b, revolute)[0]
    # a prismatic joint is not an angle
    c = (np.array([[0.1, 3.0, 0.2 + 2 * np.pi], [0.4, -1.0, 0.3]]), np.array([1, 1]))
    assert not _solution_sets(a, c, revolute)[0]
    # a solution at a singularity (2) is not the same answer as a regular one (1)
    d = (a[0], np.array([1, 2, 0]))
    assert not _solution_sets(a, d, revolute)[0]
    # one solution more
    e = (np.vstack([a[0], [[1.0, 1.0, 1.0]]]), np.array([1, 1, 0, 1]))
    assert not _solution_sets(a, e, revolute)[0]
