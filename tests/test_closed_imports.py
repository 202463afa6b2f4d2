"""Closed loops imported from files that can say them: ``symgen import-sdf`` (an SDF model,
its spanning tree and one cut joint per loop) and ``symgen import-urdf --loops`` (a URDF of
the equivalent tree plus a loop list naming the joints that close the loops).

References, independent of symgen's import:
- the URDF fixtures' tree against Pinocchio's URDF parser (link poses, rnea, crba at random
  q), and the loops' closure checked on Pinocchio's link frames: at a configuration the
  imported table closes, the cut joint's frame on its parent link (the loop list's
  ``origin``) and on its child (``child_origin``) coincide (centre; axis for a revolute);
- the palletizer's closed configurations against robots/palletizer.yaml (the table the
  fixture's tree was written from);
- Cassie (example-robot-data's cassie_v2.sdf) against ``helpers.sdf_reference``: the model
  Pinocchio's SDF parser builds from the file (the installed pin is built without
  SDFormat, so the reference assembles it in Pinocchio from the XML as that parser does),
  its tree (poses, rnea, crba) and its loop constraint models (the welds of the loops'
  link copies, whose residual must vanish at the table's closed configurations);
- cassie.sdf (with gearbox joints) refused at the joints' lines.

The imported tables are evaluated by ``helpers.loop_reference`` (numpy forward kinematics
from the table's numbers, a closure solver on all six equations of every loop, the table
as a Pinocchio tree), never by symgen's generated code: these checks take seconds. The
generated closed models of Cassie are checked under ``-m slow``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml
from click.testing import CliRunner
from helpers.erd import ERD, needs_erd
from helpers.loop_reference import LoopReference, PinocchioClosed, wrap

from symgen.cli import main

HERE = Path(__file__).resolve().parent
FIX = HERE / "closed_imports"
ROOT = HERE.parent


CASSIE = ERD / "cassie_description" / "robots" if ERD else None
# cassie_v2.sdf: the axes of the tarsus and achilles springs are 5.4e-7 rad from parallel
# and the import reads them as parallel (its note says so); the reference takes them so
PARALLEL = [("left-tarsus-spring-joint", "left-achilles-spring-joint"),
            ("right-tarsus-spring-joint", "right-achilles-spring-joint")]


def run(*args):
    return CliRunner().invoke(main, [str(a) for a in args])


def imported(tmp_path, *args, out="out.yaml"):
    res = run(*args, "-o", tmp_path / out)
    assert res.exit_code == 0, res.output
    return tmp_path / out, res.output


def refused(res, *fragments):
    """Exit 2, no traceback, every fragment in the output."""
    assert res.exit_code == 2, res.output
    assert res.exception is None or isinstance(res.exception, SystemExit), res.exception
    assert "Traceback" not in res.output
    for f in fragments:
        assert f in res.output, (f, res.output)


def labels(path) -> dict[int, str]:
    return {f["j"]: f.get("label") for f in yaml.safe_load(Path(path).read_text())["frames"]}


def closed_configurations(ref: LoopReference, rng, count: int, spread: float):
    out = []
    for _ in range(count):
        sol = ref.solve(rng.uniform(-spread, spread, len(ref.actuated)))
        assert sol.converged, sol
        out.append(sol.q)
    return out


# --- URDF plus a loop list ------------------------------------------------------------------

FIXTURES = {
    # name: (urdf, loop list, extra options, degrees of freedom, passive joints)
    "palletizer": ("palletizer_tree.urdf", "palletizer_loops.yaml", (), 6, {"j3", "j5"}),
    "rusr": ("rusr_tree.urdf", "rusr_loops.yaml", (), 1,
             {"rocker", "u1", "u2", "ball/x", "ball/y"}),
}


def _pin_urdf(urdf):
    import pinocchio as pin

    model = pin.buildModelFromUrdf(str(urdf))
    return pin, model, model.createData()


@pytest.mark.parametrize("name", list(FIXTURES))
def test_urdf_plus_loops_imports_its_tree_and_closes_its_loop(name, tmp_path):
    urdf, loops, extra, dof, passive = FIXTURES[name]
    out, output = imported(tmp_path, "import-urdf", FIX / urdf, "--loops", FIX / loops, *extra)
    assert "1 cut frame (closed loops)" in output
    assert f"the structure has {dof} degree{'s' * (dof != 1)} of freedom" in output
    data = yaml.safe_load(out.read_text())
    frames = data["frames"]
    assert {f["label"] for f in frames if f.get("mu") == 0 and "closes" not in f} == passive
    ref = LoopReference.from_table(out)
    assert ref.n_loops == 1 and len(ref.actuated) == dof
    assert ref.closure_error(np.zeros(ref.n)) < 1e-12  # the loop closes at q = 0
    names = labels(out)
    tree_joints = [names[j] for j in ref.joint_frames]
    pin, model, pdata = _pin_urdf(FIX / urdf)
    in_urdf = [i for i, n in enumerate(tree_joints) if model.existJointName(n)]
    added = [n for i, n in enumerate(tree_joints) if i not in in_urdf]
    assert added == (["ball/x", "ball/y"] if name == "rusr" else [])
    iq = [model.joints[model.getJointId(tree_joints[i])].idx_q for i in in_urdf]
    iv = [model.joints[model.getJointId(tree_joints[i])].idx_v for i in in_urdf]

    def pin_q(q):
        qp = pin.neutral(model)
        for i, k in zip(in_urdf, iq):
            nq = model.joints[model.getJointId(tree_joints[i])].nq
            qp[k:k + nq] = [np.cos(q[i]), np.sin(q[i])] if nq == 2 else [q[i]]
        return qp

    # the tree: every joint frame's pose and the dynamics against Pinocchio's URDF model
    by_label = {f["label"]: f["j"] for f in frames}
    fid = {n: model.getFrameId(n, pin.FrameType.JOINT) for n in tree_joints
           if model.existFrame(n, pin.FrameType.JOINT)}
    T0 = ref.transforms(np.zeros(ref.n))
    pin.framesForwardKinematics(model, pdata, pin_q(np.zeros(ref.n)))
    W0 = {n: pdata.oMf[f].homogeneous for n, f in fid.items()}
    tree = PinocchioClosed(ref)
    rng = np.random.default_rng(5)
    for _ in range(5):
        q, qd = rng.uniform(-1, 1, ref.n), rng.uniform(-1, 1, ref.n)
        q[[i for i in range(ref.n) if i not in in_urdf]] = 0.0
        qd[[i for i in range(ref.n) if i not in in_urdf]] = 0.0
        T = ref.transforms(q)
        pin.framesForwardKinematics(model, pdata, pin_q(q))
        for n, f in fid.items():
            # the URDF joint frame rides on table frame j: a constant offset from q = 0
            j = by_label[n]
            C = np.linalg.inv(T0[j]) @ W0[n]
            np.testing.assert_allclose(T[j] @ C, pdata.oMf[f].homogeneous, atol=1e-12)
        M, h = tree.tree_terms(q, qd)
        qp = pin_q(q)
        vp = np.zeros(model.nv)
        vp[iv] = qd[in_urdf]
        h_ref = pin.rnea(model, pdata, qp, vp, np.zeros(model.nv))[iv]
        M_ref = pin.crba(model, pdata, qp)
        M_ref = (np.triu(M_ref) + np.triu(M_ref, 1).T)[np.ix_(iv, iv)]
        np.testing.assert_allclose(h[in_urdf], h_ref, atol=1e-10 * max(1, abs(h_ref).max()))
        np.testing.assert_allclose(M[np.ix_(in_urdf, in_urdf)], M_ref, atol=1e-12)
    # the loop: at the table's closed configurations the loop list's two frames coincide
    loop = yaml.safe_load((FIX / loops).read_text())["loops"][0]

    def origin(o):
        from symgen.formats.urdf.read import _rpy

        X = np.eye(4)
        X[:3, 3] = o.get("xyz", [0, 0, 0])
        X[:3, :3] = _rpy(*o.get("rpy", [0, 0, 0]))
        return X

    A_in, B_in = origin(loop["origin"]), origin(loop["child_origin"])
    link_frame = {L: model.getFrameId(L, pin.FrameType.BODY)
                  for L in (loop["parent"], loop["child"])}
    for q in closed_configurations(ref, rng, 5, 0.4):
        pin.framesForwardKinematics(model, pdata, pin_q(q))
        A = pdata.oMf[link_frame[loop["parent"]]].homogeneous @ A_in
        B = pdata.oMf[link_frame[loop["child"]]].homogeneous @ B_in
        np.testing.assert_allclose(A[:3, 3], B[:3, 3], atol=1e-11)
        if loop["type"] == "revolute":
            a = np.array(loop["axis"], float)
            np.testing.assert_allclose(A[:3, :3] @ a, B[:3, :3] @ a, atol=1e-11)


def test_palletizer_closes_as_its_table(tmp_path):
    """The imported palletizer's passive joints at its actuated joints' values are those of
    robots/palletizer.yaml, the table its tree was written from."""
    out, _ = imported(tmp_path, "import-urdf", FIX / "palletizer_tree.urdf", "--loops",
                      FIX / "palletizer_loops.yaml", "--actuated", "j1,j2,j4,j7,j8,j9")
    mine, theirs = LoopReference.from_table(out), LoopReference.from_table(
        ROOT / "robots" / "palletizer.yaml")
    assert len(mine.actuated) == len(theirs.actuated) == 6
    rng = np.random.default_rng(3)
    for _ in range(5):
        qa = rng.uniform(-0.6, 0.6, 6)
        a, b = mine.solve(qa), theirs.solve(qa)
        assert a.converged and b.converged
        np.testing.assert_allclose(a.q, b.q, atol=1e-10)


def _loops_variant(tmp_path, source: str, old: str, new: str) -> Path:
    text = (FIX / source).read_text()
    assert old in text
    p = tmp_path / source
    p.write_text(text.replace(old, new, 1))
    return p


@pytest.mark.parametrize("source, old, new, line, fragment", [
    ("palletizer_loops.yaml", "parent: rod\n", "parent: rodd\n", 6,
     "loops[0].parent: 'rodd' is not a <link> of"),
    ("palletizer_loops.yaml", "type: revolute", "type: fixed", 5,
     "loops[0].type: 'fixed' is no cut joint"),
    ("palletizer_loops.yaml", "xyz: [1.1, 0.0, 0.0]", "xyz: [1.0, 0.0, 0.0]", 9,
     "loops[0].child_origin: the joint frame on lever is 0.1 m"),
    ("palletizer_loops.yaml", "axis: [0, 0, 1]", "axis: [0, 0, 0]", 10,
     "loops[0].axis: has no direction"),
    ("palletizer_loops.yaml", "joint: rod_lever", "joint: j3", 4,
     "loops[0].joint: 'j3' is already a joint of the URDF"),
    ("palletizer_loops.yaml", "    axis:", "    axes:", 10, "loops[0].axes: unknown key"),
    ("rusr_loops.yaml", "actuated: [crank]", "actuated: [crankk]", 10,
     "actuated: 'crankk' is not a <joint> of"),
    ("rusr_loops.yaml", "actuated: [crank]", "actuated: [u1]", 10,
     "actuated: the loops determine 4 of the 5 passive joints (ball/y, ball/x, crank, u2, "
     "rocker): 1 more must be actuated"),
])
def test_bad_loop_list_is_refused_at_its_line(source, old, new, line, fragment, tmp_path):
    urdf = FIX / ("palletizer_tree.urdf" if source.startswith("pal") else "rusr_tree.urdf")
    bad = _loops_variant(tmp_path, source, old, new)
    res = run("import-urdf", urdf, "--loops", bad, "-o", tmp_path / "out.yaml")
    refused(res, f"{bad}:{line}:", fragment)
    assert not (tmp_path / "out.yaml").exists()


def test_loop_options_are_checked(tmp_path):
    args = ("import-urdf", FIX / "palletizer_tree.urdf", "--loops",
            FIX / "palletizer_loops.yaml", "-o", tmp_path / "o.yaml")
    refused(run(*args, "--actuated", "j2"), "--actuated: the loops determine 2 of the 3 "
            "passive joints (j3, j5, j4): 1 more must be actuated")
    refused(run(*args, "--passive", "j7"), "--passive: joint j7 is in no loop")
    refused(run(*args, "--passive", "j3", "--actuated", "j2,j4"), "not both")
    refused(run(*args, "--floating"), "closed loops on a floating base are not supported")
    refused(run("import-urdf", FIX / "palletizer_tree.urdf", "--actuated", "j2", "-o",
                tmp_path / "o.yaml"), "give --loops")
    out, _ = imported(tmp_path, *args[:4], "--passive", "j3,j5")
    assert {f["label"] for f in yaml.safe_load(out.read_text())["frames"]
            if f.get("mu") == 0 and "closes" not in f} == {"j3", "j5"}


@pytest.mark.parametrize("command", ["urdf", "sdf"])
def test_outputs_follow_the_writer_rule(command, tmp_path):
    """An existing file symgen did not write is kept (exit 2) unless --force; symgen's own
    output is replaced."""
    if command == "urdf":
        args = ("import-urdf", FIX / "palletizer_tree.urdf", "--loops",
                FIX / "palletizer_loops.yaml")
    else:
        sdf = tmp_path / "four_bar.sdf"
        sdf.write_text(FOUR_BAR)
        args = ("import-sdf", sdf)
    target = tmp_path / "robot.yaml"
    target.write_text("mine\n")
    res = run(*args, "-o", target)
    refused(res, "a file symgen did not write; nothing was written", "--force")
    assert target.read_text() == "mine\n"
    res = run(*args, "-o", target, "--force")
    assert res.exit_code == 0, res.output
    assert target.read_text().startswith("# Imported by symgen") and "closes:" in target.read_text()
    res = run(*args, "-o", target)  # symgen's own file: replaced without --force
    assert res.exit_code == 0, res.output


# --- SDF ------------------------------------------------------------------------------------

# a planar four-bar in SDF 1.7: crank, coupler, rocker; the coupler-rocker joint closes it
FOUR_BAR = """<?xml version="1.0"?>
<sdf version="1.7">
  <model name="four_bar">
    <link name="ground"><inertial><mass>1</mass><inertia><ixx>1</ixx><iyy>1</iyy><izz>1</izz><ixy>0</ixy><ixz>0</ixz><iyz>0</iyz></inertia></inertial></link>
    <link name="crank"><pose>0 0 0 0 0 0</pose>
      <inertial><pose>0.05 0 0 0 0 0</pose><mass>0.5</mass><inertia><ixx>0.001</ixx><iyy>0.002</iyy><izz>0.002</izz><ixy>0</ixy><ixz>0</ixz><iyz>0</iyz></inertia></inertial></link>
    <link name="coupler"><pose>0.1 0 0 0 0 0</pose>
      <inertial><pose>0.15 0.1 0 0 0 0</pose><mass>0.8</mass><inertia><ixx>0.002</ixx><iyy>0.004</iyy><izz>0.005</izz><ixy>0</ixy><ixz>0</ixz><iyz>0</iyz></inertia></inertial></link>
    <link name="rocker"><pose>0.4 0 0 0 0 0</pose>
      <inertial><pose>0 0.1 0 0 0 0</pose><mass>0.6</mass><inertia><ixx>0.002</ixx><iyy>0.001</iyy><izz>0.003</izz><ixy>0</ixy><ixz>0</ixz><iyz>0</iyz></inertia></inertial></link>
    <joint name="crank_joint" type="revolute"><parent>ground</parent><child>crank</child>
      <axis><xyz>0 0 1</xyz><limit><lower>-3</lower><upper>3</upper><effort>10</effort></limit></axis></joint>
    <joint name="crank_coupler" type="revolute"><parent>crank</parent><child>coupler</child>
      <axis><xyz>0 0 1</xyz></axis></joint>
    <joint name="rocker_joint" type="revolute"><parent>ground</parent><child>rocker</child>
      <axis><xyz>0 0 1</xyz></axis></joint>
    <joint name="coupler_rocker" type="revolute"><parent>coupler</parent><child>rocker</child>
      <pose>0 0.2 0 0 0 0</pose>
      <axis><xyz>0 0 1</xyz></axis></joint>
  </model>
