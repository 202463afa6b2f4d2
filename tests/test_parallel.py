"""Parallel robots (symgen's parallel table form): the bundled Delta, planar 3-RRR, 6-UPS
Gough-Stewart platform and five-bar, generated C (gcc, clang) and Python, against
independent references:

- ``helpers.parallel_reference``: each robot's physical description (closed-form IGM, DGM
  by three spheres or Newton, the constraint equations and their Gosselin-Angeles Jacobians
  by central differences) and its own Khalil-Kleinfinger equivalent tree (leg 0 carrying
  the platform) in Pinocchio with a 6D weld per cut leg: ``pin.constraintDynamics`` for
  the direct dynamics, G' rnea / G' crba G for the inverse dynamics and inertia;
- ``helpers.loop_reference.LoopReference``: numpy forward kinematics of symgen's table
  (form B) itself, for the closure residual on all six equations of every loop, and
  Pinocchio on the same tree for the rank of the closed regressor.

Platform coordinates: Delta (px, py, pz); 3-RRR (px, py, phi), the reference's own; hexapod
(p, psi, theta, phi) with R = Rz(psi) Ry(theta) Rx(phi) (the reference uses (p, R) and the
twist (v, omega) in the base frame: converted here); five-bar (Cx, Cy).
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from helpers.generated import generate
from helpers.loop_reference import LoopReference, _log3
from helpers.parallel_reference import Delta, GoughStewart, Planar3RRR, rpy
from helpers.tables import TABLE_PATHS

import symgen

ROOT = Path(__file__).resolve().parent.parent
REFS = {"delta": Delta, "planar3rrr": Planar3RRR, "hexapod": GoughStewart}
NAMES = ["delta", "planar3rrr", "hexapod", "fivebar"]
_REF: dict = {}


# -- the generated code and the references --------------------------------------------------
@pytest.fixture(scope="module", params=NAMES)
def par(request, generated_root):
    return _par(request.param, generated_root)


@pytest.fixture(scope="module", params=list(REFS))
def refpar(request, generated_root):
    return _par(request.param, generated_root)


def _par(name, root):
    from conftest import _CACHE

    if name not in _CACHE:
        _CACHE[name] = generate(TABLE_PATHS[name], root)
    if name not in _REF:
        _REF[name] = (REFS[name]() if name in REFS else None,
                      LoopReference.from_table(TABLE_PATHS[name]))
    ref, loops = _REF[name]
    return _CACHE[name], ref, loops


def call(g, name, *args, rtol=1e-12):
    """(status, outputs) of the generated C (gcc; clang agrees to 1e-13), the Python
    agreeing to ``rtol`` of each output's size (it raises Singular where C returns 1)."""
    status, out = g.c.call_status(name, *args)
    out = out if isinstance(out, list) else [out]
    for other in g.c_other.values():
        st2, o2 = other.call_status(name, *args)
        assert st2 == status
        for a, b in zip(out, o2 if isinstance(o2, list) else [o2]):
            np.testing.assert_allclose(a, b, rtol=0, atol=1e-13 * (1 + np.abs(a).max()))
    if status:
        with pytest.raises(g.py.Singular):
            getattr(g.py, name)(*args)
        return status, out
    py = getattr(g.py, name)(*args)
    py = py if isinstance(py, tuple) else (py,)
    for a, b in zip(out, py):
        np.testing.assert_allclose(np.ravel(b), a, rtol=0, atol=rtol * (1 + np.abs(a).max()))
    return status, out


def ok(g, name, *args):
    status, out = call(g, name, *args)
    assert not status, name
    return out[0] if len(out) == 1 else out


def newton(g) -> bool:
    return any(a.name == "x0" for a in g.c.functions["dgm_parallel"].args)


def platform(g):
    return g.robot.parallel["platform"]


def actuated(g) -> list[int]:
    return [k for k, f in enumerate(g.robot.joints) if f.mu == 1]


# -- coordinates ----------------------------------------------------------------------------
def to_x(ref, pose) -> np.ndarray:
    """symgen's platform coordinates of a reference pose."""
    if isinstance(ref, GoughStewart):
        p, R = pose
        return np.r_[p, np.arctan2(R[1, 0], R[0, 0]), np.arcsin(-R[2, 0]),
                     np.arctan2(R[2, 1], R[2, 2])]
    return np.asarray(pose, dtype=float)


def to_pose(ref, x):
    if isinstance(ref, GoughStewart):
        return (np.asarray(x[:3]), rpy(x[5], x[4], x[3]))
    return np.asarray(x, dtype=float)


def euler_rates(a) -> np.ndarray:
    """omega = E(a) (psi', theta', phi') for R = Rz(psi) Ry(theta) Rx(phi)."""
    psi, th = a[0], a[1]
    Rz = rpy(0, 0, psi)
    return np.c_[[0, 0, 1.0], Rz @ [0, 1.0, 0], Rz @ rpy(0, th, 0) @ [1.0, 0, 0]]


def twist(ref, x, xd) -> np.ndarray:
    """The reference's task rates from symgen's coordinate rates."""
    if isinstance(ref, GoughStewart):
        return np.r_[xd[:3], euler_rates(x[3:]) @ xd[3:]]
    return np.asarray(xd, dtype=float)


def task_acceleration(ref, x, xd, xdd) -> np.ndarray:
    """d/dt of the reference's task rates: omega' = E a'' + (dE/dt) a' (central
    differences of E along a')."""
    if not isinstance(ref, GoughStewart):
        return np.asarray(xdd, dtype=float)
    a, ad = x[3:], xd[3:]
    h = 1e-6
    dE = (euler_rates(a + h * ad) - euler_rates(a - h * ad)) / (2 * h)
    return np.r_[xdd[:3], euler_rates(a) @ xdd[3:] + dE @ ad]


