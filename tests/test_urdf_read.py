"""URDF reading and frame placement at the API level (symgen.formats.urdf): every problem
of a file at its own line and column, the elements urdfdom ignores ignored, the frames
of nearly parallel axes against a 50-digit reference (mpmath), the branch parameters
recovered from their transform (numpy products of course eq. [3], helpers.khalil), the
``inertia_check`` key of a table, export-urdf read by Pinocchio (urdfdom), and a held-out
URDF of example-robot-data (Romeo's right arm, whose vendor inertias no table accepts)
against Pinocchio. The command-line side is tests/test_edges_urdf.py."""

from __future__ import annotations

import math
import re
import shutil
from pathlib import Path

import mpmath
import numpy as np
import pytest
import sympy as sp
import yaml
from helpers import khalil
from helpers.edges import CASES, ROOT, symgen_cli

import symgen
from symgen.formats.urdf import URDFError, as_read, export, frames, parse
from symgen.formats.urdf.read import _rpy

pin = pytest.importorskip("pinocchio")


def _at(text: str, fragment: str) -> tuple[int, int]:
    """1-based (line, column) of ``fragment`` in ``text`` (found, not trusted)."""
    assert text.count(fragment) == 1, fragment
    k = text.index(fragment)
    line = text.count("\n", 0, k) + 1
    return line, k - (text.rfind("\n", 0, k) + 1) + 1


BAD = """<?xml version="1.0"?>
<robot name="bad">
  <link name="a"/>
  <link name="b">
    <inertial>
      <mass value="four"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
    </inertial>
  </link>
  <link name="c"><inertial><mass value="1"/></inertial></link>
  <joint name="j1" type="revolute">
    <parent link="a"/><child link="b"/>
    <origin xyz="0 0 0.1" rpy="0.1, 0 0"/>
    <axis xyz="0 0 0"/>
  </joint>
  <joint name="j2" type="hinge"><parent link="b"/><child link="c"/></joint>
  <joint name="j3" type="fixed"><parent link="b"/><child link="d"/></joint>
</robot>
"""


def test_every_problem_of_a_file_at_its_line_and_column(tmp_path):
    """One URDFError with every problem, in file order, each at the position of the
    attribute (or element) at fault, naming the URDF element: a mass that is a word, an
    inertial without inertia, rpy with a comma, a zero axis, an unknown joint type, a
    child link that does not exist."""
    path = tmp_path / "bad.urdf"
    path.write_text(BAD)
    with pytest.raises(URDFError) as exc:
        parse(path)
    got = [(p.line, p.col, p.field) for p in exc.value.problems]
    want = [(*_at(BAD, 'value="four"'), "link b"),
            (*_at(BAD, "<inertial><mass"), "link c"),
            (*_at(BAD, 'rpy="0.1, 0 0"'), "joint j1"),
            (*_at(BAD, 'xyz="0 0 0"/>'), "joint j1"),
            (*_at(BAD, 'type="hinge"'), "joint j2"),
            (*_at(BAD, 'link="d"'), "joint j3")]
    assert got == want, exc.value
    text = str(exc.value)
    for words in ("inertial mass: 'four' is not a number", "no <inertia",
                  "origin rpy: '0.1,' is not a number", "commas", "has no direction",
                  "unknown type 'hinge'", "child link 'd' is not a <link> of the file"):
        assert words in text, (words, text)


def test_loops_and_two_parents_are_refused_at_the_joint(tmp_path):
    text = ('<robot name="r">\n<link name="a"/><link name="b"/><link name="c"/>\n'
            '<joint name="j1" type="fixed"><parent link="a"/><child link="b"/></joint>\n'
            '<joint name="j2" type="fixed"><parent link="c"/><child link="b"/></joint>\n'
            '</robot>\n')
    path = tmp_path / "two.urdf"
    path.write_text(text)
    with pytest.raises(URDFError, match=r"two.urdf:4:1: joint j2: link b is already the "
                                        r"child of joint j1 \(line 3\)"):
        parse(path)
    path.write_text(text.replace('<parent link="c"/><child link="b"/>',
                                 '<parent link="b"/><child link="a"/>'))
    with pytest.raises(URDFError, match="form a loop"):
        parse(path)


