"""Coupled (mimic) joints: q_j = k q_master + c, every model in the independent joints.

References, never symgen's output:
- URDF robots (the Robotiq 2F-85-like fixture, example-robot-data's Panda with its two
  fingers, its Talos gripper): Pinocchio 4's ``buildModelFromUrdf(path, mimic=True)``,
  whose mimic joints have nq = nv = 0 and whose rnea / crba / gravity are the projected
  quantities on the primary joints (checked here against the full model projected in numpy);
  friction and damping from the URDF's ``<dynamics>``, read here with ElementTree, and
  projected with the URDF's own multipliers;
- the hand-written table ``tests/tables_mimic/coupled_tree.yaml``: a Pinocchio model built
  from the table through ``tests/helpers/khalil.py`` (every joint independent), evaluated
  at q = G q_a + c and projected in numpy (J G, G' tau, G' A G), random consistent bodies,
  rotor inertia and friction on every joint.
Python and C (gcc and clang, loaded through ctypes)."""

from __future__ import annotations

import re
import shutil
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from helpers.edges import CASES, ROOT, assert_clean_refusal, symgen_cli
from helpers.generated import CLibrary, compile_shared, compilers, generate

import symgen
from symgen.description.errors import TableError

pin = pytest.importorskip("pinocchio")

GRIPPER = CASES / "robotiq_2f85_like.urdf"
TABLE = ROOT / "tests" / "tables_mimic" / "coupled_tree.yaml"


def _erd() -> Path | None:
    import site

    for base in site.getsitepackages():
        p = Path(base) / "cmeel.prefix" / "share" / "example-robot-data" / "robots"
        if p.is_dir():
            return p
    return None


ERD = _erd()
needs_erd = pytest.mark.skipif(ERD is None, reason="example-robot-data is not installed")


# --- generated code, Python and C ---------------------------------------------------------

class Generated:
    """A robot's generated Python module and its C compiled by every compiler found."""

    def __init__(self, robot, folder: Path, models):
        from symgen.backends.c.printer import print_function

        built = symgen.build(robot, models)
        symgen.write(folder / robot.name, symgen.render(robot, built, ("c", "python")))
        self.robot = robot
        self.py = symgen.generated_module(robot.name, folder)
        functions = [print_function(b.program, robot.name) for b in built]
        for f in functions:
            object.__setattr__(f, "name", f.name[len(robot.name) + 1:])
        src = folder / robot.name / f"{robot.name}.c"
        self.c = {cc: CLibrary(compile_shared([src], folder / f"lib_{cc}.so", cc),
                               robot.name, functions) for cc in compilers()}
        self.programs = {b.program.name: b.program for b in built}

    def call(self, name, *args):
        """The Python function's result, checked equal to every C build's (1e-12)."""
        py = np.ravel(getattr(self.py, name)(*args))
        for cc, lib in self.c.items():
            np.testing.assert_allclose(lib.call(name, *args), py, rtol=1e-12, atol=1e-13,
                                       err_msg=f"{name}: {cc} against Python")
        return py


def _import(urdf: Path, tmp_path: Path, *options) -> symgen.Robot:
    local = tmp_path / urdf.name
    if not local.exists():
        shutil.copy(urdf, local)
    res = symgen_cli("import-urdf", local.name, *options, "-o", "robot.yaml", cwd=tmp_path)
    assert "Traceback" not in res.text, res.text
    assert res.rc == 0, res.text
    return symgen.load(tmp_path / "robot.yaml")


# --- the URDF's own couplings and friction, read here -------------------------------------

def urdf_couplings(urdf: Path) -> dict[str, tuple[str, float, float]]:
    """Movable joint -> (master, k, c) of its <mimic> (k = 1, c = 0 by default)."""
    out = {}
    for el in ET.parse(urdf).getroot().findall("joint"):
        m = el.find("mimic")
        if m is not None and el.get("type") != "fixed":
            out[el.get("name")] = (m.get("joint"), float(m.get("multiplier", 1)),
                                   float(m.get("offset", 0)))
    return out


def urdf_friction(urdf: Path) -> dict[str, tuple[float, float]]:
    """Joint -> (Coulomb friction, viscous damping) from <dynamics>."""
    out = {}
    for el in ET.parse(urdf).getroot().findall("joint"):
        d = el.find("dynamics")
        out[el.get("name")] = ((float(d.get("friction", 0) or 0),
                                float(d.get("damping", 0) or 0)) if d is not None else (0, 0))
    return out