def pose_error(ref, x, y) -> float:
    if isinstance(ref, GoughStewart):
        (p, R), (pp, RR) = to_pose(ref, x), to_pose(ref, y)
        return max(np.abs(p - pp).max(), np.linalg.norm(_log3(R.T @ RR)))
    return float(np.abs(np.asarray(x) - np.asarray(y)).max())


def wrapped(a) -> np.ndarray:
    return np.angle(np.exp(1j * np.asarray(a, dtype=float)))


def joint_error(robot, q1, q2) -> float:
    """Largest difference of joint values, revolute ones modulo 2 pi."""
    d = np.asarray(q1, dtype=float) - np.asarray(q2, dtype=float)
    rev = np.array([f.sigma == 0 for f in robot.joints])
    d[rev] = wrapped(d[rev])
    return float(np.abs(d).max())


def fivebar_poses(g, rng, count):
    """Five-bar platform coordinates: the DGM of random actuated joints within the limits,
    kept when each leg is in the working mode of the reference configuration (the sign of
    (B_i - A_i) x (C - B_i), from the table's frames in numpy): within the limits some
    leg also folds the other way, a pose the IGM reaches with other joint values."""
    loops = _REF["fivebar"][1]
    lims = [f.limits for f in g.robot.actuated]
    act = actuated(g)
    elbows = [f.j for f in g.robot.joints if f.mu == 0 and f.j not in
              g.robot.parallel["coordinates"]]
    bases = [g.robot.joints[k].j for k in act]

    def modes(qa, x):
        q = np.zeros(loops.n)
        q[act] = qa
        T = loops.transforms(q)
        out = []
        for a, b in zip(bases, elbows):
            A, B = T[a][:2, 3], T[b][:2, 3]
            u, v = B - A, np.asarray(x) - B
            out.append(np.sign(u[0] * v[1] - u[1] * v[0]))
        return out

    ref_modes = modes(np.zeros(len(act)), ok(g, "dgm_parallel", np.zeros(len(act)))[0])
    out = []
    while len(out) < count:
        qa = np.array([rng.uniform(lo, hi) for lo, hi in lims])
        x = ok(g, "dgm_parallel", qa)[0]
        if modes(qa, x) == ref_modes:
            out.append((x, qa))
    return out


_FIVEBAR_QA: dict = {}  # five-bar poses -> the actuated joints they were made from


def poses(g, ref, rng, count):
    if ref is None:
        out = fivebar_poses(g, rng, count)
        _FIVEBAR_QA.update({tuple(x): qa for x, qa in out})
        return [x for x, _ in out]
    return [to_x(ref, ref.random_pose(rng)) for _ in range(count)]


def ref_igm(g, ref, loops, x, near=None):
    """The actuated joints at x by the reference: its own IGM (the five-bar: the joints
    the pose was made from, or near ``near``: the table's legs through LoopReference's
    forward kinematics, below)."""
    if ref is not None:
        return ref.igm(to_pose(ref, x))
    if near is None and tuple(x) in _FIVEBAR_QA:
        return _FIVEBAR_QA[tuple(x)]
    return _fivebar_igm(g, loops, x, near)


def _fivebar_igm(g, loops, x, near=None):
    """Each proximal angle with |C - B_i(q_a)| = 0.3 (the distal length), B_i from the
    table's frames (numpy): the roots by a scan and bisection (and Newton from the limits
    and their middle), the one nearest ``near`` (else within the joint's limits). With
    ``near`` (a trajectory's previous step, a difference's centre), Newton from it first:
    a root within 0.02 rad of it is the nearest one (the two roots of a leg meet only where
    it stretches out, which the callers' poses avoid); otherwise the scan."""
    act = actuated(g)
    elbows = [f.j for f in g.robot.joints if f.mu == 0 and f.j not in
              g.robot.parallel["coordinates"]]
    qa = np.zeros(len(act))
    for i, (k, j) in enumerate(zip(act, elbows)):
        def F(v, k=k, j=j):
            q = np.zeros(loops.n)
            q[k] = v
            B = loops.transforms(q)[j][:3, 3]
            return (B[0] - x[0]) ** 2 + (B[1] - x[1]) ** 2 - 0.09

        if near is not None:
            v = near[i]
            for _ in range(30):
                d = (F(v + 1e-7) - F(v - 1e-7)) / 2e-7
                if not d:
                    break
                step = F(v) / d
                v -= step
                if abs(step) < 1e-15:
                    break
            if abs(F(v)) < 1e-14 and abs(v - near[i]) < 0.02:
                qa[i] = v
                continue
        grid = np.linspace(-np.pi, np.pi, 721)
        vals = [F(v) for v in grid]
        roots = []
        for a, b, fa, fb in zip(grid, grid[1:], vals, vals[1:]):
            if np.sign(fa) != np.sign(fb):
                for _ in range(60):
                    mid = (a + b) / 2
                    if np.sign(F(mid)) == np.sign(fa):
                        a = mid
                    else:
                        b = mid
                roots.append((a + b) / 2)
        lo, hi = g.robot.joints[k].limits
        for v in (lo, (lo + hi) / 2, hi):  # two roots closer than the grid: Newton
            for _ in range(50):
                d = (F(v + 1e-7) - F(v - 1e-7)) / 2e-7
                v = v - F(v) / d if d else v
            if abs(F(v)) < 1e-14:
                roots.append(v)
        qa[i] = min(roots, key=lambda v: abs(v - near[i]) if near is not None else
                    max(lo - v, v - hi, 0.0))
    return qa


def constraints(g, ref, loops, x, qa):
    """The legs' constraint equations F_i(x, q_a) by the reference."""
    if ref is not None:
        return ref.constraints(to_pose(ref, x), qa)
    act = actuated(g)
    elbows = [f.j for f in g.robot.joints if f.mu == 0 and f.j not in
              g.robot.parallel["coordinates"]]
    q = np.zeros(loops.n)
    q[act] = qa
    T = loops.transforms(q)
    return np.array([(T[j][0, 3] - x[0]) ** 2 + (T[j][1, 3] - x[1]) ** 2 - 0.09
                     for j in elbows])


