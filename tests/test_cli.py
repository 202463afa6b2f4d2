"""The command line: build, --check, show, atomic writes, exit codes."""

from __future__ import annotations

from pathlib import Path

import pytest
from click.testing import CliRunner

from symgen import writer
from symgen.cli import main

ROOT = Path(__file__).resolve().parent.parent
RX90 = str(ROOT / "robots" / "rx90.yaml")


def run(*args):
    return CliRunner().invoke(main, list(args), catch_exceptions=False)


def test_build_writes_folder_and_reports_ops(tmp_path):
    res = run("build", RX90, "-o", str(tmp_path))
    assert res.exit_code == 0, res.output
    assert sorted(p.name for p in (tmp_path / "rx90").iterdir()) == ["rx90.c", "rx90.h",
                                                                      "rx90.py"]
    assert "rx90_dgm" in res.output and "mul" in res.output


def test_lang_and_models_options(tmp_path):
    res = run("build", RX90, "-o", str(tmp_path), "--lang", "python", "--models", "dgm")
    assert res.exit_code == 0
    assert [p.name for p in (tmp_path / "rx90").iterdir()] == ["rx90.py"]
    text = (tmp_path / "rx90" / "rx90.py").read_text()
    assert "def dgm(" in text and "def transforms(" not in text


def test_unknown_model_is_exit_2(tmp_path):
    res = CliRunner().invoke(main, ["build", RX90, "-o", str(tmp_path), "--models", "dgmx"])
    assert res.exit_code == 2 and "unknown dgmx" in res.output


def test_float_option(tmp_path):
    run("build", RX90, "-o", str(tmp_path), "--float", "--lang", "c", "--models", "dgm")
    assert "const float q[6]" in (tmp_path / "rx90" / "rx90.h").read_text()
    assert "sinf(" in (tmp_path / "rx90" / "rx90.c").read_text()


def test_check_detects_stale_files(tmp_path):
    fast = ("--models", "dgm")
    run("build", RX90, "-o", str(tmp_path), *fast)
    assert run("build", "--check", RX90, "-o", str(tmp_path), *fast).exit_code == 0
    src = tmp_path / "rx90" / "rx90.c"
    src.write_text(src.read_text().replace("sin(q[0])", "sin(q[0] + 1)"))
    res = CliRunner().invoke(main, ["build", "--check", RX90, "-o", str(tmp_path), *fast])
    assert res.exit_code == 1
    assert "-    const double S1 = sin(q[0] + 1);" in res.output
    assert "+    const double S1 = sin(q[0]);" in res.output


def test_check_on_missing_folder_fails(tmp_path):
    res = CliRunner().invoke(main, ["build", "--check", RX90, "-o", str(tmp_path),
                                    "--models", "dgm"])
    assert res.exit_code == 1


def test_failed_write_leaves_previous_files(tmp_path, monkeypatch):
    run("build", RX90, "-o", str(tmp_path), "--models", "dgm")
    before = {p.name: p.read_text() for p in (tmp_path / "rx90").iterdir()}
    real_open = open
    calls = {"n": 0}

    def failing_open(path, *a, **k):
        if ".staging-" in str(path):
            calls["n"] += 1
            if calls["n"] == 2:
                raise OSError("disk full")
        return real_open(path, *a, **k)

    monkeypatch.setattr(writer, "open", failing_open, raising=False)
    with pytest.raises(OSError):
        writer.write_folder(tmp_path / "rx90", {"rx90.c": "x", "rx90.h": "y", "rx90.py": "z"})
    after = {p.name: p.read_text() for p in (tmp_path / "rx90").iterdir()}
    assert after == before
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]


def test_show_prints_table():
    res = run("show", RX90)
    assert res.exit_code == 0
    lines = res.output.splitlines()
    assert any(line.split() == ["4", "0", "-pi/2", "0", "q4", "RL4"] for line in lines)


def test_duplicate_robot_names_are_bad_input(tmp_path):
    res = CliRunner().invoke(main, ["build", RX90, RX90, "-o", str(tmp_path)])
    assert res.exit_code == 2 and "also used by" in res.output
    assert not (tmp_path / "rx90").exists()


def test_igm_prints_the_solution_like_eq_18():
    res = run("igm", RX90)
    assert res.exit_code == 0
    out = res.output
    assert "8 branches" in out
    assert "q1: type 2 (2 solutions), from 1T0 U0 = 1T6, element (2,4)" in out
    assert "X2 = -2*D3*Pz" in out and "Y2 = -2*D3*U1_14" in out
    assert "U1_14 = C1*Px + Py*S1" in out  # B1 of eq. [18.2]
    assert "q6 = atan2(-U5_12, U5_11)" in out


def test_igm_without_closed_form_is_exit_1_and_says_why():
    res = run("igm", str(ROOT / "robots" / "panda.yaml"))
    assert res.exit_code == 1
    assert "No closed form: Paul's method stalled: fixed q7; solved q4" in res.output
    assert "iterative" in res.output


def test_igm_options_override_the_table():
    lwr = str(ROOT / "robots" / "lwr4.yaml")
    res = run("igm", lwr, "--fixed", "1")
    assert res.exit_code == 0 and "Fixed (inputs, from q_current): q1" in res.output
    res = run("igm", lwr, "--fixed", "4")  # the elbow fixes |P|: no closed form
    assert res.exit_code == 1 and "fixed q4" in res.output
    bad = run("igm", lwr, "--fixed", "9")
    assert bad.exit_code == 2 and "--fixed: frame 9 is not a joint" in bad.output
    bad = run("igm", lwr, "--task", "Px,Qz")
    assert bad.exit_code == 2 and "unknown pose element 'Qz'" in bad.output