class MimicReference:
    """Pinocchio's mimic model of a URDF (``mimic=True``) and the full one, the table's
    independent joints matched to Pinocchio's by name; the other joints of the file (an
    arm carrying the gripper) at their neutral position and at rest; poses in the frame
    of the table's base link."""

    def __init__(self, urdf: Path, robot, base: str | None = None):
        self.mim = pin.buildModelFromUrdf(str(urdf), True)
        self.full = pin.buildModelFromUrdf(str(urdf))
        self.dm, self.df = self.mim.createData(), self.full.createData()
        self.robot = robot
        self.base = base
        self.cps = urdf_couplings(urdf)
        self.fric = urdf_friction(urdf)
        self.labels = [f.label for f in robot.independent]
        self.v_index = [self.mim.joints[self.mim.getJointId(n)].idx_v for n in self.labels]
        assert self.mim.nq == self.mim.nv  # no continuous joint among those compared
        # the full model's joints coupled to the table's independent ones: G and c
        self.names = [n for n in self.full.names[1:]]
        m = len(self.labels)
        self.G = np.zeros((self.full.nv, m))
        self.c = np.zeros(self.full.nq)
        for name in self.names:
            jm = self.full.joints[self.full.getJointId(name)]
            master, k, c = self.cps.get(name, (name, 1.0, 0.0))
            if master in self.labels:
                self.G[jm.idx_v, self.labels.index(master)] = k
                self.c[jm.idx_q] = c
        self.G_mim = np.zeros((self.mim.nv, m))
        for a, v in enumerate(self.v_index):
            self.G_mim[v, a] = 1.0

    def _base(self, data, model) -> np.ndarray:
        if self.base is None:
            return np.eye(4)
        return np.linalg.inv(data.oMf[model.getFrameId(self.base)].homogeneous)

    def configure(self, qa, qda=None, qdda=None):
        """Mimic-model q, v, a for the table's independent values."""
        q = pin.neutral(self.mim)
        v, a = np.zeros(self.mim.nv), np.zeros(self.mim.nv)
        for k, idx in enumerate(self.v_index):
            q[idx] = qa[k]
            v[idx] = 0 if qda is None else qda[k]
            a[idx] = 0 if qdda is None else qdda[k]
        return q, v, a

    def pose(self, label: str, qa) -> np.ndarray:
        q, _, _ = self.configure(qa)
        pin.framesForwardKinematics(self.mim, self.dm, q)
        return self._base(self.dm, self.mim) @ self.dm.oMf[self.mim.getFrameId(label)].homogeneous

    def jacobian(self, label: str, qa) -> np.ndarray:
        """6 x m [v; w] of the frame's origin in the base link's frame: the full model's
        Jacobian at q = G qa + c times G (numpy), checked against the mimic model's."""
        qf = self.G @ qa + self.c
        pin.computeJointJacobians(self.full, self.df, qf)
        pin.updateFramePlacements(self.full, self.df)
        J = np.reshape(pin.getFrameJacobian(self.full, self.df, self.full.getFrameId(label),
                                            pin.LOCAL_WORLD_ALIGNED), (6, -1)) @ self.G
        q, _, _ = self.configure(qa)
        pin.computeJointJacobians(self.mim, self.dm, q)
        pin.updateFramePlacements(self.mim, self.dm)
        Jm = np.reshape(pin.getFrameJacobian(self.mim, self.dm, self.mim.getFrameId(label),
                                             pin.LOCAL_WORLD_ALIGNED), (6, -1)) @ self.G_mim
        np.testing.assert_allclose(Jm, J, atol=1e-13, err_msg="Pinocchio's mimic Jacobian")
        R = self._base(self.df, self.full)[:3, :3]
        return np.vstack([R @ J[:3], R @ J[3:]])

    def friction(self, qda) -> np.ndarray:
        """G' (FS sign(qd) + FV qd) over every coupled joint, qd = G qda."""
        qd = self.G @ qda
        f = np.zeros(self.full.nv)
        for name in self.names:
            jm = self.full.joints[self.full.getJointId(name)]
            if jm.nv == 1:
                fs, fv = self.fric.get(name, (0.0, 0.0))
                f[jm.idx_v] = fs * np.sign(qd[jm.idx_v]) + fv * qd[jm.idx_v]
        return self.G.T @ f

    def idm(self, qa, qda, qdda) -> np.ndarray:
        q, v, a = self.configure(qa, qda, qdda)
        tau = pin.rnea(self.mim, self.dm, q, v, a) @ self.G_mim + self.friction(qda)
        qf = self.G @ qa + self.c
        full = self.G.T @ pin.rnea(self.full, self.df, qf, self.G @ qda, self.G @ qdda) \
            + self.friction(qda)
        np.testing.assert_allclose(tau, full, rtol=1e-12, atol=1e-14,
                                   err_msg="Pinocchio's mimic rnea against G' rnea")
        return tau

    def inertia(self, qa) -> np.ndarray:
        q, _, _ = self.configure(qa)
        A = np.atleast_2d(pin.crba(self.mim, self.dm, q))
        A = np.triu(A) + np.triu(A, 1).T
        return self.G_mim.T @ A @ self.G_mim

    def gravity(self, qa) -> np.ndarray:
        q, _, _ = self.configure(qa)
        return pin.computeGeneralizedGravity(self.mim, self.dm, q) @ self.G_mim


