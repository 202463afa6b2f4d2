"""URDF import, checked end to end against Pinocchio on the URDF itself; export round trip."""

from __future__ import annotations

import site
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from click.testing import CliRunner
from helpers.generated import import_module

from symgen import codegen, table
from symgen.cli import main
from symgen.writer import write_folder

ROOT = Path(__file__).resolve().parent.parent
MODELS = ("dgm", "jacobian", "idm", "inertia")


def _erd() -> Path | None:
    for base in site.getsitepackages():
        p = Path(base) / "cmeel.prefix" / "share" / "example-robot-data" / "robots"
        if p.is_dir():
            return p
    return None


ERD = _erd()
ARMS = {
    # name: (urdf relative to the robots folder, base, tip)
    "panda": ("panda_description/urdf/panda.urdf", None, "panda_hand_tcp"),
    "ur5": ("ur_description/urdf/ur5_robot.urdf", None, "tool0"),
}


def _import(urdf, base, tip, name, out: Path):
    args = ["import-urdf", str(urdf), "--name", name, "-o", str(out)]
    if base:
        args += ["--base", base]
    if tip:
        args += ["--tip", tip]
    res = CliRunner().invoke(main, args)
    assert res.exit_code == 0, res.output
    return table.load(out)


def _generate(robot, folder: Path):
    built = codegen.build_models(robot, MODELS)
    files = codegen.render(robot, built, ("python",), models=MODELS)
    write_folder(folder, files)
    return import_module(folder / f"{robot.name}.py", robot.name)


def _compare(urdf: Path, tip: str, robot, py, tmp_path):
    """Tool pose, tool Jacobian, inverse dynamics and inertia matrix against Pinocchio
    built from the URDF (joints off the chain locked at 0)."""
    import pinocchio as pin

    full = pin.buildModelFromUrdf(str(urdf))
    chain = {f.label for f in robot.frames}
    lock = [full.getJointId(n) for n in full.names[1:] if n not in chain]
    model = pin.buildReducedModel(full, lock, pin.neutral(full)) if lock else full
    assert [model.names[i] for i in range(1, model.njoints)] == [f.label for f in robot.frames]
    data = model.createData()
    fid = model.getFrameId(tip)
    Z = np.array(robot.Z, dtype=float)
    RZ = np.kron(np.eye(2), Z[:3, :3])
    fv = np.array([float(f.inertia["FV"]) for f in robot.frames])
    rng = np.random.default_rng(30)
    n = robot.dof
    def config(q):  # continuous joints are (cos q, sin q) in Pinocchio
        out = []
        for k in range(1, model.njoints):
            v = q[model.joints[k].idx_v]
            out += [np.cos(v), np.sin(v)] if model.joints[k].nq == 2 else [v]
        return np.array(out)

    for _ in range(50):
        q = rng.uniform(-np.pi, np.pi, n)
        qd, qdd = rng.uniform(-2, 2, n), rng.uniform(-3, 3, n)
        qp = config(q)
        pin.framesForwardKinematics(model, data, qp)
        np.testing.assert_allclose(py.dgm(q), data.oMf[fid].homogeneous, atol=1e-9)
        pin.computeJointJacobians(model, data, qp)
        Jref = pin.getFrameJacobian(model, data, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        np.testing.assert_allclose(RZ @ py.jacobian_tool(q), Jref, atol=1e-9)
        tau = pin.rnea(model, data, qp, qd, qdd) + fv * qd  # URDF damping -> FV
        np.testing.assert_allclose(py.idm(q, qd, qdd), tau, atol=1e-9 * max(1, np.abs(tau).max()))
        M = pin.crba(model, data, qp)
        M = np.triu(M) + np.triu(M, 1).T
        np.testing.assert_allclose(py.inertia(q), M, atol=1e-9)


@pytest.mark.skipif(ERD is None, reason="example-robot-data is not installed")
@pytest.mark.parametrize("arm", sorted(ARMS))
def test_imported_arm_matches_pinocchio(arm, tmp_path):
    rel, base, tip = ARMS[arm]
    urdf = ERD / rel
    robot = _import(urdf, base, tip, arm, tmp_path / f"{arm}.yaml")
    py = _generate(robot, tmp_path / arm)
    _compare(urdf, tip, robot, py, tmp_path)


def test_prismatic_chain_round_trip(tmp_path):
    """A table with a prismatic joint (Stanford arm, numeric inertia) exported to URDF and
    imported back gives the same tool pose, Jacobian, IDM and inertia as Pinocchio on that
    URDF; the imported table's models equal the original's."""
    import dataclasses

    from symgen.numeric import with_numeric_inertia

    src = with_numeric_inertia(table.load(ROOT / "robots" / "stanford.yaml"),
                               np.random.default_rng(31))
    # URDF has no rotor inertia: IA = 0 for the round trip
    src = dataclasses.replace(src, frames=tuple(
        dataclasses.replace(f, label=f"joint{f.j}", inertia={**f.inertia, "IA": sp.Integer(0)})
        for f in src.frames))
    from symgen import urdf as urdf_mod

    path = tmp_path / "stanford.urdf"
    urdf_mod.export(src, path)
    back = _import(path, None, "frame6", "stanford_rt", tmp_path / "stanford_rt.yaml")
    assert [f.sigma for f in back.frames] == [0, 0, 1, 0, 0, 0]
    py = _generate(back, tmp_path / "rt")
    _compare(path, "frame6", back, py, tmp_path)
    orig = _generate(src, tmp_path / "orig")
    rng = np.random.default_rng(32)
    for _ in range(20):
        q = rng.uniform(-1, 1, 6)
        qd, qdd = rng.uniform(-1, 1, 6), rng.uniform(-1, 1, 6)
        np.testing.assert_allclose(py.dgm(q), orig.dgm(q), atol=1e-9)
        np.testing.assert_allclose(py.idm(q, qd, qdd), orig.idm(q, qd, qdd), atol=1e-9)


def test_import_errors(tmp_path):
    bad = tmp_path / "float.urdf"
    bad.write_text('<robot name="r"><link name="a"/><link name="b"/>'
                   '<joint name="j" type="floating"><parent link="a"/><child link="b"/>'
                   '</joint></robot>')
    res = CliRunner().invoke(main, ["import-urdf", str(bad), "-o", str(tmp_path / "x.yaml")])
    assert res.exit_code == 2
    assert "joint j: type 'floating' cannot be modelled" in res.output
    assert not (tmp_path / "x.yaml").exists()
    noinertia = tmp_path / "noi.urdf"
    noinertia.write_text('<robot name="r"><link name="a"/><link name="b"/>'
                         '<joint name="j" type="revolute"><parent link="a"/><child link="b"/>'
                         '<axis xyz="0 0 1"/></joint></robot>')
    res = CliRunner().invoke(main, ["import-urdf", str(noinertia), "-o",
                                    str(tmp_path / "y.yaml")])
    assert res.exit_code == 2 and "link b: no <inertial>" in res.output