def test_elements_urdfdom_ignores_are_ignored(tmp_path):
    """A default namespace on <robot>, declared and undeclared prefixes (Drake's
    collision filter groups, Gazebo extensions, a transmission): the same links and joints
    as the plain file, and Pinocchio (urdfdom) reads the file too."""
    plain = (CASES / "arm3.urdf").read_text()
    decorated = plain.replace('<robot name="arm3">', '<robot name="arm3" '
                              'xmlns="http://example.com/urdf" '
                              'xmlns:xacro="http://www.ros.org/wiki/xacro">').replace(
        "</robot>", '<gazebo reference="link1"><mu1>0.2</mu1></gazebo>\n'
        '<drake:collision_filter_group name="g"><drake:member link="link1"/>'
        '</drake:collision_filter_group>\n<transmission name="t"><type>x</type>'
        '</transmission>\n</robot>')
    path = tmp_path / "decorated.urdf"
    path.write_text(decorated)
    name, links, joints = parse(path)
    _, links0, joints0 = parse(CASES / "arm3.urdf")
    assert name == "arm3" and list(links) == list(links0) and list(joints) == list(joints0)
    for k in joints:
        assert np.array_equal(joints[k].origin, joints0[k].origin)
    assert pin.buildModelFromUrdf(str(path)).nq == 3


def test_a_xacro_file_is_refused_with_what_to_do(tmp_path):
    path = tmp_path / "arm.urdf.xacro"
    path.write_text('<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">\n'
                    '  <xacro:property name="l" value="0.3"/>\n  <link name="a"/>\n</robot>\n')
    with pytest.raises(URDFError, match=r"arm.urdf.xacro:2:3: urdf: <xacro:property> is a "
                                        r"xacro macro: expand the file first"):
        parse(path)


def test_as_read_changes_the_rounded_angles_only():
    """as_read: the file's text with author-rounded angles exact, nothing else changed
    (comments and line numbers kept, so that other tools' messages still point right)."""
    text = (CASES / "arm3.urdf").read_text().replace('rpy="1.5707963267948966 0 0"',
                                                      'rpy="1.5708 0 0"')
    out = as_read_text(text)
    assert out == text.replace('rpy="1.5708 0 0"', 'rpy="1.5707963267948966 0 0"')


def as_read_text(text: str) -> str:
    import tempfile

    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / "r.urdf"
        p.write_text(text)
        return as_read(p)


# --- frames -----------------------------------------------------------------------------------

def _mp_common_perpendicular(p1, u1, p2, u2):
    """The feet and unit direction of the common perpendicular at 50 digits, from the
    doubles given (the reference)."""
    with mpmath.workdps(50):
        P1, U1, P2, U2 = (mpmath.matrix([mpmath.mpf(float(x)) for x in v])
                          for v in (p1, u1, p2, u2))

        def cross(a, b):
            return mpmath.matrix([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                                  a[0] * b[1] - a[1] * b[0]])

        def dot(a, b):
            return sum(a[k] * b[k] for k in range(3))

        n = cross(U1, U2)
        nn = dot(n, n)
        w = P2 - P1
        s, t = dot(cross(w, U2), n) / nn, dot(cross(w, U1), n) / nn
        a, b = P1 + s * U1, P2 + t * U2
        x = n / mpmath.sqrt(nn)
        return [np.array([float(v[k]) for k in range(3)]) for v in (a, x, b)]


