"""Dynamic models against Pinocchio (rnea with armature, crba, gravity, aba), against each
other, and against the course's example 7 (Lagrange route)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from helpers.dynamics import Setup, friction
from helpers.khalil import numeric_values, random_state
from helpers.tables import TABLE_PATHS

from symgen.description import table
from symgen.numerics.numeric_robot import NumericRobot, sample_states

ROOT = Path(__file__).resolve().parent.parent
N = 100


def _close(a, b, rel=1e-10):
    scale = max(1.0, float(np.max(np.abs(b))))
    np.testing.assert_allclose(a, b, rtol=0, atol=rel * scale)


@pytest.fixture(scope="module")
def setups():
    return {}


def _setup(generated, setups):
    if generated.robot.name not in setups:
        setups[generated.robot.name] = Setup(generated)
    return setups[generated.robot.name]


def test_idm_against_pinocchio_rnea(generated, setups):
    import pinocchio as pin

    s = _setup(generated, setups)
    rng = np.random.default_rng(21)
    for _ in range(N):
        q, qd, qdd = random_state(s.g.robot, rng)
        ref = pin.rnea(s.model, s.data, q, qd, qdd) + friction(s.g.robot, s.std, qd)
        _close(s.call("idm", q=q, qd=qd, qdd=qdd), ref)
        _close(s.call("idm_standard", q=q, qd=qd, qdd=qdd), ref)


def test_inertia_gravity_h_against_pinocchio(generated, setups):
    import pinocchio as pin

    from symgen.models.registry import massless_joints

    s = _setup(generated, setups)
    n = s.g.robot.dof
    massless = bool(massless_joints(s.g.robot))
    rng = np.random.default_rng(22)
    for _ in range(N):
        q, qd, _ = random_state(s.g.robot, rng)
        M = pin.crba(s.model, s.data, q)
        M = np.triu(M) + np.triu(M, 1).T
        A = s.call("inertia", q=q).reshape(n, n)
        _close(A, M)
        # positive definite, or semidefinite where a joint carries no mass at all (a
        # parallel robot's tree: the zero-length links of its universal and spherical joints)
        floor = -1e-12 if massless else 0.0
        assert np.allclose(A, A.T) and np.linalg.eigvalsh(A).min() > floor
        _close(s.call("gravity", q=q), pin.computeGeneralizedGravity(s.model, s.data, q))
        h_ref = pin.rnea(s.model, s.data, q, qd, np.zeros(n)) + friction(s.g.robot, s.std, qd)
        _close(s.call("h", q=q, qd=qd), h_ref)


def test_inertia_by_columns_against_pinocchio_crba(generated, setups):
    """A(q) by n Newton-Euler passes (qd = 0, g = 0, qdd = e_k), the form the build does not
    choose (never the cheaper), is still right: the same inputs as the generated inertia."""
    import pinocchio as pin

    from symgen.codegen import build as codegen
    from symgen.models import dynamics
    from symgen.symbolic import passes

    s = _setup(generated, setups)
    robot = s.g.robot
    prog = passes.optimize(dynamics.inertia(robot, "columns", s.g.built.data.base))
    assert [i.name for i in prog.inputs] == [i.name for i in s.g.programs["inertia"].inputs]
    columns = codegen.python_functions(robot, [prog])["inertia"]
    n = robot.dof
    rng = np.random.default_rng(23)
    for _ in range(20):
        q, _, _ = random_state(robot, rng)
        M = pin.crba(s.model, s.data, q)
        M = np.triu(M) + np.triu(M, 1).T
        _close(np.reshape(columns(*s.args("inertia", q=q)), (n, n)), M)


def test_ddm_against_pinocchio_aba(generated, setups):
    import pinocchio as pin

    if "ddm" not in generated.programs:
        pytest.skip("trees whose every joint carries mass only")
    s = _setup(generated, setups)
    rng = np.random.default_rng(23)
    for _ in range(N):
        q, qd, qdd = random_state(s.g.robot, rng)
        tau = rng.uniform(-5, 5, s.g.robot.dof)
        ref = pin.aba(s.model, s.data, q, qd, tau - friction(s.g.robot, s.std, qd))
        _close(s.call("ddm", q=q, qd=qd, tau=tau), ref, 1e-9)
        back = s.call("idm", q=q, qd=qd, qdd=qdd)
        _close(s.call("ddm", q=q, qd=qd, tau=back), qdd, 1e-9)


def test_coriolis_christoffel_and_skew_property(generated, setups):
    """C qd is the Coriolis/centrifugal torque, and dA/dt - 2C is skew-symmetric."""
    import pinocchio as pin

    s = _setup(generated, setups)
    n = s.g.robot.dof
    rng = np.random.default_rng(24)
    h = 1e-6
    for _ in range(20):
        q, qd, _ = random_state(s.g.robot, rng)
        C = s.call("coriolis", q=q, qd=qd).reshape(n, n)
        ref = pin.rnea(s.model, s.data, q, qd, np.zeros(n)) - \
            pin.computeGeneralizedGravity(s.model, s.data, q)
        _close(C @ qd, ref, 1e-10)
        Adot = (s.call("inertia", q=q + h * qd) - s.call("inertia", q=q - h * qd)).reshape(
            n, n) / (2 * h)
        S = Adot - 2 * C
        np.testing.assert_allclose(S, -S.T, atol=1e-6)


def test_regressor_times_base_parameters_is_idm(generated, setups):
    s = _setup(generated, setups)
    n = s.g.robot.dof
    from symgen.models.dynamics import base_of

    base = base_of(s.g.robot)
    # chi: the full base vector (numeric values where the table fixes them)
    values = {f"{k}{f.j}": s.std[f.j][k] for f in s.g.robot.frames for k in s.std[f.j]}
    import sympy as sp

    chi = np.array([float(sp.sympify(v).subs({sp.Symbol(k, real=True): x
                                             for k, x in values.items()}).subs(
        {sym: val for sym, val in zip(s.g.robot.parameters, s.geom)}).subs(
        {sp.Symbol(k, real=True): v for k, v in s.g.robot.constants.items()}))
        for v in base.values])
    rng = np.random.default_rng(25)
    for _ in range(N):
        q, qd, qdd = random_state(s.g.robot, rng)
        Phi = s.call("regressor", q=q, qd=qd, qdd=qdd).reshape(n, len(chi))
        _close(Phi @ chi, s.call("idm", q=q, qd=qd, qdd=qdd))


def test_external_wrench(generated, setups):
    """idm_wrench adds J^T [f0; m0] of the wrench exerted on the environment."""
    s = _setup(generated, setups)
    rng = np.random.default_rng(26)
    n = s.g.robot.dof
    for _ in range(20):
        q, qd, qdd = random_state(s.g.robot, rng)
        fe = rng.uniform(-3, 3, 6)
        tau = s.call("idm_wrench", q=q, qd=qd, qdd=qdd, fe=fe)
        J = s.g.py.jacobian(q, *([s.geom] if s.g.robot.parameters else [])).reshape(6, n)
        T = s.g.py.transforms(q, *([s.geom] if s.g.robot.parameters else []))[-1]
        R = T[:3, :3]
        w0 = np.concatenate([R @ fe[:3], R @ fe[3:]])
        _close(tau, s.call("idm", q=q, qd=qd, qdd=qdd) + J.T @ w0, 1e-10)


# -- base parameters --------------------------------------------------------------------------

def _rank(robot, cols):
    nr = NumericRobot(robot, {**numeric_values(robot), **{
        s: -9.81 for g in robot.gravity for s in __import__("sympy").sympify(g).free_symbols}})
    rng = np.random.default_rng(27)
    W = np.vstack([nr.regressor(q, qd, qdd) for q, qd, qdd in sample_states(robot, 40, rng)])
    W = W[:, cols]
    sv = np.linalg.svd(W, compute_uv=False)
    return int(np.sum(sv > sv[0] * 1e-9))


def _columns(robot, keys):
    from symgen.multibody.robot import INERTIAL_KEYS

    return [13 * c + i for c, f in enumerate(robot.frames) for i, k in enumerate(INERTIAL_KEYS)
            if k in keys and f.inertia[k] != 0]


def _symbolic_inertia(robot_name):
    """The table with every inertial parameter symbolic (generic values), in block or flow
    style; a parallel robot's virtual joints stay massless (the table must say so)."""
    import re

    import yaml

    text = (TABLE_PATHS[robot_name]).read_text()
    virtual = set((yaml.safe_load(text).get("parallel") or {}).get("coordinates", []))
    text = re.sub(r"\n    inertia: \{[^}]*\}", "", text)
    lines = []
    for line in text.splitlines():
        m = re.match(r"\s*- \{j: (\d+),", line)
        if m and int(m.group(1)) not in virtual:
            line = re.sub(r", inertia: \{[^}]*\}", "", line)
        lines.append(line)
    return table.loads("\n".join(lines) + "\n")