</sdf>
"""  # noqa: E501 (the file's lines, as written)


def test_sdf_four_bar_closes_at_its_cut_joint(tmp_path):
    """A loop in SDF: the joint that moves a link a second time (coupler_rocker) is the cut
    joint; the effort-limited crank stays actuated; the loop closes along the crank's
    motion on the SDF's own frames (the cut joint's frame on the coupler and on the rocker,
    each at its link as the file places it)."""
    sdf = tmp_path / "four_bar.sdf"
    sdf.write_text(FOUR_BAR)
    out, output = imported(tmp_path, "import-sdf", sdf)
    assert "the structure has 1 degree of freedom" in output
    assert "coupler_rocker (revolute)" in output
    data = yaml.safe_load(out.read_text())
    assert {f["label"] for f in data["frames"] if f.get("mu") == 0
            and "closes" not in f} == {"crank_coupler", "rocker_joint"}
    from helpers.sdf_reference import SdfReference

    ref = LoopReference.from_table(out)
    pin_ref = SdfReference(sdf.read_text(), "ground")
    names = labels(out)
    tree = [names[j] for j in ref.joint_frames]
    rng = np.random.default_rng(2)
    for q in closed_configurations(ref, rng, 5, 1.0):
        pq = pin_ref.configuration(dict(zip(tree, q)))
        # the loop's link copy (rocker on coupler_rocker) at the cut joint's angle closes
        pq[pin_ref.q_index("coupler_rocker")] = ref.cut_joint(q)[0]
        assert pin_ref.constraint_residual(pq) < 1e-12


def test_sdf_cut_option_chooses_the_cut_joint(tmp_path):
    """--cut rocker_joint: the ground-rocker joint closes the loop instead, the tree goes
    through the coupler to the rocker; the same mechanism, so at every crank angle the
    coupler's angle on the crank (crank_coupler, in both trees) is the same."""
    sdf = tmp_path / "four_bar.sdf"
    sdf.write_text(FOUR_BAR)
    first, _ = imported(tmp_path, "import-sdf", sdf, out="first.yaml")
    cut, output = imported(tmp_path, "import-sdf", sdf, "--cut", "rocker_joint",
                           out="cut.yaml")
    assert "1 loop closed by cut joints rocker_joint (revolute)" in output
    assert [f["label"] for f in yaml.safe_load(cut.read_text())["frames"]
            if "closes" in f] == ["rocker_joint"]
    a, b = LoopReference.from_table(first), LoopReference.from_table(cut)
    ia = [labels(first)[j] for j in a.joint_frames].index("crank_coupler")
    ib = [labels(cut)[j] for j in b.joint_frames].index("crank_coupler")
    for crank in np.linspace(-1.5, 1.5, 7):
        sa, sb = a.solve([crank]), b.solve([crank])
        assert sa.converged and sb.converged
        assert abs(wrap(sa.q[ia] - sb.q[ib])) < 1e-10
    refused(run("import-sdf", sdf, "--cut", "nope", "-o", tmp_path / "o.yaml"),
            f"{sdf}:1:1: --cut: no joint named 'nope'")
    refused(run("import-sdf", sdf, "--cut", "crank_coupler", "-o", tmp_path / "o.yaml"),
            f"{sdf}:13:5: joint crank_coupler: link coupler: every joint that moves it is "
            "given as a cut (--cut): one must stay in the tree")


