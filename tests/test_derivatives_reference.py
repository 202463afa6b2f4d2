"""The references of issue 31's derivative models (``helpers.derivatives_reference``)
against central differences (one Richardson step) of Pinocchio's rnea, aba and
computeGeneralizedGravity with symgen's friction and rotor inertia:

- fixed bases: the RX-90 with random consistent parameters (rotor inertia and friction
  included) and the Panda with its table's; ∂τ/∂q, ∂τ/∂q̇ (FV on the diagonal), A,
  ∂q̈/∂q, ∂q̈/∂q̇, A⁻¹, ∂Q/∂q; ∂τ/∂q̇ = 2 C(q, q̇) + diag(FV) with the Christoffel C;
- floating bases (free flyer): Solo 12 and the floating test tree; Pinocchio's derivatives
  in its tangent space (differences through pin.integrate), the base-orientation columns
  -A[:, :3] [R0ᵀ g]× and zero base-position columns, and the conversion to symgen's own
  variables (V0 and q̇ at fixed classical dV0 = [a0; ω̇0], R0 -> R0 exp([δθ]×)) against
  differences of pin.rnea / pin.aba written in those variables (README "Floating bases")."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from helpers import derivatives_reference as dr
from helpers.dynamics import gravity_values, standard_values
from helpers.tables import TABLE_PATHS

pin = pytest.importorskip("pinocchio")

import symgen  # noqa: E402

FIXED = [r for r in ("rx90", "panda") if r in TABLE_PATHS]
FLOATING = [r for r in ("solo12", "floating_tree") if r in TABLE_PATHS]
RTOL = 1e-8  # of the largest entry; the differences are good to about 1e-12


def _close(got, want, what):
    scale = 1.0 + np.abs(want).max()
    err = np.abs(np.asarray(got) - np.asarray(want)).max() / scale
    assert err < RTOL, f"{what}: {err:.2e} relative"


@pytest.fixture(scope="module", params=FIXED)
def fixed(request):
    robot = symgen.load(TABLE_PATHS[request.param])
    rng = np.random.default_rng(3)
    std = standard_values(robot, rng)
    g, _ = gravity_values(robot)
    return dr.reference(robot, std, g), rng


@pytest.fixture(scope="module", params=FLOATING)
def floating(request):
    robot = symgen.load(TABLE_PATHS[request.param])
    assert robot.floating
    rng = np.random.default_rng(7)
    std = standard_values(robot, rng)
    return dr.reference(robot, std, [0.0, 0.0, -9.81], floating=True), rng


def _fixed_state(ref, rng):
    n = ref.n
    q = rng.uniform(-np.pi, np.pi, n)
    for k, f in enumerate(ref.robot.joints):
        if f.sigma == 1:
            q[k] = rng.uniform(-0.3, 0.3)
    qd = rng.uniform(0.2, 2.0, n) * rng.choice([-1.0, 1.0], n)  # away from sign's jump
    return q, qd, rng.uniform(-3, 3, n)


def test_rnea_derivatives_fixed(fixed):
    ref, rng = fixed
    for _ in range(4):
        _rnea_derivatives_fixed_trial(ref, rng)


def _rnea_derivatives_fixed_trial(ref, rng):
    q, qd, qdd = _fixed_state(ref, rng)
    tau, dq, dqd, A = dr.rnea_derivatives(ref, q, qd, qdd)
    _close(tau, dr.rnea(ref, q, qd, qdd), "tau")
    _close(dq, dr.central_jacobian(lambda x: dr.rnea(ref, x, qd, qdd), q), "dtau/dq")
    _close(dqd, dr.central_jacobian(lambda x: dr.rnea(ref, q, x, qdd), qd), "dtau/dqd")
    _close(A, dr.central_jacobian(lambda x: dr.rnea(ref, q, qd, x), qdd), "A")
    np.testing.assert_allclose(A, A.T, atol=1e-12)
    # the friction's share of dtau/dqd is FV on the diagonal
    pdv = pin.computeRNEADerivatives(ref.model, ref.data, dr._fixed_q(ref, q),
                                     dr._fixed_v(ref, qd), dr._fixed_v(ref, qdd))[1]
    np.testing.assert_allclose(dqd - ref._cut(pdv), np.diag(ref.fv), atol=1e-12)
    # h = C q̇ is quadratic in q̇ with Christoffel symbols symmetric in their last two
    # indices (course eq. [49]), so ∂τ/∂q̇ = 2 C(q, q̇) + diag(FV): Pinocchio's Coriolis
    # matrix is the Christoffel one (the form of symgen's ``coriolis``)
    C = pin.computeCoriolisMatrix(ref.model, ref.data, dr._fixed_q(ref, q),
                                  dr._fixed_v(ref, qd))
    _close(dqd, 2 * ref._cut(C) + np.diag(ref.fv), "dtau/dqd = 2 C + diag(FV)")


def test_aba_derivatives_fixed(fixed):
    ref, rng = fixed
    for _ in range(4):
        _aba_derivatives_fixed_trial(ref, rng)


def _aba_derivatives_fixed_trial(ref, rng):
    q, qd, _ = _fixed_state(ref, rng)
    tau = rng.uniform(-5, 5, ref.n)
    qdd, dq, dqd, Minv = dr.aba_derivatives(ref, q, qd, tau)
    _close(qdd, dr.aba(ref, q, qd, tau), "qdd")
    _close(dr.rnea(ref, q, qd, qdd), tau, "rnea(aba(tau)) = tau")  # friction consistent
    _close(dq, dr.central_jacobian(lambda x: dr.aba(ref, x, qd, tau), q), "dqdd/dq")
    _close(dqd, dr.central_jacobian(lambda x: dr.aba(ref, q, x, tau), qd), "dqdd/dqd")
    _close(Minv, dr.central_jacobian(lambda x: dr.aba(ref, q, qd, x), tau), "Minv")
    # the identity of the issue: dqdd/dx = -A^-1 dtau/dx at qdd
    _, tq, tqd, A = dr.rnea_derivatives(ref, q, qd, qdd)
    _close(Minv @ A, np.eye(ref.n), "Minv A")
    _close(-Minv @ tq, dq, "-Minv dtau/dq")
    _close(-Minv @ tqd, dqd, "-Minv dtau/dqd")


def test_gravity_derivatives_fixed(fixed):
    ref, rng = fixed
    for _ in range(4):
        _gravity_derivatives_fixed_trial(ref, rng)


def _gravity_derivatives_fixed_trial(ref, rng):
    q, _, _ = _fixed_state(ref, rng)
    Q, dQ = dr.gravity_derivatives(ref, q)
    zero = np.zeros(ref.n)
    _close(Q, dr.rnea(ref, q, zero, zero), "Q = idm(q, 0, 0)")
    _close(dQ, dr.central_jacobian(lambda x: dr.gravity(ref, x), q), "dQ/dq")


def _tangent(ref, f, s):
    """∂f/∂δ through pin.integrate (Pinocchio's tangent at its q), in symgen's order."""
    J = dr.central_jacobian(f, s.pin_q(ref), lambda x, e: pin.integrate(ref.model, x, e),
                            dim=ref.model.nv)
    return J[:, ref.perm]


def _rotated(s, th):
    return dataclasses.replace(s, R0=s.R0 @ pin.exp3(np.asarray(th, float)))


def test_rnea_derivatives_floating(floating):
    ref, rng = floating
    for _ in range(3):
        _rnea_derivatives_floating_trial(ref, rng)


def _rnea_derivatives_floating_trial(ref, rng):
    s = dr.random_floating_state(ref, rng)
    F, dq, dv, A = dr.rnea_derivatives_floating(ref, s)
    _close(F, dr.rnea_floating(ref, s), "[F0; tau]")
    v, a = s.pin_v(ref), s.pin_a(ref)

    def at_q(qq):
        out = ref._vec(pin.rnea(ref.model, ref.data, qq, v, a)).copy()
        out[6:] += ref.friction(s.qd)
        return out

    def at_v(vv):  # symgen's order of v, Pinocchio's a held fixed
        w = np.zeros(ref.model.nv)
        w[ref.perm] = vv
        out = ref._vec(pin.rnea(ref.model, ref.data, s.pin_q(ref), w, a)).copy()
        out[6:] += ref.friction(vv[6:])
        return out

    _close(dq, _tangent(ref, at_q, s), "d[F0;tau]/d(delta q), tangent")
    _close(dv, dr.central_jacobian(at_v, v[ref.perm]), "d[F0;tau]/dv")
    assert np.abs(dq[:, :3]).max() == 0.0  # no dependence on the base position
    gam = dr.gravity_in_base(ref, s)
    _close(dq[:, 3:6], -A[:, :3] @ dr.skew(gam), "d/d(theta) = -A[:, :3] [R0^T g]x")


def test_floating_conventions(floating):
    """Pinocchio's convention against symgen's variables: differences of [F0; τ] in V0 and
    q̇ at fixed classical dV0, in R0 -> R0 exp([δθ]×), in dV0 (the inertia matrix)."""
    ref, rng = floating
    for _ in range(3):
        _floating_conventions_trial(ref, rng)


def _floating_conventions_trial(ref, rng):
    s = dr.random_floating_state(ref, rng)
    _, dq, dv, A = dr.rnea_derivatives_floating(ref, s)
    f = dr.rnea_floating
    d_V0 = dr.central_jacobian(lambda x: f(ref, dataclasses.replace(s, V0=x)), s.V0)
    d_qd = dr.central_jacobian(lambda x: f(ref, dataclasses.replace(s, qd=x)), s.qd)
    classical = np.hstack([d_V0, d_qd])
    _close(dr.to_classical(s, A, dv), classical, "to_classical (idm)")
    _close(dr.from_classical(s, A, classical), dv, "from_classical (idm)")
    _close(d_V0[:, :3], np.zeros((ref.n + 6, 3)), "(d/dv0) at fixed classical a0 = 0")
    d_th = dr.central_jacobian(lambda x: f(ref, _rotated(s, x)), np.zeros(3))
    _close(d_th, dq[:, 3:6], "R0 exp([theta]x) against the tangent")
    d_qj = dr.central_jacobian(lambda x: f(ref, dataclasses.replace(s, qj=x)), s.qj)
    _close(d_qj, dq[:, 6:], "joint columns")
    d_dV0 = dr.central_jacobian(lambda x: f(ref, dataclasses.replace(s, dV0=x)), s.dV0)
    _close(d_dV0, A[:, :6], "d[F0;tau]/d dV0 = A[:, :6]")


def test_aba_derivatives_floating(floating):
    ref, rng = floating
    for _ in range(3):
        _aba_derivatives_floating_trial(ref, rng)


def _aba_derivatives_floating_trial(ref, rng):
    s = dr.random_floating_state(ref, rng)
    tau, F0 = rng.normal(size=ref.n), rng.normal(size=6)
    vd, dq, dv, Minv = dr.aba_derivatives_floating(ref, s, tau, F0)
    _close(vd, dr.aba_floating(ref, s, tau, F0), "vdot")
    # back through the IDM in symgen's variables: dV0 classical
    s2 = dataclasses.replace(s, dV0=dr.classical_base_acceleration(s, vd), qdd=vd[6:])
    _close(dr.rnea_floating(ref, s2), np.r_[F0, tau], "idm(ddm) = [F0; tau]")
    u = np.zeros(ref.model.nv)
    u[:6] = F0
    u[ref.iv] = tau - ref.friction(s.qd)

    def at_q(qq):
        return ref._vec(pin.aba(ref.model, ref.data, qq, s.pin_v(ref), u)).copy()

    def at_v(vv):  # symgen's order of v
        return dr.aba_floating(ref, dataclasses.replace(s, V0=vv[:6], qd=vv[6:]), tau, F0)

    def at_u(uu):
        return dr.aba_floating(ref, s, uu[6:], uu[:6])

    _close(dq, _tangent(ref, at_q, s), "dvdot/d(delta q)")
    _close(dv, dr.central_jacobian(at_v, s.pin_v(ref)[ref.perm]), "dvdot/dv")
    _close(Minv, dr.central_jacobian(at_u, np.r_[F0, tau]), "Minv")
    # the identity dvdot/dx = -A^-1 d[F0; tau]/dx at vdot, in Pinocchio's convention
    _, tq, tv, A = dr.rnea_derivatives_floating(ref, s2)
    _close(Minv @ A, np.eye(ref.n + 6), "Minv A")
    _close(-Minv @ tq, dq, "-Minv dID/dq")
    _close(-Minv @ tv, dv, "-Minv dID/dv")

    # symgen's own outputs dV0 (classical a0) and qdd, in V0 and qd
    def classical(ss):
        w = dr.aba_floating(ref, ss, tau, F0)
        return np.r_[dr.classical_base_acceleration(ss, w), w[6:]]

    d_V0 = dr.central_jacobian(lambda x: classical(dataclasses.replace(s, V0=x)), s.V0)
    d_qd = dr.central_jacobian(lambda x: classical(dataclasses.replace(s, qd=x)), s.qd)
    _close(dr.to_classical(s, None, dv, rows="ddm"), np.hstack([d_V0, d_qd]),
           "to_classical (ddm)")
    _close(dr.from_classical(s, None, np.hstack([d_V0, d_qd]), rows="ddm"), dv,
           "from_classical (ddm)")


def test_gravity_derivatives_floating(floating):
    ref, rng = floating
    for _ in range(3):
        _gravity_derivatives_floating_trial(ref, rng)


def _gravity_derivatives_floating_trial(ref, rng):
    s = dr.random_floating_state(ref, rng)
    Q, dQ = dr.gravity_derivatives_floating(ref, s)

    def at_q(qq):
        return ref._vec(pin.computeGeneralizedGravity(ref.model, ref.data, qq)).copy()

    _close(dQ, _tangent(ref, at_q, s), "dQ/d(delta q)")
    A = dr.rnea_derivatives_floating(ref, s)[3]
    _close(dQ[:, 3:6], -A[:, :3] @ dr.skew(dr.gravity_in_base(ref, s)), "dQ/d(theta)")
    assert np.abs(dQ[:, :3]).max() == 0.0
    still = dataclasses.replace(s, V0=np.zeros(6), dV0=np.zeros(6), qd=np.zeros(ref.n),
                                qdd=np.zeros(ref.n))
    _close(Q, dr.rnea_floating(ref, still), "Q = idm_floating at rest")