def test_base_parameter_count_is_regressor_rank(robot_name):
    """The base set spans the regressor's column space and its size is the rank (generic,
    symbolic inertial parameters: numeric tables may have fewer, e.g. PUMA's XX6 = YY6
    makes XXR6 vanish)."""
    from symgen.models import base_parameters as bp
    from symgen.multibody.robot import INERTIAL_KEYS

    robot = _symbolic_inertia(robot_name)
    base = bp.compute(robot)
    assert len(base.names) == _rank(robot, _columns(robot, INERTIAL_KEYS))
    counts = base.counts()
    assert counts["inertial"] == _rank(robot, _columns(robot, INERTIAL_KEYS[:10]))
    assert counts["inertial"] + counts["IA"] == _rank(robot, _columns(robot, INERTIAL_KEYS[:11]))


def test_known_base_parameter_counts():
    """RX-90: 36 base inertial parameters, 40 with IA1..IA6, 52 with friction; PUMA 560
    (AKB geometry, symbolic inertia): 36 / 40."""
    from symgen.models import base_parameters as bp

    rx = bp.compute(table.load(ROOT / "robots" / "rx90.yaml")).counts()
    assert (rx["inertial"], rx["inertial"] + rx["IA"], sum(rx.values())) == (36, 40, 52)
    puma = bp.compute(_symbolic_inertia("puma560")).counts()
    assert (puma["inertial"], puma["inertial"] + puma["IA"]) == (36, 40)


