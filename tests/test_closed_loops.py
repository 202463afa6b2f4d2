"""Closed structures against Pinocchio: the equivalent tree built from the table through
the test helpers (not symgen's models), the loop closed by the cut joint's point
coincidence. The references: the loops solved by Newton on Pinocchio's frame placements
and Jacobians; W = -Jp^+ Ja from Pinocchio's frame Jacobians; the dynamics projected by
G = [I; W] from rnea, crba and the generalized gravity, and pin.constraintDynamics for the
direct dynamics. Generated C (gcc and clang) and Python."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
from helpers.dynamics import (
    friction,
    gravity_values,
    pinocchio_dynamics,
    standard_values,
    std_vector,
)
from helpers.generated import generate
from helpers.khalil import kk, numeric_values
from helpers.tables import TABLE_PATHS

pin = pytest.importorskip("pinocchio")

CLOSED = [n for n in ("fourbar", "fivebar", "palletizer", "slidercrank") if n in TABLE_PATHS]


class Reference:
    """Pinocchio's tree with an operational frame at each cut frame (cut joint at 0)."""

    def __init__(self, g, seed=3):
        robot = g.robot
        rng = np.random.default_rng(seed)
        self.std = standard_values(robot, rng)
        gravity, self.grav = gravity_values(robot)
        self.model, self.ids, _ = pinocchio_dynamics(robot, self.std, gravity)
        values = numeric_values(robot)
        self.cuts = []
        for cut in robot.cuts:
            f = cut.frame
            geo = [float(sp.sympify(getattr(f, k)).subs(values).subs({f.q: 0}))
                   for k in ("gamma", "b", "alpha", "d", "theta", "r")]
            M = kk(*geo)
            se3 = pin.SE3(M[:3, :3], M[:3, 3])
            parent = self.ids.joint_of[f.ant]
            if f.ant in self.ids.fixed:
                se3 = self.ids.in_joint[f.ant] * se3
            a = self.model.addFrame(pin.Frame(f"cut{f.j}", parent, se3,
                                              pin.FrameType.OP_FRAME))
            c = cut.closes
            if c in self.ids.fixed:
                b = self.ids[c]
            else:
                b = self.model.addFrame(pin.Frame(f"closes{c}", self.ids[c], pin.SE3.Identity(),
                                                  pin.FrameType.OP_FRAME))
            self.cuts.append((a, b))
        self.data = self.model.createData()
        self.robot = robot
        idx = {f.j: k for k, f in enumerate(robot.joints)}
        # Pinocchio's velocity index of each tree joint, in the table's joint order
        self.v = [self.model.joints[self.ids[f.j]].idx_v for f in robot.joints]
        self.act = [idx[f.j] for f in robot.actuated]
        self.pas = [idx[f.j] for f in robot.passive]

    def pin_q(self, q):
        out = np.zeros(self.model.nq)
        out[self.v] = q
        return out

    def residual(self, q):
        pin.framesForwardKinematics(self.model, self.data, self.pin_q(q))
        r = []
        for a, b in self.cuts:
            r.append(self.data.oMf[a].translation - self.data.oMf[b].translation)
        return np.concatenate(r)

    def constraint_jacobian(self, q):
        """Rows: point coincidence of each cut (world axes); columns: table joints."""
        pq = self.pin_q(q)
        pin.computeJointJacobians(self.model, self.data, pq)
        pin.updateFramePlacements(self.model, self.data)
        rows = []
        for a, b in self.cuts:
            Ja = pin.getFrameJacobian(self.model, self.data, a, pin.LOCAL_WORLD_ALIGNED)
            Jb = pin.getFrameJacobian(self.model, self.data, b, pin.LOCAL_WORLD_ALIGNED)
            rows.append((Ja - Jb)[:3][:, self.v])
        return np.vstack(rows)

    def solve(self, qa, q0=None, steps=10):
        n = self.robot.dof
        q = np.zeros(n) if q0 is None else q0.copy()
        start = q[self.act].copy()
        for s in range(1, steps + 1):
            q[self.act] = start + (qa - start) * s / steps
            for _ in range(50):
                r = self.residual(q)
                if np.abs(r).max() < 1e-15:
                    break
                J = self.constraint_jacobian(q)[:, self.pas]
                q[self.pas] -= np.linalg.lstsq(J, r, rcond=None)[0]
        return q

    def W(self, q):
        J = self.constraint_jacobian(q)
        return -np.linalg.pinv(J[:, self.pas], rcond=1e-10) @ J[:, self.act]

    def G(self, q):
        G = np.zeros((self.robot.dof, len(self.act)))
        G[self.act] = np.eye(len(self.act))
        G[self.pas] = self.W(q)
        return G

    def drift(self, q, qd):
        """qdd_p at qdd_a = 0: the point accelerations of each cut must agree."""
        pq, pv = self.pin_q(q), np.zeros(self.model.nv)
        pv[self.v] = qd
        pin.forwardKinematics(self.model, self.data, pq, pv, np.zeros(self.model.nv))
        pin.updateFramePlacements(self.model, self.data)
        acc = []
        for a, b in self.cuts:
            aa = pin.getFrameClassicalAcceleration(self.model, self.data, a,
                                                   pin.LOCAL_WORLD_ALIGNED).linear
            ab = pin.getFrameClassicalAcceleration(self.model, self.data, b,
                                                   pin.LOCAL_WORLD_ALIGNED).linear
            acc.append(aa - ab)
        J = self.constraint_jacobian(q)
        return -np.linalg.pinv(J[:, self.pas], rcond=1e-10) @ np.concatenate(acc)

    def vec(self, x):
        out = np.zeros(self.model.nv)
        out[self.v] = x
        return out

    def back(self, x):
        return np.asarray(x)[self.v]