def _tree_chi(robot) -> np.ndarray:
    """The tree's base parameters in numbers (a numeric table's grouping relations)."""
    from symgen.models.dynamics import base_of

    consts = {sp.Symbol(k, real=True): v for k, v in robot.constants.items()}
    return np.array([float(sp.sympify(v).subs(consts)) for v in base_of(robot).values])


def _random(robot, rng):
    lims = [f.limits or (-1.5, 1.5) for f in robot.independent]
    return (np.array([rng.uniform(lo, hi) for lo, hi in lims]),
            rng.uniform(-2, 2, robot.nq), rng.uniform(-3, 3, robot.nq))


def check_urdf_robot(g: Generated, ref: MimicReference, rng, samples: int = 8,
                     tool: str | None = None) -> dict:
    """Every pose of a labelled fixed frame (and ``tool`` at E), its Jacobian, idm,
    inertia, gravity, ddm and regressor times the coupled base parameters, against the
    reference; returns the largest errors."""
    robot = g.robot
    m = robot.nq
    last = robot.frames[-1].j
    leaves = {f.label: f.j for f in robot.frames if f.sigma == 2 and f.label}
    chi = _tree_chi(robot)
    chi_m = g.call("base_parameters_mimic", chi) if "base_parameters_mimic" in g.programs \
        else chi
    worst = {"pose": 0.0, "jacobian": 0.0, "dynamics": 0.0}
    Z = np.eye(4) if robot.Z is None else np.array(robot.Z, dtype=float)
    for _ in range(samples):
        qa, qda, qdda = _random(robot, rng)
        targets = [(label, k) for label, k in leaves.items()]
        if tool is not None:
            targets.append((tool, None))
        for label, k in targets:
            if k is None or k == last:
                T = g.call("dgm", qa).reshape(4, 4)
                J = g.call("jacobian_tool" if k is None else "jacobian", qa).reshape(6, m)
            else:
                T = g.call(f"dgm_frame_{k}", qa).reshape(4, 4)
                J = g.call(f"jacobian_frame_{k}", qa).reshape(6, m)
            ref_T = ref.pose(label, qa)
            worst["pose"] = max(worst["pose"], float(np.abs(T - ref_T).max()))
            np.testing.assert_allclose(T, ref_T, atol=1e-11, err_msg=label)
            R = Z[:3, :3]
            J0 = np.vstack([R @ J[:3], R @ J[3:]])  # 0J in the base link's frame (Z)
            ref_J = ref.jacobian(label, qa)
            worst["jacobian"] = max(worst["jacobian"], float(np.abs(J0 - ref_J).max()))
            np.testing.assert_allclose(J0, ref_J, atol=1e-11, err_msg=f"J {label}")
        tau = ref.idm(qa, qda, qdda)
        A, Q = ref.inertia(qa), ref.gravity(qa)
        scale = max(1.0, np.abs(tau).max())
        got = {"idm": g.call("idm", qa, qda, qdda), "inertia": g.call("inertia", qa),
               "gravity": g.call("gravity", qa)}
        for name, mine, theirs in (("idm", got["idm"], tau), ("inertia", got["inertia"],
                                   A.ravel()), ("gravity", got["gravity"], Q)):
            err = float(np.abs(mine - theirs).max()) / max(1.0, np.abs(theirs).max())
            worst["dynamics"] = max(worst["dynamics"], err)
            np.testing.assert_allclose(mine, theirs, rtol=1e-10, atol=1e-12 * scale,
                                       err_msg=name)
        H = ref.idm(qa, qda, np.zeros(m))
        qdd = g.call("ddm", qa, qda, tau)
        np.testing.assert_allclose(qdd, np.linalg.solve(A, tau - H), rtol=1e-8, atol=1e-9,
                                   err_msg="ddm")
        np.testing.assert_allclose(qdd, qdda, rtol=1e-8, atol=1e-8, err_msg="ddm")
        Phi = g.call("regressor", qa, qda, qdda).reshape(m, -1)
        np.testing.assert_allclose(Phi @ chi_m, tau, rtol=1e-9, atol=1e-11 * scale,
                                   err_msg="regressor")
    return worst


URDF_MODELS = ("dgm", "jacobian", "idm", "inertia", "gravity", "ddm", "regressor")


