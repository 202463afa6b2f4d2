"""Motion laws of the course's section 2: boundary conditions, continuity, peak velocity and
acceleration formulas, minimum times, limits, synchronization; the straight line."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from symgen import motion

ROOT = Path(__file__).resolve().parent.parent
QI = np.array([0.2, -1.0, 0.5, 0.0])
QF = np.array([1.4, 0.3, 0.5, -2.0])  # joint 3 does not move
KV = np.array([1.0, 2.0, 1.5, 3.0])
KA = np.array([2.0, 5.0, 4.0, 4.0])


def _grid(traj, n=20001):
    t = np.linspace(0, traj.tf, n)
    return (t, *traj.sample(t))


def _derivative(t, y):
    return np.gradient(y, t, axis=0)


def _common_checks(traj, order):
    t, q, qd, qdd = _grid(traj)
    np.testing.assert_allclose(q[0], traj.qi, atol=1e-12)
    np.testing.assert_allclose(q[-1], traj.qf, atol=1e-12)
    np.testing.assert_allclose(qd[0], 0, atol=1e-12)
    np.testing.assert_allclose(qd[-1], 0, atol=1e-12)
    # the limits hold (to the sampling), and the law is consistent: qd = dq/dt, qdd = dqd/dt
    assert np.all(np.abs(qd) <= KV * (1 + 1e-9))
    assert np.all(np.abs(qdd) <= KA * (1 + 1e-9))
    np.testing.assert_allclose(_derivative(t, q)[1:-1], qd[1:-1], atol=2e-3)
    if order >= 2:  # C2: acceleration continuous and zero at both ends
        np.testing.assert_allclose(qdd[0], 0, atol=1e-9)
        np.testing.assert_allclose(qdd[-1], 0, atol=1e-9)
        assert np.max(np.abs(np.diff(qdd, axis=0))) < 1e-2
        np.testing.assert_allclose(_derivative(t, qd)[1:-1], qdd[1:-1], atol=2e-2)
    # the joint that does not move stays still
    assert np.all(q[:, 2] == QI[2]) and not np.any(qd[:, 2])
    return t, q, qd, qdd


def test_quintic():
    traj = motion.quintic(QI, QF, KV, KA)
    t, q, qd, qdd = _common_checks(traj, 2)
    D = np.abs(QF - QI)
    np.testing.assert_allclose(np.abs(qd).max(axis=0), 15 * D / (8 * traj.tf), rtol=1e-6)  # [93]
    np.testing.assert_allclose(np.abs(qdd).max(axis=0), 10 * D / (math.sqrt(3) * traj.tf**2),
                               rtol=1e-5)  # [94]
    tfj = np.maximum(15 * D / (8 * KV), np.sqrt(10 * D / (math.sqrt(3) * KA)))  # [95]
    assert traj.tf == pytest.approx(tfj.max())  # [96]
    k = int(np.argmax(tfj))  # the slowest joint saturates a limit
    assert max(np.abs(qd[:, k]).max() / KV[k], np.abs(qdd[:, k]).max() / KA[k]) == \
        pytest.approx(1, rel=1e-5)


def test_bang_bang():
    traj = motion.bang_bang(QI, QF, KV, KA)
    t, q, qd, qdd = _common_checks(traj, 1)
    D = np.abs(QF - QI)
    np.testing.assert_allclose(np.abs(qd).max(axis=0), 2 * D / traj.tf, rtol=1e-4)  # [98]
    np.testing.assert_allclose(np.abs(qdd).max(axis=0), 4 * D / traj.tf**2, rtol=1e-12)  # [99]
    assert traj.tf == pytest.approx(np.max(np.maximum(2 * D / KV, 2 * np.sqrt(D / KA))))


def test_trapezoid_homothetic():
    traj = motion.trapezoid(QI, QF, KV, KA)
    t, q, qd, qdd = _common_checks(traj, 1)
    D = QF - QI
    # homothety (eq. [107]): every joint's velocity is D_j times one common profile
    ratio = qd[:, [0, 1, 3]] / D[[0, 1, 3]]
    np.testing.assert_allclose(ratio, ratio[:, :1].repeat(3, axis=1), atol=1e-12)
    # minimum time: some joint saturates its velocity, some its acceleration
    assert np.max(np.abs(qd).max(axis=0) / KV) == pytest.approx(1, rel=1e-6)
    assert np.max(np.abs(qdd).max(axis=0) / KA) == pytest.approx(1, rel=1e-6)


def test_trapezoid_single_joint_minimum_time():
    traj = motion.trapezoid([0.0], [3.0], [1.0], [2.0])  # |D| > kv^2/ka: a plateau [101]
    assert traj.tf == pytest.approx(1.0 / 2.0 + 3.0 / 1.0)  # [106]
    short = motion.trapezoid([0.0], [0.1], [1.0], [2.0])  # no plateau: kv = sqrt(D ka) [102]
    assert short.tf == pytest.approx(2 * math.sqrt(0.1 / 2.0))


def test_smooth_trapezoid():
    traj = motion.smooth_trapezoid(QI, QF, KV, KA)
    t, q, qd, qdd = _common_checks(traj, 2)
    D = np.abs(QF - QI)
    vmax = np.abs(qd).max(axis=0)
    # [123]: peak acceleration 3/2 lambda kv / tau at t = tau/2
    np.testing.assert_allclose(np.abs(qdd).max(axis=0), 1.5 * vmax / traj.tau, rtol=1e-5)
    # [126]: tf = tau + |D_j| / (lambda_j kv_j)
    moving = D > 0
    np.testing.assert_allclose(traj.tau + D[moving] / vmax[moving], traj.tf, rtol=1e-6)
    assert np.max(np.abs(qdd).max(axis=0) / KA) == pytest.approx(1, rel=1e-5)


@pytest.mark.parametrize("bad", [
    dict(kv=[-1, 1, 1, 1]), dict(ka=[0, 1, 1, 1]), dict(qi=[np.nan, 0, 0, 0]),
])
def test_bad_inputs(bad):
    args = {**dict(qi=QI, qf=QF, kv=KV, ka=KA), **bad}
    for law in motion.LAWS.values():
        with pytest.raises(motion.MotionError):
            law(args["qi"], QF, args["kv"], args["ka"])
    with pytest.raises(motion.MotionError):
        motion.quintic(QI, QF, KV, KA, tf=0.0)


def _pose(R, p):
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, p
    return T


@pytest.mark.parametrize("alpha", [1.1, 1e-9, math.pi - 1e-9, 0.0])
def test_line_stays_on_segment_and_geodesic(alpha):
    u = np.array([1.0, 2.0, -0.5])
    u /= np.linalg.norm(u)
    Ri = motion.rot(np.array([0.3, 0.1, 0.9]) / np.linalg.norm([0.3, 0.1, 0.9]), 0.7)
    Ti = _pose(Ri, [0.4, 0.1, 0.3])
    Tf = _pose(Ri @ motion.rot(u, alpha), [0.1, 0.5, 0.6])
    traj = motion.line(Ti, Tf, kv=(0.5, 1.0), ka=(1.0, 2.0))
    a, b = Ti[:3, 3], Tf[:3, 3]
    for t in np.linspace(0, traj.tf, 51):
        T = traj.pose(t)
        p = T[:3, 3]
        s = (p - a) @ (b - a) / ((b - a) @ (b - a))
        assert np.linalg.norm(p - (a + s * (b - a))) <= 1e-9 and -1e-12 <= s <= 1 + 1e-12
        # orientation on the geodesic: Ai^T A(t) is a rotation about the fixed axis u
        v, ang = motion.axis_angle(Ri.T @ T[:3, :3])
        if ang > 1e-6:
            assert abs(abs(v @ traj.u) - 1) < 1e-6
    np.testing.assert_allclose(traj.pose(traj.tf), Tf, atol=1e-9)


def test_line_followed_by_the_rx90():
    """Joint motion along a line through the generated RX-90 models (eqs. [155]-[157])."""
    import tempfile

    from helpers.generated import generate

    g = generate(ROOT / "robots" / "rx90.yaml", Path(tempfile.mkdtemp()))
    q0 = np.array([0.1, -0.6, 1.2, 0.3, 0.8, -0.2])
    Ti = g.py.dgm(q0)
    Tf = Ti.copy()
    Tf[:3, 3] += [0.05, -0.08, 0.04]
    Tf[:3, :3] = Ti[:3, :3] @ motion.rot(np.array([0.0, 0.6, 0.8]), 0.3)
    traj = motion.line(Ti, Tf, kv=(0.5, 1.0), ka=(1.0, 2.0))
    times = np.linspace(0, traj.tf, 40)
    q, qd, qdd = motion.follow_line(g.py, traj, q0, times)
    for t, qk, qdk in zip(times, q, qd):
        np.testing.assert_allclose(g.py.dgm(qk), traj.pose(t), atol=1e-9)
        np.testing.assert_allclose(g.py.velocity(qk, qdk), traj.twist(t)[0], atol=1e-9)