@pytest.mark.parametrize("old, new, line, fragment", [
    ('<joint name="coupler_rocker" type="revolute">',
     '<joint name="coupler_rocker" type="fixed">', 17,
     "joint coupler_rocker: a fixed joint that closes a loop"),
    ('<joint name="coupler_rocker" type="revolute">',
     '<joint name="coupler_rocker" type="screw">', 17,
     "joint coupler_rocker: type 'screw': it couples two motions"),
    ("<mass>0.6</mass>", "<mass>-0.6</mass>", 10, "link rocker: inertial mass: -0.6 is "
     "negative"),
    ("<pose>0 0.2 0 0 0 0</pose>", "<pose>0 0.2 0 0 0</pose>", 18,
     "joint coupler_rocker: pose: expected 6 numbers"),
    ("<child>rocker</child>\n      <pose>", "<child>rockerr</child>\n      <pose>", 17,
     "joint coupler_rocker: child 'rockerr' is not a <link> of the model"),
    ('<model name="four_bar">', '<model name="four_bar"><include><uri>x</uri></include>', 3,
     "<include>"),
])
def test_bad_sdf_is_refused_at_its_line(old, new, line, fragment, tmp_path):
    assert old in FOUR_BAR
    sdf = tmp_path / "bad.sdf"
    sdf.write_text(FOUR_BAR.replace(old, new, 1))
    res = run("import-sdf", sdf, "-o", tmp_path / "out.yaml")
    refused(res, f"{sdf}:{line}:", fragment)
    assert not (tmp_path / "out.yaml").exists()