# --- the Robotiq 2F-85-like gripper -------------------------------------------------------

def test_gripper_every_model_against_pinocchio_mimic(tmp_path):
    """``import-urdf --tree``: one independent joint (finger_joint), five mimic joints
    (two with k = -1, one with an offset); both pads' poses and Jacobians, idm (URDF
    damping and friction), inertia, gravity, ddm and regressor, Python and C."""
    robot = _import(GRIPPER, tmp_path, "--tree")
    assert robot.nq == 1 and robot.dof == 6
    mim = {f.label: (robot.frame(f.mimic.joint).label, float(f.mimic.multiplier),
                     float(f.mimic.offset)) for f in robot.joints if f.mimic is not None}
    assert mim == urdf_couplings(GRIPPER)
    g = Generated(robot, tmp_path / "gen", URDF_MODELS)
    assert g.py.NQ == 1
    ref = MimicReference(GRIPPER, robot)
    worst = check_urdf_robot(g, ref, np.random.default_rng(1), samples=15)
    print(f"gripper: {worst}")
    # the coupling ties the six links to one coordinate: fewer base parameters than the tree
    doc = g.programs["base_parameters_mimic"].doc
    n_m, n_t = map(int, re.search(r"\((\d+), against (\d+)", doc).groups())
    assert n_m < n_t, doc


def test_gripper_chain_import_models_the_followers(tmp_path):
    """``--tip left_pad``: the mimic joints off that chain follow its finger_joint and
    carry links that move with it: imported as branches (a note says so), not locked, so
    that the dynamics match Pinocchio's mimic model and the other pad's pose is right."""
    shutil.copy(GRIPPER, tmp_path / GRIPPER.name)
    res = symgen_cli("import-urdf", GRIPPER.name, "--tip", "left_pad", "-o", "robot.yaml",
                     cwd=tmp_path)
    assert res.rc == 0, res.text
    text = (tmp_path / "robot.yaml").read_text()
    assert "follow joints of the chain: the links they carry are modelled" in text
    robot = symgen.load(tmp_path / "robot.yaml")
    assert robot.frames[-1].label == "left_pad" and robot.nq == 1
    g = Generated(robot, tmp_path / "gen", URDF_MODELS)
    check_urdf_robot(g, MimicReference(GRIPPER, robot), np.random.default_rng(2), samples=6)


def test_urdf_mimic_refusals(tmp_path):
    """A cycle of couplings, a master of another type, a multiplier that is no number, a
    master off the chain and a floating base: each refused by joint name (the floating
    base at the URDF's joint, not at the table that is never written), exit 2, nothing
    written."""
    text = GRIPPER.read_text()
    cases = {
        "cycle": (text.replace('<limit lower="0" upper="0.8" effort="60" velocity="2.0"/>\n'
                               '    <dynamics damping="0.02" friction="0.01"/>',
                               '<limit lower="0" upper="0.8" effort="60" velocity="2.0"/>\n'
                               '    <mimic joint="right_outer_knuckle_joint"/>', 1),
                  ["--tree"], "its <mimic> couplings form a cycle"),
        "word": (text.replace('multiplier="-1" offset="0"/>', 'multiplier="minus one"/>', 1),
                 ["--tree"], "mimic multiplier: expected a number, got 'minus one'"),
        "type": (text.replace('<joint name="right_inner_finger_joint" type="revolute">',
                              '<joint name="right_inner_finger_joint" type="prismatic">'),
                 ["--tree"], "(prismatic) follows joint finger_joint (revolute)"),
        "off_chain": (text, ["--base", "left_outer_finger", "--tip", "left_pad"],
                      "joint left_inner_finger_joint: follows joint finger_joint (<mimic>), "
                      "which is not on the chain"),
    }
    cases["floating"] = (text, ["--floating"],
                         "floating.urdf:88:3: joint left_inner_knuckle_joint: "
                         "follows joint finger_joint (<mimic>): mimic joints on a floating "
                         "base are not supported")
    for name, (body, options, message) in cases.items():
        (tmp_path / f"{name}.urdf").write_text(body)
        res = symgen_cli("import-urdf", f"{name}.urdf", *options, "-o", f"{name}.yaml",
                         cwd=tmp_path)
        assert_clean_refusal(res)
        assert message in res.err, (name, res.err)
        assert not (tmp_path / f"{name}.yaml").exists()


# --- example-robot-data: Panda with its fingers, Talos gripper ---------------------------

@needs_erd
@pytest.mark.parametrize("options", [["--tips", "panda_leftfinger,panda_rightfinger"],
                                     ["--tip", "panda_leftfinger"]],
                         ids=["tips", "tip"])