@pytest.fixture(scope="module", params=CLOSED)
def closed(request, generated_root):
    from conftest import _CACHE

    name = request.param
    if name not in _CACHE:
        _CACHE[name] = generate(TABLE_PATHS[name], generated_root)
    g = _CACHE[name]
    ref = Reference(g)
    params = {"std": std_vector(g.robot, ref.std), "grav": ref.grav}
    params["base"] = np.ravel(g.c.call("base_parameters", params["std"]))
    # every tree base parameter is symbolic in these tables: base is the whole chi
    assert list(g.py.BASE_INPUT_NAMES) == list(g.py.BASE_NAMES)
    params["chi_closed"] = np.ravel(_call(g, "base_parameters_closed", params["base"])[1][0])
    return g, ref, params


def _call(g, name, *args):
    """C (gcc; clang must agree) and Python, as flat arrays."""
    status, c = g.c.call_status(name, *args)
    c = c if isinstance(c, list) else [c]
    for other in g.c_other.values():
        _, oc = other.call_status(name, *args)
        for x, y in zip(c, oc if isinstance(oc, list) else [oc]):
            np.testing.assert_allclose(x, y, rtol=1e-13, atol=1e-13)
    py = getattr(g.py, name)(*args)
    py = py if isinstance(py, tuple) else (py,)
    for x, y in zip(c, py):
        np.testing.assert_allclose(np.ravel(y), x, rtol=1e-12, atol=1e-12)
    return status, c


def _args(g, name, params, **state):
    fn = g.c.functions[name]
    return [state[a.name] if a.name in state else params[a.name]
            for a in fn.args if not a.is_output]


def test_iterative_passive_reports_failure(closed):
    """The iterative solution returns 1 (C) or raises Singular (Python) when it does not
    meet the loop equations, here from a non-finite seed; the outputs are zero, not NaN."""
    g, ref, params = closed
    if not _iterative(g):
        pytest.skip("iterative solution only")
    qa = np.full(len(ref.act), 0.3)
    status, qp = g.c.call_status("passive", qa, np.full(len(ref.pas), np.nan))
    assert status == 1 and np.all(qp == 0)
    with pytest.raises(g.py.Singular):
        g.py.passive(qa, np.full(len(ref.pas), np.nan))
    assert g.c.call_status("passive", qa, ref.solve(qa)[ref.pas] + 0.05)[0] == 0


def _random_qa(g, rng, count):
    lims = [f.limits or (-np.pi, np.pi) for f in g.robot.actuated]
    return [np.array([rng.uniform(lo, hi) for lo, hi in lims]) for _ in range(count)]


def _iterative(g) -> bool:
    return any(a.name == "qp0" for a in g.c.functions["passive"].args)


def _passive(g, ref, qa, rng, seed=None, both=True):
    """q_p from the generated passive: closed form from qa alone; the iterative solution
    from a seed near the solution Pinocchio's Newton finds (or ``seed``)."""
    args = [qa]
    if _iterative(g):
        if seed is None:
            seed = ref.solve(qa)[ref.pas] + rng.uniform(-0.02, 0.02, len(ref.pas))
        args.append(seed)
    status, out = _call(g, "passive", *args) if both else g.c.call_status("passive", *args)
    assert not status
    return out[0] if isinstance(out, list) else out