@pytest.mark.parametrize("angle", [1e-2, 4.6e-5, 3.7e-6, 1e-8, 1e-11])
def test_common_perpendicular_of_nearly_parallel_axes(angle):
    """Two axes ``angle`` rad from parallel, 0.1 m apart, meet 0.1/angle m away (2.2 km
    for the 4.6e-5 rad of a quadruped's rpy="1.57075"; 27 km for 1.5708 read literally):
    the direction is perpendicular to both axes to 1e-15 and equal to the 50-digit one,
    the feet equal to 1e-15 of their distance. (Through 1 - cos^2, the feet were 1e-4 m
    off at 4.6e-5 rad.)"""
    rng = np.random.default_rng(7)
    for _ in range(20):
        R = np.linalg.qr(rng.normal(size=(3, 3)))[0]
        u1 = R @ [0.0, 0.0, 1.0]
        u2 = R @ [0.0, math.sin(angle), math.cos(angle)]
        p1 = rng.uniform(-0.5, 0.5, 3)
        p2 = p1 + R @ [0.1, 0.0, 0.0] + rng.uniform(-0.3, 0.3) * u2
        a, x, b = frames.common_perpendicular(p1, u1, p2, u2)
        ra, rx, rb = _mp_common_perpendicular(p1, u1, p2, u2)
        assert abs(x @ u1) < 1e-15 and abs(x @ u2) < 1e-15
        np.testing.assert_allclose(x, rx, atol=2e-16 / angle + 1e-15)
        scale = 1.0 + np.abs(ra).max()
        np.testing.assert_allclose(a, ra, atol=1e-15 * scale)
        np.testing.assert_allclose(b, rb, atol=1e-15 * scale)


def test_decompose_gives_back_the_branch_parameters():
    """F = A Rz(gamma) Tz(b) Rx(alpha) Tx(d) Rz(theta) Tz(r) (helpers.khalil, numpy) for
    random parameters in the range the sign rule picks (|gamma| < pi/2): decompose(A, F)
    returns them; for parallel axes (alpha 0) b comes from the hint, and without one the
    frame is still reproduced (b = 0, r takes the rest)."""
    rng = np.random.default_rng(3)
    for trial in range(200):
        A = khalil.kk(*rng.uniform(-3, 3, 6))
        p = dict(gamma=rng.uniform(-1.5, 1.5), b=rng.uniform(-0.5, 0.5),
                 alpha=rng.uniform(0.2, 2.9) * rng.choice([-1, 1]), d=rng.uniform(-0.5, 0.5),
                 theta=rng.uniform(-3, 3), r=rng.uniform(-0.5, 0.5))
        parallel = trial % 4 == 0
        if parallel:
            p["alpha"] = 0.0
            p["d"] = abs(p["d"]) + 0.05
        F = A @ khalil.kk(**p)
        got = frames.decompose(A, F, {"b": p["b"]} if parallel else None)
        np.testing.assert_allclose(got, [p[k] for k in ("gamma", "b", "alpha", "d", "theta",
                                                        "r")], atol=1e-12)
        if parallel:
            np.testing.assert_allclose(A @ khalil.kk(*frames.decompose(A, F)), F, atol=1e-12)


def test_rpy_of_export_is_stable_at_every_pitch():
    """export-urdf's roll-pitch-yaw (URDF's R = Rz(y) Ry(p) Rx(r)) gives back the rotation
    to 1e-15 at pitches near +-pi/2 too, where asin(-R20) loses half the digits."""
    from symgen.formats.urdf.write import _rpy_text

    rng = np.random.default_rng(5)
    for p in (math.pi / 2, -math.pi / 2, math.pi / 2 - 1e-10, -math.pi / 2 + 3e-9, 0.3,
              math.pi / 2 - 1e-6):
        for _ in range(20):
            R = _rpy(rng.uniform(-3, 3), p, rng.uniform(-3, 3))
            back = _rpy(*[float(v) for v in _rpy_text(R).split()])
            assert np.abs(back - R).max() < 1e-15, (p, np.abs(back - R).max())


# --- the inertia_check key --------------------------------------------------------------------

TRIANGLE = """name: t
frames:
  - {j: 1, sigma: 0, alpha: 0, d: 0, theta: q1, r: 0,
     inertia: {XX: 0.01, XY: 0, XZ: 0, YY: 0.02, YZ: 0, ZZ: 0.5, MX: 0, MY: 0, MZ: 0, M: 1,
               IA: 0, FS: 0, FV: 0}%s}
"""


