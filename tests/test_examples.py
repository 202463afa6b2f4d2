"""The examples of the README run: the C controller loop on the committed generated code
(strict C99, gcc and clang), the Python script, and the Python API."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from helpers.generated import CFLAGS, compilers

import symgen

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.parametrize("cc", compilers())
def test_c_controller_example(cc, tmp_path):
    exe = tmp_path / "controller"
    subprocess.run([cc, *CFLAGS, "-I", str(ROOT / "generated" / "panda"),
                    str(ROOT / "examples" / "controller.c"),
                    str(ROOT / "generated" / "panda" / "panda.c"), "-lm", "-o", str(exe)],
                   check=True)
    out = subprocess.run([str(exe)], capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr
    err = float(out.stdout.split(":")[1].split()[0])
    assert 0 < err < 1e-2


def test_python_example():
    out = subprocess.run([sys.executable, str(ROOT / "examples" / "use_generated.py")],
                         capture_output=True, text=True, check=True)
    assert "tool position (m):" in out.stdout and "dgm program:" in out.stdout


def test_python_api_round_trip(tmp_path):
    robot = symgen.load(ROOT / "robots" / "scara.yaml")
    assert isinstance(robot, symgen.Robot) and robot.dof == 4
    built = symgen.build(robot, ["dgm", "jacobian"])
    progs = symgen.programs(built)
    assert set(progs) >= {"dgm", "jacobian"} and isinstance(progs["dgm"], symgen.Program)
    files = symgen.render(robot, built, ["python"], models=["dgm", "jacobian"])
    symgen.write(tmp_path / "scara", files)
    mod = symgen.generated_module("scara", tmp_path)
    T = mod.dgm([0.1, 0.2, 0.05, 0.3])
    assert np.allclose(T[:3, :3] @ T[:3, :3].T, np.eye(3))
    with pytest.raises(symgen.TableError) as exc:
        symgen.loads("name: r\nframes:\n  - {sigma: 5}\n", "t.yaml")
    assert exc.value.problems[0].line == 3
    (tmp_path / "scara" / "mine.txt").write_text("keep")
    with pytest.raises(symgen.OutputError):
        symgen.write(tmp_path / "scara", files)


def test_package_ships_py_typed():
    text = (ROOT / "pyproject.toml").read_text()
    assert '"symgen" = ["py.typed"]' in text
    assert (ROOT / "symgen" / "py.typed").is_file()


def test_ilqr_reaching_example(tmp_path):
    """examples/ilqr_reaching.py, small: its models generated into tmp_path, a horizon of
    30 steps and 4 iterations, no plot; every accepted iteration lowers the cost."""
    sys.path.insert(0, str(ROOT / "examples"))
    try:
        import ilqr_reaching
    finally:
        sys.path.pop(0)
    costs = ilqr_reaching.main(["--iterations", "4", "--horizon", "30", "--out",
                                str(tmp_path)])
    assert len(costs) >= 3
    assert np.all(np.diff(costs) < 0)
    assert costs[-1] < 0.2 * costs[0]
