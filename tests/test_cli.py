"""The command line: build, --check, show, atomic writes, exit codes."""

from __future__ import annotations

from pathlib import Path

import pytest
from click.testing import CliRunner

from symgen.cli import main
from symgen.codegen import writer

ROOT = Path(__file__).resolve().parent.parent
RX90 = str(ROOT / "robots" / "rx90.yaml")


def run(*args):
    return CliRunner().invoke(main, list(args), catch_exceptions=False)


def test_build_writes_folder_and_reports_ops(tmp_path):
    res = run("build", RX90, "-o", str(tmp_path))
    assert res.exit_code == 0, res.output
    assert sorted(p.name for p in (tmp_path / "rx90").iterdir()) == [
        ".symgen-manifest", "rx90.c", "rx90.h", "rx90.py", "rx90_compiled.py"]
    assert "rx90_dgm" in res.output and "mul" in res.output


def test_lang_and_models_options(tmp_path):
    res = run("build", RX90, "-o", str(tmp_path), "--lang", "python", "--models", "dgm")
    assert res.exit_code == 0
    assert sorted(p.name for p in (tmp_path / "rx90").iterdir()) == [".symgen-manifest",
                                                                      "rx90.py"]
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


def test_igm_without_closed_form_is_exit_0_and_says_why():
    """No closed form is an answer, not an error: the generated igm is the iterative one
    (exit 0; it was 1 before, which scripts read as a failure)."""
    res = run("igm", str(ROOT / "robots" / "panda.yaml"))
    assert res.exit_code == 0
    assert "No closed form: Paul's method stalled: fixed q7; solved q4" in res.output
    assert "iterative" in res.output


def test_igm_options_override_the_table():
    lwr = str(ROOT / "robots" / "lwr4.yaml")
    res = run("igm", lwr, "--fixed", "1")
    assert res.exit_code == 0 and "Fixed (inputs, from q_current): q1" in res.output
    res = run("igm", lwr, "--fixed", "4")  # the elbow fixes |P|: no closed form (exit 0)
    assert res.exit_code == 0 and "fixed q4" in res.output and "iterative" in res.output
    bad = run("igm", lwr, "--fixed", "9")
    assert bad.exit_code == 2 and "--fixed: frame 9 is not a joint" in bad.output
    bad = run("igm", lwr, "--task", "Px,Qz")
    assert bad.exit_code == 2 and "unknown pose element 'Qz'" in bad.output


# --- data safety: symgen replaces only what it wrote; file-system errors are one line ---

FAST = ("--models", "dgm", "--lang", "c")


def test_build_refuses_a_folder_with_user_files_and_touches_nothing(tmp_path):
    user = tmp_path / "rx90"
    (user / "src").mkdir(parents=True)
    (user / "src" / "main.cpp").write_text("int main() { return 0; }\n")
    (user / "CMakeLists.txt").write_text("project(controller)\n")
    res = CliRunner().invoke(main, ["build", RX90, "-o", str(tmp_path), *FAST])
    assert res.exit_code == 2
    assert "holds files symgen did not write (CMakeLists.txt, src/)" in res.output
    assert "--force" in res.output and "Traceback" not in res.output
    assert (user / "src" / "main.cpp").read_text() == "int main() { return 0; }\n"
    assert sorted(p.name for p in user.iterdir()) == ["CMakeLists.txt", "src"]
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]


def test_build_force_replaces_the_whole_folder(tmp_path):
    (tmp_path / "rx90").mkdir()
    (tmp_path / "rx90" / "notes.txt").write_text("mine")
    res = run("build", RX90, "-o", str(tmp_path), *FAST, "--force")
    assert res.exit_code == 0, res.output
    assert sorted(p.name for p in (tmp_path / "rx90").iterdir()) == [
        ".symgen-manifest", "rx90.c", "rx90.h"]


def test_build_refuses_a_generated_file_edited_by_hand(tmp_path):
    run("build", RX90, "-o", str(tmp_path), *FAST)
    src = tmp_path / "rx90" / "rx90.c"
    src.write_text(src.read_text() + "/* my fix */\n")
    res = CliRunner().invoke(main, ["build", RX90, "-o", str(tmp_path), *FAST])
    assert res.exit_code == 2
    assert "rx90.c (edited since symgen wrote it)" in res.output
    assert src.read_text().endswith("/* my fix */\n")