def test_floating_sdf_with_loops_is_refused(tmp_path):
    sdf = tmp_path / "four_bar.sdf"
    sdf.write_text(FOUR_BAR)
    refused(run("import-sdf", sdf, "--floating", "-o", tmp_path / "o.yaml"),
            f"{sdf}:17:5:", "joint coupler_rocker: closes a loop: closed loops on a floating "
            "base are not supported")


# --- Cassie ---------------------------------------------------------------------------------

def _cassie(tmp_path):
    from helpers.sdf_reference import SdfReference

    from symgen.formats.sdf import as_read

    sdf = CASSIE / "cassie_v2.sdf"
    out, output = imported(tmp_path, "import-sdf", sdf, out="cassie.yaml")
    text = as_read(sdf)  # the angles the import reads (author-rounded pi/2 exact)
    return (out, output, SdfReference(text, "pelvis", loops=False, parallel=PARALLEL),
            SdfReference(text, "pelvis", loops=True, parallel=PARALLEL))


@needs_erd
def test_cassie_imports_and_agrees_with_pinocchio_s_sdf_model(tmp_path):
    """cassie_v2.sdf: 22 revolute joints and 4 ball joints, 4 loops (each leg's
    achilles rod on the hip pitch and its plantar rod on the foot); the table against the
    reference model of the file (Pinocchio's SDF parser's construction): every link frame's
    pose, rnea and crba of the tree at random q; at configurations the table closes (its
    loops solved on all six equations), Pinocchio's loop constraints (the 6D welds of the
    links' copies, their ball joints set to close the orientation) vanish."""
    out, output, tree, loops = _cassie(tmp_path)
    assert "wrote" in output and "30 joints (18 of them passive), 4 fixed frames, 4 cut " \
        "frames (closed loops)" in output
    assert "the structure has 12 degrees of freedom" in output
    assert "axes 5.4e-07 rad from parallel read as parallel" in output
    # the knee and heel springs: left out, said at their lines
    assert f"{CASSIE / 'cassie_v2.sdf'}:310:9: joint left-knee-shin-joint: spring_stiffness " \
        "1500 left out: a table has no joint springs" in output
    assert output.count("spring_stiffness") == 4
    for cut in ("left-pitch-rod-joint", "left-plantar-foot-joint", "right-pitch-rod-joint",
                "right-plantar-foot-joint"):
        assert f"{cut} (spherical" in output
    ref = LoopReference.from_table(out)
    top = yaml.safe_load(out.read_text())
    Z = np.array(top["Z"], dtype=float)
    names = labels(out)
    joint_names = [names[j] for j in ref.joint_frames]
    assert len(joint_names) == 30 and ref.n_loops == 4 and len(ref.actuated) == 12
    shared = [i for i, n in enumerate(joint_names) if n in tree.joint_id]
    assert len(shared) == 22  # every SDF joint of the tree; 8 added for the ball cuts
    child = {j["name"]: j["child"] for j in tree.joints}
    T0 = ref.transforms(np.zeros(ref.n))
    W0 = {i: tree.link_pose(tree.configuration({}), child[joint_names[i]]) for i in shared}
    C = {i: np.linalg.inv(Z @ T0[ref.joint_frames[i]]) @ W0[i] for i in shared}
    import pinocchio as pin

    closed_tree = PinocchioClosed(ref)
    closed_tree.model.gravity.linear[:] = np.array(top["gravity"], float)
    rv = [tree.v_index(joint_names[i]) for i in shared]
    rng = np.random.default_rng(1)
    worst = {"pose": 0.0, "rnea": 0.0, "crba": 0.0}
    for _ in range(5):
        q, qd = np.zeros(ref.n), np.zeros(ref.n)
        q[shared], qd[shared] = rng.uniform(-0.6, 0.6, 22), rng.uniform(-1, 1, 22)
        pq = tree.configuration({joint_names[i]: q[i] for i in shared})
        T = ref.transforms(q)
        for i in shared:
            got = Z @ T[ref.joint_frames[i]] @ C[i]
            want = tree.link_pose(pq, child[joint_names[i]])
            worst["pose"] = max(worst["pose"], float(np.abs(got - want).max()))
        M, h = closed_tree.tree_terms(q, qd)
        pv = np.zeros(tree.model.nv)
        pv[rv] = qd[shared]
        d = tree.model.createData()
        Mr = pin.crba(tree.model, d, pq)
        Mr = np.triu(Mr) + np.triu(Mr, 1).T
        hr = pin.rnea(tree.model, d, pq, pv, np.zeros(tree.model.nv))
        worst["crba"] = max(worst["crba"], float(np.abs(M[np.ix_(shared, shared)]
                                                       - Mr[np.ix_(rv, rv)]).max()))
        worst["rnea"] = max(worst["rnea"], float(np.abs(h[shared] - hr[rv]).max()
                                                 / np.abs(hr).max()))
    assert worst["pose"] < 1e-12, worst
    assert worst["crba"] < 1e-11, worst
    assert worst["rnea"] < 1e-9, worst
    # the loops: closed by the table, closed for Pinocchio's constraint models
    assert ref.closure_error(np.zeros(ref.n)) < 1e-12
    assert len(loops.constraints) == 4
    residuals = []
    # the hips' joints (in no loop) anywhere; the loops' actuated joints (knee, knee spring,
    # foot) near the file's configuration: the knee spring at +0.1 rad already puts the
    # achilles rod out of reach (no closed configuration: the solver stalls at 5e-3)
    in_loops = ("knee-op", "knee-shin-joint", "foot-op")
    spread = np.array([0.05 if joint_names[k].endswith(in_loops) else 0.5
                       for k in ref.actuated])
    for q in closed_configurations(ref, np.random.default_rng(7), 6, spread):
        pq = loops.configuration({n: q[i] for i, n in enumerate(joint_names)
                                  if n in loops.joint_id and loops.model.joints[
                                      loops.joint_id[n]].nq == 1})
        residuals.append(loops.constraint_residual(loops.close_balls(pq)))
    # the loops' reference at q = 0 (the file's configuration) is closed to the SDF's rounding
    open_gap = loops.constraint_residual(loops.close_balls(
        loops.configuration({n: 0.3 for n in joint_names if n in tree.joint_id})))
    assert max(residuals) < 1e-10, residuals
    assert open_gap > 1e-3  # an arbitrary configuration is not closed: the check can fail