def test_panda_with_its_fingers(options, tmp_path):
    """panda_finger_joint2 mimics panda_finger_joint1 (prismatic): eight independent
    joints. With ``--tip panda_leftfinger`` the right finger follows a joint of the chain
    and is modelled as a branch. Both fingers' poses and Jacobians, and the dynamics,
    against Pinocchio's mimic model."""
    urdf = ERD / "panda_description/urdf/panda.urdf"
    robot = _import(urdf, tmp_path, *options)
    assert robot.nq == 8 and robot.dof == 9
    assert [f.label for f in robot.joints if f.mimic is not None] == ["panda_finger_joint2"]
    g = Generated(robot, tmp_path / "gen", URDF_MODELS)
    worst = check_urdf_robot(g, MimicReference(urdf, robot), np.random.default_rng(3),
                             samples=6)
    print(f"panda {options}: {worst}")


def _talos_gripper(tmp_path: Path) -> Path:
    """example-robot-data's Talos left arm, its gripper's mimic joints made revolute:
    the file declares them fixed (so urdfdom and Pinocchio ignore their <mimic>), but gives
    each its axis, limits and <mimic> of gripper_left_joint (k = 1 or -1), and a Gazebo
    mimic plugin: the gripper's linkage as its author describes it."""
    text = (ERD / "talos_data/robots/talos_left_arm.urdf").read_text()

    def revolute(match):
        block = match.group(0)
        return block.replace('type="fixed"', 'type="revolute"') if "<mimic" in block \
            else block

    text = re.sub(r"<joint name=\"[^\"]+\" type=\"fixed\">.*?</joint>", revolute, text,
                  flags=re.S)
    # Pinocchio 4 adds a mimic joint only after its primary and visits a link's child
    # joints in name order: gripper_left_inner_double_joint would come before
    # gripper_left_joint ("The parent joint of the mimic joint is not in the kinematic
    # tree"), so the primary is renamed to sort first
    text = text.replace('"gripper_left_joint"', '"gripper_left_a_joint"')
    out = tmp_path / "talos_left_gripper.urdf"
    out.write_text(text)
    return out


@needs_erd
def test_talos_gripper(tmp_path):
    """The Talos gripper from its base link (``--base gripper_left_base_link --tree``):
    gripper_left_joint and six mimic joints (five with k = -1), damping and friction
    1.0 on the master; the arm carrying it at rest at its neutral position in Pinocchio."""
    urdf = _talos_gripper(tmp_path)
    assert len(urdf_couplings(urdf)) == 6
    robot = _import(urdf, tmp_path, "--base", "gripper_left_base_link", "--tree")
    assert [f.label for f in robot.independent] == ["gripper_left_a_joint"]
    assert robot.dof == 7
    g = Generated(robot, tmp_path / "gen", URDF_MODELS)
    ref = MimicReference(urdf, robot, base="gripper_left_base_link")
    worst = check_urdf_robot(g, ref, np.random.default_rng(4), samples=8)
    print(f"talos gripper: {worst}")


@needs_erd
def test_talos_fixed_joints_with_mimic_are_fixed(tmp_path):
    """As shipped, the Talos gripper's mimic joints are fixed: their <mimic> is ignored
    (as Pinocchio ignores it), with a note; the arm imports with the gripper's one joint."""
    urdf = ERD / "talos_data/robots/talos_left_arm.urdf"
    robot = _import(urdf, tmp_path, "--tree")
    assert not robot.coupled
    assert "joint gripper_left_inner_double_joint is fixed: its <mimic> is ignored" in \
        (tmp_path / "robot.yaml").read_text()


# --- a hand-written table against Pinocchio built from it ---------------------------------