# -- the tables -------------------------------------------------------------------------------
def test_bundled_tables_are_the_references():
    """robots/delta.yaml, planar3rrr.yaml and hexapod.yaml are what helpers.parallel_tables
    writes from the references' physical descriptions."""
    from helpers.parallel_tables import tables

    for name, text in tables().items():
        assert (ROOT / "robots" / f"{name}.yaml").read_text() == text, name


@pytest.mark.parametrize("name", NAMES)
def test_structure(name):
    """The parallel form is read: the platform, its coordinates, a leg per actuated joint,
    the direct geometric model's kind (closed form for the Delta and the five-bar)."""
    from symgen.multibody.parallel import analyze

    robot = symgen.load(TABLE_PATHS[name])
    st = analyze(robot)
    assert len(st.legs) == len(robot.actuated) == st.m
    assert st.dgm == {"delta": "spheres", "fivebar": "circles"}.get(name, "newton")
    assert all(lp.actuated in {f.j for f in robot.actuated} for lp in st.legs)


# -- geometry ---------------------------------------------------------------------------------
def test_closure_on_1000_poses(par):
    """On 1000 random platform poses of the working volume, igm_parallel (C; Python in one
    batch call) closes every loop of the table's tree on all six equations to 1e-12 in
    numpy forward kinematics, places the platform frame at the pose, and its actuated part
    is the reference's IGM."""
    g, ref, loops = par
    rng = np.random.default_rng(0)
    xs = poses(g, ref, rng, 1000)
    qs = []
    worst = worst_pose = worst_igm = 0.0
    act = actuated(g)
    P = platform(g)
    for k, x in enumerate(xs):
        if k < 30:  # C (gcc, clang) and Python
            status, (q,) = call(g, "igm_parallel", x)
        else:
            status, q = g.c.call_status("igm_parallel", x)
        assert status == 0
        qs.append(q)
        worst = max(worst, loops.closure_error(q))
        T = loops.transforms(q)[P]
        if ref is None:
            worst_pose = max(worst_pose, np.abs(T[:2, 3] - x).max(),
                             np.abs(T[:3, :3] - np.eye(3)).max())
        elif isinstance(ref, GoughStewart):
            worst_pose = max(worst_pose, pose_error(ref, x, to_x(ref, (T[:3, 3], T[:3, :3]))))
        elif isinstance(ref, Delta):
            worst_pose = max(worst_pose, np.abs(T[:3, 3] - x).max(),
                             np.abs(T[:3, :3] - np.eye(3)).max())
        else:
            worst_pose = max(worst_pose, np.abs(T[:2, 3] - x[:2]).max(),
                             abs(wrapped(np.arctan2(T[1, 0], T[0, 0]) - x[2])))
        if k < 200:
            worst_igm = max(worst_igm, np.abs(wrapped(q[act] - ref_igm(g, ref, loops, x))).max())
    assert worst < 1e-12
    assert worst_pose < 1e-12
    assert worst_igm < 1e-11
    batch = g.py.igm_parallel(np.array(xs))
    np.testing.assert_allclose(batch, np.array(qs), rtol=0, atol=1e-12)


def test_igm_dgm_identity(par):
    """DGM(IGM(x)) = x (Newton from the reference pose, the closed forms in the reference's
    assembly mode) and IGM(DGM(q_a)) = q_a on 200 random poses; the closed forms' other
    assembly mode meets the constraints too."""
    g, ref, loops = par
    rng = np.random.default_rng(1)
    x_ref = np.array([f.theta.subs(f.q, 0) if f.sigma == 0 else f.r.subs(f.q, 0)
                      for f in (g.robot.frame(j) for j in g.robot.parallel["coordinates"])],
                     dtype=float)
    act = actuated(g)
    for x in poses(g, ref, rng, 200):
        qa = ref_igm(g, ref, loops, x)
        if newton(g):
            y = ok(g, "dgm_parallel", qa, x_ref)
        else:
            y, other = ok(g, "dgm_parallel", qa)
            assert np.abs(constraints(g, ref, loops, other, qa)).max() < 1e-12
            assert np.abs(other - y).max() > 1e-3
        assert pose_error(ref, x, y) < 1e-11
        q = ok(g, "igm_parallel", y)
        assert np.abs(wrapped(q[act] - qa)).max() < 1e-11
        assert np.abs(constraints(g, ref, loops, y, qa)).max() < 1e-12


def test_dgm_branch_continuous(par):
    """Along a closed trajectory through the working volume, the DGM (Newton seeded by its
    previous answer; the closed forms alone) follows the platform: one assembly mode."""
    g, ref, loops = par
    x0 = np.array([float(f.theta.subs(f.q, 0) if f.sigma == 0 else f.r.subs(f.q, 0))
                   for f in (g.robot.frame(j) for j in g.robot.parallel["coordinates"])])
    prev, worst = x0, 0.0
    for t in np.linspace(0, 2 * np.pi, 400):
        if isinstance(ref, GoughStewart):
            x = x0 + np.array([0.08 * np.sin(t), 0.06 * np.sin(2 * t), 0.05 * np.cos(t) - 0.05,
                               0.1 * np.sin(t), 0.12 * np.cos(t) - 0.12, 0.1 * np.sin(3 * t)])
        elif isinstance(ref, Delta):
            x = x0 + np.array([0.12 * np.sin(t), 0.1 * np.sin(2 * t), 0.08 * np.cos(t)])
        elif ref is None:  # below C's reference height (above it the legs stretch out),
            # within the joints' limits
            x = x0 + np.array([0.04 * np.sin(t), -0.05 + 0.03 * np.cos(2 * t)])
        else:
            x = np.array([0.04 * np.sin(t), 0.03 * np.sin(2 * t), 0.25 * np.cos(t)])
        qa = ref_igm(g, ref, loops, x, None if prev is x0 else ok(g, "igm_parallel", prev)[
            actuated(g)])
        args = (qa, prev) if newton(g) else (qa,)
        status, out = g.c.call_status("dgm_parallel", *args)
        assert status == 0
        y = out if newton(g) else out[0]
        worst = max(worst, pose_error(ref, x, y))
        prev = y
    assert worst < 1e-11