def test_rx90_grouping_relations():
    """A few of the classic relations (Khalil & Dombre) as symgen writes them."""
    from symgen.models import base_parameters as bp

    b = bp.compute(table.load(ROOT / "robots" / "rx90.yaml"))
    rel = dict(zip(b.names, map(str, b.values)))
    assert rel["XXR2"] == "-D3**2*M3 - D3**2*M4 - D3**2*M5 - D3**2*M6 + XX2 - YY2"
    assert rel["MXR2"] == "D3*M3 + D3*M4 + D3*M5 + D3*M6 + MX2"
    assert rel["XXR6"] == "XX6 - YY6"
    assert rel["MYR5"] == "MY5 + MZ6"
    assert "ZZR1" in rel and "IA1" in rel["ZZR1"]  # IA1 regroups with ZZ1 (first joint)


# -- course example 7: the Lagrange route ----------------------------------------------------

def _carrier():
    text = """
name: carrier
parameters: [D3]
frames:
  - {alpha: 0}
  - {alpha: pi/2}
  - {alpha: 0, d: D3}
"""
    return table.loads(text)


def _lagrange(robot):
    """A(q) and Q(q) from the energies (eqs. [45]-[62]), independently of Newton-Euler."""
    import sympy as sp

    from symgen.multibody.robot import symbol
    from symgen.multibody.transforms import frame_matrix

    q = list(robot.q)
    qd = [symbol(f"qd{j}") for j in range(1, len(q) + 1)]
    T = sp.eye(4)
    E = 0
    U = 0
    axes, origins = [], []
    g = sp.Matrix(robot.gravity)
    for f in robot.frames:
        T = sp.simplify(T * frame_matrix(f))
        R, P = T[:3, :3], T[:3, 3]
        axes.append(R[:, 2])
        origins.append(P)
        w0 = sum((axes[k] * qd[k] for k in range(f.j)), sp.zeros(3, 1))
        v0 = P.jacobian(q) * sp.Matrix(qd)
        w, v = R.T * w0, R.T * v0
        p = f.inertia
        J = sp.Matrix([[p["XX"], p["XY"], p["XZ"]], [p["XY"], p["YY"], p["YZ"]],
                       [p["XZ"], p["YZ"], p["ZZ"]]])
        MS = sp.Matrix([p["MX"], p["MY"], p["MZ"]])
        E += (w.T * J * w)[0] / 2 + p["M"] * (v.T * v)[0] / 2 + (MS.T * v.cross(w))[0]
        E += p["IA"] * qd[f.j - 1] ** 2 / 2
        U += -(g.T * (p["M"] * P + R * MS))[0]
    A = sp.hessian(sp.expand(E), qd)
    Q = sp.Matrix([sp.diff(U, qj) for qj in q])
    return A, Q, U


