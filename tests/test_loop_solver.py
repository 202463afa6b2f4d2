"""The generated closure solver (``symgen.models.loop_solver``) beyond the regression tests of
``test_loops_general.py``, against the independent references of ``helpers.loop_reference``
(numpy forward kinematics and Levenberg–Marquardt on all closure equations, W = -Jp^+ Ja
from the screw Jacobian, the second-order term by differences of the Jacobian) and of
``helpers.parallel_reference`` (the parallel robots' equivalent trees):

- ``loop_rates`` on the issue-30 tables: qd_p = W qd_a and qdd_p = W qdd_a + w;
- the solver's API with other unknowns than the passive joints (the R-S-U-R loop driven
  from its rocker: the crank becomes an unknown);
- the passive joints of parallel robots (Delta, planar 3-RRR; the 6-UPS hexapod with 25
  passive joints in ``-m slow``): tracked along a path, every loop closed, W;
- no NaN and no false success from bad seeds;
- a reference configuration that is really singular refused with its location.
"""

from __future__ import annotations

import inspect
from pathlib import Path

import numpy as np
import pytest
from helpers.loop_reference import LoopReference, NumFrame, PinocchioClosed, wrap

import symgen
from symgen.codegen.build import python_functions
from symgen.models import closed_loop, loop_solver
from symgen.models.robot_data import RobotData
from symgen.symbolic.passes import optimize

TABLES = Path(__file__).resolve().parent / "tables_loops"
NAMES = ["bennett_level", "bennett_tilted", "rsur", "stephenson_a", "stephenson_b"]
_NS: dict = {}


def functions(robot, key: str, builders):
    """The generated Python of ``builders`` (closure -> Program) for ``robot``, cached."""
    if key not in _NS:
        cl = RobotData(robot).closure
        _NS[key] = (cl, python_functions(robot, [optimize(b(cl)) for b in builders]))
    return _NS[key]


def tables(name: str):
    robot = symgen.load(TABLES / f"{name}.yaml")
    return robot, LoopReference.from_table(TABLES / f"{name}.yaml")


@pytest.mark.parametrize("name", NAMES)
def test_loop_rates_against_reference(name):
    """At closed configurations along a turn of the crank (the reference's solutions):
    qd_p = W qd_a with the reference's W, and qdd_p = W qdd_a + w with w from differences of
    the reference's closure Jacobian, to 1e-8 of their scale."""
    robot, ref = tables(name)
    _, ns = functions(robot, name, [closed_loop.passive, closed_loop.loop_rates])
    pc = PinocchioClosed(ref)
    rng = np.random.default_rng(2)
    path = np.linspace(0, 2 * np.pi, 401)
    worst = 0.0
    rates = ns["loop_rates"]
    names = list(inspect.signature(rates).parameters)
    for qa, sol in list(zip(path, ref.track(path, np.zeros(len(ref.passive)))))[5::10]:
        assert sol.converged
        qa, q = np.array([qa]), sol.q
        qp = q[ref.passive]
        qda, qdda = rng.normal(size=1), rng.normal(size=1)
        state = {"qa": qa, "qp": qp, "qda": qda, "qdda": qdda}
        qdp, qddp = rates(*[state[n] for n in names])
        W = ref.W(q)
        qd = ref.full(qda, W @ qda)
        want_v = W @ qda
        want_a = W @ qdda + pc.drift(q, qd)
        scale = 1 + np.abs(want_a).max() + np.abs(want_v).max()
        worst = max(worst, np.abs(qdp - want_v).max() / scale,
                    np.abs(qddp - want_a).max() / scale)
    assert worst < 1e-8


def test_solver_with_other_unknowns():
    """``closure_program`` with the R-S-U-R loop's rocker joint (q6) known and every other
    joint, the crank included, unknown: along a sweep of q6 seeded by the previous answer,
    status 0, the loop closed to 1e-12 on all six equations, and the answer equal to the
    reference solver's on the same loop with q6 as its actuated joint."""
    robot, _ = tables("rsur")
    frames = []
    for f in LoopReference.from_table(TABLES / "rsur.yaml").frames:
        mu = {1: 0, 6: 1}.get(f.j, f.mu)
        frames.append(NumFrame(f.j, f.ant, f.sigma, mu, f.geo, f.closes, f.inertia))
    ref = LoopReference(frames)  # the same loop driven from q6
    an = RobotData(robot).closure.an
    j6 = [f.j for f in robot.joints].index(6)
    unknown = [k for k in range(robot.dof) if k != j6]
    prog = loop_solver.closure_program(an, unknown, name="rocker")
    assert [i.name for i in prog.inputs] == ["qk", "qu0"]
    ns = python_functions(robot, [optimize(prog)])
    seed = np.zeros(len(unknown))
    q6 = 0.0
    for _ in range(60):
        q6 += 0.004
        qu = ns["rocker"](np.array([q6]), seed)
        want = ref.solve([q6], seed).q[ref.passive]
        q = np.zeros(robot.dof)
        q[unknown], q[j6] = qu, q6
        assert ref.closure_error(q) < 1e-12
        assert np.abs(wrap(qu - want)).max() < 1e-9
        seed = qu


