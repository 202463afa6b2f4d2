"""Floating-base models against Pinocchio with a free-flyer root joint (its velocity in the
base's local frame; its acceleration the spatial one, a_spatial = a0 - w0 x v0): the
generated C (gcc and clang) and Python of idm_floating (rnea), inertia_floating (crba),
ddm_floating (aba), com_floating (centerOfMass, jacobianCenterOfMass)."""

from __future__ import annotations

import numpy as np
import pytest
from helpers.dynamics import friction, pinocchio_dynamics, standard_values, std_vector
from helpers.generated import generate
from helpers.tables import TABLE_PATHS

pin = pytest.importorskip("pinocchio")

FLOATING = [name for name in ("floating_tree",) if name in TABLE_PATHS]


@pytest.fixture(scope="module", params=FLOATING)
def floating(request, generated_root):
    from conftest import _CACHE

    name = request.param
    if name not in _CACHE:
        _CACHE[name] = generate(TABLE_PATHS[name], generated_root)
    g = _CACHE[name]
    rng = np.random.default_rng(5)
    std = standard_values(g.robot, rng)
    model, ids, data = pinocchio_dynamics(g.robot, std, np.array([0.0, 0.0, -9.81]),
                                         floating=True)
    return g, std, model, data, rng


def _state(g, rng):
    n = g.robot.dof
    quat = pin.Quaternion(rng.normal(size=4)).normalized()
    s = dict(qj=rng.uniform(-1.2, 1.2, n), qd=rng.normal(size=n), qdd=rng.normal(size=n),
             R0=quat.toRotationMatrix(), pos=rng.normal(size=3), v0=rng.normal(size=3),
             w0=rng.normal(size=3), a_spatial=rng.normal(size=3), wd0=rng.normal(size=3))
    s["q"] = np.concatenate([s["pos"], quat.coeffs(), s["qj"]])
    s["v"] = np.concatenate([s["v0"], s["w0"], s["qd"]])
    s["a0"] = s["a_spatial"] + np.cross(s["w0"], s["v0"])  # classical
    return s


def _both(g, name, *args):
    """C (gcc; clang must agree) and Python, as flat arrays."""
    c = g.c.call(name, *args)
    for other in g.c_other.values():
        for x, y in zip(c, other.call(name, *args)):
            np.testing.assert_allclose(x, y, rtol=1e-13, atol=1e-13)
    py = getattr(g.py, name)(*args)
    py = py if isinstance(py, tuple) else (py,)
    outs = [np.ravel(x) for x in c] if isinstance(c, (list, tuple)) else [np.ravel(c)]
    for x, y in zip(outs, py):
        np.testing.assert_allclose(np.ravel(y), x, rtol=1e-12, atol=1e-12)
    return outs


def _params(g, std):
    s = std_vector(g.robot, std)
    return [s] if s.size else []


def test_idm_floating_against_rnea(floating):
    g, std, model, data, rng = floating
    for _ in range(20):
        s = _state(g, rng)
        a = np.concatenate([s["a_spatial"], s["wd0"], s["qdd"]])
        ref = pin.rnea(model, data, s["q"], s["v"], a)
        F0, tau = _both(g, "idm_floating", s["qj"], s["qd"], s["qdd"], np.r_[s["v0"], s["w0"]],
                        np.r_[s["a0"], s["wd0"]], s["R0"].ravel(), *_params(g, std))
        scale = 1.0 + np.abs(ref).max()
        np.testing.assert_allclose(F0, ref[:6], atol=1e-10 * scale)
        np.testing.assert_allclose(tau, ref[6:] + friction(g.robot, std, s["qd"]),
                                   atol=1e-10 * scale)


def test_inertia_floating_against_crba(floating):
    g, std, model, data, rng = floating
    n = g.robot.dof + 6
    for _ in range(20):
        s = _state(g, rng)
        M = pin.crba(model, data, s["q"])
        M = np.triu(M) + np.triu(M, 1).T
        (A,) = _both(g, "inertia_floating", s["qj"], *_params(g, std))
        np.testing.assert_allclose(A.reshape(n, n), M, atol=1e-12 * (1 + np.abs(M).max()))


def test_ddm_floating_against_aba(floating):
    g, std, model, data, rng = floating
    for _ in range(20):
        s = _state(g, rng)
        tau = rng.normal(size=g.robot.dof)
        fext = rng.normal(size=6)
        dV0, qdd = _both(g, "ddm_floating", s["qj"], s["qd"], np.r_[s["v0"], s["w0"]],
                         s["R0"].ravel(), tau, fext, *_params(g, std))
        # Pinocchio: the base's generalized force is the wrench in its frame; no friction
        ref = pin.aba(model, data, s["q"], s["v"],
                      np.r_[fext, tau - friction(g.robot, std, s["qd"])])
        a0_ref = ref[:3] + np.cross(s["w0"], s["v0"])
        scale = 1.0 + np.abs(ref).max()
        np.testing.assert_allclose(dV0, np.r_[a0_ref, ref[3:6]], atol=1e-9 * scale)
        np.testing.assert_allclose(qdd, ref[6:], atol=1e-9 * scale)


def test_com_floating_against_pinocchio(floating):
    g, std, model, data, rng = floating
    total = sum(i.mass for i in model.inertias)
    for _ in range(20):
        s = _state(g, rng)
        mass, c, Jc = _both(g, "com_floating", s["qj"], *_params(g, std))
        assert mass[0] == pytest.approx(total, rel=1e-14)
        pin.centerOfMass(model, data, s["q"])
        np.testing.assert_allclose(s["R0"] @ c + s["pos"], data.com[0], atol=1e-12)
        J = pin.jacobianCenterOfMass(model, data, s["q"])  # world axes, local base velocity
        np.testing.assert_allclose(s["R0"] @ Jc.reshape(3, -1), J, atol=1e-12)


def test_floating_table_errors(tmp_path):
    import symgen

    bad = tmp_path / "bad.yaml"
    bad.write_text("name: b\nbase: flying\nframes:\n  - {j: 1}\n")
    with pytest.raises(symgen.TableError, match=r"bad.yaml:2:7: base: expected fixed or "
                       "floating"):
        symgen.load(bad)
    bad.write_text("name: b\nbase_inertia: {M: 1}\nframes:\n  - {j: 1}\n")
    with pytest.raises(symgen.TableError, match="only a floating base"):
        symgen.load(bad)
    bad.write_text("name: b\nbase: floating\nbase_inertia: {M: -1}\nframes:\n  - {j: 1}\n")
    with pytest.raises(symgen.TableError, match="mass must not be negative"):
        symgen.load(bad)