def test_rebuild_over_own_files_and_bytecode_cache(tmp_path):
    run("build", RX90, "-o", str(tmp_path), "--models", "dgm")
    cache = tmp_path / "rx90" / "__pycache__"
    cache.mkdir()
    (cache / "rx90.cpython-311.pyc").write_bytes(b"\0")
    res = run("build", RX90, "-o", str(tmp_path), "--models", "dgm")
    assert res.exit_code == 0, res.output
    manifest = (tmp_path / "rx90" / ".symgen-manifest").read_text()
    assert "  rx90.c\n" in manifest and "  rx90.py\n" in manifest


def test_folder_written_before_manifests_is_recognized_by_its_banner(tmp_path):
    run("build", RX90, "-o", str(tmp_path), *FAST)
    (tmp_path / "rx90" / ".symgen-manifest").unlink()
    assert run("build", RX90, "-o", str(tmp_path), *FAST).exit_code == 0
    (tmp_path / "rx90" / ".symgen-manifest").unlink()
    (tmp_path / "rx90" / "plain.c").write_text("int x;\n")
    res = CliRunner().invoke(main, ["build", RX90, "-o", str(tmp_path), *FAST])
    assert res.exit_code == 2 and "(plain.c)" in res.output


def test_several_tables_write_nothing_when_one_folder_is_refused(tmp_path):
    scara = str(ROOT / "robots" / "scara.yaml")
    (tmp_path / "scara").mkdir()
    (tmp_path / "scara" / "keep.txt").write_text("mine")
    res = CliRunner().invoke(main, ["build", RX90, scara, "-o", str(tmp_path), *FAST])
    assert res.exit_code == 2
    assert not (tmp_path / "rx90").exists()


@pytest.mark.parametrize("where", ["proc", "under_a_file"])
def test_unwritable_output_is_one_line_and_exit_2(tmp_path, where):
    if where == "proc":
        out = "/proc/symgen-test"
    else:
        (tmp_path / "plain").write_text("x")
        out = str(tmp_path / "plain" / "sub")
    res = CliRunner().invoke(main, ["build", RX90, "-o", out, *FAST, "-q"])
    assert res.exit_code == 2, res.output
    lines = res.output.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("symgen: ") and out in lines[0]
    assert res.exception is None or isinstance(res.exception, SystemExit)


def test_file_name_too_long_is_one_line_and_exit_2(tmp_path):
    text = Path(RX90).read_text().replace("name: rx90", "name: r" + "x" * 299)
    t = tmp_path / "long.yaml"
    t.write_text(text)
    res = CliRunner().invoke(main, ["build", str(t), "-o", str(tmp_path / "out"), *FAST, "-q"])
    assert res.exit_code == 2, res.output
    assert "File name too long" in res.output and "Traceback" not in res.output
    out = tmp_path / "out"
    assert not out.exists() or not any(out.iterdir())


def test_import_urdf_to_unwritable_path_is_exit_2(tmp_path):
    exported = tmp_path / "s.urdf"
    assert run("export-urdf", str(ROOT / "robots" / "ur5.yaml"), "-o", str(exported)
               ).exit_code == 0
    res = CliRunner().invoke(main, ["import-urdf", str(exported), "-o", "/proc/x/s.yaml"])
    assert res.exit_code == 2
    assert "symgen: /proc/x/s.yaml: No such file or directory" in res.output.splitlines()


# --- simulate: says what it assumes, refuses a singular start, leaves nothing behind ---