def _parallel(kind: str, tmp_path):
    from helpers import parallel_reference as pr

    model = {"delta": pr.Delta, "rrr3": pr.Planar3RRR, "hexapod": pr.GoughStewart}[kind]()
    path = tmp_path / f"{kind}.yaml"
    path.write_text(model.table_text())
    return symgen.load(path), LoopReference.from_table(path)


def _track_parallel(kind, tmp_path, steps, size):
    robot, ref = _parallel(kind, tmp_path)
    cl, ns = functions(robot, kind, [closed_loop.passive, closed_loop.loop_jacobian])
    assert [s.kind for s in cl.plan] == ["iterative"]
    rng = np.random.default_rng(0)
    na, npas = len(ref.actuated), len(ref.passive)
    qa, seed = np.zeros(na), np.zeros(npas)
    worst = werr = 0.0
    for _ in range(steps):
        qa = qa + rng.normal(size=na) * size
        qp = ns["passive"](qa, seed)
        q = ref.full(qa, qp)
        worst = max(worst, ref.closure_error(q))
        assert np.abs(wrap(qp - ref.solve(qa, seed).q[ref.passive])).max() < 1e-9
        W = np.reshape(ns["loop_jacobian"](qa, qp), (npas, na))
        werr = max(werr, np.abs(W - ref.W(q)).max() / (1 + np.abs(W).max()))
        seed = qp
    assert worst < 1e-12 and werr < 1e-9
    for _ in range(10):  # seeds 0.05 rad (or m) off the solution
        qa = rng.normal(size=na) * size * 3
        sol = ref.solve(qa).q[ref.passive]
        qp = ns["passive"](qa, sol + rng.uniform(-0.05, 0.05, npas))
        assert np.abs(wrap(qp - sol)).max() < 1e-9


@pytest.mark.parametrize("kind", ["delta", "rrr3"])
def test_parallel_passive(kind, tmp_path):
    """The Delta (10 passive joints, two loops sharing the platform's leg) and the planar
    3-RRR (4 passive, planar loops coupled through the platform, no triangle): a random
    walk of the actuated joints from the reference, each solve seeded by the previous
    one; every loop closed to 1e-12, the reference's branch, W to 1e-9; then from seeds
    0.05 off the solution."""
    _track_parallel(kind, tmp_path, 60, 0.01)


@pytest.mark.slow
def test_parallel_passive_hexapod(tmp_path):
    """The 6-UPS hexapod's equivalent tree (25 passive joints, five loops through the leg
    that carries the platform): as above (about a minute to generate)."""
    _track_parallel("hexapod", tmp_path, 40, 0.003)


@pytest.mark.parametrize("name", ["bennett_tilted", "rsur"])
def test_bad_seeds(name):
    """A NaN seed raises Singular (the C returns 1 with zero outputs: the same guard); far
    seeds either close every loop to 1e-10 or raise Singular, never a wrong answer."""
    robot, ref = tables(name)
    _, ns = functions(robot, name, [closed_loop.passive, closed_loop.loop_rates])
    npas = len(ref.passive)
    with pytest.raises(ns["Singular"]):
        ns["passive"](np.array([0.3]), np.full(npas, np.nan))
    rng = np.random.default_rng(5)
    closed = 0
    for _ in range(40):
        qa = rng.uniform(-np.pi, np.pi, 1)
        try:
            qp = ns["passive"](qa, rng.uniform(-np.pi, np.pi, npas) * 3)
        except ns["Singular"]:
            continue
        closed += 1
        e = ref.closure(ref.full(qa, qp)).reshape(-1, 3)
        assert np.linalg.norm(e, axis=1).max() / np.sqrt(3) < 1e-10
    assert closed < 40  # some far seeds fail honestly


FLAT = """name: flat
gravity: [0, -9.81, 0]
frames:
  - {j: 1, mu: 1, theta: q1}
  - {j: 2, ant: 1, mu: 0, d: 0.1, theta: q2}
  - {j: 3, ant: 0, mu: 0, d: 0.4, theta: q3}
  - {j: 4, ant: 3, sigma: 2, d: 0.05}
  - {j: 5, ant: 2, d: 0.35, theta: q5, closes: 4}
"""