def test_jacobians_against_differences(par):
    """A = dF/dx and B = -dF/dq_a (Gosselin-Angeles) against central differences of the
    reference's constraint equations; the IKM against the IGM's differences, the DKM its
    inverse, the singularity tests det B and det A of those matrices."""
    g, ref, loops = par
    rng = np.random.default_rng(3)
    h = 1e-6
    for x in poses(g, ref, rng, 10):
        qa = ref_igm(g, ref, loops, x)
        A, B = ok(g, "jacobians_parallel", x, qa)
        m = len(qa)
        A, B = A.reshape(m, m), B.reshape(m, m)
        E = np.eye(m)
        A_fd = np.array([(constraints(g, ref, loops, x + h * e, qa)
                          - constraints(g, ref, loops, x - h * e, qa)) / (2 * h) for e in E]).T
        B_fd = -np.array([(constraints(g, ref, loops, x, qa + h * e)
                           - constraints(g, ref, loops, x, qa - h * e)) / (2 * h) for e in E]).T
        np.testing.assert_allclose(A, A_fd, rtol=0, atol=1e-7 * (1 + np.abs(A).max()))
        np.testing.assert_allclose(B, B_fd, rtol=0, atol=1e-7 * (1 + np.abs(B).max()))
        xd = rng.normal(size=m)
        qda = ok(g, "ikm_parallel", x, qa, xd)
        qd_fd = (ref_igm(g, ref, loops, x + h * xd, qa)
                 - ref_igm(g, ref, loops, x - h * xd, qa)) / (2 * h)
        np.testing.assert_allclose(qda, qd_fd, rtol=0, atol=1e-7 * (1 + np.abs(qda).max()))
        np.testing.assert_allclose(ok(g, "dkm_parallel", x, qa, qda), xd, atol=1e-10)
        s = ok(g, "singularity_parallel", x, qa)
        np.testing.assert_allclose(s, [np.linalg.det(B_fd), np.linalg.det(A_fd)],
                                   rtol=1e-6, atol=1e-12)


# -- singular configurations --------------------------------------------------------------------
def test_unreachable_pose_and_nan_refused(par):
    """A pose out of every leg's reach: igm_parallel returns 1 with its outputs zero (never
    NaN), Python raises Singular; so does every model on NaN inputs, the DGM included."""
    g, ref, loops = par
    m = len(g.robot.parallel["coordinates"])
    far = np.full(m, 5.0)
    status, out = call(g, "igm_parallel", far)
    assert status == 1 and np.all(out[0] == 0)
    nan = np.full(m, np.nan)
    for name in ("igm_parallel", "idm_parallel", "ddm_parallel"):
        params = {i.name for i in g.programs[name].inputs if i.parameter}
        args = [np.full(a.size, 0.5 if a.name in params else np.nan)
                for a in g.c.functions[name].args if not a.is_output]
        status, out = call(g, name, *args)
        assert status == 1 and all(np.all(o == 0) for o in out)
    args = (nan, nan) if newton(g) else (nan,)
    status, out = call(g, "dgm_parallel", *args)
    assert status == 1 and all(np.all(o == 0) for o in out)


def test_delta_singularities_refused(generated_root):
    """Type 1 (leg 0 stretched: its forearm along its upper arm, B_00 = 0): ikm_parallel
    refuses, det B = 0; type 2 (the forearms parallel to the base plane, at every arm
    horizontal and the platform in their plane: det A = 0): dkm_parallel refuses, det A =
    0. Each with status 1 in C and Singular in Python, as ijacobian does."""
    g, ref, _ = _par("delta", generated_root)
    qa = np.zeros(3)
    # leg 0's elbow at (R + LA, 0, 0), its platform joint LB further along e_r
    x1 = np.array([ref.R + ref.LA + ref.LB - ref.r, 0.0, 0.0])
    status, _ = call(g, "ikm_parallel", x1, qa, np.ones(3))
    assert status == 1
    s = ok(g, "singularity_parallel", x1, qa)
    assert abs(s[0]) < 1e-12
    x2 = np.zeros(3)
    status, _ = call(g, "dkm_parallel", x2, qa, np.ones(3))
    assert status == 1
    assert abs(ok(g, "singularity_parallel", x2, qa)[1]) < 1e-12


def test_planar3rrr_type2_singularity_refused(generated_root):
    """A type-2 singularity of the assembled 3-RRR (p = 0, phi near -0.715: det A of the
    reference changes sign), located by bisection on the generated det A: there the DKM
    and the dynamics refuse (status 1, Singular), the IKM does not (det B far from 0)."""
    g, ref, _ = _par("planar3rrr", generated_root)

    def detA(phi):
        x = np.array([0.0, 0.0, phi])
        return ok(g, "singularity_parallel", x, ref.igm(x))[1]

    lo, hi = -0.70, -0.73
    assert np.sign(np.linalg.det(ref.jacobians(np.array([0, 0, lo]))[0])) != \
        np.sign(np.linalg.det(ref.jacobians(np.array([0, 0, hi]))[0]))
    for _ in range(80):
        mid = (lo + hi) / 2
        if np.sign(detA(mid)) == np.sign(detA(lo)):
            lo = mid
        else:
            hi = mid
    x = np.array([0.0, 0.0, lo])
    qa = ref.igm(x)
    assert abs(detA(lo)) < 1e-12
    assert call(g, "dkm_parallel", x, qa, np.ones(3))[0] == 1
    assert call(g, "idm_parallel", x, np.zeros(3), np.zeros(3))[0] == 1
    assert call(g, "ikm_parallel", x, qa, np.ones(3))[0] == 0