def test_simulate_says_what_it_assumes_and_cleans_up(tmp_path, monkeypatch):
    import tempfile

    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path / "tmp"))
    (tmp_path / "tmp").mkdir()
    planar = str(ROOT / "robots" / "planar3r.yaml")
    values = tmp_path / "v.yaml"
    values.write_text("L1: 0.4\nL2: 0.3\nM1: 2.0\n")
    res = CliRunner().invoke(main, ["simulate", planar, "--law", "pid", "--values",
                                    str(values), "-o", str(tmp_path / "out")])
    assert res.exit_code == 0, res.output
    assert "note: symbolic lengths set to 0.5 m: L3; give them with --values" in res.output
    assert "random physically consistent values (seed 0): M2, M3," in res.output
    assert "note: symbolic friction (FS, FV) set to 0" in res.output
    assert (tmp_path / "out" / "planar3r_pid_quintic.csv").is_file()
    assert list((tmp_path / "tmp").iterdir()) == []  # no symgen-sim-* folder left
    bad = tmp_path / "bad.yaml"
    bad.write_text("L9: 0.4\n")
    res = CliRunner().invoke(main, ["simulate", planar, "--values", str(bad), "-o",
                                    str(tmp_path / "out")])
    assert res.exit_code == 2
    assert f"{bad}:1:1: L9: not a symbolic length, inertial parameter" in res.output


def test_simulate_refuses_a_singular_start_of_a_line(tmp_path):
    res = CliRunner().invoke(main, ["simulate", RX90, "--trajectory", "line", "-o",
                                    str(tmp_path / "out")])
    assert res.exit_code == 2
    assert "--from: the start q = 0,0,0,0,0,0 is a singular configuration" in res.output
    assert not (tmp_path / "out").exists()


def test_simulate_without_matplotlib_says_no_png(tmp_path, monkeypatch):
    import builtins

    real_import = builtins.__import__

    def no_mpl(name, *a, **k):
        if name == "matplotlib" or name.startswith("matplotlib."):
            raise ImportError(name)
        return real_import(name, *a, **k)

    monkeypatch.setattr(builtins, "__import__", no_mpl)
    res = CliRunner().invoke(main, ["simulate", str(ROOT / "robots" / "planar3r.yaml"),
                                    "--law", "pid", "-o", str(tmp_path / "out")])
    assert res.exit_code == 0, res.output
    assert "note: no PNG written: matplotlib is not installed" in res.output
    assert sorted(p.suffix for p in (tmp_path / "out").iterdir()
                  if p.name != ".symgen-manifest") == [".csv"]  # the manifest lists it


def test_simulate_output_error_is_one_line(tmp_path):
    (tmp_path / "file").write_text("x")
    res = CliRunner().invoke(main, ["simulate", str(ROOT / "robots" / "planar3r.yaml"),
                                    "--law", "pid", "-o", str(tmp_path / "file" / "out")])
    assert res.exit_code == 2 and "symgen: " in res.output and "Traceback" not in res.output


def test_python_dash_m_symgen():
    import subprocess
    import sys

    out = subprocess.run([sys.executable, "-m", "symgen", "--version"], capture_output=True,
                         text=True, check=True)
    assert out.stdout.startswith("symgen, version ")


def test_build_summary_lists_every_generated_function(tmp_path):
    res = run("build", RX90, "-o", str(tmp_path))
    assert res.exit_code == 0
    header = (tmp_path / "rx90" / "rx90.h").read_text()
    import re

    declared = sorted(set(re.findall(r"^(?:void|int) (rx90_\w+)\(", header, re.M)))
    listed = sorted(set(re.findall(r"^  (rx90_\w+) ", res.output, re.M)))
    assert declared == listed
    assert "rx90_igm" in listed and "rx90_ikm" in listed and "rx90_ctc_step" in listed


def test_build_jobs_gives_the_same_files(tmp_path):
    scara = str(ROOT / "robots" / "scara.yaml")
    planar = str(ROOT / "robots" / "planar3r.yaml")
    assert run("build", scara, planar, "-o", str(tmp_path / "a"), "-q").exit_code == 0
    assert run("build", scara, planar, "-o", str(tmp_path / "b"), "-q", "-j", "2"
               ).exit_code == 0
    for name in ("scara", "planar3r"):
        for f in (tmp_path / "a" / name).iterdir():
            assert f.read_bytes() == (tmp_path / "b" / name / f.name).read_bytes()


def test_show_prints_limits_and_inertia():
    res = run("show", str(ROOT / "robots" / "ur5.yaml"))
    out = res.output
    assert "3  0      0      0.425    q3       0" in out  # 0.425, not 0.425000000000000
    assert "joint limits (rad or m)" in out and "-3.14159265359  3.14159265359  3.15" in out
    assert "inertial parameters (about O_j, in frame j" in out and "8.393" in out