def _full(ref, qa, qp):
    q = np.zeros(ref.robot.dof)
    q[ref.act], q[ref.pas] = qa, qp
    return q


def test_passive_closes_the_loops(closed):
    """1000 random actuated configurations within the limits: the generated q_p closes
    every loop to 1e-12 in Pinocchio's tree, on the branch Pinocchio's Newton finds from
    the reference configuration."""
    g, ref, params = closed
    rng = np.random.default_rng(0)
    worst = 0.0
    for k, qa in enumerate(_random_qa(g, rng, 1000)):
        qp = _passive(g, ref, qa, rng, both=k < 50)
        q = _full(ref, qa, qp)
        worst = max(worst, np.abs(ref.residual(q)).max())
        if k < 30:
            qn = ref.solve(qa)
            np.testing.assert_allclose(np.angle(np.exp(1j * (qn[ref.pas] - qp))), 0,
                                       atol=1e-10)
    assert worst < 1e-12


def test_passive_branch_is_continuous(closed):
    """Along a smooth sweep of the actuated joints over their range, q_p moves by small
    steps (the assembly branch never switches; angles compared modulo 2 pi)."""
    g, ref, params = closed
    lims = np.array([f.limits or (-np.pi, np.pi) for f in g.robot.actuated])
    t = np.linspace(0, 1, 2001)
    prev = None
    for s in t:
        qa = lims[:, 0] + (lims[:, 1] - lims[:, 0]) * (0.5 + 0.49 * np.sin(2 * np.pi * s
                                                                         + np.arange(len(lims))))
        # the iterative solution starts from the previous one, as in a control loop
        qp = _passive(g, ref, qa, None, seed=prev if prev is not None else np.zeros(
            len(ref.pas)), both=False)
        if prev is not None:
            assert np.abs(np.angle(np.exp(1j * (qp - prev)))).max() < 0.05
        prev = qp


def test_kinematic_constraints(closed):
    g, ref, params = closed
    rng = np.random.default_rng(1)
    for qa in _random_qa(g, rng, 30):
        qp = _passive(g, ref, qa, rng)
        q = _full(ref, qa, qp)
        (W,) = _call(g, "loop_jacobian", *_args(g, "loop_jacobian", {}, qa=qa, qp=qp))[1]
        W = W.reshape(len(ref.pas), len(ref.act))
        np.testing.assert_allclose(W, ref.W(q), atol=1e-10)
        qda, qdda = rng.normal(size=len(ref.act)), rng.normal(size=len(ref.act))
        _, (qdp, qddp) = _call(g, "loop_rates", *_args(g, "loop_rates", {}, qa=qa, qp=qp,
                                                         qda=qda, qdda=qdda))
        np.testing.assert_allclose(qdp, W @ qda, atol=1e-10)
        qd = _full(ref, qda, qdp)
        np.testing.assert_allclose(ref.constraint_jacobian(q) @ qd, 0, atol=1e-10)
        np.testing.assert_allclose(qddp, W @ qdda + ref.drift(q, qd), atol=1e-9)


def test_closed_geometry(closed):
    g, ref, params = closed
    rng = np.random.default_rng(2)
    last = g.robot.frames[-1].j
    for qa in _random_qa(g, rng, 20):
        qp = _passive(g, ref, qa, rng)
        q = _full(ref, qa, qp)
        (T,) = _call(g, "dgm_closed", *_args(g, "dgm_closed", params, qa=qa, qp=qp))[1]
        pin.framesForwardKinematics(ref.model, ref.data, ref.pin_q(q))
        np.testing.assert_allclose(T.reshape(4, 4), ref.ids.pose(ref.data, last), atol=1e-12)


def _closed_state(g, ref, rng, qa):
    qp = _passive(g, ref, qa, rng)
    q = _full(ref, qa, qp)
    qda, qdda = rng.normal(size=len(ref.act)), rng.normal(size=len(ref.act))
    _, (qdp, qddp) = _call(g, "loop_rates", *_args(g, "loop_rates", {}, qa=qa, qp=qp,
                                                     qda=qda, qdda=qdda))
    return q, _full(ref, qda, qdp), _full(ref, qdda, qddp), qda, qdda, qp