def test_singular_reference_refused(tmp_path):
    """A four-bar assembled folded flat at q = 0 (crank, coupler and rocker on the ground
    line, the coupler over the rocker: where its two assembly branches meet, the passive
    Jacobian of rank 1 on all equations, the crank free to turn either way) is refused at
    the cut frame's line, as really singular."""
    bad = tmp_path / "flat.yaml"
    bad.write_text(FLAT)
    ref = LoopReference.from_table(bad)
    assert ref.closure_error(np.zeros(3)) < 1e-15
    assert ref.passive_singular_values(np.zeros(3))[-1] < 1e-9
    with pytest.raises(symgen.TableError, match=r"flat.yaml:8:.*singular"):
        symgen.load(bad)


def test_mixed_plan_closed_form_then_newton():
    """The six-bar with its first-solved loop (P2) by the triangle and the other (Q) forced
    to Gauss-Newton: passive seeds only the Newton loop's joints (the triangle's are not
    read), W and the second-order term chain through the triangle's q2; against the
    reference along a turn."""
    robot, ref = tables("stephenson_b")
    cl = closed_loop.Closure(RobotData(robot).closure.an)
    assert [s.kind for s in cl.plan] == ["triangle", "triangle"]
    cl._refused = {cl.plan[1].loops[0].k}
    cl.plan = cl._plan()
    cl.iterative = True
    assert [s.kind for s in cl.plan] == ["triangle", "iterative"]
    newton = cl.plan[1].unknown
    ns = python_functions(robot, [optimize(b(cl)) for b in
                                  (closed_loop.passive, closed_loop.loop_rates)])
    pc = PinocchioClosed(ref)
    path = np.linspace(0, 2 * np.pi, 401)
    rng = np.random.default_rng(8)
    seed = np.zeros(len(ref.passive))
    pos = [ref.passive.index(k) for k in newton]
    for qa, sol in zip(path, ref.track(path, seed)):
        qa = np.array([qa])
        junk = seed.copy()
        junk[[i for i in range(len(seed)) if i not in pos]] = 7.0  # never read
        qp = ns["passive"](qa, junk)
        assert np.abs(wrap(qp - sol.q[ref.passive])).max() < 1e-9
        seed = qp
    for qa, sol in list(zip(path, ref.track(path, np.zeros(len(ref.passive)))))[3::25]:
        q = sol.q
        qda, qdda = rng.normal(size=1), rng.normal(size=1)
        qdp, qddp = ns["loop_rates"](np.array([qa]), q[ref.passive], qda, qdda)
        W = ref.W(q)
        np.testing.assert_allclose(qdp, W @ qda, atol=1e-9)
        want = W @ qdda + pc.drift(q, ref.full(qda, W @ qda))
        np.testing.assert_allclose(qddp, want, atol=1e-8 * (1 + np.abs(want).max()))


def _yaml_frames(name: str, frames: list[NumFrame]) -> str:
    """A closed-structure table of NumFrames (joint variables in theta or r, the offsets
    the geometry's)."""
    from helpers.loop_reference import fmt

    lines = [f"name: {name}", "gravity: [0, 0, -9.81]", "frames:"]
    for f in frames:
        g = dict(zip(("gamma", "b", "alpha", "d", "theta", "r"), f.geo))
        items = [f"j: {f.j}", f"ant: {f.ant}", f"sigma: {f.sigma}"]
        if f.sigma != 2 and f.closes is None:
            items.append(f"mu: {f.mu}")
        for k in ("gamma", "b", "alpha", "d"):
            items.append(f"{k}: {fmt(g[k])}")
        th, r = fmt(g["theta"]), fmt(g["r"])
        items.append(f"theta: q{f.j} + {th}" if f.sigma == 0 else f"theta: {th}")
        items.append(f"r: q{f.j} + {r}" if f.sigma == 1 else f"r: {r}")
        if f.closes is not None:
            items.append(f"closes: {f.closes}")
        elif f.inertia is not None:
            body = dict(f.inertia)
            if f.sigma == 2:
                body = {k: v for k, v in body.items() if k not in ("IA", "FS", "FV")}
            items.append("inertia: {" + ", ".join(f"{k}: {fmt(float(v))}"
                                                  for k, v in body.items()) + "}")
        lines.append("  - {" + ", ".join(items).replace("+ -", "- ") + "}")
    return "\n".join(lines) + "\n"