# -- dynamics -------------------------------------------------------------------------------------
def _state(ref, x, xd):
    """The reference tree's q, qd (its own joint order) at the pose and rates."""
    return ref.state(to_pose(ref, x), twist(ref, x, xd))


def test_inverse_dynamics_against_reference(refpar):
    """idm_parallel (platform coordinates) and idm_closed (actuated joints) against the
    reference's G' rnea on its own equivalent tree (Pinocchio), on random platform motions."""
    g, ref, loops = refpar
    rng = np.random.default_rng(5)
    for x in poses(g, ref, rng, 8):
        m = len(x)
        xd, xdd = 0.5 * rng.normal(size=m), rng.normal(size=m)
        tw, acc = twist(ref, x, xd), task_acceleration(ref, x, xd, xdd)
        tau_ref = ref.inverse_dynamics(to_pose(ref, x), tw, acc)
        scale = 1 + np.abs(tau_ref).max()
        tau = ok(g, "idm_parallel", x, xd, xdd)
        np.testing.assert_allclose(tau, tau_ref, rtol=0, atol=1e-8 * scale)
        q, qd = _state(ref, x, xd)
        qdd = ref.tree_accelerations(q, qd, acc)
        a = ref.ref.actuated
        extra = [x] if newton(g) else []
        tau_c = ok(g, "idm_closed", ref.igm(to_pose(ref, x)), *extra, qd[a], qdd[a])
        np.testing.assert_allclose(tau_c, tau_ref, rtol=0, atol=1e-8 * scale)


def test_direct_dynamics_against_constraint_dynamics(refpar):
    """ddm_closed (q_a'') and ddm_parallel (x'') against pin.constraintDynamics on the
    reference's tree (one 6D weld per cut leg); idm_parallel of ddm_parallel's answer gives
    the torques back."""
    g, ref, loops = refpar
    rng = np.random.default_rng(6)
    scale_tau = 200.0 if isinstance(ref, GoughStewart) else 5.0
    for x in poses(g, ref, rng, 6):
        m = len(x)
        xd = 0.5 * rng.normal(size=m)
        tau = scale_tau * rng.normal(size=m)
        pose, tw = to_pose(ref, x), twist(ref, x, xd)
        qdda_ref, acc_ref, _ = ref.direct_dynamics(pose, tw, tau)
        scale = 1 + np.abs(qdda_ref).max()
        qa = ref.igm(pose)
        q, qd = _state(ref, x, xd)
        extra = [x] if newton(g) else []
        qdda = ok(g, "ddm_closed", qa, *extra, qd[ref.ref.actuated], tau)
        np.testing.assert_allclose(qdda, qdda_ref, rtol=0, atol=1e-9 * scale)
        xdd = ok(g, "ddm_parallel", x, xd, tau)
        acc = task_acceleration(ref, x, xd, xdd)
        np.testing.assert_allclose(acc, acc_ref, rtol=0, atol=1e-8 * (1 + np.abs(acc_ref).max()))
        np.testing.assert_allclose(ok(g, "idm_parallel", x, xd, xdd), tau, rtol=0,
                                   atol=1e-10 * (1 + np.abs(tau).max()))


def test_inertia_matrices(refpar):
    """inertia_closed = the reference's G' crba G (Pinocchio); inertia_parallel = J' A_a J
    with J = dq_a/dx by differences of the reference's IGM; both positive definite."""
    g, ref, loops = refpar
    rng = np.random.default_rng(7)
    h = 1e-6
    for x in poses(g, ref, rng, 5):
        m = len(x)
        pose = to_pose(ref, x)
        Aa_ref = ref.actuated_inertia(pose)
        qa = ref.igm(pose)
        extra = [x] if newton(g) else []
        Aa = ok(g, "inertia_closed", qa, *extra).reshape(m, m)
        np.testing.assert_allclose(Aa, Aa_ref, rtol=0, atol=1e-9 * np.abs(Aa_ref).max())
        J = np.array([(ref.igm(to_pose(ref, x + h * e)) - ref.igm(to_pose(ref, x - h * e)))
                      / (2 * h) for e in np.eye(m)]).T
        L = ok(g, "inertia_parallel", x).reshape(m, m)
        np.testing.assert_allclose(L, J.T @ Aa_ref @ J, rtol=0,
                                   atol=1e-6 * np.abs(L).max())
        assert np.linalg.eigvalsh(L).min() > 0 and np.linalg.eigvalsh(Aa).min() > 0