def test_closed_dynamics_against_pinocchio(closed):
    """Gamma_a, A_a, Q_a and Phi_a chi against G' rnea / crba / gravity (G from
    Pinocchio's Jacobians); friction on every joint of the tree as the table says."""
    g, ref, params = closed
    rng = np.random.default_rng(4)
    m, d = ref.model, ref.data
    for qa in _random_qa(g, rng, 20):
        q, qd, qdd, qda, qdda, qp = _closed_state(g, ref, rng, qa)
        G = ref.G(q)
        tau_tree = ref.back(pin.rnea(m, d, ref.pin_q(q), ref.vec(qd), ref.vec(qdd)))
        tau_tree = tau_tree + friction(g.robot, ref.std, qd)
        (tau,) = _call(g, "idm_closed", *_args(g, "idm_closed", params, qa=qa, qp=qp, qda=qda,
                                                qdda=qdda))[1]
        scale = 1 + np.abs(tau_tree).max()
        np.testing.assert_allclose(tau, G.T @ tau_tree, atol=1e-10 * scale)
        M = pin.crba(m, d, ref.pin_q(q))
        M = np.triu(M) + np.triu(M, 1).T
        M = M[np.ix_(ref.v, ref.v)]
        (A,) = _call(g, "inertia_closed", *_args(g, "inertia_closed", params, qa=qa, qp=qp))[1]
        na = len(ref.act)
        np.testing.assert_allclose(A.reshape(na, na), G.T @ M @ G,
                                   atol=1e-10 * (1 + np.abs(M).max()))
        Q = ref.back(pin.computeGeneralizedGravity(m, d, ref.pin_q(q)))
        (Qa,) = _call(g, "gravity_closed", *_args(g, "gravity_closed", params, qa=qa, qp=qp))[1]
        np.testing.assert_allclose(Qa, G.T @ Q, atol=1e-10 * (1 + np.abs(Q).max()))
        (Phi,) = _call(g, "regressor_closed", *_args(
            g, "regressor_closed", params, qa=qa, qp=qp, qda=qda, qdda=qdda))[1]
        np.testing.assert_allclose(Phi.reshape(na, -1) @ params["chi_closed"],
                                   G.T @ tau_tree, atol=1e-10 * scale)


def test_closed_base_parameters_are_the_rank_of_pinocchio_closed_regressor(closed):
    """As many closed-structure base parameters (rotor inertia and friction apart) as the
    rank of G' Y, Y Pinocchio's joint torque regressor on the parameters the table leaves
    unknown, stacked over closed states; fewer than the tree's whenever a loop links its
    bodies' motions."""
    g, ref, params = closed
    rng = np.random.default_rng(9)
    rows = []
    # the columns of the parameters the table leaves unknown: a body it fixes at 0 (the
    # five-bar's massless virtual joints) has none
    live = np.concatenate([np.abs(ref.model.inertias[j].toDynamicParameters()) > 0
                           for j in range(1, ref.model.njoints)])
    for qa in _random_qa(g, rng, 12 * g.robot.dof):
        q, qd, qdd, *_ = _closed_state(g, ref, rng, qa)
        Y = pin.computeJointTorqueRegressor(ref.model, ref.data, ref.pin_q(q), ref.vec(qd),
                                            ref.vec(qdd))
        rows.append(ref.G(q).T @ Y[ref.v][:, live])
    sv = np.linalg.svd(np.vstack(rows), compute_uv=False)
    rank = int((sv > 1e-9 * sv[0]).sum())
    names = g.py.BASE_NAMES
    prog = g.programs["base_parameters_closed"]
    kept = prog.outputs[0].doc.split(": ")[-1].split(", ")
    inertial = [n for n in kept if not n.startswith(("IA", "FS", "FV"))]
    assert len(inertial) == rank
    assert len(kept) < len(names)


def test_closed_ddm_against_constraint_dynamics(closed):
    """qdd_a of the generated DDM equals the actuated part of pin.constraintDynamics on
    the tree with each cut closed by a 3D point contact (passive joints: their friction
    only)."""
    g, ref, params = closed
    rng = np.random.default_rng(5)
    m = ref.model
    contacts = pin.StdVec_RigidConstraintModel()
    cdatas = pin.StdVec_RigidConstraintData()
    for c in [pin.RigidConstraintModel(pin.ContactType.CONTACT_3D, m, m.frames[a].parentJoint,
                                         m.frames[a].placement, m.frames[b].parentJoint,
                                         m.frames[b].placement, pin.LOCAL_WORLD_ALIGNED)
              for a, b in ref.cuts]:
        contacts.append(c)
        cdatas.append(c.createData())
    data = m.createData()
    pin.initConstraintDynamics(m, data, contacts, cdatas)
    prox = pin.ProximalSettings(1e-14, 1e-10, 200)
    for qa in _random_qa(g, rng, 20):
        q, qd, _, qda, _, qp = _closed_state(g, ref, rng, qa)
        tau_a = rng.normal(size=len(ref.act))
        (qdda,) = _call(g, "ddm_closed", *_args(g, "ddm_closed", params, qa=qa, qp=qp, qda=qda,
                                                 tau=tau_a))[1]
        tau = np.zeros(g.robot.dof)
        tau[ref.act] = tau_a
        tau -= friction(g.robot, ref.std, qd)
        a = pin.constraintDynamics(m, data, ref.pin_q(q), ref.vec(qd), ref.vec(tau), contacts,
                                   cdatas, prox)
        ref_qdd = ref.back(a)
        np.testing.assert_allclose(qdda, ref_qdd[ref.act],
                                   atol=1e-10 * (1 + np.abs(ref_qdd).max()))