def delta_form_b(tmp_path):
    """The Delta in the parallel robots' form "B": three massless passive prismatic
    joints along x0, y0, z0 from the base to the platform (their values the platform
    centre's displacement from the reference pose), every leg a branch from the base cut at
    the platform's universal joint; built from the form-A tree of ``parallel_reference``
    (same legs, same numbers): (robot, the reference on the new table, the Delta)."""
    from helpers import parallel_reference as pr
    from helpers.loop_reference import kk_of

    delta = pr.Delta()
    A = {f.j: f for f in delta.frames}
    TA = delta.ref.transforms(np.zeros(delta.ref.n))
    zero = {**pr.ZERO, "FS": 0.0, "FV": 0.0}

    def place(T_ant, T):
        return kk_of(np.linalg.inv(T_ant) @ T)

    def R(cols):
        T = np.eye(4)
        T[:3, :3] = np.array(cols, dtype=float).T
        return T

    T1 = R([(0, 1, 0), (0, 0, 1), (1, 0, 0)])  # z1 along x0
    T2 = R([(0, 0, 1), (1, 0, 0), (0, 1, 0)])  # z2 along y0
    T3 = np.eye(4)
    T3[:3, 3] = delta.x_ref  # z3 along z0, at the reference centre
    frames = [NumFrame(1, 0, 1, 0, place(np.eye(4), T1), inertia=zero),
              NumFrame(2, 1, 1, 0, place(T1, T2), inertia=zero),
              NumFrame(3, 2, 1, 0, place(T2, T3), inertia=zero)]
    P = delta.platform  # form A: fixed on leg 0's platform U
    frames.append(NumFrame(4, 3, 2, 0, place(T3, TA[P]), inertia=A[P].inertia))
    frames.append(NumFrame(5, 4, 2, 0, place(TA[P], TA[delta.legs[0][4]]), inertia=pr.ZERO))
    for new, old in ((6, delta.K[1]), (7, delta.K[2])):
        frames.append(NumFrame(new, 4, 2, 0, A[old].geo, inertia=pr.ZERO))
    j = 8
    tops = []
    for leg in delta.legs:
        ant = 0
        for old in leg[:4]:
            f = A[old]
            frames.append(NumFrame(j, ant, f.sigma, f.mu, f.geo, inertia=f.inertia))
            ant, j = j, j + 1
        tops.append(ant)
    cut_geo = [A[delta.legs[0][4]].geo, A[delta.cuts[1]].geo, A[delta.cuts[2]].geo]
    for top, geo, closes in zip(tops, cut_geo, (5, 6, 7)):
        g = list(geo)
        g[4] = 0.0  # the cut joint's variable alone
        frames.append(NumFrame(j, top, 0, 0, tuple(g), closes=closes))
        j += 1
    path = tmp_path / "delta_b.yaml"
    path.write_text(_yaml_frames("delta_b", frames))
    return symgen.load(path), LoopReference.from_table(path), delta


def test_parallel_form_b_delta(tmp_path):
    """The Delta in form B: three loops sharing the three virtual joints, each of rank 4 on
    its six equations (overconstrained: the platform cannot turn), 12 unknowns. The
    generated passive along a random walk of the actuators: every loop closed to 1e-12,
    the virtual joints equal to the platform centre of the Delta's own direct geometric
    model (the intersection of three spheres) minus the reference pose, W to 1e-9."""
    robot, ref, delta = delta_form_b(tmp_path)
    cl, ns = functions(robot, "delta_b", [closed_loop.passive, closed_loop.loop_jacobian])
    assert [lp.rank for lp in cl.an.loops] == [4, 4, 4]
    assert [s.kind for s in cl.plan] == ["iterative"] and len(ref.passive) == 12
    offsets = np.array([f.geo[4] for f in ref.frames if f.index in ref.actuated])
    rng = np.random.default_rng(4)
    qa, seed = np.zeros(3), np.zeros(12)
    virtual = [ref.passive.index(k) for k in (0, 1, 2)]
    for _ in range(50):
        qa = qa + rng.normal(size=3) * 0.01
        qp = ns["passive"](qa, seed)
        q = ref.full(qa, qp)
        assert ref.closure_error(q) < 1e-12
        p = delta.dgm(qa + offsets)
        np.testing.assert_allclose(qp[virtual], p - delta.x_ref, atol=1e-12)
        W = np.reshape(ns["loop_jacobian"](qa, qp), (12, 3))
        np.testing.assert_allclose(W, ref.W(q), atol=1e-9 * (1 + np.abs(W).max()))
        seed = qp