@pytest.mark.parametrize("oversampling", [2, pytest.param(6, marks=pytest.mark.slow)])
def test_regressor_and_base_parameters(refpar, oversampling):
    """Gamma_a = Phi_x chi_closed (regressor_parallel) and Phi_a chi_closed
    (regressor_closed) equal the reference's inverse dynamics, chi_closed from
    base_parameters_closed of the tree's base parameters; as many closed-structure base
    parameters as the rank of G' Y over platform motions, up to the tree's own excess
    (below) (Y Pinocchio's joint torque
    regressor of symgen's tree on the parameters the table does not fix at 0 (the nonzero
    ones of each joint's body in Pinocchio, fixed frames' merged in), G = dq/dq_a of its
    loops by the numpy reference). The rank over ``oversampling`` times as many random
    platform motions as there are closed base parameters (m rows each: 2 m rows per
    closed base parameter), 6 times in the slow run."""
    from helpers.dynamics import gravity_values, pinocchio_dynamics, standard_values

    from symgen.models.dynamics import base_of

    pin = pytest.importorskip("pinocchio")
    g, ref, loops = refpar
    robot = g.robot
    base = base_of(robot)
    std = standard_values(robot, np.random.default_rng(0))
    values = {sp.Symbol(f"{k}{f.j}", real=True): std[f.j][k] for f in robot.frames
              for k in std[f.j]}
    chi = np.array([float(sp.sympify(v).subs(values)) for v in base.values])
    chi_c = ok(g, "base_parameters_closed", chi)
    rng = np.random.default_rng(8)
    model, ids, data = pinocchio_dynamics(robot, std, gravity_values(robot)[0])
    v_of = [model.joints[ids[f.j]].idx_v for f in robot.joints]
    live = np.concatenate([np.abs(model.inertias[j].toDynamicParameters()) > 1e-12
                           for j in range(1, model.njoints)])
    rows = []
    for x in poses(g, ref, rng, oversampling * len(chi_c)):
        m = len(x)
        xd, xdd = 0.5 * rng.normal(size=m), rng.normal(size=m)
        Phi = ok(g, "regressor_parallel", x, xd, xdd).reshape(m, -1)
        if len(rows) < 5 * m:
            tau_ref = ref.inverse_dynamics(to_pose(ref, x), twist(ref, x, xd),
                                           task_acceleration(ref, x, xd, xdd))
            np.testing.assert_allclose(Phi @ chi_c, tau_ref, rtol=0,
                                       atol=1e-8 * (1 + np.abs(tau_ref).max()))
        # symgen's tree at a closed motion: q from igm_parallel, qd = G qd_a and
        # qdd = G qdd_a + [0; w], G and the drift w from the numpy reference's loops
        q = ok(g, "igm_parallel", x)
        G = np.zeros((loops.n, m))
        G[loops.actuated] = np.eye(m)
        G[loops.passive] = loops.W(q)
        qd = G @ rng.normal(size=m)
        Jq, hq = loops.jacobian, 1e-4
        dJ = (8 * (Jq(q + hq * qd) - Jq(q - hq * qd)) - Jq(q + 2 * hq * qd)
              + Jq(q - 2 * hq * qd)) / (12 * hq)
        w = np.zeros(loops.n)
        w[loops.passive] = -np.linalg.lstsq(Jq(q)[:, loops.passive], dJ @ qd, rcond=1e-10)[0]
        qdd = G @ rng.normal(size=m) + w
        pq, pv, pa = np.zeros(model.nq), np.zeros(model.nv), np.zeros(model.nv)
        pq[v_of], pv[v_of], pa[v_of] = q, qd, qdd
        Y = pin.computeJointTorqueRegressor(model, data, pq, pv, pa)[v_of][:, live]
        rows.append(G.T @ Y)
    sv = np.linalg.svd(np.vstack(rows), compute_uv=False)
    rank = int((sv > 1e-9 * sv[0]).sum())
    # the tree's own count against Pinocchio's rank on open-tree states: where massless
    # virtual joints carry regrouped parameters of the platform (the hexapod's Euler
    # chain: ZZR4, XXR5 and ZZR5 all reduce to frame 6's YY when frames 4 and 5 are given
    # as 0), the ties leave one base parameter of them: no excess, in the tree or closed
    open_rows = []
    for _ in range(3 * len(chi)):
        pq, pv, pa = (np.zeros(model.nq) for _ in range(3))
        pq[v_of], pv[v_of], pa[v_of] = (rng.uniform(-1, 1, robot.dof) for _ in range(3))
        open_rows.append(pin.computeJointTorqueRegressor(model, data, pq, pv, pa)[v_of][:, live])
    sv = np.linalg.svd(np.vstack(open_rows), compute_uv=False)
    rank_tree = int((sv > 1e-9 * sv[0]).sum())
    assert len(chi) == rank_tree
    assert len(chi_c) == rank
    assert len(chi_c) < len(chi)


# -- the table form -----------------------------------------------------------------------------
FIVEBAR = (ROOT / "robots" / "fivebar.yaml").read_text()


@pytest.mark.parametrize("edit, where, message", [
    (("{XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, M: 0, IA: 0, FS: 0, "
      "FV: 0}}\n  - {j: 2", "{XX: 0, XY: 0, XZ: 0, YY: 0, YZ: 0, ZZ: 0, MX: 0, MY: 0, MZ: 0, "
      "M: 1, IA: 0, FS: 0, FV: 0}}\n  - {j: 2"), r"18:\d+: frames\[1\]\.inertia",
     "virtual joint: it must be massless and frictionless"),
    (("coordinates: [1, 2]", "coordinates: [2, 1]"), r"\d+:\d+: frames\[2\]\.ant",
     "the virtual joints must form a chain from the base"),
    (("coordinates: [1, 2]", "coordinates: [1, 4]"), r"\d+:\d+: frames\[4\]\.mu",
     "virtual joint of the platform .* must be passive"),
    (("platform: 3,", "platform: 4,"), r"15:\d+: parallel\.platform",
     "must be at the end of the virtual joints' chain"),
    ((("{j: 4, ant: 0, sigma: 0, mu: 1", "{j: 4, ant: 0, sigma: 0, mu: 0"),
      ("{j: 5, ant: 4, sigma: 0, mu: 0", "{j: 5, ant: 4, sigma: 0, mu: 1")),
     r"\d+:\d+: frames\[5\]\.mu", "its actuated joint must be joint 4"),
    (("coordinates: [1, 2]", "coordinates: [1, 9]"), r"15:\d+: parallel\.coordinates\[1\]",
     "frame 9 is not a frame of the tree"),
])
def test_parallel_table_errors(tmp_path, edit, where, message):
    """A parallel table that breaks the form: file:line:col, the field and what is wrong."""
    bad = tmp_path / "bad.yaml"
    text = FIVEBAR
    for old, new in (edit if isinstance(edit[0], tuple) else (edit,)):
        assert old in text
        text = text.replace(old, new)
    bad.write_text(text)
    with pytest.raises(symgen.TableError, match=f"bad.yaml:{where}.*{message}"):
        symgen.load(bad)