def test_singular_loop_reports_status(closed):
    """Where a loop cannot be assembled (actuated joints far outside the workspace),
    passive returns 1 (C) or raises Singular (Python) instead of NaN."""
    g, ref, params = closed
    if g.robot.name != "fivebar":
        pytest.skip("fivebar only")
    qa = np.array([1.5, -1.5])
    status, _ = g.c.call_status("passive", qa)
    assert status == 1
    with pytest.raises(g.py.Singular):
        g.py.passive(qa)


FOURBAR = """name: fb
gravity: [0, -9.81, 0]
frames:
  - {j: 1, mu: 1, theta: q1}
  - {j: 2, ant: 1, mu: 0, d: 0.1, theta: q2 + 0.8956647938578651}
  - {j: 3, ant: 0, mu: 0, d: 0.3, theta: q3 + 1.79132958771573}
  - {j: 4, ant: 3, sigma: 2, d: 0.2}
  - {j: 5, ant: 2, d: 0.25, theta: q5, closes: 4}
"""


@pytest.mark.parametrize("edit, where, message", [
    (("q3 + 1.79132958771573", "q3 + 1.7"), "8:48", "loop 1 does not close at the reference "
     "configuration \\(every q = 0\\): frame 5 is 0.0\\d+ m from frame 4"),
    (("closes: 4", "closes: 9"), "8:48", "closes: must name a frame of the tree \\(1..4\\)"),
    (("{j: 2, ant: 1, mu: 0", "{j: 2, ant: 1, mu: 1"), "5:", "the loops constrain the "
     "actuated joints: the structure has 1 degree of freedom, 2 joints are actuated; 1 "
     "must be passive"),
    (("{j: 1, mu: 1", "{j: 1, mu: 0"), "6:", "the loops determine 2 of the 3 passive "
     "joints: 1 more must be actuated"),
    (("d: 0.25, theta: q5, closes: 4}", "d: 0.25, theta: q5, closes: 4, inertia: {M: 1}}"),
     "8:", "a cut frame carries no link: no inertia"),
    (("closes: 4}", "closes: 4}\n  - {j: 6, ant: 3}"), "9:", "the cut frames \\(with "
     "closes\\) come last"),
    (("gravity:", "base: floating\ngravity:"), "2:7", "base: closed loops on a floating "
     "base are not supported"),
    (("  - {j: 5, ant: 2, d: 0.25, theta: q5, closes: 4}\n", ""), "5:24",
     "frames\\[2\\].mu: joint 2 is passive \\(mu: 0\\) in an open structure: nothing "
     "determines it"),
])
def test_closed_table_errors(tmp_path, edit, where, message):
    """Bad closed structures: file:line:col, the field and what is wrong."""
    import symgen

    bad = tmp_path / "bad.yaml"
    bad.write_text(FOURBAR.replace(*edit))
    with pytest.raises(symgen.TableError, match=f"bad.yaml:{where}.*{message}"):
        symgen.load(bad)


def test_closed_table_error_exit_code(tmp_path):
    from click.testing import CliRunner

    from symgen.cli import main

    bad = tmp_path / "bad.yaml"
    bad.write_text(FOURBAR.replace("closes: 4", "closes: 9"))
    out = tmp_path / "out"
    res = CliRunner().invoke(main, ["build", str(bad), "-o", str(out)])
    assert res.exit_code == 2 and "bad.yaml:8:48: frames[5].closes" in res.output
    assert not out.exists()


def test_show_describes_the_loops():
    from click.testing import CliRunner

    from symgen.cli import main

    res = CliRunner().invoke(main, ["show", str(TABLE_PATHS["palletizer"])])
    assert res.exit_code == 0
    assert "closed: 1 loop (cut frames 10), 6 actuated joints (q1, q2, q4, q7, q8, q9)" \
        in res.output
    assert any(line.split()[-1:] == ["closes"] for line in res.output.splitlines())