def test_inertia_check_warn_keeps_a_vendor_inertia_and_says_so():
    with pytest.raises(symgen.TableError, match="triangle inequality"):
        symgen.loads(TRIANGLE % "")
    robot = symgen.loads(TRIANGLE % ", inertia_check: warn", "t.yaml")
    notes = [str(n) for n in robot.notes]
    assert any("t.yaml:4:" in n and "warning: inertia about the centre of mass violates the "
               "triangle inequality" in n and "inertia_check: warn" in n for n in notes), notes
    with pytest.raises(symgen.TableError, match=r"inertia_check: expected error or warn"):
        symgen.loads(TRIANGLE % ", inertia_check: maybe")
    not_psd = TRIANGLE.replace("XX: 0.01", "XX: -0.01") % ", inertia_check: warn"
    with pytest.raises(symgen.TableError, match="not positive semidefinite"):
        symgen.loads(not_psd)  # warn is for the triangle inequality only


def test_a_urdf_given_as_a_table_is_named_in_one_line():
    with pytest.raises(symgen.TableError) as exc:
        symgen.load(CASES / "arm3.urdf")
    assert len(str(exc.value).splitlines()) == 1 and len(str(exc.value)) < 300
    assert "symgen import-urdf" in str(exc.value)


# --- export-urdf as other tools read it -------------------------------------------------------

OPEN = sorted(p.name for p in (ROOT / "robots").glob("*.yaml") if "closes:" not in p.read_text())


@pytest.mark.parametrize("table_name", OPEN)
def test_export_is_a_urdf_pinocchio_reads(table_name, tmp_path):
    """urdfdom requires a <limit> with effort and velocity on revolute and prismatic
    joints: every export loads in Pinocchio, with the table's joint limits, kv as the
    velocity limit where the table has one and 0 (read back as none) where it has not,
    and a tool pose equal to the table's (numpy product of its transforms)."""
    robot = symgen.load(ROOT / "robots" / table_name)
    rng = np.random.default_rng(2)
    values = {s.name: float(rng.uniform(0.2, 0.6)) for s in robot.parameters}
    for f in robot.frames:
        for k, e in f.inertia.items():
            if isinstance(e, sp.Symbol):
                values[e.name] = {"M": 2.0, "XX": 0.3, "YY": 0.3, "ZZ": 0.3}.get(k, 0.0)
    for g in robot.gravity:
        values.update({s.name: -9.81 for s in sp.sympify(g).free_symbols})
    for k, e in robot.base_inertia.items():
        if isinstance(e, sp.Symbol):
            values[e.name] = 1.0 if k in ("XX", "YY", "ZZ", "M") else 0.0
    text, notes = export(robot, values)
    assert not re.search(r'velocity="10(\.0)?"|effort="100"', text)  # the old inventions
    path = tmp_path / "x.urdf"
    path.write_text(text)
    model = pin.buildModelFromUrdf(str(path))  # raises when urdfdom refuses the file
    for f in robot.joints:
        jid = model.getJointId(f.label or f"joint{f.j}")
        jm = model.joints[jid]
        if f.limits:
            assert model.lowerPositionLimit[jm.idx_q] == f.limits[0]
            assert model.upperPositionLimit[jm.idx_q] == f.limits[1]
        assert model.velocityLimit[jm.idx_v] == (f.kv or (0.0 if f.limits or f.sigma == 1
                                                          else np.inf))
    if not robot.floating and len(robot.terminal_frames()) == 1:
        data = model.createData()
        vals = {**khalil.numeric_values(robot),
                **{sp.Symbol(k, real=True): v for k, v in values.items()}}
        from helpers.edges import tool_pose_numpy

        for _ in range(5):
            q = rng.uniform(-1, 1, robot.dof)
            qp = pin.neutral(model)
            for f, v in zip(robot.joints, q):
                jm = model.joints[model.getJointId(f.label or f"joint{f.j}")]
                qp[jm.idx_q:jm.idx_q + jm.nq] = [np.cos(v), np.sin(v)] if jm.nq == 2 else [v]
            pin.framesForwardKinematics(model, data, qp)
            tip = "tool" if robot.E is not None else f"frame{robot.frames[-1].j}"
            ref = data.oMf[model.getFrameId(tip)].homogeneous
            if robot.Z is None:
                ref = np.linalg.inv(data.oMf[model.getFrameId("frame0")].homogeneous) @ ref
            np.testing.assert_allclose(tool_pose_numpy(robot, q, vals), ref, atol=1e-12)


# --- a held-out URDF: Romeo's right arm, its vendor inertias --------------------------------