def test_parallel_table_with_a_frame_typo_gets_only_that_error(tmp_path):
    """A typo in a leg's frame (an unknown symbol) is the one problem said: not also a
    'parallel robot without cut frames' or a platform out of range, which the unread frames
    would otherwise suggest; a leg with two actuated joints or none is said at that leg; a
    cut frame given as the platform is said to be one."""
    delta = (ROOT / "robots" / "delta.yaml").read_text()
    bad = tmp_path / "bad.yaml"
    assert "d: 0.2," in delta
    bad.write_text(delta.replace("d: 0.2,", "d: Rb,", 1))
    with pytest.raises(symgen.TableError) as err:
        symgen.load(bad)
    lines = str(err.value).splitlines()
    assert lines and all("unknown symbol 'Rb'" in line for line in lines), lines
    # one actuated joint too many, or none, in leg 1: said at that leg (not at a joint of
    # another leg by the structure's count of degrees of freedom)
    for old, new, field, count in (("{j: 9, ant: 8, mu: 0,", "{j: 9, ant: 8, mu: 1,", 9, 2),
                                   ("{j: 8, ant: 0, mu: 1,", "{j: 8, ant: 0, mu: 0,", 8, 0)):
        assert old in delta
        bad.write_text(delta.replace(old, new))
        with pytest.raises(symgen.TableError, match=rf"frames\[{field}\]\.mu: leg 1 \(cut "
                           rf"frame 20, joints 8, 9, 10, 11\) has {count} actuated joints"):
            symgen.load(bad)
    cut = max(int(m) for m in re.findall(r"\{j: (\d+),[^}]*closes", delta))
    platform = re.search(r"platform: (\d+)", delta).group(0)
    bad.write_text(delta.replace(platform, f"platform: {cut}"))
    with pytest.raises(symgen.TableError, match=rf"parallel\.platform: frame {cut} .*it is a "
                                                "cut frame"):
        symgen.load(bad)


# -- other leg kinds ----------------------------------------------------------------------------
EXTRA = Path(__file__).resolve().parent / "tables_parallel"


@pytest.mark.parametrize("name", ["prr2"])
def test_other_leg_kinds(name, generated_root):
    """A planar 2-PRR (an actuated prismatic joint that moves each leg's centre S: the
    distance equation's quadratic; the DGM, two circles): on 200 random actuated values
    within the limits the DGM and the IGM are each other's inverse, close every loop of the
    table's tree to 1e-12 (numpy forward kinematics), and A xd = B qd_a holds along the
    DGM's central differences."""
    g = generate(EXTRA / f"{name}.yaml", generated_root)
    loops = LoopReference.from_table(EXTRA / f"{name}.yaml")
    act = actuated(g)
    lims = [f.limits for f in g.robot.actuated]
    rng = np.random.default_rng(10)
    worst = worst_id = worst_j = 0.0
    h = 1e-6
    virtual = [k for k, f in enumerate(g.robot.joints)
               if f.j in g.robot.parallel["coordinates"]]
    values = dict(g.robot.constant_symbols)
    offsets = np.array([float(sp.expand(g.robot.joints[k].r - g.robot.joints[k].q)
                              .xreplace(values)) for k in virtual])  # prismatic: r - q

    def c_ok(name, *args):  # the C alone after the first 20 samples (Python agrees there)
        status, out = g.c.call_status(name, *args)
        assert not status, (name, args)
        return out

    for k in range(200):
        qa = np.array([rng.uniform(lo, hi) for lo, hi in lims])
        x, _ = ok(g, "dgm_parallel", qa) if k < 20 else c_ok("dgm_parallel", qa)
        q = ok(g, "igm_parallel", x) if k < 20 else c_ok("igm_parallel", x)
        worst = max(worst, loops.closure_error(q))
        worst_id = max(worst_id, np.abs(q[act] - qa).max(), np.abs(q[virtual] + offsets - x).max())
        qd = rng.normal(size=len(qa))
        xd = (g.c.call("dgm_parallel", qa + h * qd)[0]
              - g.c.call("dgm_parallel", qa - h * qd)[0]) / (2 * h)
        A, B = (M.reshape(len(qa), len(qa)) for M in ok(g, "jacobians_parallel", x, qa))
        worst_j = max(worst_j, np.abs(A @ xd - B @ qd).max())
    assert worst < 1e-12 and worst_id < 1e-12 and worst_j < 1e-7


# -- the other languages ------------------------------------------------------------------------
def _parallel_functions(g) -> list[str]:
    """The parallel robot's own models and the closed structure's (not the tree's)."""
    return [n for n in g.programs if n.endswith(("_parallel", "_closed"))
            or n in ("passive", "loop_jacobian", "loop_rates")]


def _valid_inputs(g, ref, loops, rng, fname):
    """Inputs of ``fname`` at an assembled state: x a pose of the working volume, q_a its
    IGM, rates, torques and parameters random."""
    x = poses(g, ref, rng, 1)[0]
    qa = ref_igm(g, ref, loops, x)
    out = []
    for i in g.programs[fname].inputs:
        n = len(i.symbols)
        if i.parameter or i.name == "chi":
            out.append(rng.uniform(0.2, 0.8, n))
        elif i.name in ("x", "x0"):
            out.append(np.asarray(x, dtype=float))
        elif i.name == "qa":
            out.append(np.asarray(qa, dtype=float))
        elif i.name == "tau":
            out.append(5.0 * rng.normal(size=n))
        else:
            out.append(0.5 * rng.normal(size=n))
    return out