def test_course_example_7_by_lagrange():
    import sympy as sp

    from symgen.multibody.robot import symbol

    robot = _carrier()
    A, Q, U = _lagrange(robot)
    P = {f"{k}{j}": symbol(f"{k}{j}") for j in (1, 2, 3)
         for k in ("XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ", "M", "IA")}
    q1, q2, q3 = (symbol(f"q{j}") for j in (1, 2, 3))
    S2, C2, S3, C3 = sp.sin(q2), sp.cos(q2), sp.sin(q3), sp.cos(q3)
    S23, C23 = sp.sin(q2 + q3), sp.cos(q2 + q3)
    D3, G3 = symbol("D3"), symbol("G3")
    course_A = {
        (0, 0): P["IA1"] + P["ZZ1"] + S2**2 * P["XX2"] + 2 * C2 * S2 * P["XY2"]
        + C2**2 * P["YY2"] + S23**2 * P["XX3"] + 2 * C23 * S23 * P["XY3"] + C23**2 * P["YY3"]
        + 2 * C2 * C23 * D3 * P["MX3"] - 2 * C2 * S23 * D3 * P["MY3"] + C2**2 * D3**2 * P["M3"],
        (0, 1): S2 * P["XZ2"] + C2 * P["YZ2"] + S23 * P["XZ3"] + C23 * P["YZ3"]
        - S2 * D3 * P["MZ3"],
        (0, 2): S23 * P["XZ3"] + C23 * P["YZ3"],
        (1, 1): P["IA2"] + P["ZZ2"] + P["ZZ3"] + 2 * C3 * D3 * P["MX3"] - 2 * S3 * D3 * P["MY3"]
        + D3**2 * P["M3"],
        (1, 2): P["ZZ3"] + C3 * D3 * P["MX3"] - S3 * D3 * P["MY3"],
        (2, 2): P["IA3"] + P["ZZ3"],
    }
    for (r, c), expected in course_A.items():
        diff = sp.simplify(sp.expand_trig(A[r, c] - expected))
        assert diff == 0, ((r, c), diff)
        assert sp.simplify(sp.expand_trig(A[c, r] - expected)) == 0
    course_U = -G3 * (P["MZ1"] + S2 * P["MX2"] + C2 * P["MY2"] + S23 * P["MX3"]
                      + C23 * P["MY3"] + D3 * S2 * P["M3"])
    assert sp.simplify(sp.expand_trig(U - course_U)) == 0
    course_Q = [0, -G3 * (C2 * P["MX2"] - S2 * P["MY2"] + C23 * P["MX3"] - S23 * P["MY3"]
                          + D3 * C2 * P["M3"]), -G3 * (C23 * P["MX3"] - S23 * P["MY3"])]
    for k in range(3):
        assert sp.simplify(sp.expand_trig(Q[k] - course_Q[k])) == 0


def test_newton_euler_equals_lagrange_on_the_carrier():
    """symgen's composite-link A(q) and Newton-Euler Q(q) with the standard parameters are
    the Lagrange ones of example 7, on random numbers."""
    import sympy as sp

    from symgen.models import inertia
    from symgen.models.geometry import new_program
    from symgen.models.newton_euler import inverse_dynamics
    from symgen.symbolic import passes

    robot = _carrier()
    A_l, Q_l, _ = _lagrange(robot)
    prog = new_program(robot, "a", "")
    slots = {f.j: dict(f.inertia) for f in robot.frames}
    A = inertia.composite_inertia(prog, robot, slots)
    prog.add_output("A", (3, 3), list(A), "")
    taus = inverse_dynamics(prog, robot, slots, [0] * 3, [0] * 3, robot.gravity,
                            friction=False)
    prog.add_output("Q", (3,), taus, "")
    A_ne, Q_ne = passes.optimize(prog).expand_outputs()
    rng = np.random.default_rng(28)
    syms = sorted(set().union(*(e.free_symbols for e in A_l)) |
                  set().union(*(e.free_symbols for e in Q_l)) |
                  set().union(*(e.free_symbols for e in A_ne + Q_ne)), key=lambda s: s.name)
    for _ in range(5):
        vals = {s: rng.uniform(-1, 1) for s in syms}
        np.testing.assert_allclose(np.array(sp.Matrix(3, 3, A_ne).subs(vals), dtype=float),
                                   np.array(A_l.subs(vals), dtype=float), atol=1e-12)
        np.testing.assert_allclose(np.array([float(e.subs(vals)) for e in Q_ne]),
                                   np.array(Q_l.subs(vals), dtype=float).ravel(), atol=1e-12)