def _erd() -> Path | None:
    import site

    for base in site.getsitepackages():
        p = Path(base) / "cmeel.prefix" / "share" / "example-robot-data" / "robots"
        if p.is_dir():
            return p
    return None


ERD = _erd()


@pytest.mark.skipif(ERD is None, reason="example-robot-data is not installed")
def test_romeo_right_arm_with_its_vendor_inertias_against_pinocchio(tmp_path):
    """romeo_small.urdf's right arm from the body (no test or zoo entry used it): two of
    its links (RShoulderYawLink, RElbowYawLink) have principal moments outside the
    triangle inequality, so the table was refused, pointing at the YAML never written.
    Now: imported, a warning per link at its URDF line, those frames marked
    ``inertia_check: warn`` (the table loads, with the warnings), ``--strict`` refuses
    at the same lines; the tool pose, Jacobian, IDM and inertia matrix agree with
    Pinocchio on the URDF (the vendor's numbers, as Pinocchio reads them)."""
    from test_urdf import _compare, _generate

    urdf = ERD / "romeo_description/urdf/romeo_small.urdf"
    shutil.copy(urdf, tmp_path / "romeo.urdf")
    text = (tmp_path / "romeo.urdf").read_text()
    lines = {name: _inertia_line(text, name) for name in ("RShoulderYawLink", "RElbowYawLink")}
    res = symgen_cli("import-urdf", "romeo.urdf", "--base", "body", "--tip", "r_wrist",
                     "--name", "romeo_arm", "-o", "arm.yaml", cwd=tmp_path)
    assert res.rc == 0, res.text
    for name, line in lines.items():
        assert re.search(rf"^romeo.urdf:{line}:\d+: link {name}: warning: .*triangle "
                         r"inequality", res.err, re.M), res.err
    data = yaml.safe_load((tmp_path / "arm.yaml").read_text())
    marked = [f["label"] for f in data["frames"] if f.get("inertia_check") == "warn"]
    assert marked == ["RShoulderYaw", "RElbowYaw"], marked
    robot = symgen.load(tmp_path / "arm.yaml")
    assert sum("inertia_check: warn" in str(n) for n in robot.notes) == 2
    strict = symgen_cli("import-urdf", "romeo.urdf", "--base", "body", "--tip", "r_wrist",
                        "--strict", "-o", "strict.yaml", cwd=tmp_path)
    assert strict.rc == 2 and not (tmp_path / "strict.yaml").exists()
    assert [int(m) for m in re.findall(r"^romeo.urdf:(\d+):", strict.err, re.M)] == \
        sorted(lines.values()), strict.err
    py = _generate(robot, tmp_path / "gen")
    _compare(tmp_path / "romeo.urdf", "r_wrist", robot, py, tmp_path, base="body", atol=1e-10)


def _inertia_line(text: str, link: str) -> int:
    """The line of the <inertia> element of ``link`` in the file's text."""
    start = text.index(f'<link name="{link}"')
    k = text.index("<inertia ", start)
    return text.count("\n", 0, k) + 1


# --- axes that meet far away ------------------------------------------------------------------