def test_parallel_models_in_cpp_and_matlab(generated_root, tmp_path):
    """The Delta's parallel and closed models in C++17 (g++ and clang++, -Wall -Wextra
    -Wpedantic -Werror, instantiated with double) equal the C, and in MATLAB/Octave (GNU
    Octave) equal the Python module, at assembled states (every function returns status 0
    there)."""
    import shutil
    import subprocess

    from helpers.generated import CLibrary

    from symgen.backends.c.printer import print_function
    from symgen.codegen import build as codegen

    g, ref, loops = _par("delta", generated_root)
    name = g.robot.name
    fnames = _parallel_functions(g)
    assert {"igm_parallel", "dgm_parallel", "idm_parallel", "ddm_parallel",
            "ddm_closed"} <= set(fnames)
    built = [codegen.BuiltModel(p, codegen.count_program(p), 0.0) for p in g.programs.values()]
    rng = np.random.default_rng(12)
    cases = [(f, _valid_inputs(g, ref, loops, rng, f)) for f in fnames]

    # C++: extern "C" wrappers instantiating the templates with double, against the C
    files = codegen.render(g.robot, built, ("cpp",))
    (tmp_path / f"{name}.hpp").write_text(files[f"{name}.hpp"])
    functions = {}
    for f in (print_function(g.programs[n], name) for n in fnames):
        object.__setattr__(f, "name", f.name[len(name) + 1:])
        functions[f.name] = f
    wrap = [f'#include "{name}.hpp"', 'extern "C" {']
    for f in functions.values():
        decl = ", ".join(f"{'double' if a.is_output else 'const double'}* {a.name}"
                         for a in f.args)
        wrap.append(f"{'int' if f.status else 'void'} {name}cpp_{f.name}({decl}) {{ return "
                    f"{name}::{f.name}<double>({', '.join(a.name for a in f.args)}); }}")
    (tmp_path / "wrap.cpp").write_text("\n".join(wrap + ["}"]) + "\n")
    compilers = [c for c in ("g++", "clang++") if shutil.which(c)]
    assert compilers, "no C++ compiler"
    for cxx in compilers:
        so = tmp_path / f"lib_{cxx.replace('+', 'x')}.so"
        res = subprocess.run([cxx, "-std=c++17", "-Wall", "-Wextra", "-Wpedantic", "-Werror",
                              "-O1", "-shared", "-fPIC", "-o", str(so),
                              str(tmp_path / "wrap.cpp")], capture_output=True, text=True)
        assert res.returncode == 0, res.stderr[-3000:]
        lib = CLibrary(so, f"{name}cpp", list(functions.values()))
        for fname, inputs in cases:
            a, b = lib.call_status(fname, *inputs), g.c.call_status(fname, *inputs)
            assert a[0] == b[0] and not b[0], fname
            for u, v in zip(a[1] if isinstance(a[1], list) else [a[1]],
                            b[1] if isinstance(b[1], list) else [b[1]]):
                np.testing.assert_allclose(u, v, rtol=0, atol=1e-13 * (1 + np.abs(v).max()),
                                           err_msg=fname)

    # MATLAB/Octave: one function file per model, against the Python module
    octave = shutil.which("octave-cli") or shutil.which("octave")
    if octave is None:
        pytest.skip("GNU Octave is not installed (the C++ was checked)")
    for fname, text in codegen.render(g.robot, built, ("matlab",)).items():
        (tmp_path / fname).write_text(text)
    script = [f"addpath('{tmp_path}');"]
    for k, (fname, inputs) in enumerate(cases):
        prog = g.programs[fname]
        outs = [f"o{k}_{j}" for j in range(len(prog.outputs))]
        flag = [f"s{k}"] if prog.guards else []
        args = ", ".join("[" + "; ".join(repr(float(v)) for v in x) + "]" for x in inputs)
        script.append(f"[{', '.join(outs + flag)}] = {name}_{fname}({args});")
        if flag:
            script.append(f"fprintf('singular %s %d\\n', '{fname}', s{k});")
        for j in range(len(outs)):
            script.append(f"fprintf('%s %d %s\\n', '{fname}', {j}, "
                          f"sprintf('%.17g ', o{k}_{j}));")
    (tmp_path / "run.m").write_text("\n".join(script) + "\n")
    res = subprocess.run([octave, "--no-gui", "--quiet", "--no-window-system",
                          str(tmp_path / "run.m")], capture_output=True, text=True,
                         timeout=300)
    assert res.returncode == 0, res.stderr[-3000:]
    got, singular = {}, {}
    for line in res.stdout.splitlines():
        parts = line.split()
        if parts and parts[0] == "singular":
            singular[parts[1]] = float(parts[2])
        elif len(parts) >= 2 and parts[0] in g.programs:
            got[(parts[0], int(parts[1]))] = np.array([float(v) for v in parts[2:]])
    for fname, inputs in cases:
        assert singular.get(fname, 0.0) == 0.0, fname
        py = getattr(g.py, fname)(*inputs)
        for j, r in enumerate(py if isinstance(py, tuple) else (py,)):
            r = np.ravel(r)
            np.testing.assert_allclose(got[(fname, j)], r, rtol=0,
                                       atol=1e-12 * (1 + np.abs(r).max()), err_msg=fname)


def test_closure_pickles_after_building():
    """A build of several tables sends each robot's results back from a worker process
    (``symgen build robots/*.yaml``): a parallel robot's closure pickles once it has
    written its programs (its per-program scratch holds local functions)."""
    import pickle

    from symgen.models import parallel_closure
    from symgen.models.robot_data import RobotData

    d = RobotData(symgen.load(TABLE_PATHS["fivebar"]))
    prog = parallel_closure.passive(d.closure)
    assert prog.outputs
    back = pickle.loads(pickle.dumps(d))
    assert back.closure.st.platform == d.closure.st.platform