@needs_erd
def test_cassie_with_gearboxes_is_refused_at_their_lines(tmp_path):
    """cassie.sdf couples each motor to its joint by a gearbox joint (a ratio between two
    joints' motions), which a table cannot hold: refused, every gearbox at its line."""
    sdf = CASSIE / "cassie.sdf"
    res = run("import-sdf", sdf, "-o", tmp_path / "cassie.yaml")
    lines = [ln for ln in res.output.splitlines() if "gearbox" in ln]
    refused(res, f"{sdf}:130:5: joint left-roll-joint: type 'gearbox': it couples two "
            "motions (a gearbox ratio, a screw's pitch), which a table cannot say; model it "
            "as a revolute or prismatic joint")
    assert len(lines) == 10
    assert not (tmp_path / "cassie.yaml").exists()


@needs_erd
@pytest.mark.slow
def test_cassie_generated_closed_model_closes_its_loops(tmp_path):
    """symgen's generated Python closed model of Cassie (minutes to build): from a seed
    near the closed configuration, its ``passive`` finds the reference's passive joints and
    every loop closes."""
    from helpers.generated import import_module

    import symgen

    out, _output, _tree, _loops = _cassie(tmp_path)
    robot = symgen.load(out)
    built = symgen.build(robot, ["closed"])
    files = symgen.render(robot, built, ["python"], models=["closed"])
    symgen.write(tmp_path / "gen", files, force=True)
    py = import_module(tmp_path / "gen" / f"{robot.name}.py", robot.name)
    ref = LoopReference.from_table(out)
    for q, qp in _generated_passive(py, ref, out):
        np.testing.assert_allclose(qp, q[ref.passive], atol=1e-9)
        assert ref.closure_error(ref.full(q[ref.actuated], qp)) < 1e-10


def _generated_passive(py, ref, out):
    """(closed configuration, the generated passive joints from a seed 1e-3 rad off: its
    solver takes 6 Gauss-Newton steps from the previous solution, and from 1e-2 rad off it
    may not reach 1e-10 on Cassie: Singular)"""
    joint_names = [labels(out)[j] for j in ref.joint_frames]
    in_loops = ("knee-op", "knee-shin-joint", "foot-op")
    spread = np.array([0.05 if joint_names[k].endswith(in_loops) else 0.5
                       for k in ref.actuated])
    for q in closed_configurations(ref, np.random.default_rng(4), 3, spread):
        qp = py.passive(q[ref.actuated], q[ref.passive] + 1e-3)
        yield q, np.asarray(qp[-1] if isinstance(qp, tuple) else qp, float).ravel()