def test_table_every_model_against_projected_pinocchio(tmp_path):
    """``coupled_tree.yaml`` (q3 = K3 q2 + 0.3 with K3 = -0.5, q6 = -q5 prismatic, a
    branch, a tool frame E): every generated function, Python and C (gcc, clang), against
    the table's tree in Pinocchio (khalil.py) at q = G q_a + c, projected in numpy."""
    from helpers.dynamics import friction as tree_friction
    from helpers.dynamics import pinocchio_dynamics, standard_values, std_vector
    from helpers.khalil import add_tool_frame, frame_jacobian, numeric_values

    gen = generate(TABLE, tmp_path)
    robot = gen.robot
    assert (robot.dof, robot.nq) == (6, 4) and gen.py.NQ == 4
    rng = np.random.default_rng(5)
    std = standard_values(robot, rng)
    for f in robot.joints:  # rotor inertia and friction on every joint, the mimic ones too
        std[f.j].update(IA=rng.uniform(0.01, 0.1), FS=rng.uniform(0.1, 0.5),
                        FV=rng.uniform(0.1, 0.5))
    g3 = -9.81
    model, ids, data = pinocchio_dynamics(robot, std, np.array([0, 0, g3]))
    tool = add_tool_frame(model, robot, numeric_values(robot), ids)
    data = model.createData()
    # G and c from the parsed table: joint order of the table = Pinocchio's v order here
    joints = list(robot.joints)
    vidx = [model.joints[ids[f.j]].idx_v for f in joints]
    ind = [f.j for f in robot.independent]
    G = np.zeros((model.nv, len(ind)))
    c = np.zeros(model.nq)
    for f, v in zip(joints, vidx):
        if f.mimic is None:
            G[v, ind.index(f.j)] = 1
        else:
            G[v, ind.index(f.mimic.joint)] = float(f.mimic.multiplier.subs(
                {sp.Symbol(k, real=True): x for k, x in robot.constants.items()}))
            c[v] = float(f.mimic.offset)
    perm = np.array(vidx)  # Pinocchio's vector in the table's joint order
    stdv = std_vector(robot, std)
    grav = np.array([g3])
    base = gen.py.base_parameters(stdv)
    chi_m = gen.py.base_parameters_mimic(base)
    libs = [gen.c, *gen.c_other.values()]

    def call(name, *args):
        py = np.ravel(getattr(gen.py, name)(*args))
        for lib in libs:
            np.testing.assert_allclose(lib.call(name, *args), py, rtol=1e-12, atol=1e-13,
                                       err_msg=name)
        return py

    def fric(qd_tree):
        f = np.zeros(model.nv)
        f[perm] = tree_friction(robot, std, qd_tree[perm])
        return f

    m = robot.nq
    leaves = {7: ids[7], 8: ids[8]}
    for _ in range(12):
        qa, qda, qdda = (rng.uniform(-1.5, 1.5, m), rng.uniform(-2, 2, m),
                         rng.uniform(-3, 3, m))
        q, qd, qdd = G @ qa + c, G @ qda, G @ qdda
        pin.forwardKinematics(model, data, q, qd, qdd)
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        T_all = call("transforms", qa).reshape(-1, 4, 4)
        for f in robot.frames:
            np.testing.assert_allclose(T_all[f.j - 1], ids.pose(data, f.j), atol=1e-12)
        np.testing.assert_allclose(call("dgm", qa).reshape(4, 4),
                                   data.oMf[tool].homogeneous, atol=1e-12)
        np.testing.assert_allclose(call("dgm_frame_7", qa).reshape(4, 4),
                                   ids.pose(data, 7), atol=1e-12)
        rf = pin.LOCAL_WORLD_ALIGNED
        for name, j in (("jacobian", 8), ("jacobian_frame_7", 7)):
            J = frame_jacobian(model, data, ids, j, rf) @ G
            np.testing.assert_allclose(call(name, qa).reshape(6, m), J, atol=1e-12,
                                       err_msg=name)
        Jt = pin.getFrameJacobian(model, data, tool, rf) @ G
        np.testing.assert_allclose(call("jacobian_tool", qa).reshape(6, m), Jt, atol=1e-12)
        v = pin.getFrameVelocity(model, data, leaves[8], rf).vector
        a = pin.getFrameClassicalAcceleration(model, data, leaves[8], rf).vector
        np.testing.assert_allclose(call("velocity", qa, qda), v, atol=1e-12)
        np.testing.assert_allclose(call("acceleration", qa, qda, qdda), a, atol=1e-11)
        pin.forwardKinematics(model, data, q, qd, 0 * qd)
        a0 = pin.getFrameClassicalAcceleration(model, data, leaves[8], rf).vector
        np.testing.assert_allclose(call("jdot_qdot", qa, qda), a0, atol=1e-11)
        # dynamics, projected: G' (rnea + friction), G' A G (armature on the diagonal)
        tau = G.T @ (pin.rnea(model, data, q, qd, qdd) + fric(qd))
        H = G.T @ (pin.rnea(model, data, q, qd, 0 * qd) + fric(qd))
        Q = G.T @ pin.computeGeneralizedGravity(model, data, q)
        A = pin.crba(model, data, q)
        A = G.T @ (np.triu(A) + np.triu(A, 1).T) @ G
        Cqd = G.T @ (pin.rnea(model, data, q, qd, 0 * qd)) - Q
        tol = dict(rtol=1e-10, atol=1e-10)
        np.testing.assert_allclose(call("idm", qa, qda, qdda, base, grav), tau, **tol)
        np.testing.assert_allclose(call("idm_standard", qa, qda, qdda, stdv, grav), tau,
                                   **tol)
        np.testing.assert_allclose(call("inertia", qa, base).reshape(m, m), A, **tol)
        np.testing.assert_allclose(call("gravity", qa, base, grav), Q, **tol)
        np.testing.assert_allclose(call("h", qa, qda, base, grav), H, **tol)
        C = call("coriolis", qa, qda, base).reshape(m, m)
        np.testing.assert_allclose(C @ qda, Cqd, **tol)
        np.testing.assert_allclose(call("ddm", qa, qda, tau, base, grav), qdda, rtol=1e-8,
                                   atol=1e-9)
        Phi = call("regressor", qa, qda, qdda, grav).reshape(m, -1)
        np.testing.assert_allclose(Phi @ chi_m, tau, **tol)
        fe = rng.uniform(-3, 3, 6)
        R = ids.pose(data, 8)[:3, :3]
        w0 = np.r_[R @ fe[:3], R @ fe[3:]]
        J8 = frame_jacobian(model, data, ids, 8, rf) @ G
        np.testing.assert_allclose(call("idm_wrench", qa, qda, qdda, fe, base, grav),
                                   tau + J8.T @ w0, **tol)
    # the Coriolis matrix of the reduced system: dA/dt - 2C skew (Christoffel form)
    qa, qda = rng.uniform(-1, 1, m), rng.uniform(-1, 1, m)
    h = 1e-6
    Adot = (call("inertia", qa + h * qda, base) - call("inertia", qa - h * qda, base)) \
        .reshape(m, m) / (2 * h)
    S = Adot - 2 * call("coriolis", qa, qda, base).reshape(m, m)
    np.testing.assert_allclose(S, -S.T, atol=1e-7)
    # the couplings group more parameters: fewer base parameters than the tree's
    assert 0 < len(chi_m) < len(base)
    # ikm: J qdot = xdot through Pinocchio's projected Jacobian; the iterative IGM reaches
    # a reachable pose of the terminal frame
    qa = rng.uniform(-1, 1, m)
    pin.computeJointJacobians(model, data, G @ qa + c)
    J = frame_jacobian(model, data, ids, 8, pin.LOCAL_WORLD_ALIGNED) @ G
    xdot = J @ rng.uniform(-1, 1, m)
    qdot = gen.py.ikm(qa, xdot)
    qdot = qdot[0] if isinstance(qdot, tuple) else qdot
    np.testing.assert_allclose(J @ np.ravel(qdot), xdot, atol=1e-9)
    target = np.reshape(gen.py.dgm(qa), (4, 4))  # the pose as the DGM gives it (with E)
    sols = gen.py.igm(target, qa + 0.05)
    assert len(sols) == 1
    np.testing.assert_allclose(np.reshape(gen.py.dgm(sols[0]), (4, 4)), target, atol=1e-10)