def test_axes_meeting_far_away_give_exact_models(tmp_path):
    """near_half_pi.urdf (joint2 turned by rpy 1.57075, 4.6e-5 rad short of pi/2): the
    import names the two joints in a note, and the table, whose frame 1 is 2.5 km away on
    the common perpendicular, gives the tool pose, the IDM and the inertia matrix of
    Pinocchio on the URDF (1e-11 m; 1e-12 relative: measured 5e-13 m and 3e-15)."""
    from helpers.edges import module_of, pinocchio_of

    from symgen.formats.urdf import import_chain
    from symgen.formats.urdf.chain import to_yaml

    urdf = CASES / "near_half_pi.urdf"
    data, warnings = import_chain(urdf)
    assert any(w.startswith("joint joint1: its axis and that of joint joint2 are 4.6e-05 rad "
                            "from parallel and meet 2.48e+03 m away") for w in warnings), warnings
    robot = symgen.loads(to_yaml(data, warnings), "near.yaml")
    assert abs(float(robot.frames[0].r)) > 2000  # where Khalil-Kleinfinger's frame 1 must be
    py = module_of(robot, ("dgm", "idm", "inertia"), tmp_path / "gen")
    model = pinocchio_of(urdf)
    pdata = model.createData()
    fv = np.array([float(f.inertia["FV"]) for f in robot.joints])
    fs = np.array([float(f.inertia["FS"]) for f in robot.joints])
    rng = np.random.default_rng(9)
    for _ in range(20):
        q, qd, qdd = (rng.uniform(-1.5, 1.5, 3) for _ in range(3))
        pin.framesForwardKinematics(model, pdata, q)
        np.testing.assert_allclose(np.reshape(py.dgm(q), (4, 4)),
                                   pdata.oMf[model.getFrameId("tool")].homogeneous, atol=1e-11)
        tau = pin.rnea(model, pdata, q, qd, qdd) + fv * qd + fs * np.sign(qd)
        np.testing.assert_allclose(py.idm(q, qd, qdd), tau, rtol=0,
                                   atol=1e-12 * np.abs(tau).max())
        M = pin.crba(model, pdata, q)
        M = np.triu(M) + np.triu(M, 1).T
        np.testing.assert_allclose(np.reshape(py.inertia(q), (3, 3)), M, rtol=0,
                                   atol=1e-12 * np.abs(M).max())


def test_axes_nearly_parallel_meeting_too_far_away_are_read_as_parallel(tmp_path):
    """The same arm with joint2 1e-9 rad from parallel to joint1: they meet 1.2e8 m away,
    where an exact frame would lose 1e-7 m to rounding, while reading the axes as parallel
    moves the tool by 1e-9 times the reach: read as parallel, with a note giving the angle
    and the distance, no length of the table beyond the robot's, and the poses within
    5e-9 m of Pinocchio's on the file."""
    from helpers.edges import table_poses_match_urdf

    from symgen.formats.urdf import import_chain
    from symgen.formats.urdf.chain import to_yaml

    text = (CASES / "near_half_pi.urdf").read_text().replace(
        'rpy="1.57075 0 0"', f'rpy="{math.pi / 2 - 1e-9!r} 0 0"')
    path = tmp_path / "far.urdf"
    path.write_text(text)
    data, warnings = import_chain(path)
    note = next(w for w in warnings if "read as parallel" in w)
    assert re.search(r"axes 1\.0e-09 rad from parallel read as parallel \(their exact "
                     r"Khalil-Kleinfinger frame would be 1\.[0-9]e\+08 m away", note), note
    robot = symgen.loads(to_yaml(data, warnings), "far.yaml")
    assert max(abs(float(f.r)) + abs(float(f.d)) for f in robot.frames) < 1.0
    table_poses_match_urdf(robot, path, "tool", atol=5e-9)


@pytest.mark.skipif(_erd() is None, reason="example-robot-data is not installed")
def test_romeo_tree_with_nearly_parallel_finger_axes(tmp_path):
    """romeo.urdf (no test used it; the import failed with 'reproduce its poses only to
    2.0e-08: internal error'): finger axes 1.3e-13 rad from parallel, read as parallel
    (their exact frame would be 8e10 m away), and a finger base 4.4e-8 rad from parallel to
    the wrist, placed exactly through a branch frame 75 km away (the more accurate of the
    two, with a note). Every fixed frame's pose against Pinocchio on the URDF as read, to
    1e-9 (measured 1.4e-10: the branch frame's rounding)."""
    from helpers.edges import table_poses_match_urdf

    from symgen.formats.urdf import import_tree
    from symgen.formats.urdf.chain import to_yaml

    urdf = _erd() / "romeo_description/urdf/romeo.urdf"
    data, warnings = import_tree(urdf, None, None)
    assert any("axes 1.3e-13 rad from parallel read as parallel" in w for w in warnings)
    assert any(w.startswith("joint LFinger21: placed from frame") and "m away (b)" in w
               for w in warnings), warnings
    robot = symgen.loads(to_yaml(data, warnings), "romeo.yaml")
    (tmp_path / "as_read.urdf").write_text(as_read(urdf))
    table_poses_match_urdf(robot, tmp_path / "as_read.urdf", None, atol=1e-9, samples=5)
