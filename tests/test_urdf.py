"""URDF import, checked end to end against Pinocchio on the URDF itself; export round trip."""

from __future__ import annotations

import re
import site
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from click.testing import CliRunner
from helpers.generated import import_module

from symgen.cli import main
from symgen.codegen import build as codegen
from symgen.codegen.writer import write_folder
from symgen.description import table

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


def _import(urdf, base, tip, name, out: Path, *extra):
    args = ["import-urdf", str(urdf), "--name", name, "-o", str(out), *extra]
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


def _compare(urdf: Path, tip: str, robot, py, tmp_path, base: str | None = None,
             atol: float = 1e-9, gravity=None):
    """Tool pose, tool Jacobian, inverse dynamics and inertia matrix against Pinocchio
    built from the URDF (joints off the chain locked at 0). Poses and Jacobians are in the
    base link's frame; gravity is Pinocchio's, in the URDF's root link."""
    import pinocchio as pin

    full = pin.buildModelFromUrdf(str(urdf))
    if gravity is not None:
        full.gravity.linear = np.asarray(gravity, dtype=float)
    chain = {f.label for f in robot.frames}
    lock = [full.getJointId(n) for n in full.names[1:] if n not in chain]
    model = pin.buildReducedModel(full, lock, pin.neutral(full)) if lock else full
    assert [model.names[i] for i in range(1, model.njoints)] == [f.label for f in robot.frames]
    data = model.createData()
    fid = model.getFrameId(tip)
    bid = model.getFrameId(base) if base else None
    Z = np.array(robot.Z, dtype=float)
    RZ = np.kron(np.eye(2), Z[:3, :3])
    fv = np.array([float(f.inertia["FV"]) for f in robot.frames])
    fs = np.array([float(f.inertia["FS"]) for f in robot.frames])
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
        B = data.oMf[bid].homogeneous if bid is not None else np.eye(4)
        np.testing.assert_allclose(py.dgm(q), np.linalg.inv(B) @ data.oMf[fid].homogeneous,
                                   atol=atol)
        pin.computeJointJacobians(model, data, qp)
        Jref = pin.getFrameJacobian(model, data, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        Jref = np.kron(np.eye(2), B[:3, :3].T) @ Jref
        np.testing.assert_allclose(RZ @ py.jacobian_tool(q), Jref, atol=atol)
        # URDF damping -> FV, friction -> FS
        tau = pin.rnea(model, data, qp, qd, qdd) + fv * qd + fs * np.sign(qd)
        np.testing.assert_allclose(py.idm(q, qd, qdd), tau,
                                   atol=atol * max(1, np.abs(tau).max()))
        M = pin.crba(model, data, qp)
        M = np.triu(M) + np.triu(M, 1).T
        np.testing.assert_allclose(py.inertia(q), M, atol=atol)


@pytest.mark.skipif(ERD is None, reason="example-robot-data is not installed")
@pytest.mark.parametrize("arm", sorted(ARMS))
def test_imported_arm_matches_pinocchio(arm, tmp_path):
    rel, base, tip = ARMS[arm]
    urdf = ERD / rel
    robot = _import(urdf, base, tip, arm, tmp_path / f"{arm}.yaml")
    py = _generate(robot, tmp_path / arm)
    _compare(urdf, tip, robot, py, tmp_path)


@pytest.mark.skipif(ERD is None, reason="example-robot-data is not installed")
def test_vector_batches_of_an_imported_arm_match_pinocchio(tmp_path):
    """The C batches vectorized across states (-D<NAME>_VECTOR_BATCH=1, AVX2 where the
    machine has it) of the UR5 imported from its URDF, gcc and clang, on 29 states (three
    blocks and a tail): each state bit for bit the scalar function (no multiply-add fused,
    as in test_vector_batch), and idm (with the URDF's damping and friction) and inertia
    against Pinocchio on the URDF as read (its author-rounded angles exact, as the table
    has them, ``urdf.as_read``; on the literal file, scalar and batch alike are 1.7e-11 off
    on this inertia matrix, within the import's 1e-10)."""
    import ctypes
    import subprocess

    import pinocchio as pin
    from helpers.generated import CFLAGS, compilers

    from symgen.formats import urdf as urdf_mod

    rel, base, tip = ARMS["ur5"]
    urdf = ERD / rel
    robot = _import(urdf, base, tip, "ur5", tmp_path / "ur5.yaml")
    models = ("idm", "inertia")
    built = codegen.build_models(robot, models)
    assert all(not i.parameter for b in built for i in b.program.inputs)
    write_folder(tmp_path / "c", codegen.render(robot, built, ("c",), models=models))
    as_read = tmp_path / "as_read.urdf"
    as_read.write_text(urdf_mod.as_read(urdf))
    model = pin.buildModelFromUrdf(str(as_read))
    assert [model.names[i] for i in range(1, model.njoints)] == [f.label for f in robot.frames]
    data = model.createData()
    fv = np.array([float(f.inertia["FV"]) for f in robot.frames])
    fs = np.array([float(f.inertia["FS"]) for f in robot.frames])
    n, N = robot.dof, 29
    rng = np.random.default_rng(31)
    q, qd, qdd = (np.ascontiguousarray(rng.uniform(-lim, lim, (N, n))) for lim in (3, 2, 3))
    avx2 = " avx2" in Path("/proc/cpuinfo").read_text() if Path("/proc/cpuinfo").exists() \
        else False
    dbl = ctypes.POINTER(ctypes.c_double)
    for cc in compilers():
        so = tmp_path / f"libur5_{cc}.so"
        subprocess.run([cc, *CFLAGS, "-O3", "-ffp-contract=off", "-fno-tree-slp-vectorize",
                        *(["-march=x86-64-v3"] if avx2 else []),
                        "-DUR5_VECTOR_BATCH=1", "-DUR5_VECTOR_TRIG=1", "-shared", "-fPIC",
                        "-o", str(so), str(tmp_path / "c" / "ur5.c"), "-lm"],
                       check=True, capture_output=True, text=True)
        lib = ctypes.CDLL(str(so))
        tau, A = np.zeros((N, n)), np.zeros((N, n * n))
        lib.ur5_idm_batch(ctypes.c_int(N), *[a.ctypes.data_as(dbl) for a in (q, qd, qdd, tau)])
        lib.ur5_inertia_batch(ctypes.c_int(N), q.ctypes.data_as(dbl), A.ctypes.data_as(dbl))
        for k in range(N):
            one_tau, one_A = np.zeros(n), np.zeros(n * n)
            lib.ur5_idm(*[a.ctypes.data_as(dbl) for a in (q[k], qd[k], qdd[k], one_tau)])
            lib.ur5_inertia(q[k].ctypes.data_as(dbl), one_A.ctypes.data_as(dbl))
            assert np.array_equal(tau[k], one_tau) and np.array_equal(A[k], one_A), (cc, k)
            ref = pin.rnea(model, data, q[k], qd[k], qdd[k]) + fv * qd[k] + fs * np.sign(qd[k])
            np.testing.assert_allclose(tau[k], ref, rtol=0,
                                       atol=1e-12 * max(1, np.abs(ref).max()))
            M = pin.crba(model, data, q[k])
            M = np.triu(M) + np.triu(M, 1).T
            np.testing.assert_allclose(A[k].reshape(n, n), M, rtol=0,
                                       atol=1e-12 * max(1, np.abs(M).max()))


def test_prismatic_chain_round_trip(tmp_path):
    """A table with a prismatic joint (Stanford arm, numeric inertia) exported to URDF and
    imported back gives the same tool pose, Jacobian, IDM and inertia as Pinocchio on that
    URDF; the imported table's models equal the original's."""
    import dataclasses

    from symgen.numerics.numeric_robot import with_numeric_inertia

    src = with_numeric_inertia(table.load(ROOT / "robots" / "stanford.yaml"),
                               np.random.default_rng(31))
    # URDF has no rotor inertia: IA = 0 for the round trip
    src = dataclasses.replace(src, frames=tuple(
        dataclasses.replace(f, label=f"joint{f.j}", inertia={**f.inertia, "IA": sp.Integer(0)})
        for f in src.frames))
    from symgen.formats.urdf import write as urdf_write

    path = tmp_path / "stanford.urdf"
    path.write_text(urdf_write.export(src)[0])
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
    assert "joint j: type 'floating' on the chain from a to b cannot be modelled" in res.output
    assert not (tmp_path / "x.yaml").exists()
    noinertia = tmp_path / "noi.urdf"
    noinertia.write_text('<robot name="r"><link name="a"/><link name="b"/>'
                         '<joint name="j" type="revolute"><parent link="a"/><child link="b"/>'
                         '<axis xyz="0 0 1"/></joint></robot>')
    res = CliRunner().invoke(main, ["import-urdf", str(noinertia), "-o",
                                    str(tmp_path / "y.yaml")])
    assert res.exit_code == 2 and "link b: no <inertial>" in res.output


# --- real descriptions: regressions found on example-robot-data ---

needs_erd = pytest.mark.skipif(ERD is None and not __import__("os").environ.get("CI"),
                               reason="example-robot-data is not installed")


@needs_erd
def test_tilted_base_link_gets_gravity_from_the_root(tmp_path):
    """UR5 from its upper arm: that link is turned by 90 deg about y in the URDF's root, so
    gravity in frame 0 is not -9.81 along z; idm and gravity agree with Pinocchio, whose
    gravity is in the root link."""
    urdf = ERD / "ur_description/urdf/ur5_robot.urdf"
    robot = _import(urdf, "upper_arm_link", "tool0", "ur5_fore", tmp_path / "fore.yaml")
    g = np.array([float(v) for v in robot.gravity])
    assert np.abs(g - [0, 0, -9.81]).max() > 1.0
    text = (tmp_path / "fore.yaml").read_text()
    assert "# note: the base link upper_arm_link is tilted in the root link world" in text
    assert "shoulder_pan_joint, shoulder_lift_joint" in text  # taken at 0 for gravity
    py = _generate(robot, tmp_path / "fore")
    _compare(urdf, "tool0", robot, py, tmp_path, base="upper_arm_link", atol=1e-11)


@needs_erd
def test_gravity_option_is_in_the_root_frame(tmp_path):
    urdf = ERD / "ur_description/urdf/ur5_robot.urdf"
    robot = _import(urdf, "upper_arm_link", "tool0", "ur5_g", tmp_path / "g.yaml",
                    "--gravity", "1.5,-2,-9")
    py = _generate(robot, tmp_path / "g")
    _compare(urdf, "tool0", robot, py, tmp_path, base="upper_arm_link", atol=1e-11,
             gravity=[1.5, -2, -9])
    bad = CliRunner().invoke(main, ["import-urdf", str(urdf), "--gravity", "1,2", "-o",
                                    str(tmp_path / "b.yaml")])
    assert bad.exit_code == 2 and "--gravity: expected three numbers" in bad.output


@needs_erd
def test_mimic_joint_whose_master_is_off_the_chain_is_refused(tmp_path):
    """panda_finger_joint2 follows panda_finger_joint1 (<mimic>): a chain to the right
    finger holds the follower without its master, which would make it an independent joint
    (a different robot): refused by name. (A chain to the left finger, whose joint drives
    the right one, is now imported with the right finger as a branch: tests/test_mimic.py.)"""
    urdf = ERD / "panda_description/urdf/panda.urdf"
    out = tmp_path / "right.yaml"
    res = CliRunner().invoke(main, ["import-urdf", str(urdf), "--tip", "panda_rightfinger",
                                    "-o", str(out)])
    assert res.exit_code == 2, res.output
    assert ("joint panda_finger_joint2: follows joint panda_finger_joint1 (<mimic>), which is "
            "not on the chain from panda_link0 to panda_rightfinger") in res.output
    assert not out.exists()


@needs_erd
def test_floating_joint_off_the_chain_is_ignored(tmp_path):
    """A floating joint elsewhere in the file (a camera on a free mount) does not reject
    the arm; the link it carries is locked and merged, with a note."""
    text = (ERD / "ur_description/urdf/ur5_robot.urdf").read_text()
    extra = ('<link name="camera"><inertial><mass value="0"/><inertia ixx="0" ixy="0" '
             'ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>'
             '<joint name="camera_mount" type="floating"><parent link="base_link"/>'
             '<child link="camera"/></joint></robot>')
    urdf = tmp_path / "ur5_camera.urdf"
    urdf.write_text(text.replace("</robot>", extra))
    robot = _import(urdf, None, "tool0", "ur5cam", tmp_path / "cam.yaml")
    assert "joint camera_mount (floating) is off the chain" in (tmp_path / "cam.yaml").read_text()
    assert robot.dof == 6


@needs_erd
def test_nearly_intersecting_axes_build_exact_frames(tmp_path):
    """Panda axes 1 and 2 meet; moved 3e-8 m apart the common perpendicular is tiny. The
    frames still fit the Khalil-Kleinfinger form: poses and Jacobians to 1e-12."""
    text = (ERD / "panda_description/urdf/panda.urdf").read_text()
    old = '<origin rpy="-1.5707963267948966 0 0" xyz="0 0 0"/>'
    assert text.count(old) >= 1
    urdf = tmp_path / "panda_near.urdf"
    urdf.write_text(text.replace(old, old.replace("0 0 0\"", "3e-8 0 0\""), 1))
    robot = _import(urdf, None, "panda_hand_tcp", "panda_near", tmp_path / "near.yaml")
    assert abs(float(robot.frames[1].d) - 3e-8) < 1e-15
    py = _generate(robot, tmp_path / "near")
    _compare(urdf, "panda_hand_tcp", robot, py, tmp_path, atol=1e-12)


@needs_erd
def test_author_rounded_pi_reads_exactly(tmp_path):
    """ur5_robot.urdf writes pi as 3.14159265359 and pi/2 as 1.57079632679: the table says
    pi and pi/2 (no 3.1415926535848966 offsets, no 4.9e-12 matrix entries, no 1.0 factors),
    notes the largest change, and still matches Pinocchio on the URDF itself to 1e-11."""
    urdf = ERD / "ur_description/urdf/ur5_robot.urdf"
    robot = _import(urdf, None, "tool0", "ur5_exact", tmp_path / "u.yaml")
    text = (tmp_path / "u.yaml").read_text()
    body = "\n".join(line for line in text.splitlines() if not line.startswith("#"))
    assert "theta: q4 + pi" in body and "+ 3.14159" not in body and "e-12" not in body
    assert "1.0," not in body and "angles moved by at most 4.9e-12 rad" in text
    py = _generate(robot, tmp_path / "u")
    _compare(urdf, "tool0", robot, py, tmp_path, atol=1e-11)
    assert "1.0*" not in (tmp_path / "u" / "ur5_exact.py").read_text()


def test_export_refuses_symbolic_inertia_and_keeps_massless_links(tmp_path):
    res = CliRunner().invoke(main, ["export-urdf", str(ROOT / "robots" / "rx90.yaml"), "-o",
                                    str(tmp_path / "rx90.urdf")])
    assert res.exit_code == 2 and "Traceback" not in res.output
    # 78 inertial parameters and the gravity G3
    assert "values: export-urdf needs a number for every symbol; 79 have none (XX1, XY1" \
        in res.output and "give them with --values FILE" in res.output
    assert not (tmp_path / "rx90.urdf").exists()
    # the PUMA 560's link 1 has mass 0 and ZZ1 = 0.35: exported with an <inertial>, so the
    # URDF imports back, with ZZ1 kept
    assert run_ok(["export-urdf", str(ROOT / "robots" / "puma560.yaml"), "-o",
                   str(tmp_path / "puma.urdf")])
    back = _import(tmp_path / "puma.urdf", None, "frame6", "puma_rt", tmp_path / "p.yaml")
    assert float(back.frames[0].inertia["ZZ"]) == 0.35


def run_ok(args) -> bool:
    res = CliRunner().invoke(main, args)
    assert res.exit_code == 0, res.output
    return True


BUNDLED = sorted(p.stem for p in (ROOT / "robots").glob("*.yaml")
                 if "closes:" not in p.read_text())  # URDF has no closed loops


def test_export_refuses_a_closed_structure(tmp_path):
    res = CliRunner().invoke(main, ["export-urdf", str(ROOT / "robots" / "fourbar.yaml"),
                                    "-o", str(tmp_path / "x.urdf")])
    assert res.exit_code == 2 and "a URDF cannot describe closed loops (cut frames 5)" \
        in res.output
    assert not (tmp_path / "x.urdf").exists()


@pytest.mark.parametrize("name", BUNDLED)
def test_export_import_round_trip_reproduces_every_model(name, tmp_path):
    """import-urdf(export-urdf(T)) gives T's tool pose and tool Jacobian (in the world, with
    Z and E), inverse dynamics with friction and rotor inertia, and inertia matrix, for every
    bundled robot; symbolic tables get numbers from --values (random consistent inertia,
    lengths, gravity)."""
    import dataclasses

    import yaml

    from symgen.numerics.numeric_robot import random_body

    robot = table.load(ROOT / "robots" / f"{name}.yaml")
    rng = np.random.default_rng(61)
    values = {s.name: float(rng.uniform(0.2, 0.8)) for s in robot.parameters}
    for f in robot.frames:
        body = random_body(rng)
        values.update({str(e): float(body[k]) for k, e in f.inertia.items() if e.is_Symbol})
    values.update({s.name: -9.81 for g in robot.gravity for s in sp.sympify(g).free_symbols})
    vfile = tmp_path / "values.yaml"
    vfile.write_text(yaml.safe_dump(values) if values else "{}\n")
    urdf = tmp_path / f"{name}.urdf"
    res = CliRunner().invoke(main, ["export-urdf", str(ROOT / "robots" / f"{name}.yaml"),
                                    "--values", str(vfile), "-o", str(urdf)])
    assert res.exit_code == 0, res.output
    extra = []
    for line in res.output.splitlines():
        if "import with --gravity" in line:
            extra = ["--gravity", line.rsplit(" ", 1)[1]]
    tip = "tool" if robot.E is not None else f"frame{robot.frames[-1].j}"
    tree = len(robot.terminal_frames()) > 1
    back = _import(urdf, None, None if tree else tip, f"{name}_rt", tmp_path / "rt.yaml",
                   *extra, *(["--tree"] if tree else []))
    # the original with the same numbers
    subs = {sp.Symbol(k, real=True): v for k, v in values.items()}
    num = dataclasses.replace(
        robot, parameters=(), constants={**robot.constants, **{
            k: v for k, v in values.items() if k in {s.name for s in robot.parameters}}},
        gravity=tuple(sp.sympify(g).subs(subs) for g in robot.gravity),
        frames=tuple(dataclasses.replace(f, inertia={k: sp.sympify(e).subs(subs)
                                                     for k, e in f.inertia.items()})
                     for f in robot.frames))
    a = _generate(num, tmp_path / "orig")
    b = _generate(back, tmp_path / "back")

    def tool_jacobian(robot, mod, q):
        J = mod.jacobian_tool(q) if robot.E is not None else mod.jacobian(q)
        R = np.eye(3) if robot.Z is None else np.array(robot.Z, dtype=float)[:3, :3]
        return np.kron(np.eye(2), R) @ np.reshape(J, (6, -1))

    if tree:  # imported with --tree: the same joints in the same order, a frame per tip
        assert [f.label for f in back.joints] == [f.label or f"joint{f.j}" for f in
                                                  robot.joints]
    for _ in range(20):
        q, qd, qdd = (rng.uniform(-1, 1, robot.dof) for _ in range(3))
        for k, f in enumerate(robot.joints):
            if f.limits and f.sigma == 1:
                q[k] = rng.uniform(*f.limits)
        np.testing.assert_allclose(b.dgm(q), a.dgm(q), atol=1e-12)
        np.testing.assert_allclose(tool_jacobian(back, b, q), tool_jacobian(num, a, q),
                                   atol=1e-12)
        for k in [k for k in robot.terminal_frames() if k != robot.frames[-1].j]:
            # the other leaf's pose: the tip link's fixed frame of the imported tree, or the
            # frame of the tip link's joint when that frame is the link's (no fixed frame)
            label = robot.frames[k - 1].label or f"joint{k}"
            other = [f.j for f in back.frames if f.sigma == 2 and f.label == f"frame{k}"] \
                or [f.j for f in back.frames if f.sigma != 2 and f.label == label]
            np.testing.assert_allclose(getattr(b, f"dgm_frame_{other[0]}")(q),
                                       getattr(a, f"dgm_frame_{k}")(q), atol=1e-12)
        tau = a.idm(q, qd, qdd)
        np.testing.assert_allclose(b.idm(q, qd, qdd), tau,
                                   atol=1e-10 * max(1, np.abs(tau).max()))
        np.testing.assert_allclose(b.inertia(q), a.inertia(q), atol=1e-10)


@needs_erd
def test_author_rounded_angles_of_the_xarm7(tmp_path):
    """xarm7.urdf writes pi/2 as 1.5708: read as pi/2 (the table is the xArm's own DH, no
    1e-6 m offsets, and the algebra stays sparse), with a note giving the change of the tool
    pose from the literal numbers; the models match Pinocchio on the URDF as read to 1e-11.
    --literal-angles keeps 1.5708."""
    from symgen.formats import urdf as urdf_mod

    urdf = ERD / "xarm_description/urdf/xarm7.urdf"
    robot = _import(urdf, None, "link_eef", "xarm7", tmp_path / "x.yaml")
    # the URDF's link frames are UFactory's modified DH frames: the table is that DH, Z = I
    assert [str(f.alpha) for f in robot.frames] == ["0", "-pi/2", "pi/2", "pi/2", "pi/2",
                                                    "pi/2", "-pi/2"]
    assert [float(f.r) for f in robot.frames if f.sigma == 0][:4] == [0.267, 0, 0.293, 0]
    assert np.array_equal(np.array(robot.Z, dtype=float), np.eye(4))
    text = (tmp_path / "x.yaml").read_text()
    m = re.search(r"changed by up to ([0-9.e+-]+) rad: the tool pose differs from the file's "
                  r"literal numbers by up to ([0-9.e+-]+) m", text)
    assert m and 1e-6 < float(m.group(1)) < 1e-5 and 1e-6 < float(m.group(2)) < 1e-4
    as_read = tmp_path / "xarm7_as_read.urdf"
    as_read.write_text(urdf_mod.as_read(urdf))
    py = _generate(robot, tmp_path / "x")
    _compare(as_read, "link_eef", robot, py, tmp_path, atol=1e-11)
    literal = _import(urdf, None, "link_eef", "xarm7l", tmp_path / "l.yaml", "--literal-angles")
    assert abs(float(literal.frames[1].alpha) + 1.5708) < 1e-12


def _tree_against_pinocchio(urdf: Path, robot, py, base: str | None, atol=1e-11):
    """Every leaf's pose (the tips' fixed frames: dgm and dgm_frame_<k>), idm and the inertia
    matrix of an imported tree against Pinocchio's full model of the URDF, joints matched by
    name, joints off the tree at their neutral position."""
    import pinocchio as pin

    model = pin.buildModelFromUrdf(str(urdf))
    data = model.createData()
    joints = [f for f in robot.frames if f.sigma != 2]
    iv = [model.joints[model.getJointId(f.label)].idx_v for f in joints]
    iq = [model.joints[model.getJointId(f.label)].idx_q for f in joints]
    rng = np.random.default_rng(71)
    for _ in range(20):
        q = rng.uniform(-1.5, 1.5, robot.dof)
        qd, qdd = rng.uniform(-2, 2, robot.dof), rng.uniform(-2, 2, robot.dof)
        qp, vp, ap = pin.neutral(model), np.zeros(model.nv), np.zeros(model.nv)
        qp[iq], vp[iv], ap[iv] = q, qd, qdd
        pin.framesForwardKinematics(model, data, qp)
        B = data.oMf[model.getFrameId(base)].homogeneous if base else np.eye(4)
        for f in robot.frames:
            if f.sigma != 2:
                continue
            name = "dgm" if f.j == robot.frames[-1].j else f"dgm_frame_{f.j}"
            ref = np.linalg.inv(B) @ data.oMf[model.getFrameId(f.label)].homogeneous
            np.testing.assert_allclose(getattr(py, name)(q), ref, atol=atol, err_msg=name)
        fv = np.array([float(f.inertia["FV"]) for f in joints])
        fs = np.array([float(f.inertia["FS"]) for f in joints])
        tau = pin.rnea(model, data, qp, vp, ap)[iv] + fv * qd + fs * np.sign(qd)
        np.testing.assert_allclose(py.idm(q, qd, qdd), tau, atol=atol * max(1,
                                                                             np.abs(tau).max()))
        M = pin.crba(model, data, qp)
        M = (np.triu(M) + np.triu(M, 1).T)[np.ix_(iv, iv)]
        np.testing.assert_allclose(py.inertia(q), M, atol=atol)


@needs_erd
def test_import_a_hand_as_a_tree(tmp_path):
    """The Allegro hand, --tree: 16 joints on four fingers from the palm (ant, gamma, b),
    a fixed frame at each fingertip; every fingertip pose, the IDM and the inertia matrix
    against Pinocchio on the URDF."""
    urdf = ERD / "allegro_hand_description/urdf/allegro_right_hand.urdf"
    robot = _import(urdf, None, None, "allegro", tmp_path / "a.yaml", "--tree")
    assert robot.dof == 16 and len(robot.terminal_frames()) == 4
    assert sorted(f.label for f in robot.frames if f.sigma == 2) == [
        "link_11.0_tip", "link_15.0_tip", "link_3.0_tip", "link_7.0_tip"]
    assert all(f.ant < f.j for f in robot.frames)
    py = _generate(robot, tmp_path / "a")
    _tree_against_pinocchio(urdf, robot, py, None)


@needs_erd
def test_import_two_arms_on_a_torso_with_tips(tmp_path):
    """Baxter's two arms from its torso (--tips): 14 joints, the second arm's first frame
    placed on the torso by gamma and b; both grippers' poses, IDM and inertia against
    Pinocchio (the head and grippers' joints at neutral)."""
    urdf = ERD / "baxter_description/urdf/baxter.urdf"
    robot = _import(urdf, "torso", None, "baxter2", tmp_path / "b.yaml",
                    "--tips", "right_gripper,left_gripper")
    assert robot.dof == 14
    second = robot.frames[7]
    assert second.ant == 0 and (second.gamma != 0 or second.b != 0)
    py = _generate(robot, tmp_path / "b")
    _tree_against_pinocchio(urdf, robot, py, "torso")