# --- the table's checks ---------------------------------------------------------------------

HEAD = "name: t\nframes:\n  - {j: 1, theta: q1}\n"


@pytest.mark.parametrize("frames,anchor,message", [
    ("  - {j: 2, theta: q2, mimic: {joint: 3}}\n", "3}}",
     "frames[2].mimic.joint: frame 3 does not exist (frames 1..2)"),
    ("  - {j: 2, sigma: 1, r: q2, mimic: {joint: 1}}\n", "1}}",
     "frames[2].mimic.joint: frame 1 is a revolute joint, frame 2 a prismatic one: a mimic "
     "joint follows a joint of its own type"),
    ("  - {j: 2, theta: q2, mimic: {joint: 1, multiplier: 0}}\n", "0}}",
     "frames[2].mimic.multiplier: must not be 0"),
    ("  - {j: 2, theta: q2, mimic: {joint: 1, multiplier: 2, offset: 0.1}}\n"
     "  - {j: 3, theta: q3, mimic: {joint: 2, multiplier: 3}}\n", "2, multiplier: 3",
     "frames[3].mimic.joint: frame 2 is itself a mimic joint; follow its master instead: "
     "write mimic: {joint: 1, multiplier: 6, offset: 3/10}"),
    ("  - {j: 2, theta: q2, mimic: {joint: 3}}\n  - {j: 3, theta: q3, mimic: {joint: 2}}\n",
     "3}}", "frames[2].mimic.joint: frame 3 is itself a mimic joint; follow its master "
     "instead (a cycle of couplings: one of them must be an independent joint)"),
    ("  - {j: 2, theta: q2, mimic: {joint: elbow}}\n", "elbow",
     "frames[2].mimic.joint: no frame has the label 'elbow' (labels: none)"),
    ("  - {j: 2, theta: q2, mimic: {joint: 1, ratio: 2}}\n", "ratio",
     "frames[2].mimic.ratio: unknown key"),
    ("  - {j: 2, sigma: 2, mimic: {joint: 1}}\n", "mimic",
     "frames[2].mimic: a fixed frame (sigma = 2) has no joint variable to couple"),
    ("  - {j: 2, theta: q2, mimic: {joint: 2}}\n", "2}}",
     "frames[2].mimic.joint: a joint cannot follow itself"),
    ("parameters: [K]\n" + HEAD[8:] + "  - {j: 2, theta: q2, mimic: {joint: 1, multiplier: K}}\n",
     "K}}", "frames[2].mimic.multiplier: must be a number or an expression of constants; K "
     "is a symbolic parameter"),
])
def test_table_mimic_errors(frames, anchor, message):
    """Each mistake: one line, at the value's own line and column."""
    text = frames if frames.startswith("parameters") else HEAD + frames
    text = ("name: t\n" + text) if not text.startswith("name") else text
    lines = text.splitlines()
    line = next(k for k, ln in enumerate(lines) if "mimic" in ln and anchor in ln) + 1
    col = lines[line - 1].index(anchor, lines[line - 1].index("mimic")) + 1
    with pytest.raises(TableError) as exc:
        symgen.loads(text, "t.yaml")
    assert f"t.yaml:{line}:{col}: {message}" in str(exc.value), str(exc.value)


def test_table_mimic_refused_on_floating_bases_and_closed_structures():
    floating = ("name: t\nbase: floating\nframes:\n  - {j: 1, theta: q1}\n"
                "  - {j: 2, theta: q2, mimic: {joint: 1}}\n")
    with pytest.raises(TableError) as exc:
        symgen.loads(floating, "t.yaml")
    assert "t.yaml:5:23: frames[2].mimic: mimic joints on a floating base are not " \
        "supported" in str(exc.value)
    closed = (ROOT / "robots" / "fourbar.yaml").read_text().replace(
        "theta: q3 + 1.79132958771573}", "theta: q3 + 1.79132958771573, mimic: {joint: 1}}", 1)
    assert "mimic" in closed
    with pytest.raises(TableError) as exc:
        symgen.loads(closed, "fourbar.yaml")
    assert "mimic joints in a closed structure are not supported" in str(exc.value)


def test_cli_show_and_build_of_a_mimic_table(tmp_path):
    """``symgen show`` prints the couplings; the generated C header's NQ is the number of
    independent joints; a table referring to a master by its label."""
    res = symgen_cli("show", TABLE)
    assert res.rc == 0, res.text
    assert "q3 = K3*q2 + 0.3" in res.out and "q6 = -q5" in res.out
    assert "2 mimic joints follow the 4 independent ones (q1, q2, q4, q5)" in res.out
    res = symgen_cli("build", TABLE, "--models", "dgm,idm", "-o", tmp_path, "-q")
    assert res.rc == 0, res.text
    header = (tmp_path / "coupled_tree" / "coupled_tree.h").read_text()
    assert "#define COUPLED_TREE_NQ 4" in header
    assert "void coupled_tree_dgm(const double q[4], double T[16])" in header


def test_export_urdf_writes_the_couplings(tmp_path):
    """``export-urdf`` of the imported gripper writes each mimic joint's <mimic> (its
    master's name, k and c): Pinocchio's mimic model of the exported file gives the
    original table's pad poses and dynamics, and ``import-urdf --tree`` reads the same
    couplings back."""
    robot = _import(GRIPPER, tmp_path, "--tree")
    res = symgen_cli("export-urdf", "robot.yaml", "-o", "export.urdf", cwd=tmp_path)
    assert res.rc == 0, res.text
    exported = tmp_path / "export.urdf"
    assert urdf_couplings(exported) == urdf_couplings(GRIPPER)
    g = Generated(robot, tmp_path / "gen", URDF_MODELS)
    check_urdf_robot(g, MimicReference(exported, robot), np.random.default_rng(6), samples=5)
    back = tmp_path / "back"
    back.mkdir()
    again = _import(exported, back, "--tree")
    assert sorted((f.label, str(f.mimic.multiplier), str(f.mimic.offset),
                   again.frame(f.mimic.joint).label) for f in again.joints if f.mimic) == \
        sorted((f.label, str(f.mimic.multiplier), str(f.mimic.offset),
                robot.frame(f.mimic.joint).label) for f in robot.joints if f.mimic)


def test_identification_refuses_mimic_tables_cleanly(tmp_path):
    """``excite`` (and ``identify``, through the same model) say that couplings are not
    taken into account, exit 2, before any work."""
    res = symgen_cli("excite", TABLE, "-o", "traj.yaml", cwd=tmp_path)
    assert_clean_refusal(res)
    assert "the table has mimic joints; identification does not take couplings" in res.err
    assert not (tmp_path / "traj.yaml").exists()
